"""Planar leg kinematics (paper eqs. 1-10): hip and ankle positions <-> joint angles.

Convention (see :mod:`residual_gait.pattern.params`): angles are rotations about +y, so a
positive pitch tilts a link's upper end forward and moves its lower end back.
For one leg with the torso upright:

* hip angle = thigh pitch phi_t;
* knee angle = shank pitch - thigh pitch, positive when flexed;
* ankle angle = foot pitch - shank pitch, so a flat foot has
  ankle = -(hip + knee) (eqs. 5-6).

A link of length l and pitch phi points from its upper joint to its lower
joint along l (-sin phi, -cos phi) in (x, z).

Inverse kinematics keeps the knee-forward solution (knee flexion > 0), as the
paper does. Joint arrays are ordered (hip, knee, ankle) per leg; a full pose
is (right hip, right knee, right ankle, left hip, left knee, left ankle), the
paper's theta_1..theta_6.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .arrays import stack_last
from .errors import UnreachableError
from .params import RobotParams

KNEE_MIN = np.radians(1.0)
"""Smallest knee flexion IK accepts [rad]; a straighter knee counts as unreachable."""
_COS_KNEE_MIN = float(np.cos(KNEE_MIN))


def _direction(pitch: np.ndarray) -> np.ndarray:
    """Unit vector (x, z) along a link of this pitch, upper to lower end; shape (..., 2)."""
    return np.stack([-np.sin(pitch), -np.cos(pitch)], axis=-1)


def leg_ik(hip: np.ndarray, ankle: np.ndarray, robot: RobotParams) -> np.ndarray:
    """Joint angles (hip, knee, ankle) [rad] that put the ankle at ``ankle`` with the foot flat.

    Args:
        hip: (..., 2) hip position (x, z) [m].
        ankle: (..., 2) ankle position (x, z) [m].
        robot: link lengths.

    Returns:
        (..., 3) angles [rad].

    Raises:
        UnreachableError: some target is farther than the leg reaches with
            the knee flexed by at least :data:`KNEE_MIN`, or closer than
            |l1 - l2|.
    """
    d = np.subtract(ankle, hip, dtype=float)
    return stack_last(*leg_ik_offsets(d[..., 0], d[..., 1], robot))


def leg_ik_offsets(dx: np.ndarray, dz: np.ndarray, robot: RobotParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`leg_ik` from the ankle's offsets from the hip, dx and dz [m]: (hip, knee, ankle) angle arrays [rad]."""
    l1, l2 = robot.thigh_length, robot.shank_length
    dist2 = dx * dx + dz * dz
    cos_knee = (dist2 - l1**2 - l2**2) / (2 * l1 * l2)
    if not (np.abs(cos_knee) <= _COS_KNEE_MIN).all():  # also catches NaN
        raise _unreachable(float(np.sqrt(np.max(np.where(np.isfinite(dist2), dist2, np.inf)))), robot)
    knee = np.arccos(cos_knee)
    direction = np.arctan2(-dx, -dz)  # pitch of the hip-to-ankle line
    thigh = direction - np.arctan2(l2 * np.sin(knee), l1 + l2 * np.cos(knee))
    return thigh, knee, -(thigh + knee)


def leg_ik_point(
    hip: tuple[float, float], ankle: tuple[float, float], robot: RobotParams
) -> tuple[float, float, float]:
    """:func:`leg_ik` for one pose in plain floats: (hip, knee, ankle) angles [rad].

    On one pose, ``math`` is about ten times faster than numpy. A test checks that both functions agree.

    Raises:
        UnreachableError: as :func:`leg_ik`.
    """
    dx, dz = ankle[0] - hip[0], ankle[1] - hip[1]
    angles = planar_leg_ik(dx, dz, robot.thigh_length, robot.shank_length)
    if math.isnan(angles[0]):
        dist2 = dx * dx + dz * dz
        raise _unreachable(math.sqrt(dist2) if math.isfinite(dist2) else math.inf, robot)
    return angles


def planar_leg_ik(dx: float, dz: float, thigh: float, shank: float) -> tuple[float, float, float]:
    """(hip, knee, ankle) angles [rad] for the ankle at (dx, dz) [m] from the hip, foot flat; NaNs out of reach.

    Args:
        dx, dz: ankle minus hip position [m].
        thigh, shank: link lengths [m].

    Only ``math`` on floats and no exceptions, so that numba compiles this same function for the env's
    per-step task-space residual (:mod:`residual_gait.envs.step_kernels`).
    """
    cos_knee = (dx * dx + dz * dz - thigh**2 - shank**2) / (2 * thigh * shank)
    if not abs(cos_knee) <= _COS_KNEE_MIN:  # also catches NaN
        return math.nan, math.nan, math.nan
    knee = math.acos(cos_knee)
    hip = math.atan2(-dx, -dz) - math.atan2(shank * math.sin(knee), thigh + shank * math.cos(knee))
    return hip, knee, -(hip + knee)


def _unreachable(distance: float, robot: RobotParams) -> UnreachableError:
    l1, l2 = robot.thigh_length, robot.shank_length
    longest = math.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * _COS_KNEE_MIN)
    return UnreachableError(
        f"ankle target out of reach: hip-ankle distance up to {distance:.4f} m, valid range "
        f"[{abs(l1 - l2):.4f}, {longest:.4f}] m"
    )


def leg_ik_velocity(
    angles: np.ndarray, hip_velocity: np.ndarray, ankle_velocity: np.ndarray, robot: RobotParams
) -> np.ndarray:
    """Joint velocities [rad/s] for given hip and ankle velocities (x, z) [m/s], foot kept flat.

    Args:
        angles: (..., 3) current (hip, knee, ankle) angles from :func:`leg_ik`.
        hip_velocity: (..., 2).
        ankle_velocity: (..., 2).
        robot: link lengths.

    Returns:
        (..., 3) joint velocities [rad/s].
    """
    rel = np.asarray(ankle_velocity, dtype=float) - np.asarray(hip_velocity, dtype=float)
    rates = leg_ik_rates(angles[..., 0], angles[..., 1], rel[..., 0], rel[..., 1], robot.thigh_length,
                         robot.shank_length)  # fmt: skip
    return stack_last(*rates)


def leg_ik_rates(
    hip: Any, knee: Any, rel_x: Any, rel_z: Any, l1: float, l2: float
) -> tuple[Any, Any, Any]:
    """:func:`leg_ik_velocity` from the hip and knee angles [rad], the ankle's velocity relative to the hip
    (rel_x, rel_z) [m/s] and the thigh and shank lengths l1, l2 [m]: (hip, knee, ankle) rates [rad/s].

    Arrays or floats alike; numba compiles this same function for the env's per-tick nominal joints
    (:mod:`residual_gait.envs.step_kernels`).
    """
    thigh = hip
    shank = hip + knee
    # d = l1 u(thigh) + l2 u(shank), u(phi) = (-sin, -cos), du/dphi = (-cos, sin).
    j11, j21 = -l1 * np.cos(thigh), l1 * np.sin(thigh)
    j12, j22 = -l2 * np.cos(shank), l2 * np.sin(shank)
    det = j11 * j22 - j12 * j21
    thigh_rate = (j22 * rel_x - j12 * rel_z) / det
    shank_rate = (-j21 * rel_x + j11 * rel_z) / det
    return thigh_rate, shank_rate - thigh_rate, -shank_rate


@dataclass(frozen=True)
class LegPose:
    """Forward kinematics of one leg. Positions (..., 2) as (x, z) [m], pitches (...,) [rad].

    Attributes:
        knee, ankle: joint positions.
        thigh_com, shank_com, foot_com: link CoM positions.
        thigh_pitch, shank_pitch, foot_pitch: absolute link pitches.
    """

    knee: np.ndarray
    ankle: np.ndarray
    thigh_com: np.ndarray
    shank_com: np.ndarray
    foot_com: np.ndarray
    thigh_pitch: np.ndarray
    shank_pitch: np.ndarray
    foot_pitch: np.ndarray


def leg_fk(hip: np.ndarray, angles: np.ndarray, robot: RobotParams, torso_pitch: np.ndarray | float = 0.0) -> LegPose:
    """Link positions of one leg from the hip position and (hip, knee, ankle) angles (eqs. 1-2).

    Args:
        hip: (..., 2) hip (x, z) [m].
        angles: (..., 3) joint angles [rad].
        robot: link lengths and CoM placements.
        torso_pitch: torso pitch [rad]; the hip angle is relative to the torso.

    Returns:
        The :class:`LegPose`.
    """
    hip = np.asarray(hip, dtype=float)
    angles = np.asarray(angles, dtype=float)
    thigh = torso_pitch + angles[..., 0]
    shank = thigh + angles[..., 1]
    foot = shank + angles[..., 2]
    u_thigh, u_shank = _direction(thigh), _direction(shank)
    knee = hip + robot.thigh_length * u_thigh
    ankle = knee + robot.shank_length * u_shank
    # Foot CoM in the foot frame: forward along the sole, up from the sole toward the ankle.
    forward = np.stack([np.cos(foot), -np.sin(foot)], axis=-1)
    down = _direction(foot)
    foot_com = ankle + robot.foot_com_forward * forward + (robot.ankle_height / 2) * down
    return LegPose(
        knee=knee,
        ankle=ankle,
        thigh_com=hip + robot.thigh_com_fraction * robot.thigh_length * u_thigh,
        shank_com=knee + robot.shank_com_fraction * robot.shank_length * u_shank,
        foot_com=foot_com,
        thigh_pitch=thigh,
        shank_pitch=shank,
        foot_pitch=foot,
    )
