"""A capture-point stepper: the running step's landing point and touchdown time from the measured DCM.

After Khadiv et al. ("Walking control based on step timing adaptation", IEEE T-RO 2020; Humanoids 2016) and the
capturability analysis of Koolen et al. (IJRR 2012), in one axis (sagittal). With the DCM ``xi = c + c_dot /
omega`` of the measured whole-body CoM ``c``, and ``xi_ref`` of the step's plan as it was at the step's start (the
plan's reference CoM, the one the stabilizer uses), the deviation ``dxi = xi - xi_ref`` grows as ``d(dxi)/dt =
omega (dxi - dp)`` with ``dp`` the centre of pressure's offset from the plan's ZMP. The foot can hold ``dp`` up to
``r_fwd`` ahead (``r_bwd`` behind): ``ankle_share`` of the room between the plan's ZMP and the toe (the heel). While
``|dxi|`` is within that, the stabilizer's ankle strategy captures it and nothing changes. Beyond it, with the
centre of pressure held at the edge, the deviation at the step's planned touchdown ``T_nom`` would be

    e = dp + (dxi - dp) tau_nom,    dp = clip(dxi, -r_bwd, r_fwd),    tau_nom = exp(omega (T_nom - t)),

and the step must take it up: with ``tau = exp(omega (T - t))`` for a new touchdown time ``T``, the landing point
moves by ``du``, the DCM offset at touchdown by ``db`` and ``tau`` by ``dtau`` such that

    du + db - (xi - u0) dtau = e

(the touchdown condition ``u1 + b = u0 + (xi - u0) tau`` of Khadiv et al., linearised, ``u0`` the stance ankle), at
the least ``du^2 + db^2 / w_b + dtau^2 / w_tau``: ``lambda = e / (1 + w_b + (xi - u0)^2 w_tau)``, ``du = lambda``,
``dtau = -(xi - u0) w_tau lambda``. ``w_b`` (``offset_weight``) and ``w_tau`` (``timing_weight``) say how freely the
offset and the timing move against the landing point. The touchdown is clipped to the planner's limits
(``step_limits``) and rounded to the control ticks; the landing point then takes its share of what is left, ``du =
(e + (xi - u0) dtau) / (1 + w_b)``, and is clipped to the legs' reach and to ``max_backward_step`` behind the stance
ankle (the planner's limit, which the env sets from this gain); a clip is reported. A forward push steps longer and
sooner, a backward one shorter and later, or behind the stance ankle.

Every tick recomputes the request from the measured DCM against the step's original plan (the generator keeps it:
``unadjusted_sample``), so the law does not accumulate over ticks. A request within 1 cm and half a tick of the
current plan, or one whose excess ``|dxi - dp|`` is within ``dcm_deadband``, changes nothing; otherwise the plan is
re-solved through :meth:`residual_gait.pattern.generator.WalkingPatternGenerator.adjust_step` (a multibody plan
correction is solved again), from the plan's body position, and from its velocity plus ``replan_fraction`` of the
velocity change ``omega (xi - xi_plan) / B`` that would put the plan's DCM on the measured one (B the planner model's
share of the body in its CoM). Measured on the envelope's push walk with domain randomisation (60, 80 and 100 N s
forward, 50 and 70 N s backward, three phases, four seeds: 60 trials), re-planning from the plan's own velocity
(``replan_fraction`` 0, continuous in position and velocity) survives 28 of them, a share of 0.5 of the measured
DCM 10 and all of it 6 (corrected+stabilized without the stepper: 16): a plan that takes the push in asks the
stabilizer for a centre of pressure past the toe to slow the body for the farther foothold. A change the legs cannot
reach is refused by the planner (``info["step_rejected"]``) and tried again with half the change, three tries in
all; then the plan stays. With ``refused_replan_fraction`` > 0 each refused try is first tried once more from the
body's velocity plus that share of the same velocity change, before the smaller one: after a push the planned body
lags the pushed one, and a long step that the pushed body can take puts the planned one out of reach.

**The DCM's bias.** With ``dcm_bias_time`` > 0 the stepper keeps an exponential moving average of the deviation
over its single-support ticks, with that time constant, and the law (and the step residual's gate) read the
deviation and the DCM less that estimate, as the integral term of Caron's DCM stabilizer does (an exponential moving
average of the DCM error, ``lipm_walking_controller``). A push moves the deviation faster than the estimate follows,
but a 1 s average still takes in about a quarter of a deviation held for 0.3 s; with ``dcm_bias_window`` it takes in
only ticks whose deviation is within that of the estimate, so a push is kept out of it. It was built for a steady
offset of the measured DCM under domain randomisation that turned out to be the env's error, not the robot's: the CoM
sensors read M'/M times the CoM until 2026-12-17 (fixed since: the env's Version History).

The gains and their ranges: :class:`SteppingGains`; the tuned values are in ``envs/assets/stepping.yaml``
(``resgait tune-stepping``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml

from residual_gait.envs import nominal as nom
from residual_gait.envs.gains import override_gains
from residual_gait.pattern.errors import InvalidParameterError, UnreachableError, require_range
from residual_gait.pattern.generator import (
    MAX_BACKWARD_STEP,
    MIN_REMAINING_SWING,
    GaitSample,
    StepAdjustment,
    StepPlan,
    WalkingPatternGenerator,
)
from residual_gait.pattern.models import CoMModel

STEPPERS = ("none", "capture_point")
"""Accepted ``stepping`` names."""
GAINS_FILE = Path(__file__).parent / "assets" / "stepping.yaml"
"""The committed, tuned gains per plan correction (``resgait tune-stepping`` is the sweep behind them)."""


@dataclass(frozen=True)
class SteppingGains:
    """The capture-point stepper's gains, with their valid ranges.

    Attributes:
        ankle_share: the share of the sole's room around the plan's ZMP counted on to capture a DCM deviation
            without a step [-], in [0, 1].
        dcm_deadband: the stepper acts when the DCM deviation exceeds that room by more than this [m], in [0, 0.5].
        offset_weight: w_b, how freely the DCM offset at touchdown moves against the landing point [-], in [0, 100].
        backward_offset_share: the share of ``offset_weight`` that a backward error (``e < 0``) uses [-], in [0, 1];
            1: the same weight both ways, 0: a backward error goes into the landing point alone. Measured by hand
            (2026-12-24) a backward 70 N s push at mid single support lands 3-4 cm ahead of the stance ankle with
            the committed weight and topples the robot; with w_b = 0 the foot lands behind the ankle.
        timing_weight: w_tau, how freely tau = exp(omega T) moves against the landing point [1/m^2], in [0, 1000];
            0: landing point only.
        replan_fraction: the share of the DCM's deviation from the current plan that a re-plan takes into the
            body's velocity [-], in [0, 1] (1: the re-planned DCM is the measured one).
        refused_replan_fraction: a request the planner refuses as out of the legs' reach is tried again at once,
            before a smaller one, re-planned with this share of the DCM's deviation in the body's velocity (as
            ``replan_fraction``) [-], in [0, 1]; 0: not (a smaller request next). After a push the planned body lags
            the pushed one, so a long step that the pushed body could take puts the planned one out of reach.
        max_backward_step: how far behind the stance ankle a step may land [m], in [0, 0.5] (the planner's
            ``max_backward_step``; 0: no farther back than beside it). A DCM pushed behind the heel can only be
            caught by a foot behind it.
        dcm_bias_time: the time constant of the DCM bias estimate [s], 0 (none: the law and the gate read the
            deviation as measured) or in [0.05, 30]. It counts the ticks the estimate is updated on (those the law
            runs on: single support, up to the last ``MIN_REMAINING_SWING`` of the swing), so in walking time the
            average is longer, by the walk's share of those ticks. See the module docstring.
        dcm_bias_window: the estimate takes in only ticks whose deviation is within this [m] of it, in [0, 0.5]; 0:
            every tick. A push then does not leak into the estimate while it is being recovered from.
    """

    ankle_share: float = 0.5
    dcm_deadband: float = 0.01
    offset_weight: float = 0.5
    backward_offset_share: float = 1.0
    timing_weight: float = 5.0
    replan_fraction: float = 0.0
    max_backward_step: float = 0.0
    refused_replan_fraction: float = 0.0
    dcm_bias_time: float = 0.0
    dcm_bias_window: float = 0.0

    def __post_init__(self) -> None:
        require_range("ankle_share", self.ankle_share, 0.0, 1.0)
        require_range("dcm_deadband", self.dcm_deadband, 0.0, 0.5)
        require_range("offset_weight", self.offset_weight, 0.0, 100.0)
        require_range("backward_offset_share", self.backward_offset_share, 0.0, 1.0)
        require_range("timing_weight", self.timing_weight, 0.0, 1000.0)
        require_range("replan_fraction", self.replan_fraction, 0.0, 1.0)
        require_range("refused_replan_fraction", self.refused_replan_fraction, 0.0, 1.0)
        require_range("max_backward_step", self.max_backward_step, 0.0, MAX_BACKWARD_STEP)
        require_range("dcm_bias_time", self.dcm_bias_time, 0.0, 30.0)
        if 0.0 < self.dcm_bias_time < MIN_BIAS_TIME:
            raise InvalidParameterError(f"dcm_bias_time={self.dcm_bias_time!r}; valid values are 0 (off) or "
                                        f"[{MIN_BIAS_TIME}, 30] s: a shorter average follows the deviation itself")
        require_range("dcm_bias_window", self.dcm_bias_window, 0.0, 0.5)

    @classmethod
    def from_mapping(cls, values: dict[str, float] | None, base: SteppingGains) -> SteppingGains:
        """``base`` with ``values`` replacing some of its fields.

        Raises:
            ValueError: an unknown gain name or a value out of range; the message names it.
        """
        return override_gains(cls, values, base, "stepping_gains")


MIN_BIAS_TIME = 0.05
"""The shortest ``dcm_bias_time`` [s] other than 0 (5 control ticks)."""
UNITS = {"ankle_share": "-", "dcm_deadband": "m", "offset_weight": "-", "timing_weight": "1/m^2",
         "replan_fraction": "-", "max_backward_step": "m", "dcm_bias_time": "s", "dcm_bias_window": "m",
         "refused_replan_fraction": "-", "backward_offset_share": "-"}  # fmt: skip
MAX_TRIES = 3
"""A request the legs cannot follow is tried again with half the change, at most this many tries in all."""
LANDING_RESOLUTION = 0.01
"""A request within this [m] of the current landing point (and half a tick of its touchdown) changes nothing."""


def committed_gains(plan_correction: str = "none") -> SteppingGains:
    """The gains in :data:`GAINS_FILE` for this nominal plan (each entry a ``value`` with its ``unit``)."""
    entries = yaml.safe_load(GAINS_FILE.read_text())[plan_correction]
    return SteppingGains(**{name: float(entry["value"]) for name, entry in entries.items()})


def gains_document(gains: SteppingGains) -> dict:
    """``gains`` as one plan correction's entry of :data:`GAINS_FILE` (value and unit per gain)."""
    return {name: {"value": value, "unit": UNITS[name]} for name, value in asdict(gains).items()}


class StepRequest(NamedTuple):
    """A step change: the landing x [m] and the touchdown time [s], and whether the law's request was clipped to the
    planner's limits."""

    landing: float
    touchdown_time: float
    clipped: bool


def on_ticks(duration: float, tick: float) -> float:
    """``duration`` [s] rounded to whole control ticks, at least one (touchdowns stay on the ticks from now)."""
    return max(round(duration / tick), 1) * tick


def ankle_held(gains: SteppingGains, deviation: float, cop_room: tuple[float, float]) -> float:
    """The part of a DCM ``deviation`` [m] the ankle holds: ``ankle_share`` of the sole's (behind, ahead) room."""
    return min(max(deviation, -gains.ankle_share * cop_room[0]), gains.ankle_share * cop_room[1])


def capture_point_step(gains: SteppingGains, time: float, stance: float, nominal_landing: float,
                       nominal_touchdown: float, xi: float, deviation: float, cop_room: tuple[float, float],
                       omega: float, landing_range: tuple[float, float], touchdown_range: tuple[float, float],
                       tick: float) -> StepRequest | None:  # fmt: skip
    """The stepper's request at ``time`` (see the module docstring), or None while the ankle captures the deviation.

    Args:
        gains: the stepper's gains.
        time: now [s].
        stance: the stance ankle x [m].
        nominal_landing, nominal_touchdown: u1 [m] and T [s] of the step's plan at its start.
        xi: the measured DCM [m].
        deviation: its deviation from the step's original plan, ``xi - xi_ref`` [m].
        cop_room: (behind, ahead) the sole's room around the plan's ZMP [m], both >= 0.
        omega: the DCM's natural frequency [1/s].
        landing_range, touchdown_range: the planner's limits at ``time`` (``step_limits``).
        tick: the control period [s]; the touchdown is rounded to ticks from ``time``.
    """
    held = ankle_held(gains, deviation, cop_room)
    if abs(deviation - held) <= gains.dcm_deadband:
        return None
    tau_nominal = math.exp(omega * (nominal_touchdown - time))
    error = held + (deviation - held) * tau_nominal
    lever = xi - stance
    offset_weight = gains.offset_weight * (gains.backward_offset_share if error < 0.0 else 1.0)
    lam = error / (1.0 + offset_weight + lever * lever * gains.timing_weight)
    tau = tau_nominal - lever * gains.timing_weight * lam
    low, high = (math.exp(omega * (t - time)) for t in touchdown_range)
    clipped = not low <= tau <= high
    remaining = on_ticks(math.log(min(max(tau, low), high)) / omega, tick)
    tau = math.exp(omega * remaining)
    wanted = nominal_landing + (error + lever * (tau - tau_nominal)) / (1.0 + offset_weight)
    landing = min(max(wanted, landing_range[0]), landing_range[1])
    return StepRequest(landing, time + remaining, clipped or landing != wanted)


class CommandedSchedule:
    """The walk as commanded, before any step change: each step's landing x [m], touchdown time [s] and speed [m/s].

    A step change moves the later footholds with its landing point and the later steps with its touchdown
    (``adjust_step``), so the walk drifts from its command for good unless a later step takes the drift back. The
    drift of a plan of step k is ``(u_k - u*_k) - v*_k (T_k - T*_k)`` [m]: its landing's shift, less its
    touchdown's delay at the step's commanded speed ``v*_k = L*_k / (T_ss* + T_ds*)``, with ``*`` the command's.
    Positive: ahead of the commanded walk.

    Args:
        generator: the walk's generator; its commands as given (``commanded``) are the schedule.
    """

    def __init__(self, generator: WalkingPatternGenerator) -> None:
        self.generator = generator
        self._revision = -1
        self.landing = self.touchdown = self.speed = np.zeros(0)

    def _update(self) -> None:
        """The arrays of the generator's commands as given (again after a ``set_step`` or ``append_step``)."""
        generator = self.generator
        commands = generator.commanded
        lengths = np.array([c.length for c in commands])
        periods = np.array([c.period for c in commands])
        starts = generator.start_time + np.concatenate(([0.0], np.cumsum(periods)[:-1]))
        self.landing = np.cumsum(lengths)  # the first stance foot, f_0, is at x = 0
        self.touchdown = starts + np.array([c.single_support for c in commands])
        self.speed = lengths / periods
        self._revision = generator.commanded_revision

    def drift(self, plan: StepPlan) -> float:
        """The drift [m] of ``plan`` (step k's current plan) from the commanded walk."""
        if self._revision != self.generator.commanded_revision:
            self._update()
        k = min(plan.index, len(self.speed) - 1)
        delay = plan.touchdown_time - self.touchdown[k]
        return float(plan.footprints[2] - self.landing[k] - self.speed[k] * delay)


TASK_GATE_RELEASE = 0.2
"""The task gate's release time [s]: its gain rises from 0 to 1 in no less than this (it falls at once)."""

INFO_KEYS = ("step_adjusted", "step_clipped", "step_rejected", "landing_shift", "touchdown_shift", "schedule_drift",
             "task_residual_gain")
"""``info`` keys of a stepping env: this control step's plan changed, its request was clipped to the planner's
limits, the planner refused a request as out of the legs' reach (a smaller one may then have been taken), the
running step's landing [m] and touchdown time [s] against the plan at the step's start, the walk's drift from
its command [m] (:class:`CommandedSchedule`), and the share of the task residual in force (1 without
``task_gate``: :meth:`Stepper.task_gain`)."""


class Stepper:
    """The env's side of the capture-point stepper: reads the measured DCM each control tick of a single support,
    asks :func:`capture_point_step` and re-plans through the generator.

    Args:
        gains: the stepper's gains; None: no law (only a residual moves the step, ``action_mode="task+step"``).
        model: the planner's model (its omega, as the stabilizer's, and its CoM shares B and alpha).
        control_dt: the control period [s].
        heel, toe: the sole's extent behind and ahead of the ankle [m].
        decision_period: the residual is read on every ``decision_period``-th control tick of a single support,
            counted from the step's first tick (the step's first tick included); the ticks between keep the last
            one read. A new step starts from a zero residual.
        residual_gate: the residual acts only on ticks where the measured DCM is more than this [m] from the
            step's plan as it was at the step's start (the law's ``xi - xi_ref``, less the bias estimate with
            ``dcm_bias_time``); on the others (the gate shut)
            it is 0, so the tick asks for the law's request alone: a quiet law leaves the plan as it is (with any
            shift an open tick gave it), an acting one re-plans the step to its own request. 0: on every tick.
            Needs ``gains``: the deviation is the stepper's, against the reference CoM that the env rows carry
            only with a stabilizer or a stepper.
        task_gate: the task residual's gate, the other way round [m]: :meth:`task_gain` is 1 while the measured
            DCM is within ``task_gate`` of the plan, 0 beyond twice that, and linear between (released slowly:
            :data:`TASK_GATE_RELEASE`); 0: always 1. Needs ``gains``, as ``residual_gate``.
        timing_gated: False: ``residual_gate`` shuts the landing residual only; the touchdown residual acts on
            every tick. On a shut tick whose law is quiet, the step is then re-planned to its plan at its start with
            the touchdown residual alone (a shift that an open tick or the law gave it is undone, where a gated
            stepper keeps it). Needs ``residual_gate``.
    """

    def __init__(self, gains: SteppingGains | None, model: CoMModel, control_dt: float, heel: float,
                 toe: float, decision_period: int = 1, residual_gate: float = 0.0,
                 task_gate: float = 0.0, timing_gated: bool = True) -> None:  # fmt: skip
        if not timing_gated and not residual_gate:
            raise InvalidParameterError("timing_gated=False needs residual_gate > 0: without the gate the touchdown "
                                        "residual acts on every tick anyway")  # fmt: skip
        for name, gate in (("residual_gate", residual_gate), ("task_gate", task_gate)):
            if gate and gains is None:
                raise InvalidParameterError(f"{name}={gate!r} needs the capture-point stepper (gains): the gate "
                                            "reads the stepper's DCM deviation")  # fmt: skip
        self.gains, self.control_dt, self.heel, self.toe = gains, control_dt, heel, toe
        self.omega, self.body_share, self.feet_share = model.time_constant, model.b, model.alpha
        self.decision_period = decision_period
        self.residual_gate = residual_gate
        self.task_gate = task_gate
        self.timing_gated = timing_gated
        self.reset()

    def reset(self, generator: WalkingPatternGenerator | None = None) -> None:
        """A new episode, walking ``generator``'s walk (None: no walk yet, the drift stays 0)."""
        self.adjusted = self.clipped = self.rejected = False
        self.landing_shift = self.touchdown_shift = self.schedule_drift = 0.0
        self._schedule = None if generator is None else CommandedSchedule(generator)
        self.adjustments = 0
        self.dcm_bias = 0.0
        """The DCM bias estimate [m] (``dcm_bias_time``; 0 without it)."""
        self._held_step, self._held = -1, (0.0, 0.0)
        self.residual_in_force = (0.0, 0.0)
        """The residual (landing [m], touchdown [s]) that this tick's request carries; 0 where none can act."""
        self.task_residual_gain = 1.0
        """This tick's :meth:`task_gain`."""
        self._law_deviation: float | None = None

    def _residual(self, k: int, plan: StepPlan, tick: int, residual: tuple[float, float]) -> tuple[float, float]:
        """The residual in force on ``tick`` of step ``k``: ``residual`` on a decision tick, else the last one read
        in this step (zero before the first)."""
        if k != self._held_step:
            self._held_step, self._held = k, (0.0, 0.0)
        if round(tick - plan.start_time / self.control_dt) % self.decision_period == 0:
            self._held = residual
        return self._held

    def update(self, generator: WalkingPatternGenerator, tick: int, row: np.ndarray, com: float,
               com_velocity: float, residual: tuple[float, float] = (0.0, 0.0)) -> bool:  # fmt: skip
        """One control tick at the nominal ``row``, with the measured whole-body CoM x [m] and velocity [m/s], and a
        residual (landing [m], touchdown [s]) on top of the law's request (or of the step's original plan, without a
        law); True if the plan changed from ``tick`` on. Sets :attr:`task_residual_gain` for the tick."""
        self._law_deviation = None
        changed = self._update(generator, tick, row, com, com_velocity, residual)
        if self.task_gate:  # fast attack, slow release: a touchdown's brief return near the plan keeps it shut
            gain = self.task_gain(self._tick_deviation(generator, tick, row, com, com_velocity))
            self.task_residual_gain = min(gain, self.task_residual_gain + self.control_dt / TASK_GATE_RELEASE)
        return changed

    def task_gain(self, deviation: float) -> float:
        """The share of the task residual that a DCM ``deviation`` [m] from the plan allows: 1 within ``task_gate``,
        0 beyond twice that, linear between (so that the servo targets do not jump when the gate moves). The tick's
        :attr:`task_residual_gain` takes a fall of it at once and a rise at most at 1 per :data:`TASK_GATE_RELEASE`."""
        return min(1.0, max(0.0, 2.0 - abs(deviation) / self.task_gate))

    def _tick_deviation(self, generator: WalkingPatternGenerator, tick: int, row: np.ndarray, com: float,
                        com_velocity: float) -> float:  # fmt: skip
        """The measured DCM's deviation [m] that the task gate reads, less the bias estimate: in single support
        against the step's plan at its start, as the law reads it (the law's own on a tick it ran), else against the
        plan in force (``row``: double support, before the first step)."""
        if self._law_deviation is not None:
            return self._law_deviation
        k = int(row[nom.STEP])
        plan = generator.plan(k) if k >= 0 and row[nom.DOUBLE_SUPPORT] == 0.0 else None
        return self._deviation(generator, plan, tick * self.control_dt, row, com, com_velocity)[1] - self.dcm_bias

    def _update(self, generator: WalkingPatternGenerator, tick: int, row: np.ndarray, com: float,
                com_velocity: float, residual: tuple[float, float]) -> bool:  # fmt: skip
        """:meth:`update` but the task gate."""
        self.adjusted = self.clipped = self.rejected = False
        self.residual_in_force = (0.0, 0.0)
        k = int(row[nom.STEP])
        if k < 0:
            self.landing_shift = self.touchdown_shift = self.schedule_drift = 0.0
            return False
        plan = generator.plan(k)
        self._shifts(plan)
        time = tick * self.control_dt
        if row[nom.DOUBLE_SUPPORT] != 0.0 or time > plan.touchdown_time - MIN_REMAINING_SWING or time < plan.origin:
            return False
        residual = self._residual(k, plan, tick, residual)
        request, xi, deviation = None, 0.0, 0.0
        if self.gains is not None:  # the DCM's reference is the stepper's
            xi, deviation = self._deviation(generator, plan, time, row, com, com_velocity)
            xi, deviation = self._debiased(xi, deviation)
            self._law_deviation = deviation
            request = self._law(generator, plan, time, row, xi, deviation)
        if self.residual_gate and abs(deviation) <= self.residual_gate:  # the gate is shut
            residual = (0.0, 0.0 if self.timing_gated else residual[1])
        self.residual_in_force = residual
        if request is None and residual == (0.0, 0.0):
            return False
        original = plan.original
        landing, touchdown, clipped = request or (original.footprints[2], original.touchdown_time, False)
        landing, touchdown = landing + residual[0], touchdown + residual[1]
        touchdown = time + on_ticks(touchdown - time, self.control_dt)
        if (abs(landing - plan.footprints[2]) < LANDING_RESOLUTION
                and abs(touchdown - plan.touchdown_time) < 0.5 * self.control_dt):
            return False  # fmt: skip
        starts = [0.0]  # the body's velocity changes a re-plan starts from: the first, then a refused one's
        if self.gains is not None:
            starts[0] = self._velocity_change(row, xi, self.gains.replan_fraction)
            refused_start = self._velocity_change(row, xi, self.gains.refused_replan_fraction)
            if self.gains.refused_replan_fraction and refused_start != starts[0]:
                starts.append(refused_start)
        for _ in range(MAX_TRIES):
            result = self._replan(generator, time, landing, touchdown, starts)
            if result is not None:
                break
            # the legs cannot follow: try half the change
            landing = 0.5 * (landing + plan.footprints[2])
            touchdown = time + on_ticks(0.5 * (touchdown + plan.touchdown_time) - time, self.control_dt)
        else:
            return False
        self.clipped = result.clipped or clipped
        self.adjusted = result.changed
        self.adjustments += result.changed
        self._shifts(generator.plan(k))
        return result.changed

    def _velocity_change(self, row: np.ndarray, xi: float, fraction: float) -> float:
        """The change of the plan's body velocity [m/s] that takes ``fraction`` of the measured DCM ``xi``'s deviation
        from the plan's (``row``) into a re-plan, within ``adjust_step``'s +-3 m/s."""
        if not fraction:
            return 0.0
        xi_row = row[nom.COM_X] + row[nom.COM_XD] / self.omega
        return max(-3.0, min(3.0, fraction * self.omega * (xi - xi_row) / self.body_share))

    def _replan(self, generator: WalkingPatternGenerator, time: float, landing: float, touchdown: float,
                starts: list[float]) -> StepAdjustment | None:  # fmt: skip
        """``adjust_step`` to ``landing`` and ``touchdown`` from the first of the body velocity changes ``starts``
        [m/s] that the planner accepts, in order; None if it refuses them all as out of the legs' reach. A refusal
        sets ``rejected``."""
        for velocity_change in starts:
            try:
                return generator.adjust_step(time, landing, touchdown, clip=True, velocity_change=velocity_change)
            except UnreachableError:
                self.rejected = True
        return None

    def _shifts(self, plan: StepPlan) -> None:
        """The running step's :meth:`step_shifts`, kept for ``info``."""
        self.landing_shift, self.touchdown_shift, self.schedule_drift = self.step_shifts(plan)

    def step_shifts(self, plan: StepPlan) -> tuple[float, float, float]:
        """``plan``'s landing shift [m] and touchdown shift [s] against the step's plan at its start, and the walk's
        drift from its command [m] (0 without a :class:`CommandedSchedule`)."""
        original = plan.original
        drift = 0.0 if self._schedule is None else self._schedule.drift(plan)
        return plan.footprints[2] - original.footprints[2], plan.touchdown_time - original.touchdown_time, drift

    def _debiased(self, xi: float, deviation: float) -> tuple[float, float]:
        """The DCM [m] and its deviation [m] less the bias estimate, which this tick's deviation then updates
        (``dcm_bias_time``; unchanged without it), if it is within ``dcm_bias_window`` of the estimate."""
        assert self.gains is not None
        if not self.gains.dcm_bias_time:
            return xi, deviation
        bias, window = self.dcm_bias, self.gains.dcm_bias_window
        if not window or abs(deviation - bias) <= window:
            self.dcm_bias += min(self.control_dt / self.gains.dcm_bias_time, 1.0) * (deviation - bias)
        return xi - bias, deviation - bias

    def _law(self, generator: WalkingPatternGenerator, plan: StepPlan, time: float, row: np.ndarray, xi: float,
             deviation: float) -> StepRequest | None:  # fmt: skip
        """The capture-point law's request from the measured DCM ``xi`` and its ``deviation`` (None: the ankle
        copes). The planner's limits are asked for only when the ankle does not cope."""
        assert self.gains is not None
        stance = plan.footprints[1]
        zmp = row[nom.ZMP] - stance
        room = (max(self.heel + zmp, 0.0), max(self.toe - zmp, 0.0))
        if abs(deviation - ankle_held(self.gains, deviation, room)) <= self.gains.dcm_deadband:
            return None
        original = plan.original
        return capture_point_step(self.gains, time, stance, original.footprints[2], original.touchdown_time, xi,
                                  deviation, room, self.omega, *generator.step_limits(time), self.control_dt)

    def _deviation(self, generator: WalkingPatternGenerator, plan: StepPlan | None, time: float, row: np.ndarray,
                   com: float, com_velocity: float) -> tuple[float, float]:  # fmt: skip
        """The measured DCM ``xi`` [m] and its deviation ``xi - xi_ref`` [m] from the step's plan as it was at the
        step's start (``plan`` None: from the plan in force, ``row``'s)."""
        omega = self.omega
        xi = com + com_velocity / omega
        xi_ref = row[nom.COM_X] + row[nom.COM_XD] / omega
        if plan is not None and plan.previous is not None:  # the row is the adjusted plan's: the original's differs
            xi_ref -= self._model_dcm(generator.sample(time)) - self._model_dcm(generator.unadjusted_sample(time))
        return xi, xi - xi_ref

    def observation(self, generator: WalkingPatternGenerator, tick: int, row: np.ndarray) -> tuple[float, ...]:
        """The running step's landing shift [m] and touchdown shift [s] against its plan at the step's start, the
        time left to its touchdown [s] (0 in double support or before the first step), and the walk's drift from its
        command [m] (:class:`CommandedSchedule`)."""
        k = int(row[nom.STEP])
        if k < 0:
            return 0.0, 0.0, 0.0, 0.0
        plan = generator.plan(k)
        landing, touchdown, drift = self.step_shifts(plan)
        return landing, touchdown, max(plan.touchdown_time - tick * self.control_dt, 0.0), drift

    def _model_dcm(self, sample: GaitSample) -> float:
        """The planner model's CoM DCM ``B x + alpha (x_R + x_L)`` (and rates) of a one-time sample [m]."""
        b, alpha = self.body_share, self.feet_share
        com = b * sample.body_x[0] + alpha * sample.ankle_x[0].sum()
        rate = b * sample.body_xd[0] + alpha * sample.ankle_xd[0].sum()
        return float(com + rate / self.omega)

    def info(self) -> dict[str, float | bool]:
        """This control step's :data:`INFO_KEYS`."""
        return dict(zip(INFO_KEYS, (self.adjusted, self.clipped, self.rejected, self.landing_shift,
                                    self.touchdown_shift, self.schedule_drift, self.task_residual_gain),
                        strict=True))  # fmt: skip
