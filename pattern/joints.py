"""Nominal joint trajectories of a sampled gait: IK of the hip and both ankles."""

from __future__ import annotations

import numpy as np

from pattern.generator import LEFT, RIGHT, GaitSample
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
    hip = np.stack([sample.body_x, sample.body_z], axis=-1)
    hip_velocity = np.stack([sample.body_xd, np.zeros_like(sample.body_xd)], axis=-1)
    q, qdot = [], []
    for foot in (RIGHT, LEFT):
        ankle = np.stack([sample.ankle_x[:, foot], sample.ankle_z[:, foot]], axis=-1)
        ankle_velocity = np.stack([sample.ankle_xd[:, foot], sample.ankle_zd[:, foot]], axis=-1)
        angles = leg_ik(hip, ankle, robot)
        q.append(angles)
        qdot.append(leg_ik_velocity(angles, hip_velocity, ankle_velocity, robot))
    return np.concatenate(q, axis=-1), np.concatenate(qdot, axis=-1)
