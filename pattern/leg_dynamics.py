"""A leg's own inverse dynamics: the joint torques that move its links along a plan, as if it hung free from the hip.

A position servo ``tau = kp (q_target - q) + kv (qd_target - qd)`` makes torque only from a tracking error, so a
leg that must be accelerated and held against gravity lags its plan by about ``tau / kp``. Adding the torque the
plan needs to the target, ``q_target += tau / kp``, is the servo's torque feed-forward
(``ResidualGait(..., servo_feedforward=True)``). For the thigh, shank and foot (k = 1..3) of one leg, with CoMs
``r_k`` and accelerations ``a_k``, pitches about +y with accelerations ``theta_ddot_k`` and pitch inertias ``I_k``,
the torque of joint j at ``p_j`` (hip, knee, ankle) on the links below it is

    tau_j = sum_{k >= j} [(r_k - p_j) x m_k (a_k + g z)]_y + I_k theta_ddot_k,

with ``[u x v]_y = u_z v_x - u_x v_z``: the rate of their angular momentum about the joint, less gravity's
moment (Newton-Euler; the hip's own acceleration enters through ``a_k``). Ground contact is not in it: on a
stance foot these are the leg's own share of its torques, not the body's weight. Accelerations come from second
differences of the samples (:func:`~residual_gait.pattern.multibody_zmp.second_derivative`), as the multibody ZMP's do.
"""

from __future__ import annotations

import numpy as np

from .kinematics import leg_fk
from .multibody_zmp import second_derivative
from .params import GRAVITY, RobotParams


def leg_torques(hip: np.ndarray, angles: np.ndarray, dt: float, robot: RobotParams) -> np.ndarray:
    """Hip, knee and ankle torques [N m] (about +y, on the links below each joint) that move one leg, without
    ground contact and with the torso upright, along sampled hip positions and joint angles.

    Args:
        hip: (n, 2) hip positions (x, z) [m], sampled every ``dt``; n >= 3.
        angles: (n, 3) the leg's hip, knee and ankle angles [rad] at the same times.
        dt: the sample spacing [s], > 0.
        robot: link masses, inertias and lengths.

    Returns:
        (n, 3) torques [N m].
    """
    hip, angles = np.asarray(hip, dtype=float), np.asarray(angles, dtype=float)
    pose = leg_fk(hip, angles, robot)
    links = (
        (robot.thigh_mass, robot.thigh_inertia, pose.thigh_com, pose.thigh_pitch),
        (robot.shank_mass, robot.shank_inertia, pose.shank_com, pose.shank_pitch),
        (robot.foot_mass, robot.foot_inertia, pose.foot_com, pose.foot_pitch),
    )
    joints = (hip, pose.knee, pose.ankle)
    torques = np.zeros(angles.shape)
    for k, (mass, inertia, com, pitch) in enumerate(links):
        force = mass * (second_derivative(com, dt) + np.array([0.0, GRAVITY]))  # m_k (a_k + g z), (n, 2)
        spin = inertia * second_derivative(pitch, dt)
        for j in range(k + 1):
            arm = com - joints[j]
            torques[:, j] += arm[:, 1] * force[:, 0] - arm[:, 0] * force[:, 1] + spin
    return torques


def torso_hip_torque(hip: np.ndarray, dt: float, robot: RobotParams) -> np.ndarray:
    """The sum of the two hips' torques [N m] (about +y, on the legs) that moves the upright torso along sampled hip
    positions: ``-[(r_t - p) x m_t (a_t + g z)]_y = -c m_t xddot_hip``, with the torso's CoM ``r_t`` at ``c =
    robot.torso_com_above_hip`` above the hip ``p`` (the torso does not pitch, so its inertia needs no torque).

    In single support the stance hip must make this less the swing hip's torque: a stance servo that gets only its
    own leg's torque lets the swing leg's reaction pitch the torso (``servo_feedforward="stance_hip"`` of the env).

    Args:
        hip: (n, 2) hip positions (x, z) [m], sampled every ``dt``; n >= 3.
        dt: the sample spacing [s], > 0.
        robot: the torso's mass and CoM height.

    Returns:
        (n,) torques [N m].
    """
    hip = np.asarray(hip, dtype=float)
    return -robot.torso_com_above_hip * robot.body_mass * second_derivative(hip, dt)[:, 0]
