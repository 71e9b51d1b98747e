"""The nominal gait at the env's control ticks, evaluated one walking step at a time.

The planner replans at the start of every walking step (see
:mod:`residual_gait.pattern.generator`). Right after a replan, the new step's body and ankle
trajectories are evaluated at all of its control ticks in one vectorised call,
into a table with a row per tick and the columns below. Each control step then
reads its row and maps it to joints with the planner's IK (:meth:`joints`,
compiled with numba: the same functions as :func:`residual_gait.pattern.joints.joint_targets`,
on one tick). Step commands can still change until the step they belong to
starts, so the gait stays online.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from residual_gait.pattern.errors import UnreachableError
from residual_gait.pattern.generator import GaitSample, WalkingPatternGenerator
from residual_gait.pattern.joints import joint_targets
from residual_gait.pattern.kinematics import leg_ik_rates, planar_leg_ik
from residual_gait.pattern.leg_dynamics import leg_torques, torso_hip_torque
from residual_gait.pattern.multibody_zmp import static_com_x
from residual_gait.pattern.params import RobotParams

TICK_TOLERANCE = 1e-9
"""A tick this close [s] to a step's start belongs to that step (step start times are sums of durations, so they
carry rounding errors; without the tolerance a tick could fall a hair before its step and get evaluated alone)."""

# Columns of a row (see NominalTick for their meaning); ANKLES and ANKLE_RATES start 4 columns each
# (right x, z, left x, z) [m], [m/s].
STEP, PHASE, DOUBLE_SUPPORT, STANCE, BODY_X, BODY_XD, ZMP, REAR, FRONT, SUPPORT_PROGRESS, COMMANDED_SPEED = range(11)
BODY_Z, ANKLES, ANKLE_RATES = 11, 12, 16
COM_X, COM_XD = 20, 21  # the plan's CoM x [m] and velocity [m/s] (see com_reference; 0 without)
SERVO_OFFSET = 22  # 6: the legs' torque feed-forward tau / kp on the servo targets [rad] (0 without)
RATE_OFFSET = 28  # 6: the servo target's rate over the control step less qd [rad/s] (0 without)
WIDTH = 34

JointTargets = tuple[np.ndarray, np.ndarray]
"""What :func:`~residual_gait.pattern.joints.joint_targets` returns: (q, qd), each (n, 6) [rad], [rad/s]."""

# Joint vectors (18,) of one tick: q [rad], qd [rad/s] and servo targets [rad], 6 each.
Q, QD, SERVO = 0, 6, 12
N_JOINT_VALUES = 18

leg_ik = numba.njit(planar_leg_ik)
"""residual_gait.pattern.kinematics.planar_leg_ik, compiled."""
leg_ik_rates_compiled = numba.njit(leg_ik_rates)
"""residual_gait.pattern.kinematics.leg_ik_rates, compiled."""


@numba.njit
def dcm_deviation(com: float, com_velocity: float, row: np.ndarray, omega: float) -> float:
    """The DCM ``c + c_dot / omega`` of a CoM x [m] and velocity [m/s] minus the plan's at ``row`` (its reference
    CoM, :data:`COM_X` and :data:`COM_XD`) [m]; ``omega`` [1/s] the planner model's."""
    xi = com + com_velocity / omega
    xi_ref = row[COM_X] + row[COM_XD] / omega
    return xi - xi_ref


@numba.njit
def tick_joints(row: np.ndarray, thigh: float, shank: float, feedforward: np.ndarray, joints: np.ndarray) -> bool:
    """Joint angles, rates and servo targets ``q + feedforward * qd + servo offset`` of one row into ``joints`` (18,)
    (the offset: the row's SERVO_OFFSET columns, the legs' torque feed-forward).

    Returns False if an ankle is out of the leg's reach.
    """
    for foot in range(2):
        dx = row[ANKLES + 2 * foot] - row[BODY_X]
        dz = row[ANKLES + 2 * foot + 1] - row[BODY_Z]
        hip, knee, ankle = leg_ik(dx, dz, thigh, shank)
        if math.isnan(hip):
            return False
        rel_x = row[ANKLE_RATES + 2 * foot] - row[BODY_XD]  # the hip moves horizontally
        rates = leg_ik_rates_compiled(hip, knee, rel_x, row[ANKLE_RATES + 2 * foot + 1], thigh, shank)
        joints[Q + 3 * foot], joints[Q + 3 * foot + 1], joints[Q + 3 * foot + 2] = hip, knee, ankle
        joints[QD + 3 * foot], joints[QD + 3 * foot + 1], joints[QD + 3 * foot + 2] = rates
    for i in range(6):
        joints[SERVO + i] = joints[Q + i] + feedforward[i] * joints[QD + i] + row[SERVO_OFFSET + i]
    return True


class NominalTick(NamedTuple):
    """The nominal gait at one control tick.

    Attributes:
        step: walking step index (-1 while standing before a rest start).
        phase: fraction of the step elapsed, [0, 1).
        double_support: True in double support.
        stance: foot index of the stance (rear) foot.
        body_x, body_xd: planned hip x [m] and velocity [m/s].
        zmp: planned ZMP x [m].
        rear, front: planned rear (stance) and front (landing) ankle x [m]; after a step back
            (``max_backward_step``) the front one is behind.
        support_progress: fraction of the current single or double support elapsed, [0, 1].
        commanded_speed: the step's commanded length / period [m/s], as the walk was given (a step change,
            ``adjust_step``, does not move it; 0 while standing).
        q, qd: 6 joint targets [rad] and velocities [rad/s].
        servo: 6 servo position targets q + feedforward * qd + the legs' torque feed-forward [rad].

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

    @classmethod
    def from_row(cls, row: np.ndarray, joints: np.ndarray) -> NominalTick:
        """The tick of one table row and its joint vector."""
        v, j = row.tolist(), joints.tolist()
        return cls(int(v[STEP]), *v[PHASE:DOUBLE_SUPPORT], bool(v[DOUBLE_SUPPORT]), int(v[STANCE]),
                   *v[BODY_X:BODY_Z], tuple(j[Q:QD]), tuple(j[QD:SERVO]), tuple(j[SERVO:]))  # fmt: skip


class NominalTrajectory:
    """Nominal gait at ticks t_k = k * control_dt.

    Args:
        generator: the walk's pattern generator.
        robot: link lengths for IK.
        control_dt: control period [s].
        feedforward: (6,) velocity feed-forward of the servos, kv / kp [s].
        com_reference: what fills the COM_X and COM_XD columns, the stabilizer's reference CoM: ``"none"`` (0),
            ``"model"`` (the reduced model's CoM ``B x + alpha (x_R + x_L)``: the CoM the plain plan is consistent
            with) or ``"multibody"`` (the nominal pose's whole-body CoM: the one a corrected plan is consistent with).
        leg_compliance: (6,) 1 / kp of the servos [rad/(N m)] to feed each leg's own inverse dynamics and the
            targets' rate forward (the SERVO_OFFSET and RATE_OFFSET columns: :meth:`_servo_feedforward`), or None
            (the columns stay 0).
        stance_hip: with ``leg_compliance``, the stance hip's torque in single support is the one that holds the
            torso on its plan against the swing leg (:func:`~residual_gait.pattern.leg_dynamics.torso_hip_torque`
            less the swing hip's), instead of its own leg's.
    """

    def __init__(
        self,
        generator: WalkingPatternGenerator,
        robot: RobotParams,
        control_dt: float,
        feedforward: np.ndarray,
        com_reference: str = "none",
        leg_compliance: np.ndarray | None = None,
        stance_hip: bool = False,
    ) -> None:
        self.generator = generator
        self.com_reference = com_reference
        self.leg_compliance = leg_compliance
        self.stance_hip = stance_hip
        self.robot = robot
        self.control_dt = control_dt
        self.feedforward = feedforward
        self._thigh, self._shank = robot.thigh_length, robot.shank_length
        self._first = 0
        self._table = np.zeros((0, WIDTH))  # rows of ticks [_first, _first + len(_table))

    def row(self, tick: int) -> np.ndarray:
        """The read-only (WIDTH,) table row of tick ``tick``, evaluating its walking step first if needed."""
        i = tick - self._first
        if not 0 <= i < len(self._table):
            self._evaluate_step_of(tick)
            i = 0
        return self._table[i]

    def invalidate(self, tick: int) -> None:
        """Forget the rows from tick ``tick`` on (the plan changed there: ``WalkingPatternGenerator.adjust_step``);
        :meth:`row` evaluates them again from the generator."""
        self._table = self._table[: max(0, tick - self._first)]

    def joints(self, row: np.ndarray, out: np.ndarray) -> None:
        """Joint angles, rates and servo targets (18,) of a row into ``out``; ``UnreachableError`` out of reach."""
        if not tick_joints(row, self._thigh, self._shank, self.feedforward, out):
            raise UnreachableError(f"the plan puts an ankle out of the leg's reach at phase {row[PHASE]:.3f} of "
                                   f"step {int(row[STEP])}")  # fmt: skip

    def at(self, tick: int) -> NominalTick:
        """The nominal gait at tick ``tick`` as a :class:`NominalTick`."""
        row = self.row(tick)
        joints = np.empty(N_JOINT_VALUES)
        self.joints(row, joints)
        return NominalTick.from_row(row, joints)

    def _com_reference(self, sample: GaitSample, joints: JointTargets | None) -> tuple[np.ndarray | float,
                                                                                       np.ndarray | float]:
        """The reference CoM x [m] and velocity [m/s] at the sample's ticks (see ``com_reference``; ``joints``: the
        sample's :func:`joint_targets`, given for ``"multibody"``). The multibody CoM's velocity is the hip's plus the
        difference quotient of the CoM's offset from the hip across the ticks."""
        if self.com_reference == "none":
            return 0.0, 0.0
        if self.com_reference == "model":
            model = self.generator.model
            return (model.b * sample.body_x + model.alpha * sample.ankle_x.sum(axis=-1),
                    model.b * sample.body_xd + model.alpha * sample.ankle_xd.sum(axis=-1))  # fmt: skip
        assert joints is not None
        com = static_com_x(np.stack([sample.body_x, sample.body_z], axis=-1), joints[0], self.robot)
        offset = com - sample.body_x
        rate = np.gradient(offset, self.control_dt) if offset.size > 1 else np.zeros(1)
        return com, sample.body_xd + rate

    def _servo_feedforward(self, sample: GaitSample, joints: JointTargets | None) -> np.ndarray | float:
        """The SERVO_OFFSET and RATE_OFFSET columns at the sample's ticks, (n, 12), or 0 without ``leg_compliance``
        (``joints``: the sample's :func:`joint_targets`, given with it).

        SERVO_OFFSET is ``tau / kp`` [rad] of each leg's own inverse dynamics along the plan
        (:func:`~residual_gait.pattern.leg_dynamics.leg_torques`; its second differences run over the sample, one
        walking step or its rest after a step change, one-sided at its ends); with ``stance_hip``, the stance hip's
        ``tau`` in single support is the torso's need less the swing hip's
        (:func:`~residual_gait.pattern.leg_dynamics.torso_hip_torque`). RATE_OFFSET [rad/s] makes the servo
        target's rate over each control step the step's difference of the nominal targets
        ``q + feedforward qd + tau / kp`` over ``control_dt``, less the ``qd`` the servo command uses anyway: the
        target then moves from each tick's to the next tick's instead of along ``qd`` held for the step (the last
        tick takes its predecessor's difference). A sample of fewer than 3 ticks gets neither.
        """
        n = sample.body_x.shape[0]
        if self.leg_compliance is None or n < 3:
            return 0.0
        assert joints is not None
        q, qd = joints
        hip = np.stack([sample.body_x, sample.body_z], axis=-1)
        torques = np.concatenate([leg_torques(hip, q[:, 3 * foot : 3 * foot + 3], self.control_dt, self.robot)
                                  for foot in (0, 1)], axis=-1)  # fmt: skip
        if self.stance_hip:
            single = np.flatnonzero(~sample.double_support & (sample.step >= 0))
            stance = sample.stance[single].astype(int)
            torso = torso_hip_torque(hip, self.control_dt, self.robot)
            torques[single, 3 * stance] = torso[single] - torques[single, 3 * (1 - stance)]
        offsets = torques * self.leg_compliance
        targets = q + self.feedforward * qd + offsets
        rates = np.diff(targets, axis=0) / self.control_dt
        rates = np.concatenate([rates, rates[-1:]], axis=0)
        return np.concatenate([offsets, rates - qd], axis=-1)

    def _evaluate_step_of(self, tick: int) -> None:
        dt = self.control_dt
        gen = self.generator
        step = gen.step_at(tick * dt + TICK_TOLERANCE)
        end = gen.start_time if step < 0 else gen.plan(step).end_time
        last = max(tick + 1, math.ceil((end - TICK_TOLERANCE) / dt))
        s = gen.sample_step(step, dt * np.arange(tick, last))
        table = np.empty((len(s.time), WIDTH))
        table[:, STEP], table[:, PHASE], table[:, DOUBLE_SUPPORT], table[:, STANCE] = (
            s.step, s.phase, s.double_support, s.stance
        )
        table[:, BODY_X], table[:, BODY_XD], table[:, ZMP], table[:, REAR], table[:, FRONT] = (
            s.body_x, s.body_xd, s.zmp, s.rear, s.front
        )
        if step < 0:
            table[:, SUPPORT_PROGRESS] = table[:, COMMANDED_SPEED] = 0.0
        else:
            command = gen.plan(step).command
            elapsed = s.phase * command.period
            table[:, SUPPORT_PROGRESS] = np.where(
                s.double_support,
                (elapsed - command.single_support) / command.double_support,
                elapsed / command.single_support,
            ).clip(0.0, 1.0)
            table[:, COMMANDED_SPEED] = gen.commanded_step(step).speed  # as given: a step change does not move it
        table[:, BODY_Z] = s.body_z
        table[:, ANKLES : ANKLES + 4 : 2], table[:, ANKLES + 1 : ANKLES + 4 : 2] = s.ankle_x, s.ankle_z
        table[:, ANKLE_RATES : ANKLE_RATES + 4 : 2], table[:, ANKLE_RATES + 1 : ANKLE_RATES + 4 : 2] = (
            s.ankle_xd, s.ankle_zd
        )
        # The step's joint targets, once, for the columns that need them (the env's ticks use tick_joints).
        need = self.com_reference == "multibody" or self.leg_compliance is not None
        joints = joint_targets(s, self.robot) if need else None
        table[:, COM_X], table[:, COM_XD] = self._com_reference(s, joints)
        table[:, SERVO_OFFSET : RATE_OFFSET + 6] = self._servo_feedforward(s, joints)
        table.setflags(write=False)
        self._table = table
        self._first = tick
