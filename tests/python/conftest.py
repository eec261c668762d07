"""Shared fixtures: the ceilsim executable, and a 5 m box world made in the test's folder."""
import os
import subprocess

import pytest


@pytest.fixture
def cli():
    """Runs `ceilsim ARGS...`; returns stdout (fails the test on a non-zero exit)."""
    binary = os.environ["CEILSIM_BINARY"]

    def run(*args):
        r = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        assert r.returncode == 0, f"ceilsim {' '.join(map(str, args))}: {r.stderr}"
        return r.stdout

    return run


@pytest.fixture
def box_world(tmp_path):
    """5 m x 5 m, 200 x 200 cells of 0.025 m with a one-cell wall all round (a PGM): the free
    interior is x, y in [0.025, 4.975]; floor 0, ceiling 2.5 m."""
    n = 200
    pixels = bytearray(n * n)
    for i in range(n):
        pixels[i] = pixels[(n - 1) * n + i] = 255
        pixels[i * n] = pixels[i * n + n - 1] = 255
    (tmp_path / "box.pgm").write_bytes(b"P5\n200 200\n255\n" + bytes(pixels))
    path = tmp_path / "box.yaml"
    path.write_text("walls: box.pgm\nscale: 0.025\nfloor: 0.0\nceiling: 2.5\n")
    return path


def read_pfm(path):
    """PFM as CONVENTIONS.md fixes it (little-endian, rows bottom-to-top), independent of
    ceilsim's reader: -> (H, W) float32, row 0 the top."""
    import numpy as np

    data = open(path, "rb").read()
    header = data.split(b"\n", 3)
    assert header[0] == b"Pf"
    w, h = map(int, header[1].split())
    assert float(header[2]) < 0  # little-endian
    image = np.frombuffer(header[3], dtype="<f4", count=w * h).reshape(h, w)
    return image[::-1].astype(np.float32)
