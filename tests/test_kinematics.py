"""pattern.kinematics: IK/FK round trips and reachability."""

import numpy as np
import pytest

from residual_gait.pattern.errors import UnreachableError
from residual_gait.pattern.kinematics import leg_fk, leg_ik, leg_ik_point, leg_ik_rates, leg_ik_velocity, planar_leg_ik
from residual_gait.pattern.params import RobotParams

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT = RobotParams()


def test_fk_of_ik_is_identity():
    """FK(IK(p)) = p over a grid of reachable ankle targets, feet flat, knee forward."""
    rng = np.random.default_rng(1)
    hip = np.column_stack([rng.uniform(-0.3, 0.3, 500), np.full(500, 0.6)])
    ankle = np.column_stack([rng.uniform(-0.3, 0.3, 500), rng.uniform(0.12, 0.2, 500)])
    q = leg_ik(hip, ankle, ROBOT)
    pose = leg_fk(hip, q, ROBOT)
    np.testing.assert_allclose(pose.ankle, ankle, atol=1e-12)
    np.testing.assert_allclose(pose.foot_pitch, 0.0, atol=1e-12)
    assert np.all(q[:, 1] > 0)  # knee flexed forward
    assert np.all(pose.knee[:, 0] > hip[:, 0] + (ankle[:, 0] - hip[:, 0]) * 0.5 - 1e-9)


def test_single_pose_ik_matches_array_ik():
    """leg_ik_point (plain floats) gives leg_ik's angles, and refuses the same targets."""
    rng = np.random.default_rng(2)
    hip = np.column_stack([rng.uniform(-0.3, 0.3, 200), rng.uniform(0.55, 0.65, 200)])
    ankle = np.column_stack([rng.uniform(-0.3, 0.3, 200), rng.uniform(0.12, 0.2, 200)])
    expected = leg_ik(hip, ankle, ROBOT)
    got = [leg_ik_point(tuple(h), tuple(a), ROBOT) for h, a in zip(hip.tolist(), ankle.tolist())]
    np.testing.assert_allclose(got, expected, atol=1e-12)
    for target in ((0.7, 0.12), (0.0, 0.6), (float("nan"), 0.12)):
        with pytest.raises(UnreachableError, match="out of reach"):
            leg_ik_point((0.0, 0.6), target, ROBOT)


def test_unreachable_target_raises():
    """A target beyond the leg's reach raises a ValueError, never returns NaN."""
    with pytest.raises(ValueError, match="out of reach"):
        leg_ik(np.array([0.0, 0.6]), np.array([0.7, 0.12]), ROBOT)
    with pytest.raises(UnreachableError):
        leg_ik(np.array([0.0, 0.6]), np.array([0.0, 0.6]), ROBOT)
    with pytest.raises(UnreachableError):
        leg_ik(np.array([0.0, 0.6]), np.array([np.nan, 0.12]), ROBOT)


def test_ik_velocity_matches_finite_difference():
    """Joint velocities from the Jacobian equal the derivative of IK along a path."""
    t = np.linspace(0, 1, 2001)
    hip = np.column_stack([0.3 * t, np.full_like(t, 0.6)])
    ankle = np.column_stack([0.1 + 0.2 * np.sin(t), 0.12 + 0.05 * t**2])
    q = leg_ik(hip, ankle, ROBOT)
    qd = leg_ik_velocity(
        q, np.column_stack([np.full_like(t, 0.3), 0 * t]), np.column_stack([0.2 * np.cos(t), 0.1 * t]), ROBOT
    )
    np.testing.assert_allclose(np.gradient(q, t, axis=0)[5:-5], qd[5:-5], atol=1e-5)


def test_single_pose_functions_match_the_vectorised_ones():
    """planar_leg_ik and leg_ik_rates on floats (what numba compiles for the env) give leg_ik's and
    leg_ik_velocity's values."""
    l1, l2 = ROBOT.thigh_length, ROBOT.shank_length
    hip, ankle = np.array([0.05, 0.6]), np.array([0.2, 0.15])
    q = leg_ik(hip, ankle, ROBOT)
    np.testing.assert_allclose(planar_leg_ik(0.15, -0.45, l1, l2), q, atol=1e-12)
    qd = leg_ik_velocity(q, np.array([0.4, 0.0]), np.array([0.9, 0.3]), ROBOT)
    np.testing.assert_allclose(leg_ik_rates(float(q[0]), float(q[1]), 0.5, 0.3, l1, l2), qd, atol=1e-12)
    assert all(np.isnan(planar_leg_ik(2.0, 0.0, l1, l2)))  # out of reach


def test_standing_pose_geometry():
    """Ankle below the hip: the thigh leans forward, the shank back, symmetric about the knee."""
    q = leg_ik(np.array([0.0, 0.6]), np.array([0.0, 0.12]), ROBOT)
    assert q[0] == pytest.approx(-q[1] / 2)
    assert q[2] == pytest.approx(-(q[0] + q[1]))
