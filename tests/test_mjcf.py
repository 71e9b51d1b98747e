"""envs.mjcf: the compiled model matches pattern.RobotParams, and the committed files are current."""

import mujoco
import numpy as np
import pytest

from residual_gait.envs import names
from residual_gait.envs.mjcf import BIPED_XML, biped_xml, load_model
from residual_gait.pattern.params import RobotParams

ROBOT = RobotParams()


def _body(model, name):
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)


def test_committed_biped_is_generated():
    """envs/assets/biped.xml is exactly what `python -m residual_gait.envs.mjcf` writes."""
    assert BIPED_XML.read_text() == biped_xml()


def test_masses_lengths_inertias_match_params():
    """Link masses, joint offsets and pitch inertias equal RobotParams."""
    model = load_model()
    assert model.body_mass[_body(model, names.TORSO)] == pytest.approx(ROBOT.body_mass)
    for side in names.SIDES:
        thigh, shank, foot = (_body(model, f"{side}_{part}") for part in ("thigh", "shank", "foot"))
        assert model.body_mass[[thigh, shank, foot]] == pytest.approx(
            [ROBOT.thigh_mass, ROBOT.shank_mass, ROBOT.foot_mass]
        )
        assert model.body_pos[shank][2] == pytest.approx(-ROBOT.thigh_length)
        assert model.body_pos[foot][2] == pytest.approx(-ROBOT.shank_length)
        assert model.body_inertia[thigh][1] == pytest.approx(ROBOT.thigh_inertia, rel=1e-5)
        assert model.body_inertia[shank][1] == pytest.approx(ROBOT.shank_inertia, rel=1e-5)
        assert model.body_inertia[foot][1] == pytest.approx(ROBOT.foot_inertia, rel=1e-5)
    assert np.sum(model.body_mass) == pytest.approx(ROBOT.total_mass)


def test_home_keyframe_stands_on_flat_feet():
    """In the home pose the soles rest on the floor, flat, and the robot stays up for 2 s without warnings."""
    model = load_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, names.HOME_KEYFRAME))
    mujoco.mj_forward(model, data)
    for geom in names.FOOT_GEOMS:
        gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, geom)
        bottom = data.geom_xpos[gid][2] - model.geom_size[gid][2]
        assert bottom == pytest.approx(0.0, abs=1e-6)  # keyframe angles are written to 6 decimals
    mujoco.mj_step(model, data, nstep=1000)
    assert data.qpos[1] == pytest.approx(ROBOT.hip_height, abs=0.01)
    assert all(w.number == 0 for w in data.warning)
