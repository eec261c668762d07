"""ceilsim from Python: the simulator's world, range camera, simulation loop and scores.

See docs/python.md. Units: metres and radians (degrees only where a name says ``_deg``).
Frames: CONVENTIONS.md (world x east, y north, z up; camera body x forward, y left, z up;
TUM trajectories of the camera optical frame x right, y down, z forward).
"""
from . import _ceilsim
from ._ceilsim import (
    Camera,
    Frame,
    GroundTruth,
    Motion,
    Pose,
    SensorNoise,
    World,
    back_project,
    range_to_depth,
    read_pfm,
    read_tum,
    render,
    write_pfm,
    write_png16,
    write_tum,
)
from ._scenario import scenario_text as _scenario_text
from . import eval  # noqa: E402  (ceilsim.eval.ate / ceilsim.eval.rpe)


class Simulation(_ceilsim._Simulation):
    """World + camera + robot + map, run step by step.

    ``scenario``: None (the default scenario: default world and tour), a path to a scenario
    YAML (str or os.PathLike), YAML text, or a dict of dotted keys such as
    ``{"camera.width": 80, "localization.mode": "external", "trajectory": [{"drive": 0.5}]}``
    (docs/scenario.md names every key; unknown keys raise ValueError naming the key).
    """

    def __init__(self, scenario=None):
        kind, text = _scenario_text(scenario)
        super().__init__(kind, text)


__all__ = [
    "Camera", "Frame", "GroundTruth", "Motion", "Pose", "SensorNoise", "Simulation", "World",
    "back_project", "eval", "range_to_depth", "read_pfm", "read_tum", "render", "write_pfm",
    "write_png16", "write_tum",
]
