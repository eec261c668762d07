"""`cmake --install` puts an importable package under the prefix."""
import os
import subprocess
import sys


def test_cmake_install_gives_an_importable_package(tmp_path):
    subprocess.run([os.environ["CMAKE_COMMAND"], "--install", os.environ["CEILSIM_BUILD_DIR"],
                    "--prefix", str(tmp_path), "--component", "python"], check=True,
                   capture_output=True)
    site = [p for p in tmp_path.rglob("ceilsim/__init__.py")]
    assert len(site) == 1
    env = dict(os.environ, PYTHONPATH=str(site[0].parent.parent))
    code = ("import ceilsim; w = ceilsim.World.default(); "
            "img = ceilsim.render(w, ceilsim.Pose(2, 2, 0.6), ceilsim.Camera(8, 6)); "
            "print(ceilsim.__file__, img.shape)")
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True,
                         text=True).stdout
    assert out.startswith(str(tmp_path)) and "(6, 8)" in out
