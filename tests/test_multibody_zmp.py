"""pattern.multibody_zmp: the actual ZMP of the rigid-body model."""

import numpy as np
import pytest

from residual_gait.pattern.kinematics import leg_ik
from residual_gait.pattern.multibody_zmp import multibody_zmp, standing_hip_offset, static_com_x, zmp_from_links
from residual_gait.pattern.params import GRAVITY, RobotParams

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT = RobotParams()


def _pose(hip_x, right_x, left_x):
    hip = np.array([hip_x, ROBOT.hip_height])
    right = leg_ik(hip, np.array([right_x, ROBOT.ankle_height]), ROBOT)
    left = leg_ik(hip, np.array([left_x, ROBOT.ankle_height]), ROBOT)
    return hip, np.concatenate([right, left])


def test_static_pose_zmp_is_com_projection():
    """A pose held still has its ZMP at the whole-body CoM's ground projection."""
    hip, q = _pose(0.05, -0.1, 0.2)
    t = np.arange(0, 0.01, 1e-3)
    hips = np.tile(hip, (t.size, 1))
    joints = np.tile(q, (t.size, 1))
    zmp = multibody_zmp(t, hips, joints, ROBOT)
    np.testing.assert_allclose(zmp, static_com_x(hip, q, ROBOT), atol=1e-12)


def test_point_mass_pendulum():
    """One accelerating point mass: zmp = x - z xddot / g (the LIPM)."""
    com = np.array([[[0.1, 0.8]]])
    acc = np.array([[[0.5, 0.0]]])
    zmp = zmp_from_links(np.array([10.0]), np.array([0.0]), com, acc, np.zeros((1, 1)))
    assert zmp[0] == pytest.approx(0.1 - 0.8 * 0.5 / GRAVITY)


def test_rotational_inertia_sign():
    """Pitching up-end-forward (positive theta-ddot about +y) moves the ZMP back by I thetaddot / (m g)."""
    zmp = zmp_from_links(
        np.array([10.0]), np.array([2.0]), np.array([[[0.0, 1.0]]]), np.zeros((1, 1, 2)), np.array([[1.0]])
    )
    assert zmp[0] == pytest.approx(-2.0 / (10.0 * GRAVITY))


def test_uniform_hip_velocity_does_not_move_zmp():
    """A pose gliding at constant velocity has the same ZMP as the static pose, shifted."""
    hip, q = _pose(0.0, -0.1, 0.1)
    t = np.arange(0, 0.05, 1e-3)
    hips = hip + np.outer(0.4 * t, [1.0, 0.0])
    zmp = multibody_zmp(t, hips, np.tile(q, (t.size, 1)), ROBOT)
    np.testing.assert_allclose(zmp - 0.4 * t, static_com_x(hip, q, ROBOT), atol=1e-9)


def test_standing_hip_offset_puts_the_whole_body_com_above_the_ankles():
    """Standing on flat feet with the ankles at 0 and the hip behind them by the offset, the CoM is at 0; with the
    knees bent forward the offset is behind the ankles, and the hip above the ankles has its CoM ahead."""
    ankle = np.array([0.0, ROBOT.ankle_height])

    def com_x(hip_x):
        hip = np.array([hip_x, ROBOT.hip_height])
        leg = leg_ik(hip, ankle, ROBOT)
        return float(static_com_x(hip, np.concatenate([leg, leg]), ROBOT))

    offset = standing_hip_offset(ROBOT)
    assert abs(com_x(offset)) < 1e-9  # [m]: far below a sole's 25 cm, far above rounding
    assert offset < -0.01 and com_x(0.0) > 0.01
