"""Simulation from Python: the same run as `ceilsim run`, an outside estimate, frames, errors."""
import json

import numpy as np
import pytest

import ceilsim

# A short run of the default world: 64 x 48 camera, Kinect noise, 5 % odometry noise, ICP.
SHORT = """\
world: default
seed: 4
camera: {width: 64, height: 48}
robot: {start: [1.5, 2.8, 20]}
trajectory:
  - drive: 0.25
  - turn: 25
  - drive: 0.2
"""


def box_scenario(box_world, **extra):
    """The box, no noise anywhere, camera 32 x 24 at (2.5, 2.5, 0.6) looking east."""
    s = {"world": str(box_world), "camera.width": 32, "camera.height": 24, "noise": "none",
         "odometry": "none", "localization.mode": "external", "robot.start": [2.5, 2.5, 0],
         "trajectory": [{"drive": 0.1}], "map.method": "report"}  # one frame makes points
    s.update(extra)
    return s


def run_python(scenario):
    sim = ceilsim.Simulation(scenario)
    sim.measure()  # the first view, before any motion, as `ceilsim run`
    for motion in sim.script:
        sim.step(motion)
    return sim


def test_a_step_sequence_equals_ceilsim_run(tmp_path, cli):
    path = tmp_path / "short.yaml"
    path.write_text(SHORT)
    cli("run", "--scenario", path, "--out", tmp_path / "cli", "--no-relocalize")
    sim = run_python(str(path))
    assert [m.kind for m in sim.script] == ["drive"] * 3 + ["turn"] * 3 + ["drive"] * 2
    sim.save(tmp_path / "py")
    for name in ["trajectory_true.txt", "trajectory_odom.txt", "trajectory_est.txt", "map.ply"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    # The arrays are the files' numbers (printed to 1e-9).
    est = ceilsim.read_tum(tmp_path / "cli" / "trajectory_est.txt")
    assert sim.trajectory("estimate").shape == (9, 8)
    np.testing.assert_allclose(sim.trajectory("estimate"), est, atol=1e-9, rtol=0)
    truth = ceilsim.read_tum(tmp_path / "cli" / "trajectory_true.txt")
    np.testing.assert_allclose(sim.ground_truth.trajectory(), truth, atol=1e-9, rtol=0)
    # metrics(): the keys of metrics.json, and its values where they are not timings.
    cli_metrics = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    py_metrics = sim.metrics()
    assert list(py_metrics) == list(cli_metrics)
    for key, value in cli_metrics.items():
        if not key.startswith("timing_ms.") and key != "wall_time_s":
            assert py_metrics[key] == value, key
    assert py_metrics["frames"] == 9 and py_metrics["localization.mode"] == "icp"


def test_ate_and_rpe_equal_ceilsim_eval(tmp_path, cli):
    path = tmp_path / "short.yaml"
    path.write_text(SHORT)
    cli("run", "--scenario", path, "--out", tmp_path, "--no-relocalize")
    truth, odom = tmp_path / "trajectory_true.txt", tmp_path / "trajectory_odom.txt"
    for align in ["se3", "sim3", "none"]:
        out = json.loads(cli("eval", "--truth", truth, "--est", odom, "--align", align,
                             "--delta", "0.2", "--json"))
        ate = ceilsim.eval.ate(truth, odom, align=align)
        assert ate["rmse"] > 1e-4  # 5 % odometry noise: a real error to compare
        for k in ["rmse", "mean", "median", "max", "min", "std"]:
            assert ate[k] == pytest.approx(out["ate"]["translation_m"][k], abs=1e-9, rel=0)
        assert ate["count"] == out["ate"]["translation_m"]["count"] == 9
        assert ate["scale"] == pytest.approx(out["scale"], abs=1e-9)
        # Arrays instead of paths: the same numbers.
        arrays = ceilsim.eval.ate(ceilsim.read_tum(truth), ceilsim.read_tum(odom), align=align)
        assert arrays["rmse"] == ate["rmse"]
        rpe = ceilsim.eval.rpe(truth, odom, delta=0.2, align=align)
        assert rpe["pairs"] == out["rpe"]["pairs"] > 0
        assert rpe["translation_per_metre"] == pytest.approx(
            out["rpe"]["translation_per_metre"], abs=1e-9, rel=0)
        assert rpe["rotation_deg"]["rmse"] == pytest.approx(
            out["rpe"]["rotation_deg"]["rmse"], abs=1e-9, rel=0)


def test_set_estimate_changes_the_map_and_not_the_truth(box_world):
    # The east wall's face is at x = 4.975, 2.475 m ahead of the true camera. Told the camera
    # is 0.1 m further east, the map puts the wall at x = 5.075; the truth does not move.
    exact, shifted = ceilsim.Simulation(box_scenario(box_world)), ceilsim.Simulation(
        box_scenario(box_world))
    for sim, dx in [(exact, 0.0), (shifted, 0.1)]:
        frame = sim.measure()
        assert sim.frame_open and sim.map_points().shape == (0, 3)  # waits for the estimate
        est = frame.estimate
        sim.set_estimate(ceilsim.Pose(est.x + dx, est.y, est.z, est.yaw))
        assert not sim.frame_open
    assert exact.map_points()[:, 0].max() == pytest.approx(4.975, abs=1e-5)
    assert shifted.map_points()[:, 0].max() == pytest.approx(5.075, abs=1e-5)
    np.testing.assert_array_equal(exact.ground_truth.trajectory(), shifted.ground_truth.trajectory())
    assert shifted.ground_truth.planar() == (2.5, 2.5, 0.0)
    # Scored against the truth: 0.1 m off in every frame, unaligned.
    ate = ceilsim.eval.ate(shifted.ground_truth.trajectory(), shifted.trajectory(), align="none")
    assert ate["rmse"] == pytest.approx(0.1, abs=1e-12)
    # The wall's points lie 0.1 m inside it (the floor's stay on the floor).
    assert shifted.metrics()["map.accuracy_max_m"] == pytest.approx(0.1, abs=1e-5)
    assert exact.metrics()["map.accuracy_max_m"] < 1e-5
    # The map's arrays, one row per point, weights >= 1, unit normals (the wall's is +-x).
    pts, w, n = shifted.map_points(), shifted.map_weights(), shifted.map_normals()
    assert len(pts) == len(w) == len(n) > 100 and w.min() >= 1 and w.dtype == np.uint32
    wall = (pts[:, 0] > 5.07) & (pts[:, 2] > 0.3)  # away from the floor's crease
    assert np.count_nonzero(wall) > 50
    np.testing.assert_allclose(np.abs(n[wall, 0]), 1.0, atol=1e-6)


def test_map_surfels_hold_the_fused_maps_fields(box_world):
    # Fused, no noise, true poses: three frames of the east wall (x = 4.975) from 2.375-2.475 m.
    sim = run_python(box_scenario(box_world, **{"map.method": "fused", "localization.mode": "odometry",
                                                "trajectory": [{"drive": 0.05}] * 3}))
    sf = sim.map_surfels()
    n = len(sf["position"])
    assert n > 50 and all(len(sf[k]) == n for k in ["normal", "radius", "sigma", "confidence", "range"])
    np.testing.assert_array_equal(sf["position"], sim.map_points())
    np.testing.assert_array_equal(sf["confidence"], sim.map_weights())
    assert sf["confidence"].dtype == np.uint32 and sf["confidence"].min() >= 2  # confirm_frames 2
    wall = (sf["position"][:, 0] > 4.9) & (sf["position"][:, 2] > 0.3)
    assert np.count_nonzero(wall) > 20
    np.testing.assert_allclose(sf["position"][wall, 0], 4.975, atol=1e-4)
    # Normals towards the sensor: the east wall's is -x.
    np.testing.assert_allclose(sf["normal"][wall], np.tile([-1.0, 0.0, 0.0], (np.count_nonzero(wall), 1)),
                               atol=1e-2)
    # Radius 1.5 r / (f cos i) clamped to [0.6, 1] x surfel_size 0.03 m: at 32 px over 60 deg a
    # pixel spans r / 27.7, far more than 0.03 m / 1.5 at 2.4 m, so every wall surfel is 0.03 m.
    np.testing.assert_allclose(sf["radius"][wall], 0.03, rtol=1e-2)
    wall_range = sf["range"][wall]
    assert wall_range.min() >= 2.3 and wall_range.max() <= 3.0  # 2.375 m ahead at the last frame
    assert (sf["sigma"][wall] > 0).all() and (sf["sigma"][wall] < 0.02).all()
    # The report's map keeps none of them.
    rep = run_python(box_scenario(box_world))
    rs = rep.map_surfels()
    assert len(rs["position"]) > 0 and not rs["normal"].any() and not rs["radius"].any()


def test_a_frame_holds_what_the_robot_got(box_world):
    sim = ceilsim.Simulation(box_scenario(box_world))
    first = sim.measure()
    frame = sim.step(ceilsim.Motion.drive(0.1))
    assert (first.index, frame.index) == (0, 1)
    assert frame.timestamp == pytest.approx(0.1)  # 10 steps per second
    assert frame.odometry == (0.1, 0.0, 0.0) and not frame.bumped
    assert frame.range.shape == (24, 32) and frame.range.dtype == np.float32
    # Rows 0-18 see the east wall, 2.375 m ahead now: row 18's ray drops 6.5 / f * 2.375 =
    # 0.557 m < 0.6 m (the sensor height) by then, row 19's 0.643 m: it sees the floor nearer.
    f = 16 / np.tan(np.radians(30))
    assert 6.5 / f * 2.375 < 0.6 < 7.5 / f * 2.375
    np.testing.assert_allclose(frame.depth[:19], 2.375, atol=2e-6)
    assert (frame.depth[19:] < 2.3).all()
    points = frame.points()  # body frame: x forward
    assert points.shape == (32 * 24, 3)
    assert np.count_nonzero(np.abs(points[:, 0] - 2.375) < 2e-6) == 19 * 32
    # The range image: the frame's own copy, handed out as a read-only view (no further copy).
    assert np.shares_memory(frame.range, frame.range) and not frame.range.flags.writeable
    assert not hasattr(frame, "truth")
    turn = sim.step(ceilsim.Motion.turn(0.5))
    assert turn.odometry == (0.0, 0.0, 0.5)
    assert sim.ground_truth.pose().yaw == pytest.approx(0.5)


def test_a_dict_of_dotted_keys_and_yaml_text_are_scenarios(box_world):
    text = f"world: {box_world}\ncamera: {{width: 16, height: 12}}\nrobot: {{start: [2, 2, 0]}}\n" \
           "trajectory: [{drive: 0.1}]\nnoise: none\n"
    a = run_python(text)
    b = run_python({"world": str(box_world), "camera": {"width": 16}, "camera.height": 12,
                    "robot.start": [2, 2, 0], "trajectory": [{"drive": 0.1}], "noise": "none"})
    assert a.camera.width == b.camera.width == 16
    np.testing.assert_array_equal(a.trajectory("odometry"), b.trajectory("odometry"))


def test_bad_scenarios_and_calls_raise_with_the_message(tmp_path, box_world):
    with pytest.raises(ValueError, match="scenario.camera: unknown key 'wdith'"):
        ceilsim.Simulation({"camera.wdith": 3})
    with pytest.raises(ValueError, match="localization.mode = 'magic' is not odometry"):
        ceilsim.Simulation({"localization.mode": "magic"})
    with pytest.raises(ValueError, match="'camera.width' is given twice"):
        ceilsim.Simulation({"camera.width": 3, "camera": {"width": 4}})
    with pytest.raises(FileNotFoundError, match="missing.yaml"):
        ceilsim.Simulation(str(tmp_path / "missing.yaml"))
    with pytest.raises(ValueError, match="is not free"):
        ceilsim.Simulation(box_scenario(box_world, **{"robot.start": [0.05, 2.5, 0]}))
    sim = ceilsim.Simulation(box_scenario(box_world, **{"localization.mode": "odometry"}))
    sim.measure()
    with pytest.raises(ValueError, match="needs mode 'external'"):
        sim.set_estimate(ceilsim.Pose(2.5, 2.5, 0.6))
    with pytest.raises(ValueError, match="ground_truth.trajectory"):
        sim.trajectory("true")
    with pytest.raises(ValueError, match="truth: expected an"):
        ceilsim.eval.ate(np.zeros((3, 7)), np.zeros((3, 8)))
    with pytest.raises(ValueError, match="align: 'se2' is not an alignment"):
        ceilsim.eval.ate(sim.trajectory(), sim.trajectory(), align="se2")
