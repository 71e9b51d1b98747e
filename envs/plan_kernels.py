"""The multibody plan correction's loops, compiled with numba for the env's real-time replans.

:func:`residual_gait.pattern.plan_correction.node_errors` and
:func:`~residual_gait.pattern.plan_correction.correction_passes` are plain loops over
floats; this module compiles those same functions, with the compiled IK of
:mod:`residual_gait.envs.nominal`, and hands them to a
:class:`~residual_gait.pattern.plan_correction.PlanCorrector`. They compile on first use
(a few seconds once per process).
"""

from __future__ import annotations

import numba
import numpy as np

from residual_gait.envs.nominal import leg_ik
from residual_gait.pattern.params import GaitParams, RobotParams
from residual_gait.pattern.plan_correction import DEFAULT_ITERATIONS, PlanCorrector, correction_passes, node_errors

_node_errors = numba.njit(node_errors)
_correction_passes = numba.njit(correction_passes)


@numba.njit
def node_errors_compiled(interval: np.ndarray, tau: np.ndarray, basis: np.ndarray, swing: np.ndarray,
                         feet: np.ndarray, com: np.ndarray, zmp: np.ndarray, footprints: np.ndarray,
                         robot: np.ndarray, shift: np.ndarray, out: np.ndarray) -> bool:  # fmt: skip
    """:func:`residual_gait.pattern.plan_correction.node_errors`, compiled, with the compiled IK."""
    return _node_errors(interval, tau, basis, swing, feet, com, zmp, footprints, robot, shift, out, leg_ik)


@numba.njit
def correction_passes_compiled(interval: np.ndarray, tau: np.ndarray, basis: np.ndarray, swing: np.ndarray,
                               feet: np.ndarray, fit: np.ndarray, com: np.ndarray, zmp: np.ndarray,
                               com_forcing: np.ndarray, zmp_forcing: np.ndarray, footprints: np.ndarray,
                               robot: np.ndarray, iterations: int, forcing: np.ndarray,
                               history: np.ndarray) -> int:  # fmt: skip
    """:func:`residual_gait.pattern.plan_correction.correction_passes`, compiled, with the compiled IK and
    node kernel."""
    return _correction_passes(interval, tau, basis, swing, feet, fit, com, zmp, com_forcing, zmp_forcing, footprints,
                              robot, iterations, forcing, history, leg_ik, _node_errors)  # fmt: skip


def compiled_corrector(robot: RobotParams, gait: GaitParams, iterations: int = DEFAULT_ITERATIONS,
                       solver: str = "fixed_point") -> PlanCorrector:  # fmt: skip
    """A :class:`~residual_gait.pattern.plan_correction.PlanCorrector` running the compiled loops (the Python
    results, about 100x faster), with the given ``solver``."""
    return PlanCorrector(robot, gait, iterations, kernel=node_errors_compiled, passes=correction_passes_compiled,
                         solver=solver)  # fmt: skip
