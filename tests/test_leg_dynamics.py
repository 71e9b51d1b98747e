"""pattern.leg_dynamics: a free leg's torques against MuJoCo's inverse dynamics, and their limits."""

import mujoco
import numpy as np
import pytest

from residual_gait.envs.mjcf import load_model
from residual_gait.pattern.kinematics import leg_fk
from residual_gait.pattern.leg_dynamics import leg_torques, torso_hip_torque
from residual_gait.pattern.multibody_zmp import multibody_zmp, second_derivative
from residual_gait.pattern.params import GRAVITY, RobotParams

ROBOT = RobotParams()
DT = 1e-4  # s: second differences of smooth trajectories, accurate to ~1e-6 relative


def _trajectory(t):
    """A smooth hip path and right-leg swing (positions, rates, accelerations) at times t."""
    hip = np.stack([0.3 * t + 0.05 * np.sin(3 * t), 0.78 + 0.02 * np.cos(5 * t)], axis=-1)
    hip_d = np.stack([0.3 + 0.15 * np.cos(3 * t), -0.1 * np.sin(5 * t)], axis=-1)
    hip_dd = np.stack([-0.45 * np.sin(3 * t), -0.5 * np.cos(5 * t)], axis=-1)
    base, amp, freq = np.array([-0.4, 0.8, -0.4]), np.array([0.5, 0.6, -0.3]), np.array([6.0, 8.0, 7.0])
    q = base + amp * np.sin(freq * t[:, None])
    qd = amp * freq * np.cos(freq * t[:, None])
    qdd = -amp * freq**2 * np.sin(freq * t[:, None])
    return hip, hip_d, hip_dd, q, qd, qdd


def test_torques_match_mujoco_inverse_dynamics():
    """On the env's model, floating and out of contact: the torques equal MuJoCo's recursive Newton-Euler at the
    right leg's joints, to 1e-4 of their scale."""
    model = load_model()
    data = mujoco.MjData(model)
    t0 = 0.37
    t = t0 + DT * np.arange(-1, 2)
    hip, hip_d, hip_dd, q, qd, qdd = _trajectory(t)
    torques = leg_torques(hip, q, DT, ROBOT)[1]
    joints = [model.joint(f"right_{j}") for j in ("hip", "knee", "ankle")]
    qacc = np.zeros(model.nv)
    data.qpos[:] = data.qvel[:] = 0.0  # planar root: x, z slides and the pitch hinge (upright)
    data.qpos[:2], data.qvel[:2], qacc[:2] = hip[1], hip_d[1], hip_dd[1]
    for i, joint in enumerate(joints):
        data.qpos[joint.qposadr[0]], data.qvel[joint.dofadr[0]], qacc[joint.dofadr[0]] = q[1, i], qd[1, i], qdd[1, i]
    mujoco.mj_forward(model, data)
    data.qacc[:] = qacc  # after mj_forward, which writes its own
    expected = np.empty(model.nv)
    mujoco.mj_rne(model, data, 1, expected)
    dofs = [joint.dofadr[0] for joint in joints]
    scale = np.abs(expected[dofs]).max()
    assert scale > 10.0  # N m: the case loads the joints
    assert torques == pytest.approx(expected[dofs], abs=1e-4 * scale)


def test_a_leg_held_still_carries_its_weight_moments():
    """Hip at rest and joints still: each torque holds the links below it against gravity's moment about the joint."""
    q = np.tile([-0.3, 0.7, -0.4], (5, 1))
    hip = np.tile([0.0, 0.8], (5, 1))
    torques = leg_torques(hip, q, 0.01, ROBOT)
    pose = leg_fk(hip[0], q[0], ROBOT)
    masses = (ROBOT.thigh_mass, ROBOT.shank_mass, ROBOT.foot_mass)
    coms = (pose.thigh_com, pose.shank_com, pose.foot_com)
    for j, point in enumerate((hip[0], pose.knee, pose.ankle)):
        held = sum(m * GRAVITY * (point[0] - c[0]) for m, c in zip(masses[j:], coms[j:]))  # -[r x (-m g z)]_y
        assert torques[:, j] == pytest.approx(np.full(5, held), abs=1e-9)


def test_the_stance_hip_that_holds_the_torso_is_the_whole_bodys_balance():
    """Newton-Euler of the whole robot: in single support the stance hip's torque that holds the torso (the torso's
    need less the swing hip's) equals the stance leg's own hip torque less the moment about the hip of the ground
    reaction, ``sum m_k (a_k + g z)`` at the multibody ZMP; with a torso CoM above the hip, to 1e-6 of its scale."""
    robot = RobotParams(torso_com_above_hip=0.1)
    t = 0.2 + DT * np.arange(5)
    hip, _, _, swing, _, _ = _trajectory(t)
    stance = np.tile([0.2, 0.5, -0.3], (5, 1)) + 0.1 * np.sin(4 * t)[:, None]
    held = torso_hip_torque(hip, DT, robot) - leg_torques(hip, swing, DT, robot)[:, 0]
    joints = np.concatenate([stance, swing], axis=1)
    zmp = multibody_zmp(t, hip, joints, robot)
    total = robot.body_mass * (second_derivative(hip, DT) + [0.0, GRAVITY])  # the torso: at the hip, not pitching
    for leg in (stance, swing):
        pose = leg_fk(hip, leg, robot)
        for mass, com in ((robot.thigh_mass, pose.thigh_com), (robot.shank_mass, pose.shank_com),
                          (robot.foot_mass, pose.foot_com)):  # fmt: skip
            total = total + mass * (second_derivative(com, DT) + [0.0, GRAVITY])
    arm = np.stack([zmp, np.zeros_like(zmp)], axis=-1) - hip
    reaction = arm[:, 1] * total[:, 0] - arm[:, 0] * total[:, 1]  # [(c - p) x F]_y
    expected = leg_torques(hip, stance, DT, robot)[:, 0] - reaction
    scale = np.abs(expected).max()
    assert scale > 10.0  # N m
    assert held == pytest.approx(expected, abs=1e-6 * scale)


def test_an_upright_torso_centred_on_the_hip_needs_no_torque():
    """The default torso has its CoM at the hip: it needs no hip torque however the hip accelerates; one above the
    hip needs ``-c m xddot``."""
    t = 0.1 + 0.01 * np.arange(20)
    hip, _, hip_dd, _, _, _ = _trajectory(t)
    assert not np.any(torso_hip_torque(hip, 0.01, ROBOT))
    robot = RobotParams(torso_com_above_hip=0.1)
    expected = -0.1 * robot.body_mass * hip_dd[5:-5, 0]
    assert torso_hip_torque(hip, 0.01, robot)[5:-5] == pytest.approx(expected, rel=2e-3, abs=1e-3)


def test_massless_legs_need_no_torque():
    """With massless legs (inertias 1e-9 kg m^2) nothing has to be moved or held."""
    t = 0.1 + 0.01 * np.arange(20)
    hip, _, _, q, _, _ = _trajectory(t)
    assert np.abs(leg_torques(hip, q, 0.01, ROBOT.with_massless_legs())).max() < 1e-6


def _servo_tracking_error(torque: bool, rate: bool, substeps: int) -> float:
    """RMS joint error [rad] of the right leg swinging along ``_trajectory``'s angles for 1 s in the env's model, the
    torso held still in the air (its root dofs given an immense armature), under the env's servo command updated
    every ``substeps`` physics steps of 1 ms: targets ``q + (kv / kp) qd`` (plus ``tau / kp`` with ``torque``) moving
    at ``qd`` within the step (with ``rate``: at the step's difference of the targets, as ``servo_feedforward``
    does)."""
    model = load_model()
    model.dof_armature[:3] = 1e9  # the planar root: x, z, pitch
    data = mujoco.MjData(model)
    data.qpos[1] = 1.5  # m: the hip height, the feet well clear of the floor
    joints = [model.joint(f"right_{j}") for j in ("hip", "knee", "ankle")]
    qadr = [j.qposadr[0] for j in joints]
    kp, kv = model.actuator_gainprm[:3, 0], -model.actuator_biasprm[:3, 2]
    dt = model.opt.timestep * substeps
    ticks = round(1.0 / dt)
    t = dt * np.arange(ticks + 1)
    _, _, _, q, qd, _ = _trajectory(t)
    hip = np.tile([0.0, 1.5], (ticks + 1, 1))
    torques = leg_torques(hip, q, dt, ROBOT) if torque else np.zeros_like(q)
    targets = q + kv / kp * qd + torques / kp
    data.qpos[qadr], data.qvel[[j.dofadr[0] for j in joints]] = q[0], qd[0]
    errors = []
    for k in range(ticks):
        data.act[:3] = targets[k]
        data.ctrl[:3] = (targets[k + 1] - targets[k]) / dt if rate else qd[k]
        mujoco.mj_step(model, data, substeps)
        errors.append(data.qpos[qadr] - q[k + 1])
    return float(np.sqrt(np.mean(np.square(errors))))


def test_the_feedforward_makes_the_servos_track_a_free_swing():
    """A free leg on the env's servos lags its plan: by about tau / kp, and at 100 Hz also by the target's rate held
    for the control step while the plan curves. Updated every 1 ms, the torques remove most of the lag; at the env's
    100 Hz each part alone removes less than half, and both together most of it."""
    fine = _servo_tracking_error(False, False, 1)
    assert fine > 2e-3  # rad: the plain servos lag measurably
    assert _servo_tracking_error(True, False, 1) < 0.2 * fine
    plain = _servo_tracking_error(False, False, 10)
    assert plain > fine
    assert 0.3 * plain < _servo_tracking_error(True, False, 10) < 0.7 * plain
    assert 0.3 * plain < _servo_tracking_error(False, True, 10) < 0.7 * plain
    assert _servo_tracking_error(True, True, 10) < 0.15 * plain
