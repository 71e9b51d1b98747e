"""pattern.swing: boundary conditions of eqs. 11-14."""

import numpy as np
import pytest

from residual_gait.pattern.swing import swing_x, swing_z

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)


def test_swing_x_boundaries():
    """x goes from start to end with zero velocity and acceleration at both ends."""
    x, xd, xdd = swing_x(np.array([0.0, 0.7]), -0.2, 0.4, 0.7)
    np.testing.assert_allclose(x, [-0.2, 0.4], atol=1e-12)  # [m]
    np.testing.assert_allclose(xd, 0.0, atol=1e-12)
    np.testing.assert_allclose(xdd, 0.0, atol=1e-12)


def test_swing_z_boundaries_and_peak():
    """z starts and ends at h0 at rest, and peaks at h_max at mid-swing."""
    z, zd, zdd = swing_z(np.array([0.0, 0.4, 0.8]), 0.12, 0.17, 0.8)
    np.testing.assert_allclose(z, [0.12, 0.17, 0.12], atol=1e-12)  # [m]
    np.testing.assert_allclose(zd, 0.0, atol=1e-12)
    np.testing.assert_allclose(zdd[[0, 2]], 0.0, atol=1e-12)
    fine = np.linspace(0, 0.8, 801)
    assert swing_z(fine, 0.12, 0.17, 0.8)[0].max() == pytest.approx(0.17)


@pytest.mark.parametrize("fn", [lambda t: swing_x(t, 0.1, 0.5, 0.6), lambda t: swing_z(t, 0.12, 0.17, 0.6)])
def test_derivatives_match_finite_differences(fn):
    """The analytic velocity and acceleration are the derivatives of the position."""
    t = np.linspace(0.01, 0.59, 300)
    h = 1e-5
    p_plus, p, p_minus = fn(t + h)[0], fn(t)[0], fn(t - h)[0]
    _, v, a = fn(t)
    np.testing.assert_allclose((p_plus - p_minus) / (2 * h), v, atol=1e-6)
    np.testing.assert_allclose((p_plus - 2 * p + p_minus) / h**2, a, atol=1e-3)
