"""ZMP of the full rigid-body model (Eslami et al. 2016; docs/method.md, "The multibody ZMP"): the paper's "actual ZMP".

For links i with mass m_i, CoM (x_i, z_i), pitch theta_i and pitch inertia I_i
about their CoM, with pitch about +y (see :mod:`residual_gait.pattern.params`):

    x_zmp = [sum m_i (zddot_i + g) x_i - sum m_i xddot_i z_i - sum I_i thetaddot_i]
            / sum m_i (zddot_i + g)

The links are the body (at the hip, raised by ``torso_com_above_hip``), and
each leg's thigh, shank and foot, placed by forward kinematics. Link
accelerations come from second-order central differences of the sampled
positions, so the time grid must be uniform and fine (1 ms is plenty).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .kinematics import leg_fk, leg_ik
from .params import GRAVITY, RobotParams


def link_states(
    hip: np.ndarray, joints: np.ndarray, robot: RobotParams
) -> list[tuple[float, float, np.ndarray, np.ndarray]]:
    """(mass [kg], inertia [kg m^2], CoM (..., 2) [m], pitch (...,) [rad]) of every link.

    Args:
        hip: (..., 2) hip positions.
        joints: (..., 6) joint angles, right leg then left.
        robot: link parameters.
    """
    hip = np.asarray(hip, dtype=float)
    body_com = hip + np.array([0.0, robot.torso_com_above_hip])
    links = [(robot.body_mass, robot.torso_inertia, body_com, np.zeros(hip.shape[:-1]))]
    for leg in (joints[..., :3], joints[..., 3:]):
        pose = leg_fk(hip, leg, robot)
        links += [
            (robot.thigh_mass, robot.thigh_inertia, pose.thigh_com, pose.thigh_pitch),
            (robot.shank_mass, robot.shank_inertia, pose.shank_com, pose.shank_pitch),
            (robot.foot_mass, robot.foot_inertia, pose.foot_com, pose.foot_pitch),
        ]
    return links


def zmp_from_links(
    masses: np.ndarray, inertias: np.ndarray, com: np.ndarray, com_acc: np.ndarray, pitch_acc: np.ndarray
) -> np.ndarray:
    """The multibody ZMP x [m].

    Args:
        masses: (n_links,) [kg].
        inertias: (n_links,) [kg m^2].
        com: (..., n_links, 2) CoM positions [m].
        com_acc: (..., n_links, 2) CoM accelerations [m/s^2].
        pitch_acc: (..., n_links) pitch accelerations [rad/s^2].
    """
    vertical = masses * (com_acc[..., 1] + GRAVITY)
    numerator = np.sum(vertical * com[..., 0] - masses * com_acc[..., 0] * com[..., 1] - inertias * pitch_acc, axis=-1)
    return numerator / np.sum(vertical, axis=-1)


def multibody_zmp(times: np.ndarray, hip: np.ndarray, joints: np.ndarray, robot: RobotParams) -> np.ndarray:
    """Actual ZMP x [m] of the robot following hip and joint trajectories on a uniform time grid.

    Args:
        times: (n,) uniformly spaced times [s], n >= 3.
        hip: (n, 2) hip positions (x, z) [m].
        joints: (n, 6) joint angles [rad].
        robot: link parameters.
    """
    dt = float(times[1] - times[0])
    links = link_states(hip, joints, robot)
    masses = np.array([m for m, _, _, _ in links])
    inertias = np.array([i for _, i, _, _ in links])
    com = np.stack([c for _, _, c, _ in links], axis=1)  # (n, links, 2)
    pitch = np.stack([p for _, _, _, p in links], axis=1)  # (n, links)
    return zmp_from_links(masses, inertias, com, second_derivative(com, dt), second_derivative(pitch, dt))


def second_derivative(samples: np.ndarray, dt: float) -> np.ndarray:
    """The second time derivative of samples on a uniform grid (axis 0, spacing ``dt`` [s], at least 3 samples):
    central differences of central differences, second-order one-sided at the ends."""
    return np.gradient(np.gradient(samples, dt, axis=0, edge_order=2), dt, axis=0, edge_order=2)


def static_com_x(hip: np.ndarray, joints: np.ndarray, robot: RobotParams) -> np.ndarray:
    """Whole-body CoM x [m] of a pose: where a static pose's ZMP must be."""
    links = link_states(hip, joints, robot)
    total = sum(m for m, _, _, _ in links)
    return np.asarray(sum(m * c[..., 0] for m, _, c, _ in links) / total)


STANDING_TOLERANCE = 1e-12
"""How near [m] :func:`standing_hip_offset` puts the standing CoM to the ankles."""


@lru_cache(maxsize=16)
def standing_hip_offset(robot: RobotParams) -> float:
    """Hip x minus ankle x [m] of the standing pose whose whole-body CoM, and so its static ZMP, is above the ankles.

    Standing is both ankles at x = 0 with the feet flat and the hip at ``robot.hip_height``. With the knees bent
    forward the legs' mass sits ahead of the hip-ankle line, so the hip stands behind the ankles. Solved by the
    secant method (the CoM is nearly linear in the hip's x).

    Raises:
        UnreachableError: no standing pose puts the CoM above the ankles within the legs' reach (another robot's
            parameters); ``leg_ik`` names the distance.
        RuntimeError: the search did not converge (it takes about 4 iterations for this robot).
    """
    ankle = np.array([0.0, robot.ankle_height])

    def com_x(hip_x: float) -> float:
        hip = np.array([hip_x, robot.hip_height])
        leg = leg_ik(hip, ankle, robot)
        return float(static_com_x(hip, np.concatenate([leg, leg]), robot))

    x0, x1 = 0.0, -0.01
    f0, f1 = com_x(x0), com_x(x1)
    for _ in range(50):
        if abs(f1) <= STANDING_TOLERANCE:
            return x1
        if f1 == f0:
            break
        x0, f0, x1 = x1, f1, x1 - f1 * (x1 - x0) / (f1 - f0)
        f1 = com_x(x1)
    raise RuntimeError(f"standing_hip_offset did not converge: the CoM is {f1:.3g} m from the ankles at {x1:.4f} m")
