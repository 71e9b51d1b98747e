"""pattern.plan_correction and the horizon's forcing: plans corrected by their own multibody ZMP."""

import numpy as np
import pytest

from residual_gait.pattern.errors import InvalidParameterError
from residual_gait.pattern.generator import WalkingPatternGenerator
from residual_gait.pattern.horizon import N_FORCING, N_INTERVALS, com_state, horizon_gains
from residual_gait.pattern.models import MODEL_NAMES, make_model
from residual_gait.pattern.params import GaitParams, RobotParams, StepCommand
from residual_gait.pattern.plan_correction import NODES, PlanCorrector, nodes
from residual_gait.pattern.polynomial import N_COEF, derivative_matrix
from residual_gait.pattern.replication import compare_zmp
from residual_gait.pattern.scenarios import PAPER_SCENARIOS, Scenario

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT = RobotParams()
GAIT = GaitParams()
SINGLE = (0.8, 0.7, 0.6)
DOUBLE = (0.1, 0.15, 0.1)
INPUTS = np.array([0.03, 0.35, 0.01, -0.2, 0.0, 0.4, 0.85, 1.3])


def test_forced_plan_solves_the_forced_model_and_keeps_the_18_conditions():
    """With a forcing r, each interval's body solves B x - A x'' + q(feet) + r_j = zmp_designed, the initial state,
    X_GF and the continuity of position and velocity still hold."""
    model = make_model("proposed", ROBOT)
    gains = horizon_gains(model, SINGLE, DOUBLE)
    r = np.random.default_rng(1).normal(scale=0.01, size=N_FORCING)
    com = gains.com @ INPUTS + gains.com_forcing @ r
    zmp = gains.zmp @ INPUTS + gains.zmp_forcing @ r
    plain = gains.com @ INPUTS
    big_t = gains.time_constant
    d2 = derivative_matrix() @ derivative_matrix()
    for j in range(N_INTERVALS):
        # The body's ODE difference from the plain plan: B dx - A dx'' = -(dr) + (designed ZMP change); the
        # homogeneous part cancels, so compare polynomial parts.
        poly, poly0 = com[j, 2:], plain[j, 2:]
        forcing = r[N_COEF * j : N_COEF * (j + 1)]
        dzmp = np.zeros(N_COEF)
        dzmp[:2] = zmp[j] - gains.zmp[j] @ INPUTS
        lhs = model.b * (poly - poly0) - model.a * (d2 @ (poly - poly0))
        np.testing.assert_allclose(lhs, dzmp - forcing, atol=1e-10, err_msg=f"interval {j}")
    start = com_state(com[0], big_t, 0.0)
    assert start[:2] == pytest.approx(INPUTS[:2])
    end = com_state(com[-1], big_t, gains.durations[-1])
    assert end[0] == pytest.approx(0.5 * (INPUTS[6] + INPUTS[7]))
    for j in range(N_INTERVALS - 1):
        left = com_state(com[j], big_t, gains.durations[j])
        right = com_state(com[j + 1], big_t, 0.0)
        np.testing.assert_allclose(left[:2], right[:2], atol=1e-9)


def test_zero_forcing_is_the_plain_plan():
    """r = 0 leaves the plan exactly as the reduced model makes it (adding +-0.0 is exact on every CPU)."""
    gains = horizon_gains(make_model("three_mass", ROBOT), SINGLE, DOUBLE)
    np.testing.assert_array_equal(gains.com @ INPUTS + gains.com_forcing @ np.zeros(N_FORCING), gains.com @ INPUTS)


def test_fit_reproduces_quintics():
    """The nodes' least-squares fit returns a degree-5 polynomial's own coefficients, interval by interval."""
    gains = horizon_gains(make_model("proposed", ROBOT), SINGLE, DOUBLE)
    n = nodes(gains.durations, gains.time_constant)
    coef = np.random.default_rng(2).normal(size=(N_INTERVALS, N_COEF))
    values = np.array([np.polynomial.polynomial.polyval(t, coef[j]) for j, t in zip(n.interval, n.tau)])
    np.testing.assert_allclose(n.fit @ values, coef.ravel(), atol=1e-8)
    assert n.tau.shape == (N_INTERVALS * NODES,)


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_every_model_error_falls_with_each_pass(model):
    """For each reduced model the multibody error at the nodes falls pass after pass (a pass that would not lower
    it is not kept), and two passes remove most of it."""
    gains = horizon_gains(make_model(model, ROBOT), SINGLE, DOUBLE)
    history = PlanCorrector(ROBOT, GAIT, iterations=4)(gains, INPUTS).rms_history
    assert len(history) >= 3
    assert all(b < a for a, b in zip(history, history[1:]))
    assert history[2] < 0.2 * history[0]


def test_massless_legs_one_mass_plan_needs_no_correction():
    """With massless legs the one-mass LIPM is the multibody model: the plain plan's error is already ~0."""
    robot = ROBOT.with_massless_legs()
    gains = horizon_gains(make_model("one_mass", robot), SINGLE, DOUBLE)
    errors = PlanCorrector(robot, GAIT).errors(gains, INPUTS, np.zeros(N_FORCING))
    assert np.abs(errors).max() < 1e-6


def test_corrected_plan_multibody_zmp_matches_design():
    """The corrected plan, sampled at 1 ms through the IK and the finite-difference multibody ZMP (an independent
    computation), tracks its designed ZMP far better than the plain plan: under 1 cm^2 mean square error."""
    scenario = PAPER_SCENARIOS["paper-40-0.8"]
    plain = compare_zmp(scenario, "proposed").metrics()["mse_cm2"]
    corrected = compare_zmp(scenario, "proposed", plan_correction="multibody").metrics()["mse_cm2"]
    assert plain > 20.0
    assert corrected < 1.0


def test_corrected_walk_is_continuous_across_replans():
    """Body position and velocity are continuous at every step start of a corrected walk (where replans meet)."""
    steps = [StepCommand(0.2, 0.7, 0.1)] * 2 + [StepCommand(0.45, 0.6, 0.1)] * 4
    gen = WalkingPatternGenerator(ROBOT, "proposed", steps, plan_correction="multibody")
    for k in range(1, 5):
        t = gen.step_start(k)
        before, after = gen.sample(t - 1e-7), gen.sample(t + 1e-7)
        assert after.body_x[0] == pytest.approx(before.body_x[0], abs=1e-6)
        assert after.body_xd[0] == pytest.approx(before.body_xd[0], abs=1e-4)
        assert gen.plan(k).correction_rms[-1] < 0.2 * gen.plan(k).correction_rms[0]


def test_corrected_walking_start_is_periodic():
    """A corrected walk of one repeated command starts in its periodic state: every step starts alike."""
    gen = WalkingPatternGenerator(ROBOT, "proposed", [StepCommand(0.35, 0.7, 0.1)] * 5, plan_correction="multibody")
    starts = [(p.end_state[0] - p.footprints[2], p.end_state[1]) for p in (gen.plan(k) for k in range(4))]
    np.testing.assert_allclose(starts, [starts[0]] * 4, atol=1e-4)


def test_bad_correction_arguments():
    """Unknown correction names and out-of-range pass counts are ValueErrors that name the parameter."""
    with pytest.raises(InvalidParameterError, match="plan_correction"):
        WalkingPatternGenerator(ROBOT, "proposed", [StepCommand(0.3, 0.7)], plan_correction="kajita2003")
    with pytest.raises(ValueError, match="iterations"):
        PlanCorrector(ROBOT, GAIT, iterations=0)
    with pytest.raises(ValueError, match="iterations"):
        PlanCorrector(ROBOT, GAIT, iterations=2.5)  # type: ignore[arg-type]


FAST_STEADY = Scenario("steady-30-0.3", (StepCommand(0.3, 0.3, 0.1),) * 10, 0.3, 1.2, "0.3 m steps at T_ss 0.3 s")
"""A steady walk of short single supports, where the fixed-point passes stall (about 0.75 m/s)."""


def test_newton_jacobian_matches_finite_differences_of_the_forcing():
    """The Newton solver's Jacobian (three state differences mapped through the forcing) equals the brute-force
    one-sided difference of the node errors in each of the 42 forcing coefficients."""
    gains = horizon_gains(make_model("proposed", ROBOT), SINGLE, DOUBLE)
    corrector = PlanCorrector(ROBOT, GAIT, solver="newton")
    forcing = corrector(gains, INPUTS).forcing
    jacobian = corrector.jacobian(gains, INPUTS, forcing)
    base, step = corrector.errors(gains, INPUTS, forcing), 1e-6
    brute = np.empty_like(jacobian)
    for k in range(N_FORCING):
        moved = np.array(forcing)
        moved[k] += step
        brute[:, k] = (corrector.errors(gains, INPUTS, moved) - base) / step
    scale = np.abs(brute).max(axis=0)
    np.testing.assert_allclose(jacobian, brute, atol=1e-4 * scale.max(), rtol=1e-3)


def test_newton_solver_removes_the_error_where_the_fixed_point_stalls():
    """On 0.3 m steps at T_ss 0.3 s the fixed-point passes leave about 6 cm RMS of multibody error (1 ms grid,
    finite-difference multibody ZMP); Newton passes leave under 1 cm (measured 0.17), and their node error falls
    pass after pass (the fixed point's stalls: 8.2 -> 5.0 -> 4.9 cm)."""
    fixed = compare_zmp(FAST_STEADY, "proposed", plan_correction="multibody").metrics()["mse_cm2"]
    newton = PlanCorrector(ROBOT, GAIT, solver="newton")
    solved = compare_zmp(FAST_STEADY, "proposed", plan_correction=newton).metrics()["mse_cm2"]
    assert fixed > 3.0**2
    assert solved < 1.0**2
    gen = WalkingPatternGenerator(ROBOT, "proposed", FAST_STEADY.steps, initial_step_length=0.3, plan_correction=newton)
    history = gen.plan(4).correction_rms
    assert len(history) == 3 and history[2] < history[1] < 0.2 * history[0]


@pytest.mark.parametrize("scenario", list(PAPER_SCENARIOS))
def test_newton_solver_is_no_worse_on_the_paper_walks(scenario):
    """Where the fixed point converges (the paper's walks, 0.06-0.46 cm^2), Newton passes end at most as far from
    the design."""
    fixed = compare_zmp(PAPER_SCENARIOS[scenario], "proposed", plan_correction="multibody").metrics()["mse_cm2"]
    newton = PlanCorrector(ROBOT, GAIT, solver="newton")
    solved = compare_zmp(PAPER_SCENARIOS[scenario], "proposed", plan_correction=newton).metrics()["mse_cm2"]
    assert solved <= fixed


def test_bad_solver_is_a_value_error():
    with pytest.raises(ValueError, match="solver"):
        PlanCorrector(ROBOT, GAIT, solver="gauss")
