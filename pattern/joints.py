"""Nominal joint trajectories of a sampled gait: IK of the hip and both ankles."""

from __future__ import annotations

import numpy as np

from pattern.arrays import stack_last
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
    hip = stack_last(sample.body_x, sample.body_z)[:, None, :]  # (n, 1, xz): the same hip for both legs
    hip_velocity = stack_last(sample.body_xd, np.zeros(n))[:, None, :]
    ankle = stack_last(sample.ankle_x, sample.ankle_z)  # (n, foot, xz), feet in RIGHT, LEFT order
    ankle_velocity = stack_last(sample.ankle_xd, sample.ankle_zd)
    q = leg_ik(hip, ankle, robot)  # (n, foot, joint): both legs in one call
    qd = leg_ik_velocity(q, hip_velocity, ankle_velocity, robot)
    return q.reshape(n, 6), qd.reshape(n, 6)
