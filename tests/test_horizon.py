"""pattern.horizon: the 18 conditions of eq. 18 and the particular solution."""

import numpy as np
import pytest

from residual_gait.pattern.horizon import N_INTERVALS, com_state, horizon_gains, particular_operator
from residual_gait.pattern.models import MODEL_NAMES, make_model
from residual_gait.pattern.params import RobotParams
from residual_gait.pattern.polynomial import derivative_matrix

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)

SINGLE = (0.8, 0.7, 0.6)
DOUBLE = (0.1, 0.15, 0.1)
INPUTS = np.array([0.03, 0.35, 0.01, -0.2, 0.0, 0.4, 0.85, 1.3])  # x0, v0, zmp0, five footprints


def _plan(name):
    gains = horizon_gains(make_model(name, RobotParams()), SINGLE, DOUBLE)
    coef = gains.com @ INPUTS  # (7, 8)
    zmp = gains.zmp @ INPUTS  # (7, 2)
    return gains, coef, zmp


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_particular_solution_solves_ode(name):
    """P r solves A p'' - B p = r for a random quintic r."""
    model = make_model(name, RobotParams())
    r = np.random.default_rng(0).normal(size=6)
    p = particular_operator(model) @ r
    d = derivative_matrix()
    np.testing.assert_allclose(model.a * (d @ d @ p) - model.b * p, r, atol=1e-12)


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_all_18_conditions_hold(name):
    """Initial state, final position X_GF, ZMP conditions and 12 continuity conditions."""
    gains, coef, zmp = _plan(name)
    big_t = gains.time_constant
    x0, v0, zmp0 = INPUTS[:3]
    start = com_state(coef[0], big_t, 0.0)
    assert start[0] == pytest.approx(x0)
    assert start[1] == pytest.approx(v0)
    end = com_state(coef[-1], big_t, gains.durations[-1])
    assert end[0] == pytest.approx(0.5 * (INPUTS[6] + INPUTS[7]))
    half = gains.durations[0]
    assert zmp[0, 0] == pytest.approx(zmp0)
    assert zmp[0, 0] + zmp[0, 1] * half == pytest.approx(zmp[1, 0])
    assert zmp[1, 0] + zmp[1, 1] * half == pytest.approx(INPUTS[4])  # ends at the stance ankle
    for j in range(N_INTERVALS - 1):
        left = com_state(coef[j], big_t, gains.durations[j])
        right = com_state(coef[j + 1], big_t, 0.0)
        np.testing.assert_allclose(left[:2], right[:2], atol=1e-9, err_msg=f"boundary {j}")


def test_designed_zmp_in_fixed_intervals():
    """DS ramps rear to front ankle; later SS sits at the stance ankle (eq. 15)."""
    gains, _, zmp = _plan("proposed")
    f = INPUTS[3:]
    ds1 = gains.durations[2]
    assert zmp[2, 0] == pytest.approx(f[1])
    assert zmp[2, 0] + zmp[2, 1] * ds1 == pytest.approx(f[2])
    assert tuple(zmp[3]) == pytest.approx((f[2], 0.0))
    assert tuple(zmp[5]) == pytest.approx((f[3], 0.0))


def test_gains_are_cached():
    """The same model and durations reuse one factorised solution."""
    model = make_model("three_mass", RobotParams())
    assert horizon_gains(model, SINGLE, DOUBLE) is horizon_gains(model, SINGLE, DOUBLE)


def test_translation_invariance():
    """Shifting every position by c shifts the CoM plan by c and leaves velocities alone."""
    gains, coef, _ = _plan("proposed")
    shifted = INPUTS + np.array([1.0, 0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    coef2 = gains.com @ shifted
    tau = np.linspace(0, gains.durations[3], 5)
    a = com_state(coef[3], gains.time_constant, tau)
    b = com_state(coef2[3], gains.time_constant, tau)
    np.testing.assert_allclose(b[0] - a[0], 1.0, atol=1e-9)
    np.testing.assert_allclose(b[1:], a[1:], atol=1e-9)
