"""Trajectory scores as `ceilsim eval` computes them (docs/evaluation.md).

A trajectory is a TUM file path or an (N, 8) array of rows ``t tx ty tz qx qy qz qw`` (the
camera optical frame in the world, as ``Simulation.trajectory()`` and ``read_tum`` give).
"""
import os

from . import _ceilsim


def _trajectory(x):
    if isinstance(x, (str, os.PathLike)):
        return _ceilsim.read_tum(os.fspath(x))
    return x


def ate(truth, est, align="se3", max_diff=0.02, offset=0.0):
    """Absolute trajectory error, metres. align: "se3" | "sim3" | "none".

    Returns a dict: rmse, mean, median, max, min, std, count (of the translation errors),
    associated, scale, align, alignment (4 x 4 applied to est), errors (per associated pair).
    """
    return _ceilsim._ate(_trajectory(truth), _trajectory(est), align, max_diff, offset)


def rpe(truth, est, delta=1.0, all_pairs=False, align="se3", max_diff=0.02, offset=0.0):
    """Relative pose error over segments of `delta` metres travelled along the truth.

    Returns a dict: delta_m, pairs, associated, translation_per_metre (m/m),
    rotation_deg_per_metre, translation_m and rotation_deg (dicts of rmse, mean, ...).
    Raises ValueError when no pair spans delta.
    """
    return _ceilsim._rpe(_trajectory(truth), _trajectory(est), delta, all_pairs, align,
                         max_diff, offset)
