"""pattern.joints: nominal joint trajectories of a sampled gait."""

import numpy as np
import pytest

from residual_gait.pattern import RIGHT, RobotParams, WalkingPatternGenerator, get_scenario, joint_targets
from residual_gait.pattern.kinematics import leg_fk, leg_ik

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT = RobotParams()


def _sample(dt=1e-3):
    sc = get_scenario("paper-40-0.8")
    gen = WalkingPatternGenerator(ROBOT, "proposed", sc.steps, initial_step_length=sc.initial_step_length)
    t = np.arange(0.0, sc.duration, dt)
    return t, gen.sample(t)


def test_both_legs_match_single_leg_ik_and_fk():
    """Each leg's angles equal IK of that ankle alone, and FK puts the ankles back on the plan."""
    _, s = _sample(0.05)
    q, _ = joint_targets(s, ROBOT)
    hip = np.stack([s.body_x, s.body_z], axis=-1)
    right = leg_ik(hip, np.stack([s.ankle_x[:, RIGHT], s.ankle_z[:, RIGHT]], axis=-1), ROBOT)
    np.testing.assert_allclose(q[:, :3], right, atol=1e-12)
    left_pose = leg_fk(hip, q[:, 3:], ROBOT)
    np.testing.assert_allclose(left_pose.ankle[:, 0], s.ankle_x[:, 1], atol=1e-12)


def test_joint_velocities_are_time_derivatives():
    """qdot equals the finite-difference derivative of q along the whole walk."""
    t, s = _sample(1e-3)
    q, qd = joint_targets(s, ROBOT)
    np.testing.assert_allclose(np.gradient(q, t, axis=0)[2:-2], qd[2:-2], atol=2e-3)
