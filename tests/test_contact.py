"""envs.contact: the measured ZMP equals the centre of pressure from mujoco.mj_contactForce."""

import mujoco
import numpy as np
import pytest

from envs.residual_gait import ResidualGaitEnv


def test_sensor_cop_matches_mj_contact_force():
    """Along a walk, the sensor-based CoP equals sum f_n x / sum f_n computed contact by contact."""
    env = ResidualGaitEnv(scenario="paper-50-0.6")
    env.reset(seed=0)
    wrench = np.zeros(6)
    checked = 0
    for _ in range(200):
        env.step(np.zeros(6))
        data = env.data
        forces = []
        for i in range(data.ncon):
            mujoco.mj_contactForce(env.model, data, i, wrench)
            forces.append((wrench[0], data.contact[i].pos[0]))
        reading = env._sensor.read(data.sensordata.tolist())
        if forces:
            f, x = np.array(forces).T
            assert reading.normal_force == pytest.approx(f.sum())
            assert reading.zmp_x == pytest.approx(f @ x / f.sum(), abs=1e-12)
            checked += 1
        else:
            assert np.isnan(reading.zmp_x)
    assert checked > 150


def test_body_contact_detected():
    """A torso lying on the floor is reported as a non-foot contact."""
    env = ResidualGaitEnv()
    env.reset(seed=0)
    env.data.qpos[1] = 0.1  # hip 10 cm above the floor: torso and thighs hit it
    mujoco.mj_forward(env.model, env.data)
    assert env._sensor.read(env.data.sensordata.tolist()).other_contact


def test_support_extent_spans_loaded_contacts():
    """Standing flat on both feet, the support extent runs from heel to toe of the soles."""
    env = ResidualGaitEnv(start="rest")
    env.reset(seed=0)
    for _ in range(20):
        env.step(np.zeros(6))
    reading = env._sensor.read(env.data.sensordata.tolist())
    robot = env.robot
    assert reading.support_min == pytest.approx(-robot.ankle_to_heel, abs=5e-3)
    assert reading.support_max == pytest.approx(robot.ankle_to_toe, abs=5e-3)
