"""render(): the bytes of `ceilsim render`, numbers worked out by hand, zero-copy, threads."""
import threading
import time

import numpy as np
import pytest

import ceilsim
from conftest import read_pfm


def test_depth_of_the_box_wall_is_its_distance(box_world):
    # Camera at x = 2.5 looking east: the wall's face is at x = 4.975, so every pixel that sees
    # it has DEPTH 2.475 m; the middle rows (z = 1.25 +- 0.3 m at 2.475 m) see only that wall.
    world = ceilsim.World.load(box_world)
    cam = ceilsim.Camera(64, 48, hfov_deg=60, threads=1)
    depth = ceilsim.render(world, ceilsim.Pose(2.5, 2.5, 1.25), cam, depth=True)
    assert depth.shape == (48, 64) and depth.dtype == np.float32
    np.testing.assert_allclose(depth[20:28, :], 2.475, atol=2e-6)
    rng = ceilsim.render(world, ceilsim.Pose(2.5, 2.5, 1.25), cam)
    # RANGE along the ray through the pixel: depth / cos(angle to the axis); the corner pixel
    # (0, 0) looks along (f, W/2 - 0.5, H/2 - 0.5) with f = 32 / tan(30 deg).
    f = 32 / np.tan(np.radians(30))
    ray = np.array([f, 31.5, 23.5])
    expected = 2.475 * np.linalg.norm(ray) / f
    assert rng[0, 0] == pytest.approx(expected, abs=2e-5)


@pytest.mark.parametrize("depth", [False, True])
def test_bytes_equal_the_command_line_with_noise_and_a_seed(tmp_path, cli, depth):
    pose = "3.1,2.2,0.7,35,-4,1.5"
    out = tmp_path / "cli.pfm"
    args = ["render", "--world", "default", f"--pose={pose}", "--size", "96x72", "--hfov", "58",
            "--noise", "kinect", "--seed", "11", "--out", out]
    cli(*args, *(["--depth"] if depth else []))
    world = ceilsim.World.default()
    cam = ceilsim.Camera(96, 72, hfov_deg=58)
    image = ceilsim.render(world, ceilsim.Pose.parse(pose), cam, noise="kinect", seed=11,
                           depth=depth)
    expected = read_pfm(out)
    assert image.tobytes() == expected.tobytes()
    assert np.count_nonzero(image) > 0.5 * image.size  # not an empty image
    # Another seed is another image (the seed reaches the noise).
    other = ceilsim.render(world, ceilsim.Pose.parse(pose), cam, noise="kinect", seed=12,
                           depth=depth)
    assert other.tobytes() != image.tobytes()


def test_render_hands_its_buffer_over_without_a_copy():
    world = ceilsim.World.default()
    image = ceilsim.render(world, ceilsim.Pose(2, 2, 0.6), ceilsim.Camera(32, 24))
    assert not image.flags.owndata and image.base is not None  # the engine's vector, adopted
    assert image.flags.c_contiguous and image.flags.writeable
    image[0, 0] = 5.0  # the caller's own array


def test_world_wall_is_a_read_only_view_of_the_engine_grid(box_world):
    world = ceilsim.World.load(box_world)
    a, b = world.wall, world.wall
    assert a.shape == (200, 200) and a.dtype == np.uint8
    assert np.shares_memory(a, b)  # both views of the same engine buffer
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[1, 1] = 1
    assert a[0].all() and a[:, 0].all() and not a[1:-1, 1:-1].any()
    assert world.free_area == pytest.approx(198 * 198 * 0.025**2)
    info = world.info()
    assert info["cols"] == 200 and info["ceiling_m"] == 2.5 and info["warnings"] == []


def test_two_threads_render_at_once_and_both_get_the_right_bytes():
    world = ceilsim.World.default()
    cam = ceilsim.Camera(320, 240, threads=1)
    poses = [ceilsim.Pose.from_degrees(2.0 + 0.1 * i, 2.0, 0.6, 10 * i) for i in range(2)]
    reference = [ceilsim.render(world, p, cam, noise="kinect", seed=3).tobytes() for p in poses]
    intervals = [[], []]
    results = [[], []]

    def work(k):
        for _ in range(6):
            t0 = time.perf_counter()
            image = ceilsim.render(world, poses[k], cam, noise="kinect", seed=3)
            intervals[k].append((t0, time.perf_counter()))
            results[k].append(image.tobytes())

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(2):
        assert all(r == reference[k] for r in results[k])
    overlap = any(a0 < b1 and b0 < a1 for a0, a1 in intervals[0] for b0, b1 in intervals[1])
    assert overlap, "the renders never overlapped: is the GIL released?"


def test_bad_inputs_raise_with_the_engines_message(tmp_path):
    with pytest.raises(ValueError, match="camera: width"):
        ceilsim.Camera(0, 10)
    with pytest.raises(ValueError, match="camera.method: method 'fast' is not one of exact, march"):
        ceilsim.Camera(10, 10, method="fast")
    with pytest.raises(FileNotFoundError, match="nowhere.yaml"):
        ceilsim.World.load(tmp_path / "nowhere.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("walls: box.pgm\nscale: -1\n")
    with pytest.raises(ValueError, match="scale"):
        ceilsim.World.load(bad)
    world = ceilsim.World.default()
    with pytest.raises(ValueError, match="'bogus' is not one of none, kinect"):
        ceilsim.render(world, ceilsim.Pose(2, 2, 0.6), ceilsim.Camera(8, 6), noise="bogus")
    with pytest.raises(ValueError, match="needs 6 values"):
        ceilsim.Pose.parse("1,2")
    with pytest.raises(ValueError, match="not a rigid transform"):
        ceilsim.Pose.from_matrix(np.ones((4, 4)))
    with pytest.raises(FileNotFoundError, match="no_dir"):
        ceilsim.write_pfm(str(tmp_path / "no_dir" / "x.pfm"), np.zeros((2, 2), np.float32))


def test_pose_frames_follow_the_conventions():
    p = ceilsim.Pose.from_degrees(1, 2, 0.5, 90)
    T = p.matrix()  # world <- body: body x forward = world +y at yaw 90 deg
    np.testing.assert_allclose(T[:3, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(T[:3, 3], [1, 2, 0.5])
    O = p.optical_matrix()  # optical z forward = body x, optical x right = body -y
    np.testing.assert_allclose(O[:3, 2], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(O[:3, 0], [1, 0, 0], atol=1e-15)
    q = ceilsim.Pose.from_optical_matrix(O)
    assert q.yaw == pytest.approx(np.pi / 2) and q.x == pytest.approx(1)
