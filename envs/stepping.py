"""A capture-point stepper: the running step's landing point and touchdown time from the measured DCM.

One axis (sagittal), in the spirit of Khadiv et al. ("Walking control based on step timing adaptation", IEEE
T-RO 2020) and of DCM replanning (Englsberger et al., IEEE T-RO 2015), through this planner's own horizon. With the
DCM ``xi = c + c_dot / omega`` of the measured whole-body CoM ``c`` and ``xi_ref`` of the plan's reference CoM (the
one the stabilizer uses), each control tick of a single support:

1. **Trigger.** Nothing changes while ``|xi - xi_ref| <= dcm_deadband``: an unpushed walk keeps its plan.
2. **Re-plan from the measured DCM.** The plan's body keeps its position and takes the velocity change
   ``replan_fraction * omega (xi - xi_ref) / B`` (B the planner model's CoM share of the body), which puts the
   plan's DCM on the measured one: the plan takes the push in. (Re-planned from the planned state alone, the plan
   would keep the push's DCM error, and its new ZMP would accelerate the body towards a farther foothold: the wrong
   way.)
3. **Choose where and when to land.** The re-planned horizon's first single support has a free two-piece ZMP
   from the current planned ZMP to the stance ankle, so its middle knot (``revised_support_zmp``) is where the
   plan puts the centre of pressure; it is linear in the landing point for a given touchdown time. For each
   touchdown time from the plan's, shifted by multiples of 0.05 s up to ``max_timing_shift`` (within the
   planner's limits), the stepper takes the landing point closest to the plan's whose knot stays inside the sole
   by ``cop_margin`` and within the leg's reach, and keeps the time and point with the least
   ``(landing shift)^2 + timing_weight (touchdown shift)^2``; where no landing point can keep the knot inside
   the sole, the one that brings it closest wins (the request is then reported as clipped). This is the
   capture condition of the plan's own model: the walk goes on from the new foothold with a centre of pressure
   the foot can make. A forward push steps longer or sooner, a backward one shorter or later.
4. **Apply** through :meth:`residual_gait.pattern.generator.WalkingPatternGenerator.adjust_step` (the plan stays
   continuous in position; a multibody plan correction is solved again). A plan out of the leg's reach is tried
   with the next-best choice, then given up (``info["step_rejected"]``).

After a change, the plan's DCM is the measured one, and the stepper acts again only on a new deviation.
Touchdown times stay on the control ticks (the horizon's gains are cached by duration).

The gains and their ranges: :class:`SteppingGains`; the tuned values are in ``envs/assets/stepping.yaml``
(``resgait tune-stepping``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml

from residual_gait.envs import nominal as nom
from residual_gait.pattern.errors import InvalidParameterError, UnreachableError, require_range
from residual_gait.pattern.generator import MIN_REMAINING_SWING, WalkingPatternGenerator

STEPPERS = ("none", "capture_point")
"""Accepted ``stepping`` names."""
GAINS_FILE = Path(__file__).parent / "assets" / "stepping.yaml"
"""The committed, tuned gains per plan correction (``resgait tune-stepping`` is the sweep behind them)."""


@dataclass(frozen=True)
class SteppingGains:
    """The capture-point stepper's gains, with their valid ranges.

    Attributes:
        dcm_deadband: the stepper acts when the measured DCM is farther than this from the plan's [m], in [0, 0.5].
        replan_fraction: the share of the DCM error the re-planned body takes in [-], in [0, 1].
        cop_margin: the re-planned centre of pressure stays this far inside the sole [m], in [0, 0.05].
        max_timing_shift: the touchdown moves by at most this much [s], in [0, 0.3]; 0: landing point only.
        timing_weight: the cost of a touchdown shift against a landing shift [m^2/s^2], in [0, 100].
    """

    dcm_deadband: float = 0.03
    replan_fraction: float = 1.0
    cop_margin: float = 0.02
    max_timing_shift: float = 0.1
    timing_weight: float = 1.0

    def __post_init__(self) -> None:
        require_range("dcm_deadband", self.dcm_deadband, 0.0, 0.5)
        require_range("replan_fraction", self.replan_fraction, 0.0, 1.0)
        require_range("cop_margin", self.cop_margin, 0.0, 0.05)
        require_range("max_timing_shift", self.max_timing_shift, 0.0, 0.3)
        require_range("timing_weight", self.timing_weight, 0.0, 100.0)

    @classmethod
    def from_mapping(cls, values: dict[str, float] | None, base: SteppingGains) -> SteppingGains:
        """``base`` with ``values`` replacing some of its fields.

        Raises:
            ValueError: an unknown gain name or a value out of range; the message names it.
        """
        current = asdict(base)
        unknown = sorted(set(values or {}) - set(current))
        if unknown:
            valid = ", ".join(f.name for f in fields(cls))
            raise InvalidParameterError(f"stepping_gains: unknown gains {unknown}; valid gains are {valid}")
        current.update({k: float(v) for k, v in (values or {}).items()})
        return cls(**current)


UNITS = {"dcm_deadband": "m", "replan_fraction": "-", "cop_margin": "m", "max_timing_shift": "s",
         "timing_weight": "m^2/s^2"}  # fmt: skip
MAX_TRIES = 3
"""Choices tried, best first, before a request is given up as out of the leg's reach."""
TIMING_STEP = 0.05
"""The touchdown times tried are the plan's shifted by multiples of this [s]."""
PROBE = 0.1
"""The second landing point [m] from which the knot's slope in the landing point is taken."""


def committed_gains(plan_correction: str = "none") -> SteppingGains:
    """The gains in :data:`GAINS_FILE` for this nominal plan (each entry a ``value`` with its ``unit``)."""
    entries = yaml.safe_load(GAINS_FILE.read_text())[plan_correction]
    return SteppingGains(**{name: float(entry["value"]) for name, entry in entries.items()})


def gains_document(gains: SteppingGains) -> dict:
    """``gains`` as one plan correction's entry of :data:`GAINS_FILE` (value and unit per gain)."""
    return {name: {"value": value, "unit": UNITS[name]} for name, value in asdict(gains).items()}


class StepChoice(NamedTuple):
    """A candidate step change: its cost, the landing x [m], the touchdown time [s], and whether the knot could not
    be kept inside the sole."""

    cost: float
    landing: float
    touchdown_time: float
    outside: bool


def step_choices(generator: WalkingPatternGenerator, gains: SteppingGains, time: float, velocity_change: float,
                 heel: float, toe: float, tick: float) -> list[StepChoice]:  # fmt: skip
    """The stepper's candidate changes at ``time`` [s], best first (see the module docstring, item 3).

    Args:
        generator: the walk's planner, in a single support that can still change.
        gains: the stepper's gains.
        time: now [s].
        velocity_change: the re-plan's body velocity change [m/s].
        heel, toe: the sole's extent behind and ahead of the ankle [m].
        tick: the control period [s]; touchdown times stay on ticks from ``time``.
    """
    plan = generator.plan(generator.step_at(time))
    stance, landing, touchdown = plan.footprints[1], plan.footprints[2], plan.touchdown_time
    (land_low, land_high), (early, late) = generator.step_limits(time)
    low, high = stance - heel + gains.cop_margin, stance + toe - gains.cop_margin
    shifts = round(gains.max_timing_shift / TIMING_STEP)
    times = set()
    for i in range(-shifts, shifts + 1):
        t = min(max(touchdown + i * TIMING_STEP, early), late)
        times.add(time + max(round((t - time) / tick), 1) * tick)
    choices = []
    for t in sorted(times):
        knot = generator.revised_support_zmp(time, landing, t, velocity_change)
        slope = (generator.revised_support_zmp(time, landing + PROBE, t, velocity_change) - knot) / PROBE
        if abs(slope) < 1e-9:
            continue
        best = _best_landing(knot, slope, landing, low, high, land_low, land_high)
        choices.append(_choice(gains, landing, touchdown, t, knot, slope, best, low, high))
    choices.sort()
    if choices and generator.corrector is not None:
        # The correction moves the knot: shift the best choice's landing range by what it moved there.
        top = choices[0]
        try:
            corrected = generator.revised_support_zmp(time, top.landing, top.touchdown_time, velocity_change, True)
        except UnreachableError:  # the choice is out of reach: adjust_step will say so, and the next one is tried
            return choices
        plain = generator.revised_support_zmp(time, top.landing, top.touchdown_time, velocity_change)
        knot = generator.revised_support_zmp(time, landing, top.touchdown_time, velocity_change) + corrected - plain
        slope = (plain - generator.revised_support_zmp(time, landing, top.touchdown_time, velocity_change))
        slope = slope / (top.landing - landing) if top.landing != landing else None
        if slope is not None and abs(slope) > 1e-9:
            best = _best_landing(knot, slope, landing, low, high, land_low, land_high)
            choices[0] = _choice(gains, landing, touchdown, top.touchdown_time, knot, slope, best, low, high)
    return choices


def _best_landing(knot: float, slope: float, landing: float, low: float, high: float, land_low: float,
                  land_high: float) -> float:  # fmt: skip
    """The landing point closest to ``landing`` whose knot ``knot + slope (x - landing)`` is in [low, high], within
    [land_low, land_high]; where none is, the reachable one whose knot comes closest."""
    ends = sorted(((low - knot) / slope + landing, (high - knot) / slope + landing))
    best = min(max(landing, ends[0]), ends[1])
    return min(max(best, land_low), land_high)


def _choice(gains: SteppingGains, landing: float, touchdown: float, t: float, knot: float, slope: float,
            best: float, low: float, high: float) -> StepChoice:  # fmt: skip
    knot_there = knot + slope * (best - landing)
    miss = max(low - knot_there, knot_there - high, 0.0)
    cost = (best - landing) ** 2 + gains.timing_weight * (t - touchdown) ** 2 + 1e3 * miss
    return StepChoice(cost, best, t, miss > 0.0)


INFO_KEYS = ("step_adjusted", "step_clipped", "step_rejected", "landing_shift", "touchdown_shift")
"""``info`` keys of a stepping env: this control step's plan changed, its request was clipped to the planner's
limits, the planner refused it (out of the leg's reach: the plan stayed), and the running step's landing [m] and
touchdown time [s] against the plan at the step's start."""


class Stepper:
    """The env's side of the capture-point stepper: reads the measured DCM each control tick of a single support,
    asks :func:`capture_point_step` and re-plans through the generator.

    Args:
        gains: the stepper's gains.
        omega: the DCM's natural frequency [1/s] (the planner model's, as the stabilizer's).
        body_share: the planner model's B [-].
        control_dt: the control period [s].
        heel, toe: the sole's extent behind and ahead of the ankle [m].
    """

    def __init__(self, gains: SteppingGains, omega: float, body_share: float, control_dt: float, heel: float,
                 toe: float) -> None:  # fmt: skip
        self.gains, self.omega, self.body_share, self.control_dt = gains, omega, body_share, control_dt
        self.heel, self.toe = heel, toe
        self.reset()

    def reset(self) -> None:
        """A new episode."""
        self._step = -1
        self._nominal_landing = self._nominal_touchdown = 0.0
        self.adjusted = self.clipped = self.rejected = False
        self.landing_shift = self.touchdown_shift = 0.0
        self.adjustments = 0

    def update(self, generator: WalkingPatternGenerator, tick: int, row: np.ndarray, com: float,
               com_velocity: float) -> bool:  # fmt: skip
        """One control tick at the nominal ``row``, with the measured whole-body CoM x [m] and velocity [m/s];
        True if the plan changed from ``tick`` on."""
        self.adjusted = self.clipped = self.rejected = False
        k = int(row[nom.STEP])
        if k < 0:
            return False
        plan = generator.plan(k)
        if k != self._step:  # a new step: its plan before any change
            self._step, self._nominal_landing, self._nominal_touchdown = k, plan.footprints[2], plan.touchdown_time
        self.landing_shift = plan.footprints[2] - self._nominal_landing
        self.touchdown_shift = plan.touchdown_time - self._nominal_touchdown
        time = tick * self.control_dt
        if row[nom.DOUBLE_SUPPORT] != 0.0 or time > plan.touchdown_time - MIN_REMAINING_SWING or time < plan.origin:
            return False
        omega = self.omega
        error = com + com_velocity / omega - (row[nom.COM_X] + row[nom.COM_XD] / omega)
        if abs(error) <= self.gains.dcm_deadband:
            return False
        velocity_change = max(-3.0, min(3.0, self.gains.replan_fraction * omega * error / self.body_share))
        for choice in step_choices(generator, self.gains, time, velocity_change, self.heel, self.toe,
                                   self.control_dt)[:MAX_TRIES]:  # fmt: skip
            try:
                result = generator.adjust_step(time, choice.landing, choice.touchdown_time, clip=True,
                                               velocity_change=velocity_change)  # fmt: skip
            except UnreachableError:
                continue
            self.clipped = result.clipped or choice.outside
            self.adjusted = result.changed
            self.adjustments += result.changed
            plan = generator.plan(k)
            self.landing_shift = plan.footprints[2] - self._nominal_landing
            self.touchdown_shift = plan.touchdown_time - self._nominal_touchdown
            return result.changed
        self.rejected = True
        return False

    def info(self) -> dict[str, float | bool]:
        """This control step's :data:`INFO_KEYS`."""
        return dict(zip(INFO_KEYS, (self.adjusted, self.clipped, self.rejected, self.landing_shift,
                                    self.touchdown_shift)))  # fmt: skip
