"""envs.mjcf: the compiled model matches pattern.RobotParams, and the committed files are current."""

import mujoco
import numpy as np
import pytest

from residual_gait.envs import names
from residual_gait.envs.mjcf import BIPED_XML, SOLES, biped_xml, load_model, set_sole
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


def _standing_penetration(sole: str) -> float:
    """The soles' deepest penetration [m] after 2 s standing in the home pose."""
    model = load_model()
    set_sole(model, sole)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, names.HOME_KEYFRAME))
    mujoco.mj_step(model, data, nstep=2000)
    assert all(w.number == 0 for w in data.warning)
    return -float(data.contact.dist[: data.ncon].min())


def test_compliant_sole_gives_millimetres_where_the_rigid_one_gives_a_fraction():
    """The soles' impedance (SOLES) is what the contacts use: the standing robot sinks about 2 mm on the compliant
    sole, under 0.5 mm on the rigid one; "rigid" leaves the compiled model as it is."""
    rigid, compliant = _standing_penetration("rigid"), _standing_penetration("compliant")
    assert rigid < 0.5e-3
    assert 1.5e-3 < compliant < 3e-3
    model = load_model()
    before = model.geom_solimp.copy(), model.geom_priority.copy()
    set_sole(model, "rigid")
    assert np.array_equal(model.geom_solimp, before[0]) and np.array_equal(model.geom_priority, before[1])
    set_sole(model, "compliant")
    soles = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in names.FOOT_GEOMS]
    assert np.allclose(model.geom_solimp[soles], SOLES["compliant"])
    with pytest.raises(ValueError, match="sole='soft' is unknown; valid values are 'rigid', 'compliant'"):
        set_sole(model, "soft")
