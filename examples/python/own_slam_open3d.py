#!/usr/bin/env python3
"""Your own SLAM in ceilsim's loop: Open3D point-to-plane ICP localizes the robot on the default
tour, its estimate goes back with set_estimate (so the map is built from it), and ceilsim
scores it against the truth beside its built-in localizer.

    bash tools/deps.sh --examples          # python3-open3d (only this example needs it)
    PYTHONPATH=build/python /usr/bin/python3 examples/python/own_slam_open3d.py [--frames N]

docs/python.md walks through it.
"""
import argparse
import math
import time

import numpy as np
import open3d as o3d

import ceilsim


def cloud(points):
    c = o3d.geometry.PointCloud()
    c.points = o3d.utility.Vector3dVector(points)
    return c


class PlanarIcpSlam:
    """Frame-to-model point-to-plane ICP (Open3D), predicted by odometry. The sensor height and
    pitch are the robot's own (it commands them), so only x, y and yaw are estimated, from the
    walls: points within max_range (the Kinect model's noise grows with the square of the
    depth) and between 0.1 m above the floor and 0.2 m below the ceiling."""

    def __init__(self, voxel=0.05, radius=6.0, max_correspondence=0.15, max_range=4.0,
                 band=(0.1, 2.3), gate=(0.05, math.radians(2.0))):
        self.voxel, self.radius, self.max_corr = voxel, radius, max_correspondence
        self.max_range, self.band, self.gate = max_range, band, gate
        self.model = o3d.geometry.PointCloud()
        self.x = self.y = self.yaw = None

    def pose(self, sensor):
        return ceilsim.Pose(self.x, self.y, sensor.z, self.yaw, sensor.pitch)

    def update(self, frame, sensor):
        """Returns the camera pose estimated for `frame`; `sensor` gives height and pitch."""
        if self.x is None:  # the first frame: the start the robot was told
            self.x, self.y, self.yaw = sensor.x, sensor.y, sensor.yaw
        else:  # predict: compose the odometry delta (base frame at the previous frame)
            dx, dy, dyaw = frame.odometry
            c, s = math.cos(self.yaw), math.sin(self.yaw)
            self.x, self.y = self.x + c * dx - s * dy, self.y + s * dx + c * dy
            self.yaw += dyaw
        predicted = self.pose(sensor).matrix()
        body = frame.points()
        world_z = body @ predicted[2, :3] + predicted[2, 3]
        keep = (np.linalg.norm(body, axis=1) < self.max_range) & (world_z > self.band[0]) & (
            world_z < self.band[1])
        scan = cloud(body[keep]).voxel_down_sample(self.voxel)
        if len(self.model.points) > 100 and len(scan.points) > 50:
            centre = predicted[:3, 3]
            box = o3d.geometry.AxisAlignedBoundingBox(centre - self.radius, centre + self.radius)
            target = self.model.crop(box)
            target.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(20))
            result = o3d.pipelines.registration.registration_icp(
                scan, target, self.max_corr, predicted,
                o3d.pipelines.registration.TransformationEstimationPointToPlane(),
                o3d.pipelines.registration.ICPConvergenceCriteria(max_iteration=30))
            refined = ceilsim.Pose.from_matrix(result.transformation)
            # A motion gate: a correction larger than odometry can be off by in one step is a
            # slide along a direction the scan does not constrain; keep the prediction then.
            moved = math.hypot(refined.x - self.x, refined.y - self.y)
            turned = abs(math.remainder(refined.yaw - self.yaw, 2 * math.pi))
            if result.fitness > 0.3 and moved < self.gate[0] and turned < self.gate[1]:
                self.x, self.y, self.yaw = refined.x, refined.y, refined.yaw
        estimate = self.pose(sensor)
        self.model += scan.transform(estimate.matrix())
        self.model = self.model.voxel_down_sample(self.voxel)
        return estimate


def score(name, sim, seconds):
    m = sim.metrics()
    truth = sim.ground_truth.trajectory()
    ate = ceilsim.eval.ate(truth, sim.trajectory("estimate"))
    odom = ceilsim.eval.ate(truth, sim.trajectory("odometry"))
    print(f"{name:<22} ATE {ate['rmse']:.4f} m (odometry {odom['rmse']:.4f} m, max "
          f"{ate['max']:.4f} m)  map accuracy {m['map.accuracy_mean_m']:.4f} m, completeness "
          f"{100 * m['map.completeness']:.1f} %  [{sim.frame_count} frames, {seconds:.0f} s]")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=0, help="stop after N motions (0: whole tour)")
    args = ap.parse_args()

    # Yours: the default scenario, but the robot does not localize itself.
    mine = ceilsim.Simulation({"localization.mode": "external"})
    slam = PlanarIcpSlam()
    t0 = time.time()
    frame = mine.measure()
    mine.set_estimate(slam.update(frame, mine.estimate))
    for i, motion in enumerate(mine.script):
        if args.frames and i >= args.frames:
            break
        frame = mine.step(motion)
        # mine.estimate: the odometry-propagated belief; only its height and pitch are used.
        mine.set_estimate(slam.update(frame, mine.estimate))
    mine_s = time.time() - t0

    # ceilsim's built-in localizer on the same scenario and motions.
    builtin = ceilsim.Simulation()
    t0 = time.time()
    builtin.measure()
    for i, motion in enumerate(builtin.script):
        if args.frames and i >= args.frames:
            break
        builtin.step(motion)
    builtin_s = time.time() - t0

    score("Open3D ICP (yours)", mine, mine_s)
    score("ceilsim built-in ICP", builtin, builtin_s)


if __name__ == "__main__":
    main()
