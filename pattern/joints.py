"""Nominal joint trajectories of a sampled gait: IK of the hip and both ankles."""

from __future__ import annotations

import numpy as np

from pattern.generator import GaitSample
from pattern.kinematics import leg_ik, leg_ik_velocity
from pattern.params import RobotParams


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
    hip = np.broadcast_to(np.stack([sample.body_x, sample.body_z], axis=-1)[:, None, :], (n, 2, 2))
    hip_velocity = np.zeros((n, 2, 2))
    hip_velocity[..., 0] = sample.body_xd[:, None]
    ankle = np.stack([sample.ankle_x, sample.ankle_z], axis=-1)  # (n, foot, xz), feet in RIGHT, LEFT order
    ankle_velocity = np.stack([sample.ankle_xd, sample.ankle_zd], axis=-1)
    q = leg_ik(hip, ankle, robot)  # (n, foot, joint): both legs in one call
    qd = leg_ik_velocity(q, hip_velocity, ankle_velocity, robot)
    return q.reshape(n, 6), qd.reshape(n, 6)
