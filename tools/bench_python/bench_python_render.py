#!/usr/bin/env python3
"""Overhead of rendering from Python: the median time of a 320 x 240 render through
ceilsim.render against the same renders in C++ (`ceilsim render --poses FILE --time`, which
times RenderRange alone), same poses, camera, noise and threads.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench_python/bench_python_render.py \
        --binary build/bin/ceilsim [--poses 200] [--noise kinect] [--threads 0]

Run it on a quiet machine; it prints both medians and the overhead in per cent.
"""
import argparse
import os
import subprocess
import tempfile
import time

import ceilsim


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", default="build/bin/ceilsim")
    ap.add_argument("--poses", type=int, default=200, help="renders per side")
    ap.add_argument("--size", default="320x240")
    ap.add_argument("--noise", default="none", choices=["none", "kinect"])
    ap.add_argument("--threads", type=int, default=0, help="render threads, 0 = all cores")
    args = ap.parse_args()
    width, height = map(int, args.size.split("x"))
    # Poses on a line through the default world's south-west room, turning as they go.
    poses = [f"{1.0 + 3.0 * i / args.poses:.4f},2.8,0.6,{(7 * i) % 360 - 180},0,0"
             for i in range(args.poses)]
    with tempfile.TemporaryDirectory() as tmp:
        pose_file = os.path.join(tmp, "poses.txt")
        with open(pose_file, "w") as f:
            f.write("\n".join(poses) + "\n")
        out = subprocess.run(
            [args.binary, "render", "--world", "default", "--poses", pose_file, "--size",
             args.size, "--noise", args.noise, "--threads", str(args.threads), "--time",
             "--out", os.path.join(tmp, "f{i}.pfm")],
            check=True, capture_output=True, text=True).stdout
        cpp_ms = float(out.split("median ")[1].split(" ms")[0])
        check = ceilsim.read_pfm(os.path.join(tmp, "f00.pfm"))

    world = ceilsim.World.default()
    cam = ceilsim.Camera(width, height, threads=args.threads)
    parsed = [ceilsim.Pose.parse(p) for p in poses]
    first = ceilsim.render(world, parsed[0], cam, noise=args.noise, seed=0, frame=0)
    assert first.tobytes() == check.tobytes(), "Python and C++ renders differ"
    ms = []
    for i, pose in enumerate(parsed):
        t0 = time.perf_counter()
        ceilsim.render(world, pose, cam, noise=args.noise, seed=0, frame=i)
        ms.append(1e3 * (time.perf_counter() - t0))
    py_ms = sorted(ms)[len(ms) // 2]  # the median as `ceilsim render --time` takes it
    print(f"render {args.size}, {args.poses} poses, noise {args.noise}, threads {args.threads}")
    print(f"  C++ (ceilsim render --time)  median {cpp_ms:.3f} ms")
    print(f"  Python (ceilsim.render)      median {py_ms:.3f} ms")
    print(f"  overhead                     {100 * (py_ms - cpp_ms) / cpp_ms:+.1f} %")


if __name__ == "__main__":
    main()
