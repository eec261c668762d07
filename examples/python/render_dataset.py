#!/usr/bin/env python3
"""Renders a dataset to .npz: the default tour's frames (range, depth), the true and the
odometry trajectories (TUM rows) and the camera intrinsics.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/render_dataset.py --out tour.npz

Arrays in the file: range, depth (N, H, W) float32 metres (0 = no data); truth, odometry
(N, 8) rows t tx ty tz qx qy qz qw of the camera optical frame in the world (TUM);
K (3, 3) the pinhole matrix of the optical frame with pixel centres at integer (u, row), as
OpenCV and Open3D take it: fx = fy = f, cx = W/2 - 0.5, cy = H/2 - 0.5 (CONVENTIONS.md).
"""
import argparse

import numpy as np

import ceilsim


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="output .npz")
    ap.add_argument("--frames", type=int, default=0, help="stop after N motions (0: whole tour)")
    ap.add_argument("--size", default="320x240", help="WxH pixels")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    width, height = map(int, args.size.split("x"))
    # Dead reckoning is enough to drive the tour: no localization, the fastest loop.
    sim = ceilsim.Simulation({"camera.width": width, "camera.height": height, "seed": args.seed,
                              "localization.mode": "odometry"})
    frames = [sim.measure()]
    for i, motion in enumerate(sim.script):
        if args.frames and i >= args.frames:
            break
        frames.append(sim.step(motion))
    cam = sim.camera
    K = np.array([[cam.focal, 0, width / 2 - 0.5], [0, cam.focal, height / 2 - 0.5], [0, 0, 1]])
    np.savez_compressed(args.out,
                        range=np.stack([f.range for f in frames]),
                        depth=np.stack([f.depth for f in frames]),
                        truth=sim.ground_truth.trajectory(),
                        odometry=sim.trajectory("odometry"), K=K)
    print(f"{args.out}: {len(frames)} frames of {width} x {height}")


if __name__ == "__main__":
    main()
