"""The online walking-pattern generator: step commands in, body and ankle trajectories out.

Timeline. Step k starts at t_k with single support (SS, duration T_ss) and
ends with double support (DS, T_ds). Its stance ankle is footprint f_k, the
swing ankle travels from f_(k-1) to f_(k+1) = f_k + length_k, and in the DS
that follows the feet are at f_k (rear) and f_(k+1) (front). Stance feet
alternate: step 0 stands on the right foot.

Receding horizon. At the start of every SS the generator solves the 7-interval
problem of :mod:`residual_gait.pattern.horizon` for steps k, k+1, k+2 from the CoM state the
previous plan reached, keeps the first step (SS and DS) and moves on. A
command for step k can be changed, or appended, at any time before step k
starts; beyond the last command the horizon assumes that the last command
repeats (the walk goes on at that length and timing).

Starts.
* ``"walking"``: as in the paper, the robot is already walking with
  ``initial_step_length`` steps at the first command's timing: the CoM starts
  in the periodic state of that gait (found by iterating the planner), and
  the last footprint behind the stance foot is ``initial_step_length`` back.
* ``"rest"``: both ankles at x = 0 and the CoM at rest above them; the robot
  stands for ``rest_duration`` and then takes the commanded steps. The reduced
  model's CoM is the hip, which then stands above the ankles; a corrected plan
  stands the whole-body CoM above them instead, with the hip
  :func:`~residual_gait.pattern.multibody_zmp.standing_hip_offset` behind (the
  bent legs' mass is ahead of the hip), so its ZMP is where the plan puts it.

Plan correction. With ``plan_correction="multibody"`` every replan is
corrected by its own multibody ZMP (:mod:`residual_gait.pattern.plan_correction`): the
committed step is then the corrected one, and the next replan starts from its
end state.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import NamedTuple

import numpy as np

from .errors import InvalidParameterError, UnreachableError, require_range
from .horizon import N_INPUTS, HorizonGains, com_state, horizon_gains
from .models import CoMModel, make_model
from .multibody_zmp import standing_hip_offset
from .params import MAX_STEP_LENGTH, GaitParams, RobotParams, StepCommand
from .plan_correction import CORRECTIONS, PlanCorrector, nodes
from .polynomial import N_COEF, boundary_quintic, derivative_matrix, evaluation_rows, shift_matrix
from .swing import MIN_JERK, WARP_DEGREE, longest_warp, phase_warp, swing_profiles, swing_states, warped_lift

STARTS = ("walking", "rest")
PERIODIC_CORRECTED_STEPS = 5
"""Steps of the corrected step map walked to find a corrected walk's periodic start state (it contracts about
10-fold per step)."""
RIGHT, LEFT = 0, 1
"""Foot indices in every (..., 2) ankle array."""
MIN_REMAINING_SWING = 0.1
"""The shortest remaining single support [s] a step adjustment may ask for: the swing foot cannot land sooner (its
re-planned height profile comes down from mid-swing in 0.1 s at about 3.5 g peak, and the servos lag 20-30 ms)."""
MAX_SINGLE_SUPPORT = 1.0
"""The longest single support [s] a step adjustment may make."""
MAX_BACKWARD_STEP = 0.5
"""The farthest ``WalkingPatternGenerator(max_backward_step=...)`` [m]: about the leg's reach behind the hip (the
reach check still refuses a plan the legs cannot follow)."""
REACH_MARGIN = 5e-3
"""How far inside the leg's full length [m] an adjusted plan keeps every ankle (:meth:`WalkingPatternGenerator.
adjust_step` checks the hip-ankle distances at the horizon's correction nodes, and every :data:`REACH_CHECK_DT`
through the next step: the margin covers what happens between the samples)."""
REACH_CHECK_DT = 0.01
"""Sampling period [s] of the reach check of an adjusted plan through the next step."""
_SWING_SPAN = 1.0
"""An adjusted step's swing enters the horizon as a lift-off footprint this far [m] behind the touchdown, plus its
difference from the min-jerk blend as a forcing (see :meth:`WalkingPatternGenerator.adjust_step`)."""
_D = derivative_matrix()


@dataclass(frozen=True)
class StepPlan:
    """The committed part of one replan: one step's SS (two halves) and DS.

    Attributes:
        index: step number k.
        start_time: t_k [s].
        command: the step's command.
        footprints: (f_(k-1), f_k, f_(k+1)) ankle x [m].
        stance: foot index of the stance foot (RIGHT or LEFT).
        com: (3, 8) rows [V, W, p0..p5] for SS1a, SS1b, DS1.
        zmp: (3, 2) rows [offset, slope] of the planned ZMP.
        durations: the 3 interval durations [s].
        time_constant: T [1/s].
        end_state: CoM x [m], xdot [m/s] and planned ZMP [m] at the step's end.
        correction_rms: with a plan correction, the horizon's multibody ZMP error at the correction's nodes [m],
            before and after each pass (:class:`residual_gait.pattern.plan_correction.Correction`); empty without.
        origin: the time the ``com`` and ``zmp`` intervals start from [s]: ``start_time``, or the time of the step
            adjustment that made this plan (:meth:`WalkingPatternGenerator.adjust_step`).
        swing: for an adjusted step, (2, 7) polynomials in the time since ``origin``, until touchdown: the swing
            ankle's x [m] (a quintic) and the phase of its height profile
            (:func:`residual_gait.pattern.swing.phase_warp`); None: the standard swing from ``footprints[0]`` to
            ``footprints[2]``.
        previous: for an adjusted step, the plan it replaced, which still holds before ``origin``.
    """

    index: int
    start_time: float
    command: StepCommand
    footprints: tuple[float, float, float]
    stance: int
    com: np.ndarray
    zmp: np.ndarray
    durations: tuple[float, float, float]
    time_constant: float
    end_state: tuple[float, float, float]
    correction_rms: tuple[float, ...] = ()
    origin: float = math.nan
    swing: np.ndarray | None = None
    previous: StepPlan | None = None

    def __post_init__(self) -> None:
        if math.isnan(self.origin):
            object.__setattr__(self, "origin", self.start_time)

    @property
    def end_time(self) -> float:
        """t_(k+1) [s]."""
        return self.start_time + self.command.period

    @property
    def touchdown_time(self) -> float:
        """The end of the single support [s]."""
        return self.start_time + self.command.single_support

    @property
    def original(self) -> StepPlan:
        """The step's plan before any adjustment (this plan, if it was never adjusted)."""
        plan = self
        while plan.previous is not None:
            plan = plan.previous
        return plan


@dataclass(frozen=True)
class StepAdjustment:
    """What :meth:`WalkingPatternGenerator.adjust_step` did.

    Attributes:
        step: the adjusted step's index.
        time: when the adjustment took effect [s].
        landing: the swing ankle's new touchdown x [m].
        touchdown_time: its new touchdown time [s].
        clipped: the request was out of the limits and was clipped to them.
        changed: the plan changed (False: the request was the current plan, which stays as it is).
    """

    step: int
    time: float
    landing: float
    touchdown_time: float
    clipped: bool
    changed: bool


@dataclass(frozen=True)
class GaitSample:
    """The nominal gait at one or more times. Arrays are shaped like the times, plus a trailing foot axis (right, left).

    Attributes:
        time: [s].
        step: step index k.
        phase: fraction of the step's period elapsed, in [0, 1).
        double_support: True in DS.
        stance: foot index of the step's stance foot (the rear foot in DS, the front one after a step back).
        body_x, body_xd, body_xdd: hip x [m], [m/s], [m/s^2].
        body_z: hip height [m] (constant).
        ankle_x, ankle_xd, ankle_xdd: (..., 2) [m], [m/s], [m/s^2].
        ankle_z, ankle_zd, ankle_zdd: (..., 2) [m], [m/s], [m/s^2].
        zmp: planned ZMP x [m].
        rear, front: ankle x of the stance and landing footprints [m] (equal in SS
            to the stance ankle); the support polygon is [rear - heel, front + toe], or
            [front - heel, rear + toe] after a step behind the stance ankle (``max_backward_step``).
    """

    time: np.ndarray
    step: np.ndarray
    phase: np.ndarray
    double_support: np.ndarray
    stance: np.ndarray
    body_x: np.ndarray
    body_xd: np.ndarray
    body_xdd: np.ndarray
    body_z: np.ndarray
    ankle_x: np.ndarray
    ankle_xd: np.ndarray
    ankle_xdd: np.ndarray
    ankle_z: np.ndarray
    ankle_zd: np.ndarray
    ankle_zdd: np.ndarray
    zmp: np.ndarray
    rear: np.ndarray
    front: np.ndarray


class _Revision(NamedTuple):
    """The parts of a re-planned horizon (:meth:`WalkingPatternGenerator.adjust_step`), before any correction."""

    command: StepCommand
    gains: HorizonGains
    inputs: np.ndarray
    forcing: np.ndarray
    swing: np.ndarray
    feet: np.ndarray


class WalkingPatternGenerator:
    """Online receding-horizon generator for one model and a list of step commands.

    Args:
        robot: robot parameters.
        model: ``"one_mass"``, ``"three_mass"`` or ``"proposed"``.
        steps: the step commands, at least one.
        gait: swing-foot parameters.
        start: ``"walking"`` or ``"rest"`` (see the module docstring).
        initial_step_length: step length of the walk already under way for
            ``start="walking"`` [m], in [0, 0.6]; defaults to the first command's.
        rest_duration: standing time before the first step for ``start="rest"`` [s], >= 0.
        plan_correction: ``"none"`` (the reduced model's plan), ``"multibody"`` (corrected by its multibody ZMP,
            :mod:`residual_gait.pattern.plan_correction`), or a
            :class:`~residual_gait.pattern.plan_correction.PlanCorrector`.
        max_backward_step: how far behind the stance ankle :meth:`adjust_step` may land the swing foot [m], in
            [0, :data:`MAX_BACKWARD_STEP`]; 0: no farther back than beside it (the step commands never step back).

    Raises:
        ValueError: an argument is out of range; the message names it.
    """

    def __init__(
        self,
        robot: RobotParams,
        model: str | CoMModel,
        steps: Sequence[StepCommand],
        gait: GaitParams | None = None,
        start: str = "walking",
        initial_step_length: float | None = None,
        rest_duration: float = 0.0,
        plan_correction: str | PlanCorrector = "none",
        max_backward_step: float = 0.0,
    ) -> None:
        require_range("max_backward_step", max_backward_step, 0.0, MAX_BACKWARD_STEP)
        self.max_backward_step = float(max_backward_step)
        self.robot = robot
        self.gait = gait or GaitParams()
        self.model = model if isinstance(model, CoMModel) else make_model(model, robot)
        self.corrector = self._make_corrector(plan_correction)
        if start not in STARTS:
            raise InvalidParameterError(f"start={start!r} is unknown; valid starts are {', '.join(STARTS)}")
        if len(steps) == 0:
            raise InvalidParameterError("steps is empty; give at least one StepCommand")
        require_range("rest_duration", rest_duration, 0.0, 60.0)
        self.start = start
        self._commands: list[StepCommand] = []
        self._commanded: list[StepCommand] = []  # as given: adjust_step changes _commands only
        self.commanded_revision = 0
        """Counts the changes of :attr:`commanded` (``append_step``, ``set_step``), for caches of it."""
        self._plans: list[StepPlan] = []
        self._plan_starts: list[float] = []  # start time of each planned step, for bisection
        self._end_time: float | None = None
        for command in steps:
            self.append_step(command)
        first = self._commands[0]
        if start == "walking":
            prior = first.length if initial_step_length is None else initial_step_length
            require_range("initial_step_length", prior, 0.0, 1.0)
            self._check_reach("initial_step_length", prior)
            self._footprints = [-prior, 0.0]
            x0, v0 = self._periodic_state(StepCommand(prior, first.single_support, first.double_support))
            self._time0 = 0.0
        else:
            self._footprints = [0.0, 0.0]
            x0 = 0.0 if self.corrector is None else standing_hip_offset(robot)
            v0 = 0.0
            self._time0 = rest_duration
        self._standing_offset = x0 if start == "rest" else 0.0
        """Hip x minus ankle x [m] while standing before a rest start."""
        self._initial_state = (x0, v0, 0.0)

    def _make_corrector(self, plan_correction: str | PlanCorrector) -> PlanCorrector | None:
        if isinstance(plan_correction, PlanCorrector):
            return plan_correction
        if plan_correction not in CORRECTIONS:
            raise InvalidParameterError(
                f"plan_correction={plan_correction!r} is unknown; valid values are {', '.join(CORRECTIONS)}"
            )
        return PlanCorrector(self.robot, self.gait) if plan_correction == "multibody" else None

    # ----------------------------------------------------------------- commands
    @property
    def commands(self) -> tuple[StepCommand, ...]:
        """The step commands given so far."""
        return tuple(self._commands)

    @property
    def commanded(self) -> tuple[StepCommand, ...]:
        """The step commands as given (``steps``, :meth:`append_step`, :meth:`set_step`), before any
        :meth:`adjust_step`, which changes :attr:`commands` only."""
        return tuple(self._commanded)

    def commanded_step(self, index: int) -> StepCommand:
        """Step ``index``'s command as given (:attr:`commanded`); past the end, the last one repeats."""
        return self._commanded[min(index, len(self._commanded) - 1)]

    def append_step(self, command: StepCommand) -> None:
        """Add a step after the last command."""
        self._check_reach("length", command.length)
        self._commands.append(command)
        self._commanded.append(command)
        self.commanded_revision += 1
        self._end_time = None

    def set_step(self, index: int, command: StepCommand) -> None:
        """Replace the command of a step that has not started yet.

        Raises:
            ValueError: step ``index`` has already been planned, or is beyond the end.
        """
        require_range("index", index, len(self._plans), len(self._commands))
        self._check_reach("length", command.length)
        if index == len(self._commands):
            self._commands.append(command)
            self._commanded.append(command)
        else:
            self._commands[index] = self._commanded[index] = command
        self.commanded_revision += 1
        self._end_time = None

    def _check_reach(self, name: str, length: float) -> None:
        limit = 2 * self.robot.max_hip_ankle_offset
        require_range(name, length, 0.0, limit)

    def command(self, index: int) -> StepCommand:
        """Command of step ``index``; past the end, the last command repeats."""
        return self._commands[min(index, len(self._commands) - 1)]

    # -------------------------------------------------------------- timeline
    @property
    def start_time(self) -> float:
        """Time at which the first step starts [s] (``rest_duration`` for a rest start)."""
        return self._time0

    def step_start(self, index: int) -> float:
        """Start time of step ``index`` [s]."""
        return self._time0 + sum(self.command(k).period for k in range(index))

    @property
    def end_time(self) -> float:
        """End of the last commanded step [s]."""
        if self._end_time is None:
            self._end_time = self.step_start(len(self._commands))
        return self._end_time

    # ------------------------------------------------------------- planning
    def _footprint(self, k: int) -> float:
        """Ankle x of footprint f_k, k >= -1."""
        while len(self._footprints) < k + 2:
            newest = len(self._footprints) - 2  # index of the newest known footprint
            self._footprints.append(self._footprints[-1] + self.command(newest).length)
        return self._footprints[k + 1]

    def _gains(self, k: int) -> HorizonGains:
        cmds = [self.command(k + i) for i in range(3)]
        single = tuple(c.single_support for c in cmds)
        double = tuple(c.double_support for c in cmds)
        return horizon_gains(self.model, single, double)  # type: ignore[arg-type]

    def _inputs(self, k: int, x0: float, v0: float, zmp0: float) -> np.ndarray:
        s = np.empty(N_INPUTS)
        s[:3] = x0, v0, zmp0
        for i in range(5):
            s[3 + i] = self._footprint(k - 1 + i)
        return s

    def _periodic_state(self, command: StepCommand) -> tuple[float, float]:
        """CoM (x - stance ankle, velocity) at SS start of an endless walk of ``command`` steps."""
        gains = horizon_gains(self.model, (command.single_support,) * 3, (command.double_support,) * 3)
        feet = command.length * np.arange(-1, 4)
        # One step maps (x, v) to M (x, v) + c, re-centred on the next stance foot; the periodic state is its
        # fixed point (the map contracts: the planner converges to the periodic gait).
        transition = gains.step_end[:2, :2]
        offset = gains.step_end[:2, 3:] @ feet - (command.length, 0.0)  # the initial ZMP input is 0
        x, v = np.linalg.solve(np.eye(2) - transition, offset)
        if self.corrector is not None:
            # The corrected step map is not linear: walk it from the plain fixed point until it settles.
            for _ in range(PERIODIC_CORRECTED_STEPS):
                s = np.concatenate([[x, v, 0.0], feet])
                end = gains.step_end @ s + gains.step_end_forcing @ self.corrector(gains, s).forcing
                x, v = end[0] - command.length, end[1]
        return float(x), float(v)

    def plan(self, k: int) -> StepPlan:
        """The committed plan of step ``k``, computing earlier steps' plans first as needed."""
        while len(self._plans) <= k:
            j = len(self._plans)
            if j == 0:
                x0, v0, _ = self._initial_state
                x0 += self._footprint(0)
                zmp0 = self._footprint(0)
            else:
                x0, v0, zmp0 = self._plans[-1].end_state
            gains = self._gains(j)
            s = self._inputs(j, x0, v0, zmp0)
            start = self._time0 if j == 0 else self._plans[-1].end_time
            com, zmp, end = gains.com[:3] @ s, gains.zmp[:3] @ s, gains.step_end @ s
            history: tuple[float, ...] = ()
            if self.corrector is not None:
                correction = self.corrector(gains, s)
                r, history = correction.forcing, correction.rms_history
                com, zmp = com + gains.com_forcing[:3] @ r, zmp + gains.zmp_forcing[:3] @ r
                end = end + gains.step_end_forcing @ r
            self._plan_starts.append(start)
            self._plans.append(
                StepPlan(
                    index=j,
                    start_time=start,
                    command=self.command(j),
                    footprints=(self._footprint(j - 1), self._footprint(j), self._footprint(j + 1)),
                    stance=j % 2,
                    com=com,
                    zmp=zmp,
                    durations=gains.durations[:3],  # type: ignore[arg-type]
                    time_constant=gains.time_constant,
                    end_state=tuple(end.tolist()),  # type: ignore[arg-type]
                    correction_rms=history,
                )
            )
        return self._plans[k]

    def step_at(self, t: float) -> int:
        """Index of the step running at time ``t`` (-1 while standing before a rest start)."""
        if t < self._time0:
            return -1
        while not self._plans or self._plans[-1].end_time <= t:
            self.plan(len(self._plans))  # plan ahead until the step containing t exists
        return bisect.bisect_right(self._plan_starts, t) - 1

    # ------------------------------------------------------ step adjustment
    def step_limits(self, time: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """The landing x [m] and touchdown time [s] range that :meth:`adjust_step` accepts at ``time`` [s].

        Landing: from ``max_backward_step`` behind the stance ankle (0 by default: beside it) to the leg's reach
        ahead of it (and a step command's longest length).
        Touchdown: no sooner than :data:`MIN_REMAINING_SWING` from ``time`` (and a single support no shorter
        than a command's 0.2 s), no later than a single support of :data:`MAX_SINGLE_SUPPORT` (or the step's
        own, if longer), and no later than the re-timed height profile allows without dipping to the floor
        before touchdown (:func:`residual_gait.pattern.swing.longest_warp`: twice the remaining time at the
        current pace).

        Raises:
            ValueError: no step can be adjusted at ``time`` (before the first step, in a double support, or less
                than :data:`MIN_REMAINING_SWING` before touchdown).
        """
        return self._limits(self.plan(self._adjustable_step(time)), time)

    def _limits(self, plan: StepPlan, time: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """:meth:`step_limits` of the running step's ``plan`` at ``time``."""
        stance = plan.footprints[1]
        earliest = max(time + MIN_REMAINING_SWING, plan.start_time + 0.2)
        latest = min(plan.start_time + max(MAX_SINGLE_SUPPORT, plan.command.single_support),
                     time + longest_warp(*self._lift_phase(plan, time)))  # fmt: skip
        latest = max(latest, earliest)
        reach = min(2 * self.robot.max_hip_ankle_offset, MAX_STEP_LENGTH)
        return (float(stance - self.max_backward_step), float(stance + reach)), (float(earliest), float(latest))

    @staticmethod
    def _lift_phase(plan: StepPlan, time: float) -> tuple[float, float]:
        """The phase of the swing's height profile at ``time`` [s] and its rate [1/s]."""
        if plan.swing is None:
            return (time - plan.start_time) / plan.command.single_support, 1.0 / plan.command.single_support
        rows = evaluation_rows(time - plan.origin, WARP_DEGREE + 1)[:2] @ plan.swing[1]
        return float(rows[0]), float(rows[1])

    def _adjustable_step(self, time: float) -> int:
        k = self.step_at(time)
        if k < 0:
            raise InvalidParameterError(f"time={time!r}: no step is running yet (the first starts at {self._time0})")
        if k >= len(self._commands):
            raise InvalidParameterError(f"time={time!r} is past the last commanded step ({len(self._commands) - 1})")
        plan = self.plan(k)
        if time < plan.origin:
            raise InvalidParameterError(f"time={time!r} is before step {k}'s last adjustment at {plan.origin} s")
        if time > plan.touchdown_time - MIN_REMAINING_SWING:
            raise InvalidParameterError(
                f"time={time!r}: step {k} lands at {plan.touchdown_time:.4f} s; a step can be adjusted until "
                f"{MIN_REMAINING_SWING} s before its touchdown"
            )
        return k

    def adjust_step(self, time: float, landing: float | None = None, touchdown_time: float | None = None,
                    clip: bool = False, velocity_change: float = 0.0) -> StepAdjustment:  # fmt: skip
        """Change the running step's landing point and touchdown time in mid-swing, and re-plan from ``time``.

        The swing ankle is re-planned from its planned position, velocity and acceleration at ``time`` as a quintic
        in x and in z that lands at ``landing`` at ``touchdown_time`` with zero velocity and acceleration. The
        body's horizon is solved again from the plan's CoM state and ZMP at ``time``: its first single support
        lasts until the new touchdown, its two-piece ZMP starts from the current planned ZMP, and the later
        footholds move with the landing point (the later step commands keep their lengths and timing). The plan
        stays continuous in position and velocity (and the ZMP in value) at ``time``. The swing's difference
        from the horizon's min-jerk blend enters the reduced model exactly, as a degree-5 forcing; a multibody
        plan correction is solved again for the new swing. Later plans are dropped and replanned from the
        adjusted step's end.

        Args:
            time: when the change takes effect [s]; within the running step's single support, at least
                :data:`MIN_REMAINING_SWING` before its touchdown.
            landing: the swing ankle's touchdown x [m]; None keeps the current one.
            touchdown_time: the touchdown time [s]; None keeps the current one.
            clip: clip ``landing`` and ``touchdown_time`` to :meth:`step_limits` instead of raising.
            velocity_change: added to the plan's body velocity at ``time`` before the re-solve [m/s], in [-3, 3]: to
                re-plan from a measured state (a push that moved the DCM), keeping the planned position. 0 keeps
                the plan continuous in velocity too.

        Returns:
            What was done; a request equal to the current plan changes nothing (the plan stays bitwise as it was).

        Raises:
            ValueError: ``time`` allows no adjustment, or (without ``clip``) ``landing`` or ``touchdown_time`` is out of
                :meth:`step_limits` (the message names it and its range).
            UnreachableError: the re-planned horizon, or the plan through the next step, puts an ankle out of the
                leg's reach; the plan is unchanged.
        """
        require_range("velocity_change", velocity_change, -3.0, 3.0)
        k = self._adjustable_step(time)
        plan = self.plan(k)
        (land_low, land_high), (early, late) = self._limits(plan, time)
        landing = plan.footprints[2] if landing is None else float(landing)
        touchdown = plan.touchdown_time if touchdown_time is None else float(touchdown_time)
        clipped = False
        for name, value, low, high in (("landing", landing, land_low, land_high),
                                       ("touchdown_time", touchdown, early, late)):  # fmt: skip
            if not low <= value <= high:
                if not clip or not math.isfinite(value):
                    raise InvalidParameterError(
                        f"{name}={value!r} is out of range at time {time}; valid range is [{low}, {high}]"
                    )
                clipped = True
        landing, touchdown = min(max(landing, land_low), land_high), min(max(touchdown, early), late)
        touchdown = time + round(touchdown - time, 9)  # whole nanoseconds: the horizon's gains are cached by duration
        if landing == plan.footprints[2] and touchdown == plan.touchdown_time and velocity_change == 0.0:
            return StepAdjustment(k, float(time), landing, touchdown, clipped, changed=False)
        revised = self._revised_plan(k, plan, float(time), landing, touchdown, float(velocity_change))
        kept = (list(self._commands), list(self._footprints), list(self._plans), list(self._plan_starts))
        self._commands[k] = revised.command
        del self._footprints[k + 2 :], self._plans[k + 1 :], self._plan_starts[k + 1 :]
        if landing < plan.footprints[1]:  # a step back: its command's length is 0, its footprint the landing
            self._footprints.append(landing)
        self._plans[k] = revised
        self._end_time = None
        try:
            self._check_followable(k, float(time))
        except UnreachableError:
            self._commands, self._footprints, self._plans, self._plan_starts = kept
            self._end_time = None
            raise
        return StepAdjustment(k, float(time), landing, touchdown, clipped, changed=True)

    def _check_followable(self, k: int, time: float) -> None:
        """Raise ``UnreachableError`` if the adjusted step from ``time`` on, or step ``k + 1`` replanned from its
        end, puts an ankle out of the leg's reach (less :data:`REACH_MARGIN`), checked every
        :data:`REACH_CHECK_DT`."""
        nxt = self.plan(k + 1)  # a correction raises here for its own nodes
        parts = self._step_samples(np.arange(time, nxt.end_time, REACH_CHECK_DT))  # unmerged: the max is per step
        far = max(float(np.hypot(s.ankle_x - s.body_x[:, None], s.ankle_z - s.body_z[:, None]).max()) for _, s in parts)
        reach = self.robot.thigh_length + self.robot.shank_length - REACH_MARGIN
        if far > reach:
            raise UnreachableError(f"the adjusted plan puts an ankle {far:.3f} m from the hip in step {k + 1}; the "
                                   f"leg reaches {reach:.3f} m")  # fmt: skip

    def _revision(self, k: int, plan: StepPlan, time: float, landing: float, touchdown: float,
                  velocity_change: float) -> _Revision:  # fmt: skip
        """The re-planned horizon's parts, before any correction (see :meth:`adjust_step`)."""
        now = self._sample_plan(k, plan, np.array([time]))
        swing_foot = 1 - plan.stance
        # max(): the limits' sums can round a hair below a command's ranges.
        length = min(max(landing - plan.footprints[1], 0.0), MAX_STEP_LENGTH)
        command = StepCommand(length, max(touchdown - plan.start_time, 0.2), plan.command.double_support)
        remaining = touchdown - time
        nxt, after = self.command(k + 1), self.command(k + 2)
        stance = plan.footprints[1]
        feet = np.array([landing - _SWING_SPAN, stance, landing, landing + nxt.length,
                         landing + nxt.length + after.length])  # fmt: skip
        gains = horizon_gains(self.model, (remaining, nxt.single_support, after.single_support),
                              (command.double_support, nxt.double_support, after.double_support))  # fmt: skip
        s = np.concatenate([[now.body_x[0], now.body_xd[0] + velocity_change, now.zmp[0]], feet])
        x_start = (now.ankle_x[0, swing_foot], now.ankle_xd[0, swing_foot], now.ankle_xdd[0, swing_foot])
        swing = np.zeros((2, WARP_DEGREE + 1))
        swing[0, :N_COEF] = boundary_quintic(x_start, (landing, 0.0, 0.0), remaining)
        swing[1] = phase_warp(*self._lift_phase(plan, time), remaining)
        # The horizon's swing is the min-jerk blend from feet[0] to feet[2]; the rest of the real swing is forcing.
        blend = feet[0] * np.eye(N_COEF)[0] + _SWING_SPAN * MIN_JERK / remaining ** np.arange(N_COEF)
        difference = swing[0, :N_COEF] - blend
        first = self.model.alpha * difference + self.model.gamma * (_D @ _D @ difference)
        forcing = np.zeros(gains.com_forcing.shape[-1])
        forcing[:N_COEF] = first
        forcing[N_COEF : 2 * N_COEF] = shift_matrix(remaining / 2, 1.0) @ first
        return _Revision(command, gains, s, forcing, swing, feet)

    def _revised_plan(self, k: int, plan: StepPlan, time: float, landing: float, touchdown: float,
                      velocity_change: float) -> StepPlan:  # fmt: skip
        """Step ``k``'s plan from ``time`` on, landing at ``landing`` at ``touchdown`` (see :meth:`adjust_step`)."""
        command, gains, s, forcing, swing, feet = self._revision(k, plan, time, landing, touchdown, velocity_change)
        h0, stance = self.robot.ankle_height, plan.footprints[1]
        history: tuple[float, ...] = ()
        profiles = self._node_swing(gains, swing, feet[0], h0)
        if self.corrector is not None:
            correction = self.corrector(gains, s, forcing=forcing, swing=profiles)
            forcing, history = np.asarray(correction.forcing), correction.rms_history
        com_all = gains.com @ s + gains.com_forcing @ forcing
        self._check_horizon_reach(gains, com_all, feet, profiles)
        zmp = gains.zmp[:3] @ s + gains.zmp_forcing[:3] @ forcing
        end = gains.step_end @ s + gains.step_end_forcing @ forcing
        return replace(
            plan, command=command, footprints=(plan.footprints[0], stance, landing), com=com_all[:3], zmp=zmp,
            durations=gains.durations[:3], end_state=tuple(end.tolist()), correction_rms=history, origin=time,  # type: ignore[arg-type]
            swing=swing, previous=plan,
        )  # fmt: skip

    def _node_swing(self, gains: HorizonGains, swing: np.ndarray, lift_off: float, h0: float) -> np.ndarray:
        """The correction's node swing profiles (``plan_correction.Nodes.swing``) with the re-planned swing in the
        first single support, relative to the fictitious lift-off footprint ``lift_off``."""
        n = nodes(gains.durations, gains.time_constant)
        profiles = n.swing.copy()
        first = n.interval < 2
        local = n.tau[first] + np.where(n.interval[first] == 1, gains.durations[0], 0.0)
        rows = evaluation_rows(local, WARP_DEGREE + 1) @ swing.T  # (m, 3 derivatives, x and phase)
        rise = self.gait.swing_height - h0
        profiles[first, :3] = (rows[:, :, 0] - np.array([lift_off, 0.0, 0.0])) / _SWING_SPAN
        profiles[first, 3:] = (warped_lift(rows[:, :, 1], h0, self.gait.swing_height) - np.array([h0, 0.0, 0.0])) / rise
        return profiles

    def _check_horizon_reach(self, gains: HorizonGains, com: np.ndarray, feet: np.ndarray,
                             profiles: np.ndarray) -> None:  # fmt: skip
        """Raise ``UnreachableError`` if the horizon puts an ankle farther than the leg's length (less
        :data:`REACH_MARGIN`) from the hip at one of the correction's nodes."""
        n = nodes(gains.durations, gains.time_constant)
        body = np.einsum("ij,ij->i", n.basis[:, 0], com[n.interval])
        h0, hip = self.robot.ankle_height, self.robot.hip_height
        start = feet[n.feet[:, 1]]
        swing_x = start + (feet[n.feet[:, 2]] - start) * profiles[:, 0]
        swing_z = h0 + (self.gait.swing_height - h0) * profiles[:, 3]
        reach = self.robot.thigh_length + self.robot.shank_length - REACH_MARGIN
        stance_far = np.hypot(feet[n.feet[:, 0]] - body, h0 - hip).max()
        swing_far = np.hypot(swing_x - body, swing_z - hip).max()
        if max(stance_far, swing_far) > reach:
            raise UnreachableError(
                f"the adjusted plan puts an ankle {max(stance_far, swing_far):.3f} m from the hip; the leg reaches "
                f"{reach:.3f} m"
            )

    # ------------------------------------------------------------ sampling
    def sample(self, times: np.ndarray | float) -> GaitSample:
        """The nominal gait at ``times`` [s] (scalar or 1-D, any order)."""
        t = np.array(times, dtype=float, ndmin=1)
        if t.size == 0:
            return self.sample_step(-1, t)  # empty arrays of the right shapes
        parts = self._step_samples(t)
        return parts[0][1] if len(parts) == 1 else _merge(t, parts)

    def _step_samples(self, t: np.ndarray) -> list[tuple[np.ndarray, GaitSample]]:
        """(mask of the times, that step's sample) for each step that the non-empty times ``t`` [s] fall in, planning
        every step they reach: :meth:`sample` before the merge."""
        self.step_at(float(t.max()))  # plans every step the times reach
        steps = np.searchsorted(self._plan_starts, t, side="right") - 1  # -1 before the first step
        if steps[0] == steps[-1] and (steps == steps[0]).all():
            return [(np.ones(t.shape, dtype=bool), self.sample_step(int(steps[0]), t))]
        masks = [(int(k), steps == k) for k in np.unique(steps)]
        return [(mask, self.sample_step(k, t[mask])) for k, mask in masks]

    def sample_step(self, k: int, times: np.ndarray) -> GaitSample:
        """The gait of step ``k`` (-1: standing before a rest start) at ``times`` [s], 1-D, that fall in that step.

        Times a rounding error before the step's start count as its start; :meth:`sample` picks the step itself.
        """
        t = np.array(times, dtype=float, ndmin=1)
        if k < 0:
            foot = self._footprint(0)
            return _standing_sample(t, foot, foot + self._standing_offset, self.robot.hip_height,
                                    self.robot.ankle_height)  # fmt: skip
        return self._sample_plan(k, self.plan(k), t)

    def unadjusted_sample(self, times: np.ndarray | float) -> GaitSample:
        """The running step's gait at ``times`` [s] (1-D, within one step) as planned at its start, before any
        :meth:`adjust_step`."""
        t = np.array(times, dtype=float, ndmin=1)
        k = self.step_at(float(t[0]))
        if k < 0:
            return self.sample_step(k, t)
        return self._sample_plan(k, self.plan(k).original, t)

    def _sample_plan(self, k: int, plan: StepPlan, t: np.ndarray) -> GaitSample:
        """:meth:`sample_step` on one plan of step ``k``: an adjusted plan holds from its origin, the plan it
        replaced before."""
        if plan.previous is not None:
            before = t < plan.origin
            if before.any():
                if before.all():
                    return self._sample_plan(k, plan.previous, t)
                return _merge(t, [(before, self._sample_plan(k, plan.previous, t[before])),
                                  (~before, self._sample_plan(k, plan, t[~before]))])  # fmt: skip
        n = t.shape[0]
        h0 = self.robot.ankle_height
        tau = np.maximum(t - plan.start_time, 0.0)
        t_ss = plan.command.single_support
        prev, stance, nxt = plan.footprints
        ds = tau >= t_ss
        # CoM and planned ZMP, interval by interval.
        ss1, ds1 = plan.durations[:2]
        since = tau if plan.previous is None else np.maximum(t - plan.origin, 0.0)
        interval = np.searchsorted((ss1, ss1 + ds1), since, side="right")  # 0, 1, 2; before 0 and after the end clamp
        local = since - np.array((0.0, ss1, ss1 + ds1))[interval]
        x, xd, xdd = com_state(plan.com[interval], plan.time_constant, local)
        zmp = plan.zmp[interval]
        # Ankles: stance fixed; swing moves over SS and is down at f_(k+1) in DS.
        # feet[:, i, foot]: (x, xd, xdd, z, zd, zdd) of each foot.
        feet = np.empty((n, 6, 2))
        feet[:, :, plan.stance] = (stance, 0.0, 0.0, h0, 0.0, 0.0)
        if plan.swing is None:
            feet[:, :, 1 - plan.stance] = swing_states(swing_profiles(tau, t_ss), prev, nxt, h0,
                                                       self.gait.swing_height)  # fmt: skip
        else:  # the adjusted swing until touchdown, where it ends at rest
            landed = np.minimum(since, plan.touchdown_time - plan.origin)
            rows = evaluation_rows(landed, WARP_DEGREE + 1) @ plan.swing.T
            feet[:, :3, 1 - plan.stance] = rows[:, :, 0]
            feet[:, 3:, 1 - plan.stance] = warped_lift(rows[:, :, 1], h0, self.gait.swing_height)
        return GaitSample(
            time=t,
            step=np.full(n, k),
            phase=tau / plan.command.period,
            double_support=ds,
            stance=np.full(n, plan.stance),
            body_x=x,
            body_xd=xd,
            body_xdd=xdd,
            body_z=np.full(n, self.robot.hip_height),
            ankle_x=feet[:, 0],
            ankle_xd=feet[:, 1],
            ankle_xdd=feet[:, 2],
            ankle_z=feet[:, 3],
            ankle_zd=feet[:, 4],
            ankle_zdd=feet[:, 5],
            zmp=zmp[:, 0] + zmp[:, 1] * local,
            rear=np.full(n, stance),
            front=np.where(ds, nxt, stance),
        )


def _standing_sample(t: np.ndarray, foot_x: float, body_x: float, hip_height: float, ankle_height: float) -> GaitSample:
    """Standing before a rest start: both ankles at footprint 0, the body at ``body_x``, the ZMP at the ankles,
    nothing moving."""
    n = t.shape[0]
    return GaitSample(
        time=t, step=np.full(n, -1), phase=np.zeros(n), double_support=np.ones(n, dtype=bool),
        stance=np.zeros(n, dtype=int), body_x=np.full(n, body_x), body_xd=np.zeros(n), body_xdd=np.zeros(n),
        body_z=np.full(n, hip_height), ankle_x=np.full((n, 2), foot_x), ankle_xd=np.zeros((n, 2)),
        ankle_xdd=np.zeros((n, 2)), ankle_z=np.full((n, 2), ankle_height), ankle_zd=np.zeros((n, 2)),
        ankle_zdd=np.zeros((n, 2)), zmp=np.full(n, foot_x), rear=np.full(n, foot_x), front=np.full(n, foot_x),
    )  # fmt: skip


def _merge(t: np.ndarray, parts: list[tuple[np.ndarray, GaitSample]]) -> GaitSample:
    """One sample at times ``t`` from per-step samples, each with the mask of the times it covers."""
    first = parts[0][1]
    merged = {}
    for field in fields(GaitSample):
        like = getattr(first, field.name)
        merged[field.name] = np.empty(t.shape + like.shape[1:], dtype=like.dtype)
        for mask, part in parts:
            merged[field.name][mask] = getattr(part, field.name)
    return GaitSample(**merged)
