"""pattern.polynomial: coefficient-vector helpers."""

import numpy as np
import pytest

from residual_gait.pattern.polynomial import derivative_matrix, evaluation_rows, shift_matrix

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)


def test_shift_matrix_composes():
    """(S c)(tau) = c(offset + scale tau) for a random quintic."""
    c = np.random.default_rng(0).normal(size=6)
    tau = np.linspace(-1, 2, 7)
    shifted = shift_matrix(0.3, 1.7) @ c
    np.testing.assert_allclose(np.polyval(shifted[::-1], tau), np.polyval(c[::-1], 0.3 + 1.7 * tau), atol=1e-10)


def test_evaluation_rows_give_value_and_derivatives():
    """The three rows evaluate p, p' and p'' (checked against the derivative matrix)."""
    c = np.random.default_rng(1).normal(size=6)
    d = derivative_matrix()
    rows = evaluation_rows(0.7)
    expected = [np.polyval(v[::-1], 0.7) for v in (c, d @ c, d @ d @ c)]
    assert rows @ c == pytest.approx(expected)
    assert evaluation_rows(np.zeros(4)).shape == (4, 3, 6)
