"""pattern.generator: the online receding-horizon generator."""

import numpy as np
import pytest

from residual_gait.pattern.generator import LEFT, RIGHT, WalkingPatternGenerator
from residual_gait.pattern.joints import joint_targets
from residual_gait.pattern.models import MODEL_NAMES, make_model
from residual_gait.pattern.multibody_zmp import standing_hip_offset, static_com_x
from residual_gait.pattern.params import RobotParams, StepCommand
from residual_gait.pattern.scenarios import get_scenario

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT = RobotParams()


def _generator(model="proposed", name="paper-50-0.6"):
    sc = get_scenario(name)
    return WalkingPatternGenerator(ROBOT, model, sc.steps, initial_step_length=sc.initial_step_length), sc


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_solution_satisfies_model_ode(model):
    """The model's ZMP equation on the sampled CoM (finite differences) gives back the planned ZMP."""
    gen, sc = _generator(model)
    dt = 1e-4
    t = np.arange(0.0, sc.duration, dt)
    s = gen.sample(t)
    xdd_fd = np.gradient(np.gradient(s.body_x, dt), dt)
    np.testing.assert_allclose(xdd_fd[5:-5], s.body_xdd[5:-5], atol=5e-3)
    m = make_model(model, ROBOT)
    zmp = m.zmp(s.body_x, xdd_fd, s.ankle_x.sum(axis=1), s.ankle_xdd.sum(axis=1))
    np.testing.assert_allclose(zmp[5:-5], s.zmp[5:-5], atol=1e-3)


def test_state_continuous_across_replans():
    """CoM position, velocity and acceleration and the planned ZMP are continuous at every step boundary."""
    gen, sc = _generator()
    for k in range(1, len(sc.steps)):
        t = gen.step_start(k)
        before, after = gen.sample(t - 1e-9), gen.sample(t + 1e-9)
        for field in ("body_x", "body_xd", "body_xdd", "zmp"):
            assert getattr(before, field)[0] == pytest.approx(getattr(after, field)[0], abs=1e-6), field


def test_footprints_and_stance_alternate():
    """Stance feet alternate, footprints advance by the commanded lengths, the stance ankle is still."""
    gen, sc = _generator()
    for k, cmd in enumerate(sc.steps):
        plan = gen.plan(k)
        assert plan.stance == (RIGHT if k % 2 == 0 else LEFT)
        assert plan.footprints[2] - plan.footprints[1] == pytest.approx(cmd.length)
        mid = gen.sample(plan.start_time + cmd.single_support / 2)
        assert mid.ankle_x[0, plan.stance] == pytest.approx(plan.footprints[1])
        assert mid.ankle_xd[0, plan.stance] == pytest.approx(0.0, abs=1e-12)  # [m/s]
        assert not mid.double_support[0]


def test_walking_start_is_periodic():
    """With constant commands, the CoM offset from the stance foot repeats at every SS start."""
    cmd = StepCommand(0.3, 0.7, 0.1)
    gen = WalkingPatternGenerator(ROBOT, "proposed", [cmd] * 6)
    offsets = [gen.sample(gen.step_start(k)).body_x[0] - gen.plan(k).footprints[1] for k in range(5)]
    np.testing.assert_allclose(offsets, offsets[0], atol=1e-6)


def test_online_command_change():
    """A command changed before its step starts is used; a planned step can no longer change."""
    cmd = StepCommand(0.2, 0.8)
    gen = WalkingPatternGenerator(ROBOT, "proposed", [cmd] * 3)
    gen.sample(0.1)  # plans step 0
    gen.set_step(2, StepCommand(0.4, 0.6))
    gen.append_step(StepCommand(0.3, 0.6))
    assert gen.plan(2).command.length == 0.4
    assert gen.plan(3).footprints[2] - gen.plan(3).footprints[1] == pytest.approx(0.3)
    with pytest.raises(ValueError, match="index"):
        gen.set_step(0, cmd)


def test_rest_start_stands_then_walks():
    """A rest start holds the CoM over the feet, then starts from zero velocity."""
    gen = WalkingPatternGenerator(ROBOT, "proposed", [StepCommand(0.2, 0.8)] * 3, start="rest", rest_duration=0.5)
    s = gen.sample(np.array([0.0, 0.25, 0.5]))
    np.testing.assert_allclose(s.body_x, 0.0, atol=1e-9)  # [m]: 1 nm, far above rounding, far below any drift
    np.testing.assert_allclose(s.body_xd, 0.0, atol=1e-12)
    assert gen.step_at(0.2) == -1
    assert gen.step_at(0.6) == 0


def test_corrected_rest_start_stands_its_whole_body_com_above_the_ankles():
    """A corrected plan from rest stands with the hip standing_hip_offset behind the ankles (the reduced model's
    stands above them), its ZMP at the ankles, and walks off continuously from that pose."""
    steps = [StepCommand(0.3, 0.7, 0.1)] * 4
    plain = WalkingPatternGenerator(ROBOT, "proposed", steps, start="rest", rest_duration=0.5)
    corrected = WalkingPatternGenerator(ROBOT, "proposed", steps, start="rest", rest_duration=0.5,
                                        plan_correction="multibody")  # fmt: skip
    standing = np.array([0.0, 0.25, 0.49])
    np.testing.assert_allclose(plain.sample(standing).body_x, 0.0, atol=1e-12)
    s = corrected.sample(standing)
    np.testing.assert_allclose(s.body_x, standing_hip_offset(ROBOT), atol=1e-12)
    hip = np.stack([s.body_x, s.body_z], axis=-1)
    np.testing.assert_allclose(static_com_x(hip, joint_targets(s, ROBOT)[0], ROBOT), s.zmp, atol=1e-9)  # on the plan
    edge = corrected.sample(np.array([0.5 - 1e-6, 0.5 + 1e-6]))  # across the walk's start
    assert abs(edge.body_x[1] - edge.body_x[0]) < 1e-7 and abs(edge.body_xd[1] - edge.body_xd[0]) < 1e-4
    assert abs(edge.zmp[1] - edge.zmp[0]) < 1e-4


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"model": "two_mass"}, "model"), ({"start": "running"}, "start"), ({"steps": []}, "steps"),
     ({"initial_step_length": -0.2}, "initial_step_length"), ({"rest_duration": -1.0}, "rest_duration")],
)  # fmt: skip
def test_bad_arguments(kwargs, name):
    """Each bad argument gives a ValueError naming it."""
    args = {"robot": ROBOT, "model": "proposed", "steps": [StepCommand(0.2, 0.8)], **kwargs}
    with pytest.raises(ValueError, match=name):
        WalkingPatternGenerator(**args)
