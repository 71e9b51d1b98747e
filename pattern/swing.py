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
_PROFILES = np.zeros((LIFT.size, 6))
"""Columns: the blend and its 1st and 2nd derivative in s, then the same for the lift, as coefficients in s."""
for _i, _c in enumerate((MIN_JERK, _P.polyder(MIN_JERK), _P.polyder(MIN_JERK, 2),
                         LIFT, _P.polyder(LIFT), _P.polyder(LIFT, 2))):  # fmt: skip
    _PROFILES[: _c.size, _i] = _c
_POWERS = np.arange(LIFT.size)


def swing_profiles(t: np.ndarray | float, duration: float) -> np.ndarray:
    """Blend and lift with their time derivatives at time ``t`` since lift-off, in one matrix product.

    Args:
        t: time since the start of single support [s], clipped to [0, duration].
        duration: T_ss [s].

    Returns:
        (..., 6): blend, d/dt blend [1/s], d2/dt2 blend [1/s^2], then lift and its derivatives.
    """
    s = np.minimum(np.maximum(np.asarray(t, dtype=float) / duration, 0.0), 1.0)
    scale = np.array([1.0, 1.0 / duration, 1.0 / duration**2] * 2)
    return (s[..., None] ** _POWERS @ _PROFILES) * scale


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
    states = swing_states(swing_profiles(t, duration), start, end, 0.0, 0.0)
    return states[..., 0], states[..., 1], states[..., 2]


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
    states = swing_states(swing_profiles(t, duration), 0.0, 0.0, ankle_height, peak_height)
    return states[..., 3], states[..., 4], states[..., 5]


def swing_states(profiles: np.ndarray, start: float, end: float, ankle_height: float, peak_height: float) -> np.ndarray:
    """Swing ankle (x, xdot, xddot, z, zdot, zddot) from :func:`swing_profiles`, in one multiply-add: (..., 6).

    Args:
        profiles: (..., 6) from :func:`swing_profiles`.
        start, end: ankle x at lift-off and touchdown [m].
        ankle_height, peak_height: h0 and h_max [m].
    """
    span, rise = end - start, peak_height - ankle_height
    return profiles * np.array([span, span, span, rise, rise, rise]) + np.array([start, 0, 0, ankle_height, 0, 0])


WARP_DEGREE = 6
"""Degree of the phase warp of a re-planned swing (:func:`phase_warp`)."""
_WARP_BLEND = np.array([0.0, 0.0, 0.0, 0.0, 2.5, -3.0, 1.0])
"""Coefficients in u of the integral of the min-jerk blend, 2.5 u^4 - 3 u^5 + u^6 (0 -> 1/2)."""


def phase_warp(phase: float, rate: float, duration: float) -> np.ndarray:
    """The lift profile's phase as a polynomial in time for a re-timed swing: (WARP_DEGREE + 1,) coefficients in tau.

    The phase ``sigma(tau)`` starts at ``phase`` with rate ``rate`` [1/s] and no acceleration, and reaches 1 at
    ``duration`` [s], also without acceleration; its rate blends (min-jerk) from ``rate`` to the end rate
    ``2 (1 - phase) / duration - rate``. The height ``h0 + (h_max - h0) 64 s^3 (1 - s)^3`` at ``s = sigma(tau)``
    then keeps its current height and vertical velocity and lands with zero vertical velocity and acceleration, and
    stays in [h0, h_max] while the end rate is >= 0, that is for ``duration <= 2 (1 - phase) / rate``
    (:func:`longest_warp`).
    """
    end_rate = 2.0 * (1.0 - phase) / duration - rate
    coef = (end_rate - rate) * duration * _WARP_BLEND / duration ** np.arange(WARP_DEGREE + 1)
    coef[0] += phase
    coef[1] += rate
    return coef


def longest_warp(phase: float, rate: float) -> float:
    """The longest ``duration`` [s] for which :func:`phase_warp` keeps the phase rising (the foot off the floor)."""
    return 2.0 * (1.0 - phase) / rate


def warped_lift(warp_rows: np.ndarray, ankle_height: float, peak_height: float) -> np.ndarray:
    """Swing ankle (z, zdot, zddot) [m, m/s, m/s^2] from the phase's value and two time derivatives: (..., 3).

    Args:
        warp_rows: (..., 3) sigma, sigma' [1/s], sigma'' [1/s^2] (the phase is clipped to [0, 1]).
        ankle_height, peak_height: h0 and h_max [m].
    """
    s = np.clip(warp_rows[..., 0], 0.0, 1.0)
    lift = s[..., None] ** _POWERS @ _PROFILES[:, 3:]  # LIFT and its 1st and 2nd derivative in s
    rate, accel = warp_rows[..., 1], warp_rows[..., 2]
    rise = peak_height - ankle_height
    out = np.empty(warp_rows.shape)
    out[..., 0] = ankle_height + rise * lift[..., 0]
    out[..., 1] = rise * lift[..., 1] * rate
    out[..., 2] = rise * (lift[..., 2] * rate * rate + lift[..., 1] * accel)
    return out
