"""The nominal gait at the env's control ticks, evaluated one walking step at a time.

The planner replans at the start of every walking step (see
:mod:`pattern.generator`). Right after a replan, the new step's body, ankle
and joint trajectories are evaluated at all of its control ticks in one
vectorised call; each control step then only reads a row. Step commands can
still change until the step they belong to starts, so the gait stays online.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pattern.generator import GaitSample, WalkingPatternGenerator
from pattern.joints import joint_targets
from pattern.params import RobotParams


class NominalTrajectory:
    """Nominal gait at ticks t_k = k * control_dt.

    Args:
        generator: the walk's pattern generator.
        robot: link lengths for IK.
        control_dt: control period [s].
    """

    def __init__(self, generator: WalkingPatternGenerator, robot: RobotParams, control_dt: float) -> None:
        self.generator = generator
        self.robot = robot
        self.control_dt = control_dt
        self._first = 0
        self._end = 0  # ticks [_first, _end) are cached
        self.sample: GaitSample | None = None
        self.q = np.zeros((0, 6))
        self.qd = np.zeros((0, 6))
        self.hip = np.zeros((0, 2))
        self.ankles = np.zeros((0, 2, 2))

    def at(self, tick: int) -> NominalTick:
        """The nominal gait at tick ``tick``, evaluating its walking step first if needed."""
        if not self._first <= tick < self._end:
            self._evaluate_step_of(tick)
        i = tick - self._first
        s = self.sample
        assert s is not None
        return NominalTick(
            step=int(s.step[i]),
            phase=float(s.phase[i]),
            double_support=bool(s.double_support[i]),
            stance=int(s.stance[i]),
            body_x=float(s.body_x[i]),
            body_xd=float(s.body_xd[i]),
            zmp=float(s.zmp[i]),
            rear=float(s.rear[i]),
            front=float(s.front[i]),
            q=self.q[i],
            qd=self.qd[i],
            hip=self.hip[i],
            ankles=self.ankles[i],
        )

    def _evaluate_step_of(self, tick: int) -> None:
        dt = self.control_dt
        t = tick * dt
        step = self.generator.step_at(t)
        end = self.generator.start_time if step < 0 else self.generator.plan(step).end_time
        last = max(tick + 1, math.ceil(end / dt - 1e-9))
        times = dt * np.arange(tick, last)
        self.sample = self.generator.sample(times)
        self.q, self.qd = joint_targets(self.sample, self.robot)
        self.hip = np.stack([self.sample.body_x, self.sample.body_z], axis=-1)
        self.ankles = np.stack([self.sample.ankle_x, self.sample.ankle_z], axis=-1)  # (n, foot, xz)
        for array in (self.q, self.qd, self.hip, self.ankles):
            array.setflags(write=False)
        self._first, self._end = tick, last


@dataclass(frozen=True)
class NominalTick:
    """The nominal gait at one control tick.

    Attributes:
        step: walking step index (-1 while standing before a rest start).
        phase: fraction of the step elapsed, [0, 1).
        double_support: True in double support.
        stance: foot index of the stance (rear) foot.
        body_x, body_xd: planned hip x [m] and velocity [m/s].
        zmp: planned ZMP x [m].
        rear, front: planned rear and front ankle x [m].
        q, qd: (6,) joint targets [rad] and velocities [rad/s] (read-only views).
        hip: (2,) planned hip (x, z) [m].
        ankles: (2, 2) planned (x, z) of the right and left ankle [m].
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
    q: np.ndarray
    qd: np.ndarray
    hip: np.ndarray
    ankles: np.ndarray
