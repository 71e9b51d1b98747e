"""Nominal joint trajectories of a sampled gait: IK of the hip and both ankles."""

from __future__ import annotations

import numpy as np

from .generator import GaitSample
from .kinematics import leg_ik_offsets, leg_ik_rates
from .params import RobotParams


def joint_targets(sample: GaitSample, robot: RobotParams) -> tuple[np.ndarray, np.ndarray]:
    """Joint angles and velocities of the nominal gait, torso upright and feet flat.

    Args:
        sample: the gait at n times.
        robot: link lengths.

    Returns:
        (q, qdot), each (n, 6) in the order right hip, knee, ankle, left hip,
        knee, ankle [rad], [rad/s].

    Raises:
        UnreachableError: the plan asks for an ankle out of the leg's reach.
    """
    n = sample.body_x.shape[0]
    # (n, foot) arrays: both legs in one call, the same hip for both.
    dx = sample.ankle_x - sample.body_x[:, None]
    dz = sample.ankle_z - sample.body_z[:, None]
    q, qd = np.empty((n, 2, 3)), np.empty((n, 2, 3))
    q[..., 0], q[..., 1], q[..., 2] = angles = leg_ik_offsets(dx, dz, robot)
    hip_angle, knee_angle, _ = angles
    qd[..., 0], qd[..., 1], qd[..., 2] = leg_ik_rates(
        hip_angle, knee_angle, sample.ankle_xd - sample.body_xd[:, None], sample.ankle_zd,
        robot.thigh_length, robot.shank_length,
    )  # fmt: skip  # the hip moves horizontally
    return q.reshape(n, 6), qd.reshape(n, 6)
