"""Plans corrected by their own multibody ZMP: the feed-forward fix of the reduced models' error.

The error is the one no reduced model removes (docs/method.md, "The error no model removes").

The reduced models leave an error ``e(t) = ZMP_multibody(plan) - ZMP_designed``
(the swing leg's vertical acceleration, the bent-knee legs' CoM). Kajita et
al. (2003) remove it with a second preview stage driven by the multibody ZMP;
Takanishi's compensation repeats that until the error stops falling. This
module does the same inside the receding horizon, in closed form.

Correction. Each replan adds the error to the model as a forcing: in each of
the horizon's 7 intervals the model's ZMP gets a polynomial ``r_j(tau)``
(degree 5, :mod:`residual_gait.pattern.horizon`), so the planner solves
``B x - A xddot + q(feet) + r = zmp_designed`` under its own 18 conditions.
The body correction ``dx`` therefore solves ``B dx - A d2x = -dr``: the
model's LIPM with the error as its input (for the one-mass model
``dx - (z/g) d2x = -e``). The corrected body keeps the closed form, starts
from the walk's current state, so position and velocity stay continuous
across replans, and ends at the same X_GF. It works with every reduced model:
each uses its own A and B.

Iteration. ``r`` starts at 0. Each pass evaluates the horizon's multibody ZMP
at :data:`NODES` Chebyshev nodes per interval (:func:`node_errors`: the
planner's IK, then link accelerations in closed form from the body and ankle
accelerations) and adds the least-squares degree-5 fit of the remaining error,
interval by interval, to ``r``. It stops after ``iterations`` passes, or as
soon as a pass does not lower the RMS error at the nodes (that pass is undone).

That fixed-point iteration (``solver="fixed_point"``, the default) takes the
error to fall by what the forcing adds, as it would if the multibody ZMP moved
like the model's. On short single supports it does not: the legs' inertia makes
the error depend on the corrected body's own motion, and the passes stall (on
steady 0.3 m steps at T_ss 0.3 s the node error goes 8.2 -> 5.0 -> 4.9 cm).
``solver="newton"`` solves the linearised problem instead. Each node's error
depends on the forcing only through the body's x, velocity and acceleration
at that node and the designed ZMP there, all linear in ``r``
(:func:`forcing_maps`), so the Jacobian costs three more kernel calls, one
finite difference per state (:data:`NEWTON_SHIFTS`). Each pass solves
``(F J) dr = -F e``, with ``F`` the nodes' degree-5 fit that the fixed point
applies to ``e`` alone (it takes ``F J`` to be minus the identity), and the
same rule for undoing a pass.

Readings chosen: the multibody model is the planner's own
:class:`~residual_gait.pattern.params.RobotParams` (the numbers that also generate the
MuJoCo model); the designed ZMP of the first single support, which the
horizon leaves free, is the one the corrected plan solves for.

:func:`node_errors` and :func:`correction_passes` are plain loops over floats,
so numba compiles these same functions for the env (``residual_gait.envs.plan_kernels``);
here they run as Python.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from .errors import InvalidParameterError, UnreachableError, require_range
from .horizon import N_FORCING, N_INTERVALS, HorizonGains
from .kinematics import planar_leg_ik
from .params import GRAVITY, GaitParams, RobotParams
from .polynomial import N_COEF, evaluation_rows
from .swing import swing_profiles

CORRECTIONS = ("none", "multibody")
"""Accepted ``plan_correction`` names: the reduced model's plan, or that plan corrected by its multibody ZMP."""
NODES = 8
"""Chebyshev nodes per interval at which the error is evaluated and fitted."""
DEFAULT_ITERATIONS = 2
"""Correction passes per replan, at most. On the paper's scenarios the corrected plan's kinematic mean-square error
is 1.1-2.7 cm^2 after one pass, 0.06-0.46 after two and 0.006-0.095 after three (33-39 uncorrected; ``resgait
replicate``); two keep the env's replan near 7 raw ``mj_step`` s (``resgait bench``)."""
MAX_ITERATIONS = 10
SOLVERS = ("fixed_point", "newton")
"""Accepted ``solver`` names of :class:`PlanCorrector` (see the module docstring, "Iteration")."""
NO_SHIFT = np.zeros(3)
"""The body state shift of :func:`node_errors` that evaluates the plan itself."""
NO_SHIFT.setflags(write=False)
NEWTON_SHIFTS = np.diag([1e-6, 1e-6, 1e-6])
"""Rows: the body x [m], velocity [m/s] and acceleration [m/s^2] steps of the Newton solver's one-sided finite
differences of the node errors."""
NEWTON_SHIFTS.setflags(write=False)

# Interval j of the horizon: the stance foot's footprint, and the other foot's lift-off and touchdown footprints
# (indices into the five footprints f_prev, f_stance, f_next, f_next2, f_next3). In double support the other foot
# is down at its touchdown footprint.
_STANCE = (1, 1, 1, 2, 2, 3, 3)
_LIFT_OFF = (0, 0, 2, 1, 3, 2, 4)
_TOUCHDOWN = (2, 2, 2, 3, 3, 4, 4)
_SINGLE = (True, True, False, True, False, True, False)

# Layout of the robot vector of node_errors.
(THIGH, SHANK, ANKLE_HEIGHT, HIP_HEIGHT, SWING_RISE, BODY_MASS, THIGH_MASS, SHANK_MASS, FOOT_MASS, THIGH_INERTIA,
 SHANK_INERTIA, THIGH_COM, SHANK_COM, FOOT_COM_FORWARD, TORSO_COM_ABOVE_HIP, G) = range(16)  # fmt: skip
N_ROBOT = 16


def robot_vector(robot: RobotParams, gait: GaitParams) -> np.ndarray:
    """The robot and swing constants in the layout :func:`node_errors` reads."""
    values = np.zeros(N_ROBOT)
    values[[THIGH, SHANK, ANKLE_HEIGHT, HIP_HEIGHT, SWING_RISE]] = (
        robot.thigh_length, robot.shank_length, robot.ankle_height, robot.hip_height,
        gait.swing_height - robot.ankle_height,
    )  # fmt: skip
    values[[BODY_MASS, THIGH_MASS, SHANK_MASS, FOOT_MASS, THIGH_INERTIA, SHANK_INERTIA]] = (
        robot.body_mass, robot.thigh_mass, robot.shank_mass, robot.foot_mass, robot.thigh_inertia, robot.shank_inertia,
    )  # fmt: skip
    values[[THIGH_COM, SHANK_COM, FOOT_COM_FORWARD, TORSO_COM_ABOVE_HIP, G]] = (
        robot.thigh_com_fraction * robot.thigh_length, robot.shank_com_fraction * robot.shank_length,
        robot.foot_com_forward, robot.torso_com_above_hip, GRAVITY,
    )  # fmt: skip
    values.setflags(write=False)
    return values


@dataclass(frozen=True)
class Nodes:
    """Where one horizon's error is evaluated, for one set of interval durations (cached by :func:`nodes`).

    Attributes:
        interval: (n,) interval index of each node.
        tau: (n,) local time in the interval [s].
        basis: (n, 3, 8) rows giving body x, xdot, xddot from an interval's ``[V, W, p0..p5]``.
        swing: (n, 6) the other foot's blend and lift with their time derivatives
        (``residual_gait.pattern.swing.swing_profiles``);
            in double support the foot is down (blend 1, lift 0).
        feet: (n, 3) footprint indices of the stance foot and of the other foot's lift-off and touchdown.
        fit: (42, n) the least-squares degree-5 fit of node values, interval by interval, as forcing ``r``.
    """

    interval: np.ndarray
    tau: np.ndarray
    basis: np.ndarray
    swing: np.ndarray
    feet: np.ndarray
    fit: np.ndarray


@lru_cache(maxsize=1024)
def nodes(durations: tuple[float, ...], time_constant: float) -> Nodes:
    """The :class:`Nodes` of a horizon with these 7 interval durations [s] and model time constant [1/s]."""
    unit = 0.5 * (1.0 - np.cos(np.pi * (np.arange(NODES) + 0.5) / NODES))  # Chebyshev nodes on [0, 1]
    interval = np.repeat(np.arange(N_INTERVALS), NODES)
    tau = np.concatenate([d * unit for d in durations])
    grow, decay = np.exp(time_constant * tau), np.exp(-time_constant * tau)
    basis = np.zeros((tau.size, 3, 2 + N_COEF))
    basis[:, :, 0] = grow[:, None] * time_constant ** np.arange(3)
    basis[:, :, 1] = decay[:, None] * (-time_constant) ** np.arange(3)
    basis[:, :, 2:] = evaluation_rows(tau)
    swing = np.zeros((tau.size, 6))
    swing[:, 0] = 1.0  # double support: the other foot is down at its touchdown footprint
    t_ss = durations[0] + durations[1]
    lift_off = (0.0, durations[0], None, 0.0, None, 0.0, None)  # time since lift-off at each interval's start
    steps = (t_ss, t_ss, None, durations[3], None, durations[5], None)
    for j in range(N_INTERVALS):
        if _SINGLE[j]:
            rows = interval == j
            swing[rows] = swing_profiles(tau[rows] + lift_off[j], steps[j])  # type: ignore[operator, arg-type]
    feet = np.stack([np.array(index)[interval] for index in (_STANCE, _LIFT_OFF, _TOUCHDOWN)], axis=-1)
    fit = np.zeros((N_FORCING, tau.size))
    for j, d in enumerate(durations):
        vander = (d * unit)[:, None] ** np.arange(N_COEF)
        fit[N_COEF * j : N_COEF * (j + 1), NODES * j : NODES * (j + 1)] = np.linalg.pinv(vander)
    for array in (interval, tau, basis, swing, feet, fit):
        array.setflags(write=False)
    return Nodes(interval, tau, basis, swing, feet, fit)


def node_errors(interval: np.ndarray, tau: np.ndarray, basis: np.ndarray, swing: np.ndarray, feet: np.ndarray,
                com: np.ndarray, zmp: np.ndarray, footprints: np.ndarray, robot: np.ndarray, shift: np.ndarray,
                out: np.ndarray, ik: Callable = planar_leg_ik) -> bool:  # fmt: skip
    """Multibody minus designed ZMP [m] at each node into ``out`` (n,); False if an ankle is out of reach.

    Args:
        interval, tau, basis, swing, feet: the fields of :class:`Nodes`.
        com: (7, 8) the plan's ``[V, W, p0..p5]`` per interval.
        zmp: (7, 2) the plan's designed ZMP ``[offset, slope]`` per interval [m], [m/s].
        footprints: (5,) ankle x of f_prev, f_stance, f_next, f_next2, f_next3 [m].
        robot: :func:`robot_vector`.
        shift: (3,) added to the body's x [m], velocity [m/s] and acceleration [m/s^2] at every node: zeros for
            the plan itself; the Newton solver's finite differences move one of them (:data:`NO_SHIFT`).
        out: (n,) written.
        ik: :func:`residual_gait.pattern.kinematics.planar_leg_ik`, or its compiled version.

    The body is upright at constant height and the feet are flat, so only the thigh and shank pitch. With
    ``d`` the ankle relative to the hip and ``d = l1 u(phi_t) + l2 u(phi_s)``, ``u = (-sin, -cos)``, the link
    rates are ``J^-1 d'`` and the link pitch accelerations ``J^-1 (d'' + l1 u(phi_t) w_t^2 + l2 u(phi_s) w_s^2)``.
    """
    l1, l2, h0, hip_z = robot[THIGH], robot[SHANK], robot[ANKLE_HEIGHT], robot[HIP_HEIGHT]
    g = robot[G]
    masses = (robot[THIGH_MASS], robot[SHANK_MASS])
    for i in range(tau.shape[0]):
        j = interval[i]
        x, xd, xdd = shift[0], shift[1], shift[2]
        for c in range(com.shape[1]):
            x += basis[i, 0, c] * com[j, c]
            xd += basis[i, 1, c] * com[j, c]
            xdd += basis[i, 2, c] * com[j, c]
        body_z = hip_z + robot[TORSO_COM_ABOVE_HIP]
        numerator = robot[BODY_MASS] * (g * x - xdd * body_z)
        denominator = robot[BODY_MASS] * g
        for leg in range(2):
            if leg == 0:  # the stance foot: still
                ax, axd, axdd, az, azd, azdd = footprints[feet[i, 0]], 0.0, 0.0, h0, 0.0, 0.0
            else:
                start = footprints[feet[i, 1]]
                span, rise = footprints[feet[i, 2]] - start, robot[SWING_RISE]
                ax, axd, axdd = start + span * swing[i, 0], span * swing[i, 1], span * swing[i, 2]
                az, azd, azdd = h0 + rise * swing[i, 3], rise * swing[i, 4], rise * swing[i, 5]
            hip, knee, _ = ik(ax - x, az - hip_z, l1, l2)
            if math.isnan(hip):
                return False
            shank = hip + knee
            ut_x, ut_z, us_x, us_z = -math.sin(hip), -math.cos(hip), -math.sin(shank), -math.cos(shank)
            # d' = J (w_t, w_s) with J's columns l1 u'(phi_t), l2 u'(phi_s) and u' = (-cos, sin) = (u_z, -u_x): the
            # rates of residual_gait.pattern.kinematics.leg_ik_rates, from the sines and cosines already at hand.
            det = l1 * l2 * (ut_x * us_z - ut_z * us_x)
            rel_xd = axd - xd
            w_t = l2 * (-us_x * rel_xd - us_z * azd) / det
            w_s = l1 * (ut_x * rel_xd + ut_z * azd) / det
            w_t2, w_s2 = w_t * w_t, w_s * w_s
            b_x = axdd - xdd + l1 * ut_x * w_t2 + l2 * us_x * w_s2
            b_z = azdd + l1 * ut_z * w_t2 + l2 * us_z * w_s2
            a_t = l2 * (-us_x * b_x - us_z * b_z) / det
            a_s = l1 * (ut_x * b_x + ut_z * b_z) / det
            # Tangential and centripetal accelerations of each link, per unit length.
            thigh_acc_x, thigh_acc_z = ut_z * a_t - ut_x * w_t2, -ut_x * a_t - ut_z * w_t2
            shank_acc_x, shank_acc_z = us_z * a_s - us_x * w_s2, -us_x * a_s - us_z * w_s2
            link = (
                (x + robot[THIGH_COM] * ut_x, hip_z + robot[THIGH_COM] * ut_z,
                 xdd + robot[THIGH_COM] * thigh_acc_x, robot[THIGH_COM] * thigh_acc_z, a_t),
                (x + l1 * ut_x + robot[SHANK_COM] * us_x, hip_z + l1 * ut_z + robot[SHANK_COM] * us_z,
                 xdd + l1 * thigh_acc_x + robot[SHANK_COM] * shank_acc_x,
                 l1 * thigh_acc_z + robot[SHANK_COM] * shank_acc_z, a_s),
            )  # fmt: skip
            for k in range(2):
                cx, cz, cxdd, czdd, pitch_acc = link[k]
                inertia = robot[THIGH_INERTIA] if k == 0 else robot[SHANK_INERTIA]
                numerator += masses[k] * ((czdd + g) * cx - cxdd * cz) - inertia * pitch_acc
                denominator += masses[k] * (czdd + g)
            foot_x, foot_z = ax + robot[FOOT_COM_FORWARD], az - 0.5 * h0  # the flat foot's CoM
            numerator += robot[FOOT_MASS] * ((azdd + g) * foot_x - axdd * foot_z)
            denominator += robot[FOOT_MASS] * (azdd + g)
        out[i] = numerator / denominator - (zmp[j, 0] + zmp[j, 1] * tau[i])
    return True


def correction_passes(interval: np.ndarray, tau: np.ndarray, basis: np.ndarray, swing: np.ndarray,
                      feet: np.ndarray, fit: np.ndarray, com: np.ndarray, zmp: np.ndarray, com_forcing: np.ndarray,
                      zmp_forcing: np.ndarray, footprints: np.ndarray, robot: np.ndarray, iterations: int,
                      forcing: np.ndarray, history: np.ndarray, ik: Callable = planar_leg_ik,
                      errors: Callable = node_errors) -> int:  # fmt: skip
    """The correction's passes (see the module docstring) into ``forcing`` (42,) and ``history`` (iterations + 1,).

    Args:
        interval, tau, basis, swing, feet, fit: the fields of :class:`Nodes`.
        com, zmp: (7, 8) and (7, 2) the plain plan's coefficients (``HorizonGains.com @ s``, ``.zmp @ s``).
        com_forcing, zmp_forcing: (7, 8, 42) and (7, 2, 42) their maps from the forcing.
        footprints, robot: as :func:`node_errors`.
        iterations: at most this many passes.
        forcing: (42,) written: the kept forcing.
        history: written: the RMS node error [m] before and after each kept pass.
        ik, errors: :func:`residual_gait.pattern.kinematics.planar_leg_ik` and :func:`node_errors`, or
            compiled versions.

    Returns:
        The number of kept passes, or -1 if a plan puts an ankle out of reach.

    Plain loops, so that numba compiles this same function for the env (``residual_gait.envs.plan_kernels``).
    """
    n, m = tau.shape[0], forcing.shape[0]
    error, trial_error, trial = np.empty(n), np.empty(n), np.empty(m)
    trial_com, trial_zmp = np.empty(com.shape), np.empty(zmp.shape)
    for k in range(m):
        forcing[k] = 0.0
    no_shift = np.zeros(3)
    if not errors(interval, tau, basis, swing, feet, com, zmp, footprints, robot, no_shift, error, ik):
        return -1
    square = 0.0
    for i in range(n):
        square += error[i] * error[i]
    history[0] = math.sqrt(square / n)
    kept = 0
    for _ in range(iterations):
        for k in range(m):
            value = forcing[k]
            for i in range(n):
                value += fit[k, i] * error[i]
            trial[k] = value
        for j in range(com.shape[0]):
            for c in range(com.shape[1]):
                value = com[j, c]
                for k in range(m):
                    value += com_forcing[j, c, k] * trial[k]
                trial_com[j, c] = value
            for c in range(zmp.shape[1]):
                value = zmp[j, c]
                for k in range(m):
                    value += zmp_forcing[j, c, k] * trial[k]
                trial_zmp[j, c] = value
        if not errors(interval, tau, basis, swing, feet, trial_com, trial_zmp, footprints, robot, no_shift, trial_error,
                      ik):  # fmt: skip
            return -1
        square = 0.0
        for i in range(n):
            square += trial_error[i] * trial_error[i]
        rms = math.sqrt(square / n)
        if rms >= history[kept]:
            break
        for k in range(m):
            forcing[k] = trial[k]
        for i in range(n):
            error[i] = trial_error[i]
        kept += 1
        history[kept] = rms
    return kept


@dataclass(frozen=True)
class Correction:
    """The forcing that corrects one horizon, and how the error fell.

    Attributes:
        forcing: (42,) the vector ``r`` of :mod:`residual_gait.pattern.horizon` [m].
        rms_history: RMS error at the nodes [m] of the plain plan, then after each kept pass.
    """

    forcing: np.ndarray
    rms_history: tuple[float, ...]


class PlanCorrector:
    """Corrects receding-horizon plans by their multibody ZMP (see the module docstring).

    Args:
        robot: the multibody model's parameters.
        gait: swing height.
        iterations: at most this many passes per replan, in [1, 10].
        kernel: :func:`node_errors`, or a compiled version of it with the same arguments.
        passes: :func:`correction_passes`, or a compiled version of it with the same arguments (bound to its own
            compiled ``ik`` and ``errors``).
        solver: ``"fixed_point"`` (each pass adds the fit of the remaining error) or ``"newton"`` (each pass solves
            the error's linearisation in the forcing; see the module docstring). :data:`SOLVERS`.

    Raises:
        ValueError: ``iterations`` out of range, or an unknown ``solver``.
    """

    def __init__(
        self,
        robot: RobotParams,
        gait: GaitParams,
        iterations: int = DEFAULT_ITERATIONS,
        kernel: Callable[..., bool] = node_errors,
        passes: Callable[..., int] = correction_passes,
        solver: str = "fixed_point",
    ) -> None:
        if not isinstance(iterations, (int, np.integer)):
            raise InvalidParameterError(f"iterations={iterations!r}; valid values are integers in [1, 10]")
        require_range("iterations", iterations, 1, MAX_ITERATIONS)
        if solver not in SOLVERS:
            raise InvalidParameterError(f"solver={solver!r} is unknown; valid values are {', '.join(SOLVERS)}")
        self.robot, self.gait, self.iterations, self.solver = robot, gait, int(iterations), solver
        self.kernel, self.passes = kernel, passes
        self._robot_vector = robot_vector(robot, gait)

    def errors(self, gains: HorizonGains, inputs: np.ndarray, forcing: np.ndarray,
               swing: np.ndarray | None = None) -> np.ndarray:  # fmt: skip
        """Multibody minus designed ZMP [m] of the horizon's plan with ``forcing`` at the nodes: (7 * NODES,).

        ``swing`` replaces the nodes' swing profiles (see :meth:`__call__`).

        Raises:
            UnreachableError: the plan puts an ankle out of the leg's reach.
        """
        return self._errors(self._nodes(gains, swing), *_plan(gains, inputs, forcing), inputs, NO_SHIFT)

    def __call__(self, gains: HorizonGains, inputs: np.ndarray, forcing: np.ndarray | None = None,
                 swing: np.ndarray | None = None) -> Correction:  # fmt: skip
        """The forcing that puts one horizon's multibody ZMP on its designed ZMP.

        Args:
            gains: the horizon's gains.
            inputs: (8,) the input vector ``s`` of :mod:`residual_gait.pattern.horizon`.
            forcing: (42,) a forcing the plan already carries (a re-planned swing foot's, see
                :meth:`residual_gait.pattern.generator.WalkingPatternGenerator.adjust_step`); the correction is
                added to it. None: 0.
            swing: (7 * NODES, 6) the swing foot's profiles at the nodes, if not the standard swing
                (:attr:`Nodes.swing`'s layout, relative to the lift-off and touchdown footprints of ``inputs``).

        Raises:
            UnreachableError: a plan on the way puts an ankle out of the leg's reach.
        """
        n = self._nodes(gains, swing)
        com, zmp = gains.com @ inputs, gains.zmp @ inputs
        if forcing is not None:
            com, zmp = com + gains.com_forcing @ forcing, zmp + gains.zmp_forcing @ forcing
        if self.solver == "newton":
            correction, history = self._newton(n, gains, com, zmp, inputs)
        else:
            correction, history = np.empty(N_FORCING), np.empty(self.iterations + 1)
            kept = self.passes(n.interval, n.tau, n.basis, n.swing, n.feet, n.fit, com, zmp, gains.com_forcing,
                               gains.zmp_forcing, inputs[3:8], self._robot_vector, self.iterations, correction,
                               history)  # fmt: skip
            if kept < 0:
                raise _unreachable()
            history = history[: kept + 1]
        if forcing is not None:
            correction += forcing
        correction.setflags(write=False)
        return Correction(correction, tuple(history.tolist()))

    def _errors(self, n: Nodes, com: np.ndarray, zmp: np.ndarray, inputs: np.ndarray,
                shift: np.ndarray) -> np.ndarray:  # fmt: skip
        out = np.empty(n.tau.shape)
        if not self.kernel(n.interval, n.tau, n.basis, n.swing, n.feet, com, zmp, inputs[3:8], self._robot_vector,
                           shift, out):  # fmt: skip
            raise _unreachable()
        return out

    def jacobian(self, gains: HorizonGains, inputs: np.ndarray, forcing: np.ndarray,
                 swing: np.ndarray | None = None) -> np.ndarray:  # fmt: skip
        """d :meth:`errors` / d forcing at ``forcing``, as the Newton solver computes it: (7 * NODES, 42) [m/m]."""
        n = self._nodes(gains, swing)
        com, zmp = _plan(gains, inputs, forcing)
        error = self._errors(n, com, zmp, inputs, NO_SHIFT)
        return self._jacobian(n, forcing_maps(n, gains), com, zmp, inputs, error)

    def _jacobian(self, n: Nodes, maps: tuple[np.ndarray, np.ndarray], com: np.ndarray, zmp: np.ndarray,
                  inputs: np.ndarray, error: np.ndarray) -> np.ndarray:  # fmt: skip
        """Each node's error moves with the body's state there (one finite difference per state variable) and with
        the designed ZMP; both are linear in the forcing (:func:`forcing_maps`)."""
        state_maps, zmp_map = maps
        jacobian = -zmp_map
        for k in range(3):
            shifted = self._errors(n, com, zmp, inputs, NEWTON_SHIFTS[k])
            jacobian = jacobian + ((shifted - error) / NEWTON_SHIFTS[k, k])[:, None] * state_maps[k]
        return jacobian

    def _newton(self, n: Nodes, gains: HorizonGains, com: np.ndarray, zmp: np.ndarray,
                inputs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """Newton passes from a zero correction (the module docstring): the correction (42,) and the RMS history.

        A pass is undone if it does not lower the RMS node error or if its plan (or a finite difference's) puts an
        ankle out of reach; only an unreachable uncorrected plan raises, as with the fixed-point passes.
        """
        maps = forcing_maps(n, gains)
        correction = np.zeros(N_FORCING)
        error = self._errors(n, com, zmp, inputs, NO_SHIFT)
        history = [math.sqrt(float(np.mean(error**2)))]
        for _ in range(self.iterations):
            try:
                jacobian = self._jacobian(n, maps, com, zmp, inputs, error)
                step = np.linalg.solve(n.fit @ jacobian, -(n.fit @ error))
                trial_com, trial_zmp = com + gains.com_forcing @ step, zmp + gains.zmp_forcing @ step
                trial_error = self._errors(n, trial_com, trial_zmp, inputs, NO_SHIFT)
            except UnreachableError:
                break
            rms = math.sqrt(float(np.mean(trial_error**2)))
            if rms >= history[-1]:
                break
            com, zmp, correction, error = trial_com, trial_zmp, correction + step, trial_error
            history.append(rms)
        return correction, np.array(history)

    @staticmethod
    def _nodes(gains: HorizonGains, swing: np.ndarray | None) -> Nodes:
        n = nodes(gains.durations, gains.time_constant)
        return n if swing is None else replace(n, swing=swing)


def forcing_maps(n: Nodes, gains: HorizonGains) -> tuple[np.ndarray, np.ndarray]:
    """How the forcing moves the plan at the nodes: (3, n, 42) the body's x [m], velocity [m/s] and acceleration
    [m/s^2] per unit of each forcing coefficient, and (n, 42) the designed ZMP's [m]."""
    state_maps = np.matmul(n.basis, gains.com_forcing[n.interval])  # (n, 3, 8) @ (n, 8, 42)
    zmp_forcing = gains.zmp_forcing[n.interval]  # (n, 2, 42)
    return state_maps.transpose(1, 0, 2), zmp_forcing[:, 0] + n.tau[:, None] * zmp_forcing[:, 1]


def _plan(gains: HorizonGains, inputs: np.ndarray, forcing: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The horizon's body coefficients (7, 8) and designed ZMP (7, 2) with ``forcing``."""
    return gains.com @ inputs + gains.com_forcing @ forcing, gains.zmp @ inputs + gains.zmp_forcing @ forcing


def _unreachable() -> UnreachableError:
    return UnreachableError("plan correction: the horizon's plan puts an ankle out of the leg's reach")
