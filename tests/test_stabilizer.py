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
