"""Receding-horizon CoM solver (paper eqs. 17-19): 7 intervals, 18 unknowns.

The horizon covers the current step and the next two, each single support (SS)
then double support (DS). The first SS is split in two equal halves whose ZMP
is unknown and linear (4 unknowns); every other interval has the designed ZMP
of eq. 15. Each interval's CoM is ``V e^{T tau} + W e^{-T tau} + p(tau)``
(14 unknowns V, W), with ``tau`` the time since the interval's start and ``p``
the polynomial particular solution of the model's ODE ``A xddot - B x = q - zmp``.

The 18 conditions (eq. 18): ZMP(t0) = zmp0; the two unknown ZMP pieces meet at
mid-SS; the second ends at the stance ankle (where DS1's designed ZMP starts);
x(t0) = x0; xdot(t0) = v0; x at the end of DS3 = X_GF; and position and
velocity are continuous at the 6 inner boundaries.

X_GF is not given by the paper. Our reading: the midpoint of the two ankles in
the last double support.

Everything above is linear in the inputs

    s = [x0, v0, zmp0, f_prev, f_stance, f_next, f_next2, f_next3]

(CoM state, the initial ZMP, and the ankle x of five consecutive footprints:
the swing foot's lift-off, the stance foot, and the next three touchdowns).
So for given interval durations and model, the whole solution is one fixed
matrix times ``s``. :func:`horizon_gains` builds that matrix once (it solves
the 18 x 18 system for the 8 unit inputs) and caches it; a replan is then a
single small matrix-vector product.

Forcing. The same solve also gives the plan's response to an extra term
``r_j(tau)`` added to the model's ZMP in each interval j,
``zmp = B x - A xddot + q(feet) + r_j(tau)``, with each ``r_j`` a polynomial
of degree 5 in the interval's local time. The plan stays linear:
``com[j] @ s + com_forcing[j] @ r`` with ``r`` the 7 x 6 coefficients
flattened (:data:`N_FORCING`). :mod:`residual_gait.pattern.plan_correction` uses it to put
the multibody ZMP error into the plan; with ``r = 0`` the plan is the
reduced model's.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .models import CoMModel
from .polynomial import N_COEF, derivative_matrix, evaluation_rows, shift_matrix
from .swing import MIN_JERK

N_INTERVALS = 7
N_UNKNOWNS = 18
N_INPUTS = 8
X0, V0, ZMP0, F_PREV, F_STANCE, F_NEXT, F_NEXT2, F_NEXT3 = range(N_INPUTS)
"""Indices into the input vector ``s``."""
N_FORCING = N_INTERVALS * N_COEF
"""Length of the forcing vector ``r``: interval j's polynomial coefficients are ``r[6 j : 6 j + 6]``."""
_N_ALL = N_INPUTS + N_FORCING

_D = derivative_matrix()
_D2 = _D @ _D


@dataclass(frozen=True)
class HorizonGains:
    """Linear maps from the input vector ``s`` (length 8) to the plan.

    Attributes:
        durations: the 7 interval durations [s].
        time_constant: T [1/s].
        com: shape (7, 2 + N_COEF, 8). For interval j, ``com[j] @ s`` is
            ``[V, W, p_0, ..., p_5]``.
        zmp: shape (7, 2, 8). ``zmp[j] @ s`` is the planned ZMP's
            ``[offset, slope]`` in interval j [m, m/s].
        step_end: shape (3, 8). ``step_end @ s`` is the CoM position [m],
            velocity [m/s] and planned ZMP [m] at the end of the committed
            step (end of DS1): the next replan's initial state.
        com_forcing, zmp_forcing, step_end_forcing: shapes (7, 8, 42),
            (7, 2, 42) and (3, 42): the same maps from the forcing vector
            ``r`` [m] (see the module docstring), added to the maps of ``s``.
    """

    durations: tuple[float, ...]
    time_constant: float
    com: np.ndarray
    zmp: np.ndarray
    step_end: np.ndarray
    com_forcing: np.ndarray
    zmp_forcing: np.ndarray
    step_end_forcing: np.ndarray


def _unit(index: int, n: int = N_INPUTS) -> np.ndarray:
    row = np.zeros(n)
    row[index] = 1.0
    return row


def _padded(row: np.ndarray) -> np.ndarray:
    """A map of ``s`` (last axis 8) extended with zero columns for the forcing ``r``."""
    return np.concatenate([row, np.zeros(row.shape[:-1] + (N_FORCING,))], axis=-1)


def _constant(index: int) -> np.ndarray:
    """Polynomial (N_COEF x 8 map) equal to input ``index``, constant in tau."""
    m = np.zeros((N_COEF, N_INPUTS))
    m[0, index] = 1.0
    return m


def _ramp(start: int, end: int, duration: float) -> np.ndarray:
    """Polynomial map for the line from input ``start`` (tau = 0) to input ``end`` (tau = duration)."""
    m = _constant(start)
    m[1] = (_unit(end) - _unit(start)) / duration
    return m


def _swing(start: int, end: int, single_support: float, offset: float) -> np.ndarray:
    """Polynomial map for the swing ankle x, with tau counted from ``offset`` (fraction of T_ss)."""
    blend = shift_matrix(offset, 1.0 / single_support) @ MIN_JERK
    return _constant(start) + np.outer(blend, _unit(end) - _unit(start))


def _intervals(single: tuple[float, float, float], double: tuple[float, float, float]) -> list[tuple]:
    """(duration, ankle-sum map, designed-ZMP map or None) for each interval."""
    t1, t2, t3 = single
    d1, d2, d3 = double
    half = t1 / 2
    return [
        (half, _constant(F_STANCE) + _swing(F_PREV, F_NEXT, t1, 0.0), None),
        (half, _constant(F_STANCE) + _swing(F_PREV, F_NEXT, t1, 0.5), None),
        (d1, _constant(F_STANCE) + _constant(F_NEXT), _ramp(F_STANCE, F_NEXT, d1)),
        (t2, _constant(F_NEXT) + _swing(F_STANCE, F_NEXT2, t2, 0.0), _constant(F_NEXT)),
        (d2, _constant(F_NEXT) + _constant(F_NEXT2), _ramp(F_NEXT, F_NEXT2, d2)),
        (t3, _constant(F_NEXT2) + _swing(F_NEXT, F_NEXT3, t3, 0.0), _constant(F_NEXT2)),
        (d3, _constant(F_NEXT2) + _constant(F_NEXT3), _ramp(F_NEXT2, F_NEXT3, d3)),
    ]


def com_state(coef: np.ndarray, big_t: float, tau: np.ndarray | float) -> np.ndarray:
    """CoM [x, xdot, xddot] from rows [V, W, p0..p5] at local time ``tau``; shape (3, ...)."""
    coef = np.asarray(coef)
    tau = np.asarray(tau, dtype=float)
    grow = coef[..., 0] * np.exp(big_t * tau)
    decay = coef[..., 1] * np.exp(-big_t * tau)
    state = np.einsum("...ij,...j->i...", evaluation_rows(tau), coef[..., 2:])  # polynomial part
    state[0] += grow + decay
    state[1] += big_t * (grow - decay)
    state[2] += big_t**2 * (grow + decay)
    return state


def particular_operator(model: CoMModel) -> np.ndarray:
    """Matrix P with ``p = P r`` solving ``A p'' - B p = r`` for polynomial ``r``.

    ``p = -(1/B) sum_k (A/B)^k r^(2k)``; the sum is finite since r is a polynomial.
    """
    total = np.zeros((N_COEF, N_COEF))
    term = np.eye(N_COEF)
    for _ in range(N_COEF // 2 + 1):
        total += term
        term = (model.a / model.b) * (_D2 @ term)
    return -total / model.b


@lru_cache(maxsize=1024)
def horizon_gains(
    model: CoMModel, single: tuple[float, float, float], double: tuple[float, float, float]
) -> HorizonGains:
    """Solve the 18-condition system once for this model and these durations.

    Args:
        model: the CoM model.
        single: T_ss of the current and next two steps [s].
        double: T_ds of the current and next two steps [s].

    Returns:
        The cached :class:`HorizonGains`.
    """
    big_t = model.time_constant
    p_op = particular_operator(model)
    intervals = _intervals(single, double)
    zmp_unknown = N_INTERVALS * 2  # u[14:18] = ZMP offset, slope of SS1a then SS1b

    # Particular solution of each interval: p_j = p_s[j] @ [s, r] + p_u[j] @ u.
    p_s, p_u = [], []
    for j, (_, feet, zmp) in enumerate(intervals):
        forcing = model.alpha * feet + model.gamma * (_D2 @ feet)
        if zmp is not None:
            forcing = forcing - zmp
        extra = np.zeros((N_COEF, N_FORCING))
        extra[:, N_COEF * j : N_COEF * (j + 1)] = np.eye(N_COEF)  # r_j adds to the model's ZMP, so to q
        p_s.append(p_op @ np.concatenate([forcing, extra], axis=1))
        pu = np.zeros((N_COEF, N_UNKNOWNS))
        if zmp is None:
            pu[:, zmp_unknown + 2 * j] = -p_op[:, 0]  # -P applied to the unit offset
            pu[:, zmp_unknown + 2 * j + 1] = -p_op[:, 1]  # ... and to the unit slope
        p_u.append(pu)

    def state_rows(j: int, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """Rows (in u, in s) of [x, xdot] of interval j at tau."""
        ev = evaluation_rows(tau)[:2]
        hom = np.zeros((2, N_UNKNOWNS))
        grow, decay = np.exp(big_t * tau), np.exp(-big_t * tau)
        hom[0, 2 * j : 2 * j + 2] = grow, decay
        hom[1, 2 * j : 2 * j + 2] = big_t * grow, -big_t * decay
        return hom + ev @ p_u[j], -(ev @ p_s[j])  # move the s part to the right-hand side

    rows_u, rows_s = [], []

    def add(u_row: np.ndarray, s_row: np.ndarray) -> None:
        rows_u.append(u_row)
        rows_s.append(s_row)

    half = single[0] / 2
    add(_unit(zmp_unknown, N_UNKNOWNS), _unit(ZMP0, _N_ALL))  # ZMP(t0) = zmp0
    add(  # offset_a + slope_a * half = offset_b
        _unit(zmp_unknown, N_UNKNOWNS) + half * _unit(zmp_unknown + 1, N_UNKNOWNS) - _unit(zmp_unknown + 2, N_UNKNOWNS),
        np.zeros(_N_ALL),
    )
    add(  # offset_b + slope_b * half = stance ankle
        _unit(zmp_unknown + 2, N_UNKNOWNS) + half * _unit(zmp_unknown + 3, N_UNKNOWNS), _unit(F_STANCE, _N_ALL)
    )
    u0, s0 = state_rows(0, 0.0)
    add(u0[0], s0[0] + _unit(X0, _N_ALL))
    add(u0[1], s0[1] + _unit(V0, _N_ALL))
    u_end, s_end = state_rows(N_INTERVALS - 1, intervals[-1][0])
    add(u_end[0], s_end[0] + 0.5 * (_unit(F_NEXT2, _N_ALL) + _unit(F_NEXT3, _N_ALL)))
    for j in range(N_INTERVALS - 1):
        u_a, s_a = state_rows(j, intervals[j][0])
        u_b, s_b = state_rows(j + 1, 0.0)
        for k in range(2):
            add(u_a[k] - u_b[k], s_a[k] - s_b[k])

    system = np.array(rows_u)
    assert system.shape == (N_UNKNOWNS, N_UNKNOWNS)
    rhs = np.array(rows_s)
    # u = unknowns @ [s, r], (18, 8 + 42); the two parts solved apart, so the plain plan is bitwise what a solve for
    # s alone gives.
    unknowns = np.concatenate(
        [np.linalg.solve(system, rhs[:, :N_INPUTS]), np.linalg.solve(system, rhs[:, N_INPUTS:])], axis=1
    )

    com = np.zeros((N_INTERVALS, 2 + N_COEF, _N_ALL))
    zmp_gain = np.zeros((N_INTERVALS, 2, _N_ALL))
    for j, (_, _, zmp) in enumerate(intervals):
        com[j, :2] = unknowns[2 * j : 2 * j + 2]
        com[j, 2:] = p_s[j] + p_u[j] @ unknowns
        if zmp is None:
            zmp_gain[j] = unknowns[zmp_unknown + 2 * j : zmp_unknown + 2 * j + 2]
        else:
            zmp_gain[j] = _padded(zmp[:2])
    durations = tuple(float(d) for d, _, _ in intervals)
    ds1 = durations[2]
    grow, decay = np.exp(big_t * ds1), np.exp(-big_t * ds1)
    poly = evaluation_rows(ds1)[:2]  # value and first-derivative rows at the end of DS1
    x_row = np.concatenate([[grow, decay], poly[0]])
    v_row = np.concatenate([[big_t * grow, -big_t * decay], poly[1]])
    step_end = np.stack([x_row @ com[2], v_row @ com[2], zmp_gain[2, 0] + ds1 * zmp_gain[2, 1]])
    parts = [(a[..., :N_INPUTS].copy(), a[..., N_INPUTS:].copy()) for a in (com, zmp_gain, step_end)]
    for pair in parts:
        for array in pair:
            array.setflags(write=False)
    (com_s, com_r), (zmp_s, zmp_r), (end_s, end_r) = parts
    return HorizonGains(durations, big_t, com_s, zmp_s, end_s, com_r, zmp_r, end_r)
