"""envs.nominal: the per-walking-step evaluation at control ticks."""

import numpy as np
import pytest

from residual_gait.envs.nominal import RATE_OFFSET, SERVO_OFFSET, NominalTrajectory
from residual_gait.pattern import RobotParams, StepCommand, WalkingPatternGenerator, get_scenario, joint_targets
from residual_gait.pattern.leg_dynamics import leg_torques

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT = RobotParams()


def _trajectory():
    sc = get_scenario("paper-50-0.6")
    gen = WalkingPatternGenerator(ROBOT, "proposed", sc.steps, initial_step_length=sc.initial_step_length)
    return gen, NominalTrajectory(gen, ROBOT, 0.01, np.full(6, 0.02))


def test_ticks_equal_direct_sampling():
    """Every tick holds what sampling the generator at k * dt gives, with the servo feed-forward applied."""
    gen, nominal = _trajectory()
    ticks = [nominal.at(k) for k in range(150)]
    sample = gen.sample(0.01 * np.arange(150))
    q, qd = joint_targets(sample, ROBOT)
    np.testing.assert_allclose([t.body_x for t in ticks], sample.body_x, atol=1e-12)
    np.testing.assert_allclose([t.zmp for t in ticks], sample.zmp, atol=1e-12)
    np.testing.assert_allclose(np.array([t.q for t in ticks]), q, atol=1e-12)
    np.testing.assert_allclose(np.array([t.servo for t in ticks]), q + 0.02 * qd, atol=1e-12)
    assert [t.step for t in ticks] == sample.step.tolist()


def test_one_evaluation_per_walking_step():
    """The trajectory is evaluated once per walking step, right when the step starts."""
    gen, nominal = _trajectory()
    calls = []
    original = nominal._evaluate_step_of
    nominal._evaluate_step_of = lambda tick: (calls.append(tick), original(tick))
    for k in range(int(gen.end_time / 0.01)):
        nominal.at(k)
    starts = [round(gen.plan(i).start_time / 0.01) for i in range(len(gen.commands))]
    assert calls == starts


def test_support_progress_runs_zero_to_one():
    """Support progress rises through each single and double support."""
    _, nominal = _trajectory()
    ticks = [nominal.at(k) for k in range(70)]  # step 0: 0.6 s SS then 0.1 s DS
    progress = [t.support_progress for t in ticks]
    assert progress[0] == pytest.approx(0.0, abs=1e-12) and progress[59] == pytest.approx(59 / 60)
    assert ticks[60].double_support and progress[60] == pytest.approx(0.0)


def test_step_start_rounding_does_not_split_steps():
    """Start times summed over 40 steps carry rounding errors; each step is still evaluated once, whole."""
    steps = [StepCommand(0.4, 0.8, 0.1)] * 40
    nominal = NominalTrajectory(WalkingPatternGenerator(ROBOT, "proposed", steps), ROBOT, 0.01, np.zeros(6))
    sizes = []
    original = nominal._evaluate_step_of
    nominal._evaluate_step_of = lambda tick: (original(tick), sizes.append(len(nominal._table)))
    ticks = [nominal.at(k) for k in range(3600)]
    assert sizes == [90] * 40
    assert [t.step for t in ticks[::90]] == list(range(40))  # the tick at a step's start is that step's first



def test_joints_of_an_unreachable_row_raise():
    """A row whose ankle is out of the leg's reach raises instead of giving NaN targets."""
    from residual_gait.envs import nominal as layout
    from residual_gait.pattern.errors import UnreachableError

    _, nominal = _trajectory()
    row = nominal.row(0).copy()
    row[layout.ANKLES] = row[layout.BODY_X] + 2.0
    with pytest.raises(UnreachableError, match="out of the leg's reach"):
        nominal.joints(row, np.empty(layout.N_JOINT_VALUES))


COMPLIANCE = np.array([1 / 20000, 1 / 20000, 1 / 10000] * 2)
"""1 / kp of the env's servos [rad/(N m)]."""


def _one_step_torques(gen):
    """The ticks of walking step 1, the plan sampled at them, its hip positions and each leg's own torques."""
    start, end = (round(gen.plan(1).start_time / 0.01), round(gen.plan(1).end_time / 0.01))
    ticks = np.arange(start, end)
    sample = gen.sample(0.01 * ticks)
    q, _ = joint_targets(sample, ROBOT)
    hip = np.stack([sample.body_x, sample.body_z], axis=-1)
    torques = np.concatenate([leg_torques(hip, q[:, :3], 0.01, ROBOT), leg_torques(hip, q[:, 3:], 0.01, ROBOT)], axis=1)
    return ticks, sample, hip, torques


def test_servo_feedforward_adds_each_legs_torques_and_the_targets_rate():
    """With ``leg_compliance`` the servo targets carry tau / kp of each leg's own inverse dynamics along the plan
    (the step's second differences), and qd plus the rate offset is the targets' difference over the tick; without
    it the targets are q + feedforward * qd and the rate offset 0, as before."""
    gen, plain = _trajectory()
    fed = NominalTrajectory(gen, ROBOT, 0.01, np.full(6, 0.02), leg_compliance=COMPLIANCE)
    ticks, _, _, torques = _one_step_torques(gen)
    servo = np.array([fed.at(k).servo for k in ticks])
    offsets = servo - np.array([plain.at(k).servo for k in ticks])
    np.testing.assert_allclose(offsets, torques * COMPLIANCE, rtol=1e-9, atol=1e-12)
    assert np.abs(offsets).max() > 1e-3  # rad: the legs' torques are not negligible
    rates = np.array([fed.at(k).qd for k in ticks[:-1]]) + np.array([fed.row(k)[RATE_OFFSET : RATE_OFFSET + 6]
                                                                      for k in ticks[:-1]])  # fmt: skip
    np.testing.assert_allclose(rates, np.diff(servo, axis=0) / 0.01, rtol=1e-9, atol=1e-9)
    assert not np.any([plain.row(k)[SERVO_OFFSET : RATE_OFFSET + 6] for k in ticks])


def test_stance_hip_holds_the_torso_in_single_support_only():
    """With ``stance_hip`` the stance hip's offset in single support is (the torso's need less the swing hip's torque)
    / kp; every other joint and every double-support tick keep each leg's own torques."""
    from residual_gait.pattern.leg_dynamics import torso_hip_torque

    gen, _ = _trajectory()
    legs = NominalTrajectory(gen, ROBOT, 0.01, np.full(6, 0.02), leg_compliance=COMPLIANCE)
    held = NominalTrajectory(gen, ROBOT, 0.01, np.full(6, 0.02), leg_compliance=COMPLIANCE, stance_hip=True)
    ticks, sample, hip, own = _one_step_torques(gen)
    expected = own.copy()
    single = ~sample.double_support
    stance, swing = 3 * sample.stance[single].astype(int), 3 * (1 - sample.stance[single].astype(int))
    expected[single, stance] = torso_hip_torque(hip, 0.01, ROBOT)[single] - own[single, swing]
    offsets = np.array([held.row(k)[SERVO_OFFSET : SERVO_OFFSET + 6] for k in ticks])
    np.testing.assert_allclose(offsets, expected * COMPLIANCE, rtol=1e-9, atol=1e-12)
    before = np.array([legs.row(k)[SERVO_OFFSET : SERVO_OFFSET + 6] for k in ticks])
    changed = np.abs(offsets - before) > 1e-12
    assert single.any() and sample.double_support.any()
    assert not changed[sample.double_support].any()
    assert set(np.flatnonzero(changed[single].any(axis=0))) == set(stance)  # this step's stance hip alone
    assert np.abs(offsets - before).max() > 1e-3  # rad: the swing leg's reaction is not negligible
