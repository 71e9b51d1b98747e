"""envs.plan_kernels: the compiled node kernel of the multibody plan correction."""

import numpy as np
import pytest

from residual_gait.envs.plan_kernels import compiled_corrector
from residual_gait.envs.residual_gait import ResidualGaitEnv
from residual_gait.pattern.generator import WalkingPatternGenerator
from residual_gait.pattern.horizon import horizon_gains
from residual_gait.pattern.models import make_model
from residual_gait.pattern.params import GaitParams, RobotParams
from residual_gait.pattern.plan_correction import PlanCorrector
from residual_gait.pattern.scenarios import FAST_SCENARIOS, PAPER_SCENARIOS

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

ROBOT, GAIT = RobotParams(), GaitParams()


def test_compiled_kernel_matches_python():
    """The numba-compiled node kernel gives the Python kernel's errors and forcing."""
    gains = horizon_gains(make_model("proposed", ROBOT), (0.8, 0.7, 0.6), (0.1, 0.15, 0.1))
    inputs = np.array([0.03, 0.35, 0.01, -0.2, 0.0, 0.4, 0.85, 1.3])
    python, compiled = PlanCorrector(ROBOT, GAIT), compiled_corrector(ROBOT, GAIT)
    forcing = np.random.default_rng(0).normal(scale=0.01, size=42)
    np.testing.assert_allclose(compiled.errors(gains, inputs, forcing), python.errors(gains, inputs, forcing),
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(compiled(gains, inputs).forcing, python(gains, inputs).forcing, atol=1e-10)


def test_env_plans_the_corrected_walk():
    """plan_correction="multibody" in the env gives the pattern generator's corrected plan; "none" the plain one."""
    scenario = PAPER_SCENARIOS["paper-40-0.6"]
    times = np.arange(0.0, scenario.duration, 0.05)
    for correction in ("none", "multibody"):
        env = ResidualGaitEnv(scenario=scenario.name, plan_correction=correction)
        env.reset(seed=0)
        reference = WalkingPatternGenerator(ROBOT, "proposed", scenario.steps, initial_step_length=0.2,
                                            plan_correction=correction)  # fmt: skip
        np.testing.assert_allclose(env._generator.sample(times).body_x, reference.sample(times).body_x, atol=1e-9)
    plain = WalkingPatternGenerator(ROBOT, "proposed", scenario.steps, initial_step_length=0.2)
    assert np.abs(plain.sample(times).body_x - reference.sample(times).body_x).max() > 0.02


def test_compiled_newton_solver_matches_python():
    """The Newton solver on the compiled kernel gives the Python kernel's forcing and history."""
    gains = horizon_gains(make_model("proposed", ROBOT), (0.3, 0.3, 0.4), (0.1, 0.1, 0.1))
    inputs = np.array([0.02, 0.7, 0.0, -0.3, 0.0, 0.3, 0.6, 0.9])
    python = PlanCorrector(ROBOT, GAIT, solver="newton")
    compiled = compiled_corrector(ROBOT, GAIT, solver="newton")
    a, b = python(gains, inputs), compiled(gains, inputs)
    # The forcing's coefficients reach 6e4 (powers of tau over short intervals) and pass through a solve: the
    # tolerance is relative to their scale, for CPUs whose compiled kernel rounds otherwise.
    np.testing.assert_allclose(b.forcing, a.forcing, atol=1e-6 * np.abs(a.forcing).max())
    np.testing.assert_allclose(b.rms_history, a.rms_history, rtol=1e-6)


def test_env_plans_the_newton_corrected_walk():
    """correction_solver="newton" in the env gives the pattern generator's Newton-corrected plan, which differs from
    the fixed-point one; an unknown solver is a ValueError that names the keyword."""
    scenario = FAST_SCENARIOS["fast-50-0.4"]
    times = np.arange(0.0, scenario.duration, 0.05)
    env = ResidualGaitEnv(scenario=scenario.name, plan_correction="multibody", correction_solver="newton")
    env.reset(seed=0)
    newton = WalkingPatternGenerator(ROBOT, "proposed", scenario.steps, initial_step_length=0.2,
                                     plan_correction=PlanCorrector(ROBOT, GAIT, solver="newton"))  # fmt: skip
    fixed = WalkingPatternGenerator(ROBOT, "proposed", scenario.steps, initial_step_length=0.2,
                                    plan_correction="multibody")  # fmt: skip
    body = env._generator.sample(times).body_x
    np.testing.assert_allclose(body, newton.sample(times).body_x, atol=1e-6)  # 1 um; the solvers differ by > 1 mm
    assert np.abs(body - fixed.sample(times).body_x).max() > 1e-3
    with pytest.raises(ValueError, match="correction_solver"):
        ResidualGaitEnv(plan_correction="multibody", correction_solver="gauss")
