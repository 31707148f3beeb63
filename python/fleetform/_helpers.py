"""Small helpers on top of the compiled core: tracking errors of a run, the wheel-torque map."""

from __future__ import annotations

import typing
from typing import Dict, Tuple

import numpy as np


def tracking_errors(
        robots: typing.Mapping[str, np.ndarray]) -> Dict[int, Tuple[np.ndarray, np.ndarray]]:
    """Per robot, the tracking error |P - p_d| (m) over time.

    ``robots`` is ``RunResult.robots`` or ``Simulation.history()["robots"]``. Returns
    ``{robot index: (t, error)}``, both 1-D arrays in time order.
    """
    t = np.asarray(robots["t"])
    index = np.asarray(robots["robot"])
    error = np.hypot(np.asarray(robots["px"]) - np.asarray(robots["pdx"]),
                     np.asarray(robots["py"]) - np.asarray(robots["pdy"]))
    out: Dict[int, Tuple[np.ndarray, np.ndarray]] = {}
    for i in np.unique(index):
        rows = index == i
        out[int(i)] = (t[rows], error[rows])
    return out


def wheel_torques(force: float, moment: float, wheel_radius: float = 0.05,
                  half_track: float = 0.5) -> Tuple[float, float]:
    """Wheel torques (tau_r, tau_l) in N m for a body force (N) and moment (N m).

    The inverse of the input map of the plant, B^-1 = r/2 [[1, 1/R], [1, -1/R]] (r: wheel
    radius, R: half track, both in m), as the built-in controllers use it.
    """
    k = 0.5 * wheel_radius
    return (k * (force + moment / half_track), k * (force - moment / half_track))
