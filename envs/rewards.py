"""The reward of ``ResidualGaitEnv``: its terms, their keyword parameters and the compiled function that computes them.

Every term is one named entry of :data:`REWARD_TERMS` and one line of :func:`reward_terms`; its weight and kernel
widths are keyword arguments of the env, named and defaulted in :data:`REWARD_PARAMETERS`. The env's ``info`` has
each term as ``reward_<name>``, and the reward is their sum in this order. The formulas are those of the env's
class docstring (section "Rewards").

Adding a term: its name in :data:`REWARD_TERMS`, its parameters in :data:`REWARD_PARAMETERS`, its line in
:func:`reward_terms`, and its formula in the env's docstring.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numba
import numpy as np

from residual_gait.envs import nominal as nom
from residual_gait.envs.layout import (
    ACTION,
    JOINT0,
    PREVIOUS,
    ROOT_PITCH,
    ROOT_X,
    SCHEDULE_DRIFT,
    STEP_RESIDUAL,
    scalars,
)
from residual_gait.pattern.errors import InvalidParameterError, require_range

REWARD_TERMS: tuple[str, ...] = ("zmp", "tracking", "pitch", "action", "smoothness", "alive", "step", "schedule",
                                 "dcm")
"""The reward's terms, in the order they are summed."""
TERMS = scalars(REWARD_TERMS)
ZMP, TRACKING, PITCH, ACTION_COST, SMOOTHNESS, ALIVE, STEP_COST, SCHEDULE, DCM = (TERMS[n] for n in REWARD_TERMS)

REWARD_PARAMETERS: dict[str, tuple[float, float, float]] = {
    "zmp_weight": (1.0, 0.0, 100.0),
    "zmp_sigma": (0.05, 0.0, 10.0),
    "tracking_weight": (0.5, 0.0, 100.0),
    "tracking_joint_sigma": (0.15, 0.0, 10.0),
    "tracking_body_sigma": (0.05, 0.0, 10.0),
    "pitch_weight": (0.3, 0.0, 100.0),
    "pitch_sigma": (0.1, 0.0, 10.0),
    "action_weight": (0.05, 0.0, 100.0),
    "smoothness_weight": (0.05, 0.0, 100.0),
    "alive_weight": (0.5, 0.0, 100.0),
    "step_weight": (0.0, 0.0, 100.0),
    "schedule_weight": (0.0, 0.0, 100.0),
    "schedule_sigma": (0.1, 0.0, 10.0),
    "dcm_weight": (0.0, 0.0, 100.0),
    "dcm_sigma": (0.02, 0.0, 10.0),
}
"""The env's reward keywords: name -> (default, low, high). Weights lie in [low, high], kernel widths ("sigma", in the
unit of their error: m or rad) in (low, high]; ``alive_weight`` must exceed ``action_weight + smoothness_weight +
step_weight``."""
PARAMS = scalars(REWARD_PARAMETERS)
(ZMP_WEIGHT, ZMP_SIGMA, TRACKING_WEIGHT, TRACKING_JOINT_SIGMA, TRACKING_BODY_SIGMA, PITCH_WEIGHT, PITCH_SIGMA,
 ACTION_WEIGHT, SMOOTHNESS_WEIGHT, ALIVE_WEIGHT, STEP_WEIGHT, SCHEDULE_WEIGHT, SCHEDULE_SIGMA, DCM_WEIGHT,
 DCM_SIGMA) = (PARAMS[n] for n in REWARD_PARAMETERS)  # fmt: skip


def reward_parameters(values: Mapping[str, float]) -> dict[str, float]:
    """The reward keywords with their defaults filled in, checked; raises ``ValueError`` naming a bad one."""
    unknown = sorted(set(values) - set(REWARD_PARAMETERS))
    if unknown:
        valid = ", ".join(REWARD_PARAMETERS)
        raise InvalidParameterError(f"unknown keyword argument(s) {', '.join(unknown)}; the reward's are {valid}")
    resolved = {name: float(values.get(name, default)) for name, (default, _, _) in REWARD_PARAMETERS.items()}
    for name, (_, low, high) in REWARD_PARAMETERS.items():
        if name != "alive_weight":
            require_range(name, resolved[name], low, high, low_open=name.endswith("_sigma"))
    penalties = resolved["action_weight"] + resolved["smoothness_weight"] + resolved["step_weight"]
    require_range("alive_weight", resolved["alive_weight"], penalties, REWARD_PARAMETERS["alive_weight"][2],
                  low_open=True)  # fmt: skip
    return resolved


def parameter_array(values: Mapping[str, float]) -> np.ndarray:
    """The resolved reward keywords as the float64 array :func:`reward_terms` reads (read-only)."""
    params = np.array([values[name] for name in REWARD_PARAMETERS], dtype=np.float64)
    params.setflags(write=False)
    return params


@numba.njit
def reward_terms(qpos: np.ndarray, row: np.ndarray, joints: np.ndarray, addresses: np.ndarray, state: np.ndarray,
                 zmp_error: float, dcm_error: float, params: np.ndarray, terms: np.ndarray) -> float:  # fmt: skip
    """Each term of the reward into ``terms`` (:data:`TERMS`' layout), and their sum, added in order.

    Args:
        qpos: MuJoCo's positions after the physics step.
        row, joints: the tick's nominal row and joints (``residual_gait.envs.nominal``).
        addresses, state: the env's arrays (``residual_gait.envs.layout``).
        zmp_error: measured minus desired ZMP [m], NaN without contact.
        dcm_error: the whole-body CoM's DCM minus the plan's [m], NaN where the plan has no CoM reference.
        params: :func:`parameter_array`.
        terms: (len(REWARD_TERMS),) written.
    """
    j0, pitch = addresses[JOINT0], qpos[addresses[ROOT_PITCH]]
    joint_sq, action_sq, change_sq = 0.0, 0.0, 0.0
    for i in range(6):
        error = qpos[j0 + i] - joints[nom.Q + i]
        joint_sq += error * error
    for i in range(6):
        a = state[ACTION + i]
        change = a - state[PREVIOUS + i]
        action_sq += a * a
        change_sq += change * change
    body_error = qpos[addresses[ROOT_X]] - row[nom.BODY_X]
    track = joint_sq / params[TRACKING_JOINT_SIGMA] ** 2 + body_error**2 / params[TRACKING_BODY_SIGMA] ** 2
    zmp_scaled = zmp_error / params[ZMP_SIGMA]
    terms[ZMP] = params[ZMP_WEIGHT] * math.exp(-(zmp_scaled**2)) if math.isfinite(zmp_error) else 0.0
    terms[TRACKING] = params[TRACKING_WEIGHT] * math.exp(-track)
    terms[PITCH] = params[PITCH_WEIGHT] * math.exp(-((pitch / params[PITCH_SIGMA]) ** 2))
    terms[ACTION_COST] = -params[ACTION_WEIGHT] * action_sq / 6.0
    terms[SMOOTHNESS] = -params[SMOOTHNESS_WEIGHT] * change_sq / 24.0
    terms[ALIVE] = params[ALIVE_WEIGHT]
    landing, timing = state[STEP_RESIDUAL], state[STEP_RESIDUAL + 1]
    terms[STEP_COST] = -params[STEP_WEIGHT] * (landing * landing + timing * timing) / 2.0
    terms[SCHEDULE] = params[SCHEDULE_WEIGHT] * math.exp(-((state[SCHEDULE_DRIFT] / params[SCHEDULE_SIGMA]) ** 2))
    dcm_scaled = dcm_error / params[DCM_SIGMA]
    terms[DCM] = params[DCM_WEIGHT] * math.exp(-(dcm_scaled**2)) if math.isfinite(dcm_error) else 0.0
    total = terms[0]
    for k in range(1, terms.shape[0]):
        total += terms[k]
    return total
