"""The nominal gait at the env's control ticks, evaluated one walking step at a time.

The planner replans at the start of every walking step (see
:mod:`pattern.generator`). Right after a replan, the new step's body, ankle
and joint trajectories are evaluated at all of its control ticks in one
vectorised call; each control step then only reads a prepared
:class:`NominalTick`. Step commands can still change until the step they
belong to starts, so the gait stays online.
"""

from __future__ import annotations

import itertools
import math
from typing import NamedTuple

import numpy as np

from pattern.arrays import stack_last
from pattern.generator import WalkingPatternGenerator
from pattern.joints import joint_targets
from pattern.params import RobotParams

TICK_TOLERANCE = 1e-9
"""A tick this close [s] to a step's start belongs to that step (step start times are sums of durations, so they
carry rounding errors; without the tolerance a tick could fall a hair before its step and get evaluated alone)."""


class NominalTick(NamedTuple):
    """The nominal gait at one control tick.

    Attributes:
        step: walking step index (-1 while standing before a rest start).
        phase: fraction of the step elapsed, [0, 1).
        double_support: True in double support.
        stance: foot index of the stance (rear) foot.
        body_x, body_xd: planned hip x [m] and velocity [m/s].
        zmp: planned ZMP x [m].
        rear, front: planned rear and front ankle x [m].
        support_progress: fraction of the current single or double support elapsed, [0, 1].
        commanded_speed: the step's length / period [m/s] (0 while standing).
        q, qd: 6 joint targets [rad] and velocities [rad/s].
        servo: 6 servo position targets q + feedforward * qd [rad].

    Plain floats in tuples: the env's per-step arithmetic on them is cheaper than on small numpy arrays.
    """

    step: int
    phase: float
    double_support: bool
    stance: int
    body_x: float
    body_xd: float
    zmp: float
    rear: float
    front: float
    support_progress: float
    commanded_speed: float
    q: tuple[float, ...]
    qd: tuple[float, ...]
    servo: tuple[float, ...]


class NominalTrajectory:
    """Nominal gait at ticks t_k = k * control_dt.

    Args:
        generator: the walk's pattern generator.
        robot: link lengths for IK.
        control_dt: control period [s].
        feedforward: (6,) velocity feed-forward of the servos, kv / kp [s].
    """

    def __init__(
        self, generator: WalkingPatternGenerator, robot: RobotParams, control_dt: float, feedforward: np.ndarray
    ) -> None:
        self.generator = generator
        self.robot = robot
        self.control_dt = control_dt
        self.feedforward = feedforward
        self._first = 0
        self._ticks: list[NominalTick] = []  # ticks [_first, _first + len(_ticks))
        self._hip = np.zeros((0, 2))
        self._ankles = np.zeros((0, 2, 2))

    def at(self, tick: int) -> NominalTick:
        """The nominal gait at tick ``tick``, evaluating its walking step first if needed."""
        i = tick - self._first
        if not 0 <= i < len(self._ticks):
            self._evaluate_step_of(tick)
            i = 0
        return self._ticks[i]

    def task_space(self, tick: int) -> tuple[np.ndarray, np.ndarray]:
        """Planned hip (x, z) and (right, left) ankle (x, z) [m] at tick ``tick``, as read-only (2,) and (2, 2) arrays.

        ``tick`` must be the tick of the last :meth:`at` call or another tick of its walking step.
        """
        return self._hip[tick - self._first], self._ankles[tick - self._first]

    def _evaluate_step_of(self, tick: int) -> None:
        dt = self.control_dt
        gen = self.generator
        step = gen.step_at(tick * dt + TICK_TOLERANCE)
        end = gen.start_time if step < 0 else gen.plan(step).end_time
        last = max(tick + 1, math.ceil((end - TICK_TOLERANCE) / dt))
        s = gen.sample_step(step, dt * np.arange(tick, last))
        q, qd = joint_targets(s, self.robot)
        servo = q + self.feedforward * qd
        self._hip = stack_last(s.body_x, s.body_z)
        self._ankles = stack_last(s.ankle_x, s.ankle_z)  # (n, foot, xz)
        self._hip.setflags(write=False)
        self._ankles.setflags(write=False)
        if step < 0:
            progress, speed = np.zeros(len(s.time)), 0.0
        else:
            command = gen.plan(step).command
            elapsed = s.phase * command.period
            progress = np.where(
                s.double_support,
                (elapsed - command.single_support) / command.double_support,
                elapsed / command.single_support,
            ).clip(0.0, 1.0)
            speed = command.speed
        columns = zip(s.step.tolist(), s.phase.tolist(), s.double_support.tolist(), s.stance.tolist(),
                      s.body_x.tolist(), s.body_xd.tolist(), s.zmp.tolist(), s.rear.tolist(), s.front.tolist(),
                      progress.tolist(), itertools.repeat(speed),
                      *(map(tuple, a.tolist()) for a in (q, qd, servo)))  # fmt: skip
        self._ticks = list(map(NominalTick._make, columns))
        self._first = tick
