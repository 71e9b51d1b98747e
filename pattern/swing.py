"""Swing-foot trajectory (paper eqs. 11-14) as polynomials in normalised time.

Over single support, with s = (t - t_j) / T_ss in [0, 1]:

* x: the minimum-jerk quintic ``x0 + (x1 - x0)(10 s^3 - 15 s^4 + 6 s^5)``,
  zero velocity and acceleration at both ends (eqs. 11-12).
* z: the sextic ``h0 + (h_max - h0) 64 s^3 (1 - s)^3``: z = h0, zero velocity
  and acceleration at both ends, z = h_max at mid-swing (eqs. 13-14).

Both are C^2 in time, which the designed ZMP needs to be continuous.
"""

from __future__ import annotations

import numpy as np

MIN_JERK = np.array([0.0, 0.0, 0.0, 10.0, -15.0, 6.0])
"""Coefficients in s of the blend 10 s^3 - 15 s^4 + 6 s^5 (0 -> 1)."""

LIFT = np.array([0.0, 0.0, 0.0, 64.0, -192.0, 192.0, -64.0])
"""Coefficients in s of 64 s^3 (1 - s)^3 (0 at the ends, 1 at s = 1/2)."""


_P = np.polynomial.polynomial
_MIN_JERK_AND_DERIVATIVES = (MIN_JERK, _P.polyder(MIN_JERK), _P.polyder(MIN_JERK, 2))
_LIFT_AND_DERIVATIVES = (LIFT, _P.polyder(LIFT), _P.polyder(LIFT, 2))


def _poly_derivatives(coefs: tuple[np.ndarray, ...], s: np.ndarray, duration: float) -> tuple[np.ndarray, ...]:
    """Value and time derivatives of a polynomial in s = t / duration, from (c, c', c'') in s."""
    c, d1, d2 = coefs
    return _P.polyval(s, c), _P.polyval(s, d1) / duration, _P.polyval(s, d2) / duration**2


def swing_x(
    t: np.ndarray | float, start: float, end: float, duration: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Swing ankle x, velocity and acceleration at time ``t`` since lift-off.

    Args:
        t: time since the start of single support [s], clipped to [0, duration].
        start: ankle x at lift-off [m].
        end: ankle x at touchdown [m].
        duration: T_ss [s].

    Returns:
        (x [m], xdot [m/s], xddot [m/s^2]), each shaped like ``t``.
    """
    s = np.clip(np.asarray(t, dtype=float) / duration, 0.0, 1.0)
    blend, dblend, ddblend = _poly_derivatives(_MIN_JERK_AND_DERIVATIVES, s, duration)
    span = end - start
    return start + span * blend, span * dblend, span * ddblend


def swing_z(
    t: np.ndarray | float, ankle_height: float, peak_height: float, duration: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Swing ankle z, velocity and acceleration at time ``t`` since lift-off.

    Args:
        t: time since the start of single support [s], clipped to [0, duration].
        ankle_height: h0 [m].
        peak_height: h_max, reached at mid-swing [m].
        duration: T_ss [s].

    Returns:
        (z [m], zdot [m/s], zddot [m/s^2]), each shaped like ``t``.
    """
    s = np.clip(np.asarray(t, dtype=float) / duration, 0.0, 1.0)
    lift, dlift, ddlift = _poly_derivatives(_LIFT_AND_DERIVATIVES, s, duration)
    rise = peak_height - ankle_height
    return ankle_height + rise * lift, rise * dlift, rise * ddlift
