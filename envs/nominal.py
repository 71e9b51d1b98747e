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

from pattern.generator import WalkingPatternGenerator
from pattern.joints import joint_targets
from pattern.params import RobotParams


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
        q, qd: (6,) joint targets [rad] and velocities [rad/s] (read-only).
        servo: (6,) servo position targets q + feedforward * qd [rad] (read-only).
        hip: (2,) planned hip (x, z) [m] (read-only).
        ankles: (2, 2) planned (x, z) of the right and left ankle [m] (read-only).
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
    q: np.ndarray
    qd: np.ndarray
    servo: np.ndarray
    hip: np.ndarray
    ankles: np.ndarray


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

    def at(self, tick: int) -> NominalTick:
        """The nominal gait at tick ``tick``, evaluating its walking step first if needed."""
        i = tick - self._first
        if not 0 <= i < len(self._ticks):
            self._evaluate_step_of(tick)
            i = 0
        return self._ticks[i]

    def _evaluate_step_of(self, tick: int) -> None:
        dt = self.control_dt
        gen = self.generator
        step = gen.step_at(tick * dt)
        end = gen.start_time if step < 0 else gen.plan(step).end_time
        last = max(tick + 1, math.ceil(end / dt - 1e-9))
        s = gen.sample(dt * np.arange(tick, last))
        q, qd = joint_targets(s, self.robot)
        servo = q + self.feedforward * qd
        hip = np.stack([s.body_x, s.body_z], axis=-1)
        ankles = np.stack([s.ankle_x, s.ankle_z], axis=-1)  # (n, foot, xz)
        for array in (q, qd, servo, hip, ankles):
            array.setflags(write=False)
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
                      progress.tolist(), itertools.repeat(speed), q, qd, servo, hip, ankles)  # fmt: skip
        self._ticks = list(map(NominalTick._make, columns))
        self._first = tick
