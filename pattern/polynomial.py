"""Small helpers for polynomials stored as coefficient vectors, lowest power first."""

from __future__ import annotations

import math
from functools import cache

import numpy as np

DEGREE = 5
"""Every polynomial in the planner is stored with DEGREE + 1 coefficients."""

N_COEF = DEGREE + 1


def derivative_matrix(n: int = N_COEF) -> np.ndarray:
    """Matrix D with ``D @ c`` the coefficients of d/dt of the polynomial ``c``."""
    d = np.zeros((n, n))
    for i in range(1, n):
        d[i - 1, i] = i
    return d


def shift_matrix(offset: float, scale: float, n: int = N_COEF) -> np.ndarray:
    """Matrix S with ``(S @ c)(tau) = c(offset + scale * tau)``.

    Column j is (offset + scale tau)^j expanded by the binomial theorem: S[i, j] = C(j, i) offset^(j-i) scale^i.
    """
    i, j = np.indices((n, n))
    upper = j >= i
    powers = np.where(upper, j - i, 0)
    return np.where(upper, _binomials(n) * float(offset) ** powers * float(scale) ** i, 0.0)


@cache
def _binomials(n: int) -> np.ndarray:
    """C(j, i) at [i, j] (0 for i > j)."""
    return np.array([[math.comb(j, i) for j in range(n)] for i in range(n)], dtype=float)


def evaluation_rows(tau: float | np.ndarray, n: int = N_COEF) -> np.ndarray:
    """Rows that evaluate value, 1st and 2nd derivative at ``tau``: shape (..., 3, n).

    Row i, column j is d^i/dtau^i tau^j = j! / (j - i)! tau^(j - i) (0 for j < i), from one table of powers.
    """
    factors, exponents = _derivative_factors(n)
    powers = np.asarray(tau, dtype=float)[..., None] ** np.arange(n)
    return factors * powers[..., exponents]


@cache
def _derivative_factors(n: int) -> tuple[np.ndarray, np.ndarray]:
    """j! / (j - i)! (0 for j < i) and max(j - i, 0) at [i, j], i = 0, 1, 2."""
    i, j = np.indices((3, n))
    factors = np.where(j >= i, [[math.perm(jj, ii) for jj in range(n)] for ii in range(3)], 0).astype(float)
    return factors, np.maximum(j - i, 0)


def boundary_quintic(start: tuple[float, float, float], end: tuple[float, float, float], duration: float) -> np.ndarray:
    """The quintic (N_COEF coefficients in tau) with value, rate and second derivative ``start`` at tau = 0 and
    ``end`` at tau = ``duration`` (> 0)."""
    p0, v0, a0 = start
    coef = np.array([p0, v0, 0.5 * a0, 0.0, 0.0, 0.0])
    rows = evaluation_rows(duration)
    known = rows[:, :3] @ coef[:3]
    coef[3:] = np.linalg.solve(rows[:, 3:], np.asarray(end, dtype=float) - known)
    return coef
