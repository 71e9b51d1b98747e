"""envs.stabilizer: the ZMP stabilizer on the measured contact forces, and its place in the env."""

import numpy as np
import pytest

from residual_gait.envs import stabilizer as stab
from residual_gait.envs import step_kernels
from residual_gait.envs.residual_gait import ResidualGaitEnv
from residual_gait.envs.stabilizer import GAINS_FILE, StabilizerGains, committed_gains
from residual_gait.pattern.plan_correction import CORRECTIONS
from residual_gait.training.tune_stabilizer import standing_cop_errors


def test_quiet_standing_cop_error_falls_with_the_stabilizer():
    """Standing in the home pose, each foot's CoP sits about 6 cm ahead of the plan (the legs' CoM); with the
    stabilizer on (the plain plan's committed gains), each foot's CoP error is at most half of that."""
    off = standing_cop_errors("none")
    on = standing_cop_errors("kajita")
    rms_off, rms_on = np.sqrt(np.mean(off**2)), np.sqrt(np.mean(on**2))
    assert rms_off > 0.04
    assert rms_on < 0.5 * rms_off


def test_off_by_default_and_then_inert():
    """The default env has no stabilizer: its corrections stay exactly 0 and info has no stabilizer keys."""
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    assert env.stabilizer == "none"
    env.reset(seed=0)
    for _ in range(50):
        _, _, _, _, info = env.step(np.zeros(6))
    assert not env._stabilizer_state.any()
    assert "foot_cop" not in info


def test_walking_distribution_and_corrections():
    """While walking: in single support the swing foot's desired force is 0 and the stance foot's is the measured
    total; in double support the desired forces add up to the total; the corrections stay within their clips."""
    env = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita", plan_correction="multibody")
    env.reset(seed=0)
    gains = env.stabilizer_gains
    seen = set()
    for _ in range(250):
        _, _, terminated, _, info = env.step(np.zeros(6))
        assert not terminated
        force, desired = np.array(info["foot_force"]), np.array(info["foot_force_desired"])
        assert desired.sum() == pytest.approx(force.sum())
        if info["support_phase"] == "single":
            stance = int(env._row[3])
            assert desired[1 - stance] == 0.0
        seen.add(info["support_phase"])
        assert np.all(np.abs(info["ankle_correction"]) <= gains.max_ankle_correction)
        assert abs(info["height_correction"]) <= gains.max_height_correction
    assert seen == {"single", "double"}
    assert np.isfinite(info["stabilizer_zmp_command"])


def test_committed_gains_load_for_every_nominal():
    """The committed file has a valid gain set, with units, for each plan correction."""
    text = GAINS_FILE.read_text()
    for correction in CORRECTIONS:
        assert isinstance(committed_gains(correction), StabilizerGains)
        assert f"{correction}:" in text
    assert "unit: N m s/rad" in text


def test_gain_overrides_and_bad_input():
    """Gains override by name; unknown names, out-of-range values and unknown stabilizers are ValueErrors that name
    the parameter, raised at construction."""
    env = ResidualGaitEnv(stabilizer="kajita", stabilizer_gains={"dcm_gain": 3.0})
    assert env.stabilizer_gains.dcm_gain == 3.0
    assert env._stabilizer_params[stab.DCM_GAIN] == 3.0
    with pytest.raises(ValueError, match="stabilizer_gains.*dcm_gian"):
        ResidualGaitEnv(stabilizer="kajita", stabilizer_gains={"dcm_gian": 3.0})
    with pytest.raises(ValueError, match="foot_damping"):
        ResidualGaitEnv(stabilizer="kajita", stabilizer_gains={"foot_damping": -1.0})
    with pytest.raises(ValueError, match="stabilizer"):
        ResidualGaitEnv(stabilizer="hrpsys")
    with pytest.raises(ValueError, match="stabilizer_gains"):
        ResidualGaitEnv(stabilizer_gains={"dcm_gain": 3.0})


def test_residual_acts_on_top_of_the_stabilized_targets():
    """With the stabilizer on, a joint residual adds exactly scale * action to the stabilized servo targets."""
    env = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita")
    env.reset(seed=0)
    for _ in range(30):
        env.step(np.zeros(6))
    state = env._state.copy(), env._stabilizer_state.copy()
    action = np.full(6, 0.5)
    targets = []
    for a in (np.zeros(6), action):
        act, ctrl = np.zeros(6), np.zeros(6)
        step_kernels.command_servos(a, env._row, env._joints, env._params, state[0].copy(), state[1], act, ctrl)
        targets.append(act)
    np.testing.assert_allclose(targets[1] - targets[0], env.residual_scale * action, atol=1e-12)
    assert state[1][stab.ANKLE_PITCH : stab.ANKLE_PITCH + 2].any()


# ------------------------------------------------------------------ touchdown adaptation
def _adaptation_params() -> np.ndarray:
    return stab.stabilizer_params(None, 3.5, 0.01, 0.1, 0.15, touchdown_adaptation=True, ankle_height=0.12)


def _row(double_support: bool, progress: float, right_z: float, left_z: float) -> np.ndarray:
    """A nominal row of step 1, the right foot the stance one, with these planned ankle heights [m]."""
    from residual_gait.envs import nominal as nom

    row = np.zeros(nom.WIDTH)
    row[nom.STEP], row[nom.STANCE] = 1.0, 0.0
    row[nom.DOUBLE_SUPPORT], row[nom.SUPPORT_PROGRESS] = double_support, progress
    row[nom.ANKLES + 1], row[nom.ANKLES + 3] = right_z, left_z
    return row


def test_an_early_touchdown_takes_the_ground_where_the_foot_touched():
    """A swing foot loaded in the second half of its swing has landed: its ground estimate and offset become the
    height where its sole touches, relative to the stance sole's, and the rest of the plan's swing lands there; the
    hip's offset moves toward the loaded feet's ground."""
    params, state = _adaptation_params(), np.zeros(stab.N_STATE)
    forces = np.array([700.0, 200.0])
    contact = (-0.62, -0.60)  # the left sole touches 2 cm above the right one
    targets = []
    for progress, planned in ((0.8, 0.03), (0.9, 0.01), (1.0, 0.0)):
        stab.adapt_to_ground(_row(False, progress, 0.1, 0.1 + planned), forces, contact, params, state)
        targets.append(planned + state[stab.GROUND + 1])
        assert state[stab.GROUND + 1] == pytest.approx(0.02)
    np.testing.assert_allclose(targets, [0.05, 0.03, 0.02], atol=1e-12)
    assert state[stab.LANDED + 1] == 1.0 and state[stab.GROUND] == 0.0
    assert 0.0 < state[stab.GROUND_BODY] < 0.02 * 200.0 / 900.0


def test_a_late_landing_foot_searches_down_and_stops_at_load():
    """In double support a landing foot without load lowers its target at TOUCHDOWN_SEARCH_RATE, at most
    TOUCHDOWN_SEARCH_DEPTH below the stance foot's ground, and keeps the height its joints measure once loaded."""
    params, state = _adaptation_params(), np.zeros(stab.N_STATE)
    row = _row(True, 0.2, 0.1, 0.1)
    stab.adapt_to_ground(row, np.array([800.0, 0.0]), (-0.5, -0.5), params, state)
    assert state[stab.GROUND + 1] == pytest.approx(-stab.TOUCHDOWN_SEARCH_RATE * 0.01)
    for _ in range(100):
        stab.adapt_to_ground(row, np.array([800.0, 0.0]), (-0.5, -0.5), params, state)
    assert state[stab.GROUND + 1] == pytest.approx(-stab.TOUCHDOWN_SEARCH_DEPTH)
    stab.adapt_to_ground(row, np.array([600.0, 200.0]), (-0.5, -0.53), params, state)
    assert state[stab.LANDED + 1] == 1.0
    assert state[stab.GROUND + 1] == pytest.approx(-0.03)


def test_a_swing_foot_aims_at_its_stance_foots_ground():
    """From lift-off (progress < LIFTOFF_PROGRESS) to LANDING_PROGRESS the swing foot's offset moves monotonically from
    its lift-off ground to the stance foot's, and stays there."""
    params, state = _adaptation_params(), np.zeros(stab.N_STATE)
    state[stab.GROUND] = 0.02
    state[stab.LANDED] = 1.0
    offsets = []
    for progress in np.linspace(0.0, 0.7, 15):
        stab.adapt_to_ground(_row(False, progress, 0.1, 0.15), np.array([800.0, 0.0]), (-0.5, -0.4), params, state)
        offsets.append(state[stab.GROUND + 1])
    assert offsets[0] == 0.0 and np.all(np.diff(offsets) >= 0.0)
    assert offsets[-1] == pytest.approx(0.02) and state[stab.LANDED + 1] == 0.0


@pytest.mark.parametrize("height", [0.02, -0.02])
def test_touchdown_adaptation_finds_an_unknown_step(height):
    """Walking onto a step of +-2 cm that the plan does not know, with the stabilizer: on the flat floor before it a
    landed foot's ground estimate stays within 4 mm of 0; once both feet stand on the step, their estimates are 2 cm
    above (or below) the last one before it, to a quarter of the step (measured: 1.5-1.8 mm up and down, the rear
    foot's roll at the landing and a drift of under 1 mm per step after it), and the hip's offset is theirs to
    2 mm."""
    kwargs = dict(scenario=[(0.4, 0.6, 0.1)] * 8, stabilizer="kajita", plan_correction="multibody",
                  ground_step=height, touchdown_adaptation=True, reset_noise_scale=0.0)  # fmt: skip
    env = ResidualGaitEnv(**kwargs)

    def between_footholds(start: float) -> bool:
        """The step lies 1-2 m ahead, where no sole straddles its edge (soles reach 0.15 m from the ankle)."""
        return 1.0 < start < 2.0 and 0.15 < start % 0.4 < 0.25

    seed = next(s for s in range(100) if env.reset(seed=s) and between_footholds(env.ground.start))
    env.reset(seed=seed)
    before, info, terminated, truncated = [], {}, False, False
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(np.zeros(6))
        right_x, left_x = env.data.site("right_ankle").xpos[0], env.data.site("left_ankle").xpos[0]
        landed = env._stabilizer_state[stab.LANDED : stab.LANDED + 2] != 0.0
        if max(right_x, left_x) + 0.2 < env.ground.start:
            before += list(np.array(info["ground_estimate"])[landed])
    assert not terminated and len(before) > 100
    np.testing.assert_allclose(before, 0.0, atol=0.004)
    np.testing.assert_allclose(np.array(info["ground_estimate"]) - before[-1], height, atol=0.25 * abs(height))
    assert info["ground_body"] == pytest.approx(np.mean(info["ground_estimate"]), abs=0.002)


def test_leg_kinematics_place_each_soles_lowest_point_as_mujoco_does():
    """Over a walk, the ankle heights and foot pitches from the torso pitch and joints give each sole's lowest corner
    (``contact_height`` of an unloaded foot) where MuJoCo's sole box has it, relative to the hip, to 0.5 mm (the box's
    thickness and rounding)."""
    from residual_gait.envs.layout import JOINT0, ROOT_PITCH

    env = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita", touchdown_adaptation=True)
    env.reset(seed=0)
    m, d, a = env.model, env.data, env._addresses
    errors = []
    for _ in range(150):
        env.step(np.zeros(6))
        j0 = a[JOINT0]
        legs = stab.leg_kinematics(d.qpos[a[ROOT_PITCH]], d.qpos[j0 : j0 + 6].copy(), env.robot.thigh_length,
                                   env.robot.shank_length)  # fmt: skip
        for foot, name in enumerate(("right_sole", "left_sole")):
            geom = m.geom(name).id
            corners = [d.geom_xpos[geom] + d.geom_xmat[geom].reshape(3, 3) @ ((2 * np.array(c) - 1) * m.geom_size[geom])
                       for c in np.ndindex(2, 2, 2)]  # fmt: skip
            lowest = min(c[2] for c in corners) - d.site("hip").xpos[2]
            errors.append(stab.contact_height(legs[foot], legs[2 + foot], np.nan, env._stabilizer_params) - lowest)
    assert np.max(np.abs(errors)) < 5e-4


def test_a_loaded_foot_touches_its_ground_under_its_centre_of_pressure():
    """A flat foot touches at its sole whatever its centre of pressure; a foot pitched toe down by 0.2 rad with its
    centre of pressure at the toe touches at the toe, ``ankle_to_toe * sin(0.2)`` below a flat sole; the offset is
    clipped to the sole."""
    params = _adaptation_params()
    assert stab.contact_height(-0.5, 0.0, 0.05, params) == pytest.approx(-0.62)
    toe = 0.15 * np.cos(0.2) - 0.12 * np.sin(0.2)  # the toe's x ahead of the ankle
    pitched = stab.contact_height(-0.5, 0.2, toe, params)
    assert pitched == pytest.approx(-0.5 - 0.12 * np.cos(0.2) - 0.15 * np.sin(0.2))
    assert stab.contact_height(-0.5, 0.2, 1.0, params) == pytest.approx(pitched)
    assert stab.contact_height(-0.5, 0.2, np.nan, params) == pytest.approx(pitched)


def test_touchdown_adaptation_is_off_by_default_and_checked():
    """Without it the adaptation's state stays 0 and info has no ground keys; a non-bool value is a ValueError that
    names it."""
    env = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita")
    env.reset(seed=0)
    for _ in range(100):
        _, _, _, _, info = env.step(np.zeros(6))
    assert not env._stabilizer_state[stab.GROUND : stab.N_STATE].any()
    assert "ground_estimate" not in info
    with pytest.raises(ValueError, match="touchdown_adaptation"):
        ResidualGaitEnv(touchdown_adaptation="yes")
