"""pattern.generator: changing the running step's landing point and touchdown time in mid-swing."""

from dataclasses import fields

import numpy as np
import pytest

from residual_gait.pattern.generator import (
    MIN_REMAINING_SWING,
    GaitSample,
    WalkingPatternGenerator,
)
from residual_gait.pattern.joints import joint_targets
from residual_gait.pattern.multibody_zmp import multibody_zmp
from residual_gait.pattern.params import GaitParams, RobotParams, StepCommand
from residual_gait.pattern.plan_correction import PlanCorrector
from residual_gait.pattern.swing import longest_warp, phase_warp

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT = RobotParams()
STEPS = [StepCommand(0.4, 0.7, 0.1)] * 8
# (landing change [m], touchdown change [s]) requests, all within the limits at ADJUST_AT into the swing of step 2;
# the last lands 0.15 m behind the stance ankle (within BACKWARD).
CHANGES = [(0.12, -0.05), (0.0, 0.2), (-0.1, 0.1), (0.05, 0.0), (0.0, -0.2), (-0.55, 0.05)]
ADJUST_AT = 0.3
BACKWARD = 0.3
"""max_backward_step [m] of the test walks."""


def _walk(plan_correction="none", model="proposed"):
    if plan_correction == "newton":  # the multibody correction, solved by Newton passes
        plan_correction = PlanCorrector(ROBOT, GaitParams(), solver="newton")
    gen = WalkingPatternGenerator(ROBOT, model, STEPS, plan_correction=plan_correction, max_backward_step=BACKWARD)
    time = gen.step_start(2) + ADJUST_AT
    gen.sample(np.array([time]))  # plans up to step 2
    return gen, time


def _adjusted(change, plan_correction="none", model="proposed"):
    gen, time = _walk(plan_correction, model)
    plan = gen.plan(2)
    result = gen.adjust_step(time, plan.footprints[2] + change[0], plan.touchdown_time + change[1])
    return gen, time, result


@pytest.mark.parametrize("plan_correction", ["none", "multibody", "newton"])
@pytest.mark.parametrize("change", CHANGES)
def test_plan_continuous_at_the_change(change, plan_correction):
    """Body and swing ankle positions and velocities, and the planned ZMP, are continuous at the change."""
    gen, time, result = _adjusted(change, plan_correction)
    assert result.changed and not result.clipped
    eps = 1e-7
    before, after = gen.sample(np.array([time - eps])), gen.sample(np.array([time]))
    swing = 1 - gen.plan(2).stance
    for name, rate in (("body_x", "body_xd"), ("ankle_x", "ankle_xd"), ("ankle_z", "ankle_zd")):
        a, b = getattr(before, name), getattr(after, name)
        ra, rb = getattr(before, rate), getattr(after, rate)
        if a.ndim == 2:
            a, b, ra, rb = a[:, swing], b[:, swing], ra[:, swing], rb[:, swing]
        # Over eps the position moves by the velocity times eps, and the velocity by at most 50 m/s^2 times eps.
        assert abs(b[0] - a[0] - ra[0] * eps) < 1e-11, name
        assert abs(rb[0] - ra[0]) < 50 * eps, rate
    assert abs(after.zmp[0] - before.zmp[0]) < 5 * eps  # the ZMP moves by less than 5 m/s times eps


@pytest.mark.parametrize("change", CHANGES)
def test_swing_lands_at_the_new_point_and_time_without_touching_the_floor(change):
    gen, time, result = _adjusted(change)
    plan = gen.plan(2)
    swing = 1 - plan.stance
    assert plan.touchdown_time == pytest.approx(result.touchdown_time, abs=1e-12)
    assert plan.footprints[2] == result.landing
    land = gen.sample(np.array([result.touchdown_time]))
    assert land.ankle_x[0, swing] == pytest.approx(result.landing, abs=1e-12)
    for name in ("ankle_xd", "ankle_zd", "ankle_xdd", "ankle_zdd"):
        assert abs(getattr(land, name)[0, swing]) < 1e-9, name
    assert land.ankle_z[0, swing] == pytest.approx(ROBOT.ankle_height, abs=1e-12)
    during = gen.sample(np.linspace(time, result.touchdown_time, 400))
    assert (during.ankle_z[:, swing] >= ROBOT.ankle_height - 1e-12).all()
    assert (during.ankle_z[:, swing] <= GaitParams().swing_height + 1e-12).all()
    assert not during.double_support[:-1].any()


@pytest.mark.parametrize("model", ["one_mass", "three_mass", "proposed"])
@pytest.mark.parametrize("change", [*CHANGES[:3], CHANGES[-1]])
def test_adjusted_plain_plan_satisfies_the_model(change, model):
    """With the re-planned swing in the model's feet terms, the reduced model's ZMP of the adjusted plan is the
    planned ZMP: the swing's difference from the horizon's min-jerk blend entered exactly as forcing."""
    gen, time, _ = _adjusted(change, model=model)
    s = gen.sample(np.linspace(time, gen.step_start(5) - 1e-6, 600))
    zmp = gen.model.zmp(s.body_x, s.body_xdd, s.ankle_x.sum(axis=1), s.ankle_xdd.sum(axis=1))
    np.testing.assert_allclose(zmp, s.zmp, atol=1e-9)


@pytest.mark.parametrize("change", [*CHANGES[:3], CHANGES[-1]])
def test_corrected_adjustment_removes_the_multibody_error(change):
    """The correction is solved again for the adjusted swing: the multibody ZMP stays on the plan."""
    errors = {}
    for correction in ("none", "multibody", "newton"):
        gen, time, _ = _adjusted(change, correction)
        t = np.arange(time, gen.step_start(4), 0.002)
        s = gen.sample(t)
        q, _ = joint_targets(s, ROBOT)
        error = multibody_zmp(t, np.stack([s.body_x, s.body_z], axis=-1), q, ROBOT) - s.zmp
        errors[correction] = np.sqrt(np.mean(error[5:-5] ** 2))
    assert errors["none"] > 0.05  # about 6 cm
    assert errors["multibody"] < errors["none"] / 5  # 0.3-0.75 cm
    assert errors["newton"] < errors["none"] / 5


def test_later_footholds_and_timeline_follow_the_adjusted_step():
    gen, time, result = _adjusted((0.1, -0.1))
    stance = gen.plan(2).footprints[1]
    assert gen.commands[2].length == pytest.approx(result.landing - stance, abs=1e-12)
    assert gen.step_start(3) == pytest.approx(result.touchdown_time + STEPS[2].double_support, abs=1e-12)
    assert gen.plan(3).start_time == pytest.approx(gen.step_start(3), abs=1e-12)
    assert gen.plan(3).footprints == pytest.approx((stance, result.landing, result.landing + STEPS[3].length))
    assert gen.end_time == pytest.approx(sum(c.period for c in gen.commands), abs=1e-12)
    # The next step starts from the adjusted step's end state: continuous across that replan too.
    t = gen.step_start(3)
    before, after = gen.sample(np.array([t - 1e-8])), gen.sample(np.array([t]))
    assert abs(after.body_x[0] - before.body_x[0]) < 1e-7
    assert abs(after.body_xd[0] - before.body_xd[0]) < 1e-6


@pytest.mark.parametrize("plan_correction", ["none", "multibody"])
def test_a_step_behind_the_stance_ankle(plan_correction):
    """A step back: the next step starts from it, the later footholds follow it, and its command keeps a length of
    0 (commands never step back)."""
    gen, time, result = _adjusted(CHANGES[-1], plan_correction)
    stance = gen.plan(2).footprints[1]
    assert result.landing == pytest.approx(stance - 0.15, abs=1e-12) and not result.clipped
    assert gen.commands[2].length == 0.0
    assert gen.plan(3).footprints == pytest.approx((stance, result.landing, result.landing + STEPS[3].length))
    assert gen.plan(4).footprints[1] == pytest.approx(result.landing + STEPS[3].length)
    s = gen.sample(np.arange(time, gen.step_start(5), 0.01))
    joint_targets(s, ROBOT)  # the legs follow it (raises otherwise)


def _samples_equal(a: GaitSample, b: GaitSample) -> bool:
    return all(np.array_equal(getattr(a, f.name), getattr(b, f.name)) for f in fields(GaitSample))


@pytest.mark.parametrize("plan_correction", ["none", "multibody"])
def test_zero_change_is_bitwise_the_plain_plan(plan_correction):
    gen, time = _walk(plan_correction)
    reference, _ = _walk(plan_correction)
    for request in ({}, {"landing": gen.plan(2).footprints[2]}, {"touchdown_time": gen.plan(2).touchdown_time}):
        result = gen.adjust_step(time, **request)
        assert not result.changed
    t = np.arange(0.0, gen.end_time, 0.01)
    assert _samples_equal(gen.sample(t), reference.sample(t))


def test_repeated_adjustments_chain():
    """A second adjustment later in the same swing starts from the first one's plan, and the first holds between."""
    gen, time, first = _adjusted((0.08, -0.05))
    between = gen.sample(np.array([time + 0.05]))
    second = gen.adjust_step(time + 0.1, first.landing + 0.05)
    assert second.changed
    assert gen.plan(2).previous is not None and gen.plan(2).previous.previous is not None
    assert _samples_equal(gen.sample(np.array([time + 0.05])), between)
    land = gen.sample(np.array([second.touchdown_time]))
    assert land.ankle_x[0, 1 - gen.plan(2).stance] == pytest.approx(first.landing + 0.05, abs=1e-12)
    with pytest.raises(ValueError, match="before step 2's last adjustment"):
        gen.adjust_step(time + 0.05, first.landing)


def test_limits_raise_or_clip():
    gen, time = _walk()
    (low, high), (early, late) = gen.step_limits(time)
    stance = gen.plan(2).footprints[1]
    assert low == stance - BACKWARD
    assert high == pytest.approx(stance + min(2 * ROBOT.max_hip_ankle_offset, 1.0))
    forward_only = WalkingPatternGenerator(ROBOT, "proposed", STEPS)
    forward_only.sample(np.array([time]))
    assert forward_only.step_limits(time)[0] == (stance, high)  # by default no step back
    with pytest.raises(ValueError, match=r"max_backward_step=.* valid range"):
        WalkingPatternGenerator(ROBOT, "proposed", STEPS, max_backward_step=-0.1)
    assert early == pytest.approx(time + MIN_REMAINING_SWING)
    assert late <= time + longest_warp(ADJUST_AT / 0.7, 1 / 0.7) + 1e-12
    with pytest.raises(ValueError, match=r"landing=.* valid range"):
        gen.adjust_step(time, landing=low - 0.01)
    with pytest.raises(ValueError, match=r"touchdown_time=.* valid range"):
        gen.adjust_step(time, touchdown_time=early - 0.01)
    with pytest.raises(ValueError, match=r"touchdown_time=.* valid range"):
        gen.adjust_step(time, touchdown_time=float("nan"), clip=True)
    result = gen.adjust_step(time, landing=low - 0.01, touchdown_time=early - 0.01, clip=True)
    assert result.clipped and result.changed
    assert result.landing == low and result.touchdown_time == pytest.approx(early, abs=1e-9)


@pytest.mark.parametrize(("step", "time_into_step"), [(0, -0.25), (1, 0.65), (1, 0.75)])
def test_no_adjustment_outside_the_swing(step, time_into_step):
    """Before the first step there is none; late in the swing (< MIN_REMAINING_SWING) or in double support the
    step can no longer change."""
    gen = WalkingPatternGenerator(ROBOT, "proposed", STEPS, start="rest", rest_duration=0.5)
    time = gen.step_start(step) + time_into_step
    with pytest.raises(ValueError, match="time="):
        gen.adjust_step(time, landing=gen.plan(step).footprints[2] + 0.05)


def test_unreachable_adjustment_leaves_the_plan_unchanged():
    gen, time = _walk()
    reference, _ = _walk()
    (_, high), (early, _) = gen.step_limits(time)
    with pytest.raises(ValueError, match="out of the leg's reach|the leg reaches"):
        gen.adjust_step(time, landing=high, touchdown_time=early)  # the longest step in the shortest time
    t = np.arange(0.0, gen.end_time, 0.01)
    assert _samples_equal(gen.sample(t), reference.sample(t))


def test_phase_warp_boundary_values():
    phase, rate, duration = 0.4, 1 / 0.7, 0.5
    coef = np.polynomial.Polynomial(phase_warp(phase, rate, duration))
    assert coef(0.0) == pytest.approx(phase) and coef.deriv()(0.0) == pytest.approx(rate)
    assert coef.deriv(2)(0.0) == pytest.approx(0.0, abs=1e-12)
    assert coef(duration) == pytest.approx(1.0) and coef.deriv(2)(duration) == pytest.approx(0.0, abs=1e-9)
    longest = longest_warp(phase, rate)
    rising = np.polynomial.Polynomial(phase_warp(phase, rate, longest)).deriv()
    assert rising(np.linspace(0, longest, 50)).min() >= -1e-12
