"""envs.contact and the contact part of envs.step_kernels.measure: the measured ZMP is the centre of pressure of
the contact forces that mujoco.mj_contactForce gives."""

import mujoco
import numpy as np
import pytest

from residual_gait.envs import step_kernels
from residual_gait.envs.contact import LOADED
from residual_gait.envs.residual_gait import ResidualGaitEnv


def test_sensor_cop_matches_mj_contact_force():
    """Along a walk, the measured ZMP and support extent equal those computed contact by contact."""
    env = ResidualGaitEnv(scenario="paper-50-0.6")
    env.reset(seed=0)
    wrench = np.zeros(6)
    checked = 0
    for _ in range(200):
        _, _, _, _, info = env.step(np.zeros(6))
        data = env.data
        forces = []
        for i in range(data.ncon):
            mujoco.mj_contactForce(env.model, data, i, wrench)
            forces.append((wrench[0], data.contact[i].pos[0]))
        if forces:
            f, x = np.array(forces).T
            assert env._values[step_kernels.NORMAL_FORCE] == pytest.approx(f.sum())
            assert info["zmp_measured"] == pytest.approx(f @ x / f.sum(), abs=1e-12)
            assert info["support_min"] == pytest.approx(x[f > LOADED].min(), abs=1e-12)
            assert info["support_max"] == pytest.approx(x[f > LOADED].max(), abs=1e-12)
            checked += 1
        else:
            assert np.isnan(info["zmp_measured"])
    assert checked > 150


def test_body_contact_detected():
    """A torso lying on the floor is reported as a non-foot contact; standing on the feet is not."""
    env = ResidualGaitEnv()
    env.reset(seed=0)
    assert env._values[step_kernels.BODY_CONTACT] == 0.0
    env.data.qpos[1] = 0.1  # hip 10 cm above the floor: torso and thighs hit it
    mujoco.mj_forward(env.model, env.data)
    env._measure(failed=False)
    assert env._values[step_kernels.BODY_CONTACT] == 1.0


def test_support_extent_spans_loaded_contacts():
    """Standing flat on both feet, the support extent runs from heel to toe of the soles."""
    env = ResidualGaitEnv(start="rest")
    env.reset(seed=0)
    for _ in range(20):
        _, _, _, _, info = env.step(np.zeros(6))
    robot = env.robot
    assert info["support_min"] == pytest.approx(-robot.ankle_to_heel, abs=5e-3)
    assert info["support_max"] == pytest.approx(robot.ankle_to_toe, abs=5e-3)
