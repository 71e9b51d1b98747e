"""The online walking-pattern generator: step commands in, body and ankle trajectories out.

Timeline. Step k starts at t_k with single support (SS, duration T_ss) and
ends with double support (DS, T_ds). Its stance ankle is footprint f_k, the
swing ankle travels from f_(k-1) to f_(k+1) = f_k + length_k, and in the DS
that follows the feet are at f_k (rear) and f_(k+1) (front). Stance feet
alternate: step 0 stands on the right foot.

Receding horizon. At the start of every SS the generator solves the 7-interval
problem of :mod:`pattern.horizon` for steps k, k+1, k+2 from the CoM state the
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
  stands for ``rest_duration`` and then takes the commanded steps.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pattern.errors import InvalidParameterError, require_range
from pattern.horizon import N_INPUTS, HorizonGains, horizon_gains
from pattern.models import CoMModel, make_model
from pattern.params import GaitParams, RobotParams, StepCommand
from pattern.polynomial import evaluation_rows
from pattern.swing import swing_x, swing_z

STARTS = ("walking", "rest")
RIGHT, LEFT = 0, 1
"""Foot indices in every (..., 2) ankle array."""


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

    @property
    def end_time(self) -> float:
        """t_(k+1) [s]."""
        return self.start_time + self.command.period


@dataclass(frozen=True)
class GaitSample:
    """The nominal gait at one or more times. Arrays are shaped like the times, plus a trailing foot axis (right, left).

    Attributes:
        time: [s].
        step: step index k.
        phase: fraction of the step's period elapsed, in [0, 1).
        double_support: True in DS.
        stance: foot index of the step's stance foot (the rear foot in DS).
        body_x, body_xd, body_xdd: hip x [m], [m/s], [m/s^2].
        body_z: hip height [m] (constant).
        ankle_x, ankle_xd, ankle_xdd: (..., 2) [m], [m/s], [m/s^2].
        ankle_z, ankle_zd, ankle_zdd: (..., 2) [m], [m/s], [m/s^2].
        zmp: planned ZMP x [m].
        rear, front: ankle x of the rear and front footprints [m] (equal in SS
            to the stance ankle); the support polygon is [rear - heel, front + toe].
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
    ) -> None:
        self.robot = robot
        self.gait = gait or GaitParams()
        self.model = model if isinstance(model, CoMModel) else make_model(model, robot)
        if start not in STARTS:
            raise InvalidParameterError(f"start={start!r} is unknown; valid starts are {', '.join(STARTS)}")
        if len(steps) == 0:
            raise InvalidParameterError("steps is empty; give at least one StepCommand")
        require_range("rest_duration", rest_duration, 0.0, 60.0)
        self.start = start
        self._commands: list[StepCommand] = []
        self._plans: list[StepPlan] = []
        self._plan_starts: list[float] = []  # start time of each planned step, for bisection
        self._end_time: float | None = None
        for command in steps:
            self.append_step(command)
        first = self._commands[0]
        if start == "walking":
            prior = first.length if initial_step_length is None else initial_step_length
            require_range("initial_step_length", prior, 0.0, 0.6)
            self._check_reach("initial_step_length", prior)
            self._footprints = [-prior, 0.0]
            x0, v0 = self._periodic_state(StepCommand(prior, first.single_support, first.double_support))
            self._time0 = 0.0
        else:
            self._footprints = [0.0, 0.0]
            x0, v0 = 0.0, 0.0
            self._time0 = rest_duration
        self._initial_state = (x0, v0, 0.0)

    # ----------------------------------------------------------------- commands
    @property
    def commands(self) -> tuple[StepCommand, ...]:
        """The step commands given so far."""
        return tuple(self._commands)

    def append_step(self, command: StepCommand) -> None:
        """Add a step after the last command."""
        self._check_reach("length", command.length)
        self._commands.append(command)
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
        else:
            self._commands[index] = command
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
        x, v = 0.0, command.speed
        for _ in range(60):
            end = gains.step_end @ np.concatenate([[x, v, 0.0], feet])
            x, v = end[0] - command.length, end[1]  # re-centre on the next stance foot
        return x, v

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
            self._plan_starts.append(start)
            self._plans.append(
                StepPlan(
                    index=j,
                    start_time=start,
                    command=self.command(j),
                    footprints=(self._footprint(j - 1), self._footprint(j), self._footprint(j + 1)),
                    stance=j % 2,
                    com=gains.com[:3] @ s,
                    zmp=gains.zmp[:3] @ s,
                    durations=gains.durations[:3],  # type: ignore[arg-type]
                    time_constant=gains.time_constant,
                    end_state=tuple((gains.step_end @ s).tolist()),  # type: ignore[arg-type]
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

    # ------------------------------------------------------------ sampling
    def sample(self, times: np.ndarray | float) -> GaitSample:
        """The nominal gait at ``times`` [s] (scalar or 1-D, any order)."""
        t = np.atleast_1d(np.asarray(times, dtype=float))
        if t.size:
            self.step_at(float(t.max()))  # plans every step the times reach
        steps = np.searchsorted(self._plan_starts, t, side="right") - 1  # -1 before the first step
        out = _empty_sample(t, self.robot.hip_height)
        groups = (
            [(int(steps[0]), slice(None))]
            if steps[0] == steps[-1] and (steps == steps[0]).all()
            else [(int(k), steps == k) for k in np.unique(steps)]
        )  # one step (the env's case): slices, not masks
        for k, mask in groups:
            if k < 0:
                _fill_standing(out, mask, self._footprint(0), self.robot.ankle_height)
            else:
                self._fill_step(out, mask, self.plan(k))
        return out

    def _fill_step(self, out: GaitSample, mask: np.ndarray | slice, plan: StepPlan) -> None:
        tau = out.time[mask] - plan.start_time
        t_ss = plan.command.single_support
        prev, stance, nxt = plan.footprints
        swing = 1 - plan.stance
        out.step[mask] = plan.index
        out.phase[mask] = tau / plan.command.period
        out.stance[mask] = plan.stance
        ds = tau >= t_ss
        out.double_support[mask] = ds
        # CoM and planned ZMP, interval by interval.
        edges = np.cumsum((0.0,) + plan.durations)
        interval = np.clip(np.searchsorted(edges, tau, side="right") - 1, 0, 2)
        local = tau - edges[interval]
        x, xd, xdd = _com_state(plan.com[interval], plan.time_constant, local)
        out.body_x[mask], out.body_xd[mask], out.body_xdd[mask] = x, xd, xdd
        out.zmp[mask] = plan.zmp[interval, 0] + plan.zmp[interval, 1] * local
        out.rear[mask] = stance
        out.front[mask] = np.where(ds, nxt, stance)
        # Ankles: stance fixed; swing moves over SS and is down at f_(k+1) in DS.
        h0 = self.robot.ankle_height
        sx, sxd, sxdd = swing_x(tau, prev, nxt, t_ss)
        sz, szd, szdd = swing_z(tau, h0, self.gait.swing_height, t_ss)
        out.ankle_x[mask, plan.stance] = stance
        out.ankle_z[mask, plan.stance] = h0
        for name, value in (("x", sx), ("xd", sxd), ("xdd", sxdd), ("z", sz), ("zd", szd), ("zdd", szdd)):
            getattr(out, f"ankle_{name}")[mask, swing] = value


def _com_state(coef: np.ndarray, big_t: float, tau: np.ndarray | float) -> np.ndarray:
    """CoM [x, xdot, xddot] from rows [V, W, p0..p5] at local time ``tau``; shape (3, ...)."""
    coef = np.asarray(coef)
    tau = np.asarray(tau, dtype=float)
    grow = coef[..., 0] * np.exp(big_t * tau)
    decay = coef[..., 1] * np.exp(-big_t * tau)
    poly = np.einsum("...ij,...j->i...", evaluation_rows(tau), coef[..., 2:])  # value, 1st, 2nd derivative
    return np.stack([grow + decay, big_t * (grow - decay), big_t**2 * (grow + decay)]) + poly


def _empty_sample(t: np.ndarray, hip_height: float) -> GaitSample:
    n = t.shape[0]
    zeros = np.zeros(n)
    return GaitSample(
        time=t.copy(),
        step=np.zeros(n, dtype=int),
        phase=zeros.copy(),
        double_support=np.ones(n, dtype=bool),
        stance=np.zeros(n, dtype=int),
        body_x=zeros.copy(),
        body_xd=zeros.copy(),
        body_xdd=zeros.copy(),
        body_z=np.full(n, hip_height),
        ankle_x=np.zeros((n, 2)),
        ankle_xd=np.zeros((n, 2)),
        ankle_xdd=np.zeros((n, 2)),
        ankle_z=np.zeros((n, 2)),
        ankle_zd=np.zeros((n, 2)),
        ankle_zdd=np.zeros((n, 2)),
        zmp=zeros.copy(),
        rear=zeros.copy(),
        front=zeros.copy(),
    )


def _fill_standing(out: GaitSample, mask: np.ndarray | slice, foot_x: float, ankle_height: float) -> None:
    out.step[mask] = -1
    out.body_x[mask] = foot_x
    out.zmp[mask] = foot_x
    out.rear[mask] = foot_x
    out.front[mask] = foot_x
    out.ankle_x[mask] = foot_x
    out.ankle_z[mask] = ankle_height
