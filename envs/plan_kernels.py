"""The multibody plan correction's node kernel, compiled with numba for the env's real-time replans.

:func:`pattern.plan_correction.node_errors` is plain loops over floats; this
module compiles that same function, with the compiled IK of
:mod:`envs.nominal`, and hands it to a :class:`~pattern.plan_correction.PlanCorrector`.
It compiles on first use (about 1.5 s once per process).
"""

from __future__ import annotations

import numba
import numpy as np

from envs.nominal import leg_ik, leg_ik_rates_compiled
from pattern.params import GaitParams, RobotParams
from pattern.plan_correction import DEFAULT_ITERATIONS, PlanCorrector, node_errors

_node_errors = numba.njit(node_errors)


@numba.njit
def node_errors_compiled(interval: np.ndarray, tau: np.ndarray, basis: np.ndarray, swing: np.ndarray,
                         feet: np.ndarray, com: np.ndarray, zmp: np.ndarray, footprints: np.ndarray,
                         robot: np.ndarray, out: np.ndarray) -> bool:  # fmt: skip
    """:func:`pattern.plan_correction.node_errors`, compiled, with the compiled IK."""
    return _node_errors(interval, tau, basis, swing, feet, com, zmp, footprints, robot, out, leg_ik,
                        leg_ik_rates_compiled)  # fmt: skip


def compiled_corrector(robot: RobotParams, gait: GaitParams, iterations: int = DEFAULT_ITERATIONS) -> PlanCorrector:
    """A :class:`~pattern.plan_correction.PlanCorrector` running the compiled kernel (same results, about 100x
    faster than the Python one)."""
    return PlanCorrector(robot, gait, iterations, kernel=node_errors_compiled)
