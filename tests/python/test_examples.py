"""examples/python run (a few frames each); the Open3D one only where Open3D is installed."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "python"


def run(script, *args):
    r = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)],
                       capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_render_dataset_writes_the_frames_and_trajectories(tmp_path):
    out = tmp_path / "d.npz"
    run("render_dataset.py", "--out", out, "--frames", "3", "--size", "16x12")
    d = np.load(out)
    assert d["range"].shape == d["depth"].shape == (4, 12, 16)
    assert d["truth"].shape == d["odometry"].shape == (4, 8)
    f = 8 / np.tan(np.radians(30))
    np.testing.assert_allclose(d["K"], [[f, 0, 7.5], [0, f, 5.5], [0, 0, 1]])
    assert (d["depth"] <= d["range"] + 1e-6).all() and d["range"].max() > 0


def test_the_open3d_slam_example_runs():
    pytest.importorskip("open3d")
    out = run("own_slam_open3d.py", "--frames", "3")
    assert "Open3D ICP (yours)" in out and "ceilsim built-in ICP" in out and "ATE" in out
