"""What the controllers read: a sensed copy of the MuJoCo state, with the sensor model of ``realism``.

:func:`sense` copies ``qpos``, ``qvel`` and ``sensordata`` (the true state, or the delayed one,
:mod:`residual_gait.envs.latency`) into the sensed arrays and perturbs them in place:

* Gaussian noise on the joint angles and rates, the torso pitch and pitch rate, the hip position and velocity (x, z)
  and the whole-body CoM sensors (x, x velocity); ``draws`` holds this step's standard normal numbers;
* each sole's force/torque sensor: from the contact sensor's points, the foot's normal force ``F`` and pitch moment
  ``M = sum f_n (x - x_ankle)`` about its ankle; ``F + bias + noise`` and ``M + bias + noise``, low-passed, are
  written back as equivalent contact points per sole (``F`` at the ankle and ``M`` as a force couple), so that
  every reader of the contact sensors (the measured ZMP, the stabilizer's CoPs and forces, the contact flags) reads
  the sensed forces. Both soles together give the sensed ZMP ``sum (F x_ankle + M) / sum F``.

With every setting 0 the env does not call this: the controllers then read the true arrays themselves.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from residual_gait.envs.contact import FIELDS, FOUND, MAX_CONTACTS, NORMAL, POS_X
from residual_gait.envs.layout import (
    COM_X,
    COM_XD,
    JOINT0,
    LEFT_ANKLE_X,
    RIGHT_ANKLE_X,
    ROOT_PITCH,
    ROOT_X,
    ROOT_Z,
    SOLES,
    Layout,
)
from residual_gait.envs.realism import Realism

NOISE = Layout((("joint_position", 6), ("joint_velocity", 6), ("torso_pitch", 1), ("torso_rate", 1),
                ("hip_position", 2), ("hip_velocity", 2), ("com_position", 1), ("com_velocity", 1),
                ("sole_force_torque", 4)))  # fmt: skip
"""The standard normal draws of one control step, and the noise std per draw in ``params``: (right F, right M,
left F, left M) for the soles."""
N_DRAWS = NOISE.size
PARAMS = Layout((("std", N_DRAWS), ("force_sensor", 1), ("filter", 1)))
"""The float64 sensing params: each draw's std (its unit's), 1 if the force-sensor model is on, and the low-pass
factor per control step (0: no filter)."""
STD, FORCE_SENSOR, FILTER = PARAMS["std"], PARAMS["force_sensor"], PARAMS["filter"]
STATE = Layout((("bias", 4), ("filtered", 4), ("started", 1)))
"""The float64 sensing state of one episode: the soles' (F, M) biases [N, N m], their low-passed values, and 1
once the filter has its first reading."""
BIAS, FILTERED, STARTED = STATE["bias"], STATE["filtered"], STATE["started"]
N_PARAMS, N_STATE = PARAMS.size, STATE.size
COUPLE_ARM = 0.1
"""Arm of the force couple that carries a sole's sensed moment [m]."""


def sensing_params(realism: Realism, control_dt: float) -> np.ndarray:
    """The read-only params of ``realism`` for a control period of ``control_dt`` [s]."""
    std = {"joint_position": realism.joint_position_noise, "joint_velocity": realism.joint_velocity_noise,
           "torso_pitch": realism.torso_pitch_noise, "torso_rate": realism.torso_rate_noise,
           "hip_position": realism.com_position_noise, "hip_velocity": realism.com_velocity_noise,
           "com_position": realism.com_position_noise, "com_velocity": realism.com_velocity_noise,
           "sole_force_torque": np.array([realism.force_noise, realism.torque_noise] * 2)}  # fmt: skip
    params = np.zeros(N_PARAMS)
    for name, block in NOISE.slices.items():
        params[STD + block.start : STD + block.stop] = std[name]
    params[FORCE_SENSOR] = float(realism.force_sensor)
    if realism.force_filter_hz > 0.0:
        params[FILTER] = math.exp(-2.0 * math.pi * realism.force_filter_hz * control_dt)
    params.setflags(write=False)
    return params


def reset_state(state: np.ndarray, realism: Realism, rng: np.random.Generator) -> None:
    """A new episode's sensing state: the soles' biases drawn uniformly in +-``force_bias``, +-``torque_bias``."""
    state[:] = 0.0
    if realism.force_bias or realism.torque_bias:
        bounds = np.array([realism.force_bias, realism.torque_bias] * 2)
        state[BIAS : BIAS + 4] = rng.uniform(-bounds, bounds)


@numba.njit
def sense(qpos: np.ndarray, qvel: np.ndarray, sensordata: np.ndarray, addresses: np.ndarray, params: np.ndarray,
          draws: np.ndarray, state: np.ndarray, sensed_qpos: np.ndarray, sensed_qvel: np.ndarray,
          sensed_sensordata: np.ndarray) -> None:  # fmt: skip
    """The sensed copy of (``qpos``, ``qvel``, ``sensordata``) into the ``sensed_`` arrays (see the module)."""
    sensed_qpos[:] = qpos
    sensed_qvel[:] = qvel
    sensed_sensordata[:] = sensordata
    j0 = addresses[JOINT0]
    for i in range(6):
        sensed_qpos[j0 + i] += params[STD + i] * draws[i]
        sensed_qvel[j0 + i] += params[STD + 6 + i] * draws[6 + i]
    k = 12
    sensed_qpos[addresses[ROOT_PITCH]] += params[STD + k] * draws[k]
    sensed_qvel[addresses[ROOT_PITCH]] += params[STD + k + 1] * draws[k + 1]
    sensed_qpos[addresses[ROOT_X]] += params[STD + k + 2] * draws[k + 2]
    sensed_qpos[addresses[ROOT_Z]] += params[STD + k + 3] * draws[k + 3]
    sensed_qvel[addresses[ROOT_X]] += params[STD + k + 4] * draws[k + 4]
    sensed_qvel[addresses[ROOT_Z]] += params[STD + k + 5] * draws[k + 5]
    sensed_sensordata[addresses[COM_X]] += params[STD + k + 6] * draws[k + 6]
    sensed_sensordata[addresses[COM_XD]] += params[STD + k + 7] * draws[k + 7]
    if params[FORCE_SENSOR] == 0.0:
        return
    k += 8
    base, a = addresses[SOLES], params[FILTER]
    for foot in range(2):
        ankle = sensordata[addresses[RIGHT_ANKLE_X] if foot == 0 else addresses[LEFT_ANKLE_X]]
        start = base + foot * MAX_CONTACTS * FIELDS
        force, moment = 0.0, 0.0
        for slot in range(min(int(sensordata[start]), MAX_CONTACTS)):  # the sole's `found` contacts
            normal = sensordata[start + slot * FIELDS + NORMAL]
            force += normal
            moment += normal * (sensordata[start + slot * FIELDS + POS_X] - ankle)
        force += state[BIAS + 2 * foot] + params[STD + k + 2 * foot] * draws[k + 2 * foot]
        moment += state[BIAS + 2 * foot + 1] + params[STD + k + 2 * foot + 1] * draws[k + 2 * foot + 1]
        if state[STARTED] != 0.0:
            force = a * state[FILTERED + 2 * foot] + (1.0 - a) * force
            moment = a * state[FILTERED + 2 * foot + 1] + (1.0 - a) * moment
        state[FILTERED + 2 * foot], state[FILTERED + 2 * foot + 1] = force, moment
        for slot in range(MAX_CONTACTS):
            sensed_sensordata[start + slot * FIELDS + NORMAL] = 0.0
        # The force at the ankle, and the moment as a couple of +-M/d at ankle + d and at the ankle (no net force):
        # every reader's sums give F and F x_ankle + M, also for an unloaded sole that reads a moment.
        couple = moment / COUPLE_ARM
        sensed_sensordata[start + FOUND] = 3.0  # the three equivalent points below
        sensed_sensordata[start + NORMAL], sensed_sensordata[start + POS_X] = force, ankle
        sensed_sensordata[start + FIELDS + NORMAL] = couple
        sensed_sensordata[start + FIELDS + POS_X] = ankle + COUPLE_ARM
        sensed_sensordata[start + 2 * FIELDS + NORMAL] = -couple
        sensed_sensordata[start + 2 * FIELDS + POS_X] = ankle
    state[STARTED] = 1.0
