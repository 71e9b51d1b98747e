"""envs.residual_gait: Gymnasium/SB3 conventions, determinism, rewards, validation, physics honesty."""

import pickle
import re
from dataclasses import asdict
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from residual_gait import envs
from residual_gait.envs import layout, names, nominal, step_kernels
from residual_gait.envs.residual_gait import (
    OBS_LAYOUT,
    OBS_SIZE,
    OBS_SLICES,
    REWARD_TERMS,
    TERMINATION_REASONS,
    ResidualGaitEnv,
)
from residual_gait.pattern.errors import UnreachableError
from residual_gait.pattern.kinematics import leg_ik_point
from residual_gait.pattern.models import MODEL_NAMES, make_model
from residual_gait.pattern.multibody_zmp import standing_hip_offset
from residual_gait.pattern.params import StepCommand


def _rollout(env, seed, n=60, action_seed=0):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    out = [obs]
    for _ in range(n):
        obs, reward, term, trunc, _ = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        out.append(np.append(obs, reward))
        if term or trunc:
            break
    return out


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_gymnasium_and_sb3_checkers(model):
    """Both libraries' env checkers pass for every planner model."""
    env = ResidualGaitEnv(model=model)
    gym_check_env(env, skip_render_check=True)
    sb3_check_env(ResidualGaitEnv(model=model), warn=True)


def test_registered_ids():
    """The env is registered with a TimeLimit, under both import styles."""
    env = gym.make(envs.ENV_ID)
    assert env.spec.max_episode_steps == envs.MAX_EPISODE_STEPS
    assert isinstance(gym.make("residual_gait.envs:ResidualGait-v0").unwrapped, ResidualGaitEnv)


@pytest.mark.float_paths
def test_v1_is_registered_with_the_shipped_defaults_and_v0_is_unchanged():
    """ResidualGait-v1 builds the class with envs.V1_DEFAULTS (overridable); ResidualGait-v0 with the class's own
    defaults, and v0 steps exactly as a directly built default env."""
    v1 = gym.make(envs.ENV_ID_V1)
    assert v1.spec.max_episode_steps == envs.MAX_EPISODE_STEPS
    assert envs.V1_DEFAULTS.items() <= v1.spec.kwargs.items()
    inner = v1.unwrapped
    d = envs.V1_DEFAULTS
    assert (inner.plan_correction, inner.stabilizer, inner.action_mode, inner.action_filter,
            inner.reward_parameters["zmp_sigma"]) == (
        d["plan_correction"],
        d["stabilizer"],
        d["action_mode"],
        d["action_filter"],
        d["zmp_sigma"],
    )
    assert gym.make(envs.ENV_ID_V1, stabilizer="none").unwrapped.stabilizer == "none"
    v0 = gym.make(envs.ENV_ID).unwrapped
    assert v0.plan_correction == "none" and v0.stabilizer == "none" and v0.action_mode == "joint"
    a = _rollout(v0, seed=5, n=30)
    b = _rollout(ResidualGaitEnv(), seed=5, n=30)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)


def test_v2_pins_the_stepper_gains_it_was_trained_on():
    """ResidualGait-v2's stepper keeps the gains of its training whatever the committed (comparator's) gains become;
    without a stepper the pinned gains must be dropped too, and the error says so."""
    from dataclasses import replace

    from residual_gait.envs.stepping import SteppingGains, committed_gains

    v2 = gym.make(envs.ENV_ID_V2).unwrapped
    trained_on = SteppingGains(ankle_share=1.0, dcm_deadband=0.02, offset_weight=2.0, timing_weight=5.0,
                               replan_fraction=0.0, max_backward_step=0.0)  # fmt: skip
    assert v2.stepping_gains == trained_on and v2.stepping_gains != committed_gains("multibody")
    # An explicit stepping_gains replaces the pin: the gains it omits are the committed ones.
    partial = gym.make(envs.ENV_ID_V2, stepping_gains={"dcm_deadband": 0.03}).unwrapped.stepping_gains
    assert partial == replace(committed_gains("multibody"), dcm_deadband=0.03)
    with pytest.raises(ValueError, match="stepping_gains=None"):
        gym.make(envs.ENV_ID_V2, stepping="none")
    assert gym.make(envs.ENV_ID_V2, stepping="none", stepping_gains=None).unwrapped.stepping_gains is None


@pytest.mark.parametrize("pinned", ["V2_STEPPING_GAINS", "V3_STEPPING_GAINS", "V5_STEPPING_GAINS", "V6_STEPPING_GAINS"])
def test_pinned_stepper_gains_name_every_gain(pinned):
    """A pinned gain set names every stepper gain, so that no committed value (``stepping.yaml``) leaks into an id:
    the comparator's ``refused_replan_fraction`` 0.25 once reached v2-v5 through the gains their pins left out."""
    from dataclasses import fields

    from residual_gait.envs.stepping import SteppingGains

    assert set(getattr(envs, pinned)) == {f.name for f in fields(SteppingGains)}


def test_v3_is_v2_on_the_retuned_stepper():
    """ResidualGait-v3 is v2's settings with its own pinned gains (written out here by value), steps behind the
    stance ankle on; spaces as v2's."""
    from residual_gait.envs.stepping import SteppingGains

    v2, v3 = gym.make(envs.ENV_ID_V2).unwrapped, gym.make(envs.ENV_ID_V3).unwrapped
    trained_on = SteppingGains(ankle_share=0.5, dcm_deadband=0.02, offset_weight=0.25, timing_weight=5.0,
                               replan_fraction=0.0, max_backward_step=0.3)  # fmt: skip
    assert v3.stepping_gains == trained_on
    assert {k: v for k, v in envs.V3_DEFAULTS.items() if k != "stepping_gains"} == {
        k: v for k, v in envs.V2_DEFAULTS.items() if k != "stepping_gains"}
    assert v3.observation_space == v2.observation_space and v3.action_space == v2.action_space


def test_v4_is_v3_with_the_gated_step_residual():
    """ResidualGait-v4 is v3's settings with step_residual_gate 0.04 m; spaces as v3's."""
    v3, v4 = gym.make(envs.ENV_ID_V3).unwrapped, gym.make(envs.ENV_ID_V4).unwrapped
    assert v4.step_residual_gate == 0.04 and v3.step_residual_gate == 0.0
    assert envs.V4_DEFAULTS == {**envs.V3_DEFAULTS, "step_residual_gate": 0.04}
    assert v4.stepping_gains == v3.stepping_gains
    assert v4.observation_space == v3.observation_space and v4.action_space == v3.action_space


def test_v5_is_v4_on_the_debiased_stepper():
    """ResidualGait-v5 is v4's settings with the stepper's DCM bias estimate (1 s): v4's gains otherwise, v4's
    spaces."""
    from residual_gait.envs.stepping import SteppingGains

    v4, v5 = gym.make(envs.ENV_ID_V4).unwrapped, gym.make(envs.ENV_ID_V5).unwrapped
    assert v5.stepping_gains == SteppingGains(**{**asdict(v4.stepping_gains), "dcm_bias_time": 1.0})
    assert v4.stepping_gains.dcm_bias_time == 0.0 and v5.step_residual_gate == v4.step_residual_gate
    assert envs.V5_DEFAULTS == {**envs.V4_DEFAULTS, "stepping_gains": envs.V5_STEPPING_GAINS}
    assert v5.observation_space == v4.observation_space and v5.action_space == v4.action_space


def test_v6_is_the_backward_share_experiments_env():
    """ResidualGait-v6 with its config's keywords is the env the backward-share experiment trained on
    (``ResidualGait-v4`` with the task gate and the stepper gains written out), keyword for keyword; v4's spaces."""
    from residual_gait.training.config import load_config

    def resolved(config_name: str) -> dict:
        config = load_config(Path(__file__).parents[1] / "training/configs" / config_name)
        return {**gym.spec(config["env_id"]).kwargs, **config["env_kwargs"]}

    assert resolved("ppo_residual_v6.yaml") == resolved("experiments/v4_backward_share.yaml")
    v4, v6 = gym.make(envs.ENV_ID_V4).unwrapped, gym.make(envs.ENV_ID_V6).unwrapped
    assert v6.task_residual_gate == 0.03 and v4.task_residual_gate == 0.0
    assert (v6.stepping_gains.backward_offset_share, v4.stepping_gains.backward_offset_share) == (0.25, 1.0)
    assert v6.observation_space == v4.observation_space and v6.action_space == v4.action_space


@pytest.mark.float_paths
def test_same_seed_same_rollout_different_seed_differs():
    """Two envs with one seed roll out identically; another seed gives another random walk."""
    a = _rollout(ResidualGaitEnv(), seed=3)
    b = _rollout(ResidualGaitEnv(), seed=3)
    c = _rollout(ResidualGaitEnv(), seed=4)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


@pytest.mark.float_paths
def test_reset_with_seed_restores_mujoco_state():
    """reset(seed) twice gives the same MuJoCo state."""
    env = ResidualGaitEnv()
    env.reset(seed=11)
    first = (env.data.qpos.copy(), env.data.qvel.copy(), env.data.act.copy())
    for _ in range(20):
        env.step(env.action_space.sample())
    env.reset(seed=11)
    for before, after in zip(first, (env.data.qpos, env.data.qvel, env.data.act)):
        np.testing.assert_array_equal(before, after)


@pytest.mark.float_paths
def test_pickle_round_trip():
    """A pickled env continues exactly like the original."""
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    env.reset(seed=0)
    for _ in range(10):
        env.step(np.zeros(6))
    clone = pickle.loads(pickle.dumps(env))
    action = np.full(6, 0.3)
    np.testing.assert_array_equal(env.step(action)[0], clone.step(action)[0])


@pytest.mark.float_paths
def test_reward_is_sum_of_terms():
    """The reward equals the sum of the reward_<name> terms in info, and a surviving step earns > 0.

    Exact on every CPU: the kernel adds the terms in the same order as this sum.
    """
    env = ResidualGaitEnv()
    env.reset(seed=1)
    for _ in range(50):
        _, reward, term, _, info = env.step(env.action_space.sample())
        assert reward == sum(info[f"reward_{name}"] for name in REWARD_TERMS)
        if not term:
            assert reward > 0
        else:
            break


def test_dcm_term_scores_the_true_dcm_against_the_plan():
    """dcm = w exp(-(e / sigma)^2) with e = info["dcm_error"], the whole-body CoM's DCM (MuJoCo's, c + c_dot / omega)
    minus the plan's at the env's row; the reward stays the sum of its terms. Without a stabilizer or stepper there
    is no error in info and a weight is refused."""
    env = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", action_mode="task", dcm_weight=0.7,
                          dcm_sigma=0.03)  # fmt: skip
    env.reset(seed=0)
    omega = make_model("proposed", env.robot).time_constant
    root = mujoco.mj_name2id(env.model, mujoco.mjtObj.mjOBJ_BODY, names.TORSO)
    errors = []
    for _ in range(120):
        _, reward, terminated, _, info = env.step(np.full(6, 0.2))
        assert not terminated
        assert reward == sum(info[f"reward_{name}"] for name in REWARD_TERMS)
        mujoco.mj_subtreeVel(env.model, env.data)
        xi = env.data.subtree_com[root, 0] + env.data.subtree_linvel[root, 0] / omega
        row = env.unwrapped._row
        expected = xi - (row[nominal.COM_X] + row[nominal.COM_XD] / omega)
        assert info["dcm_error"] == pytest.approx(expected, abs=1e-9)  # m; the CoM sensors read the same subtree
        assert info["reward_dcm"] == pytest.approx(0.7 * np.exp(-((expected / 0.03) ** 2)), rel=1e-9, abs=1e-12)
        errors.append(expected)
    assert 0.002 < np.ptp(errors) < 0.1  # the DCM moves about the plan's, by mm to cm
    plain = ResidualGaitEnv()
    plain.reset(seed=0)
    _, _, _, _, info = plain.step(np.zeros(6))
    assert "dcm_error" not in info and info["reward_dcm"] == 0.0
    with pytest.raises(ValueError, match="dcm_weight=0.5 needs the plan's CoM reference"):
        ResidualGaitEnv(dcm_weight=0.5)
    with pytest.raises(ValueError, match="dcm_sigma"):
        ResidualGaitEnv(stabilizer="kajita", dcm_weight=0.5, dcm_sigma=0.0)


def test_returned_arrays_are_not_views():
    """Observations never alias the env's buffers: editing one changes nothing else."""
    env = ResidualGaitEnv()
    obs0, _ = env.reset(seed=0)
    obs1, *_ = env.step(np.zeros(6))
    assert not np.shares_memory(obs0, obs1)
    assert obs1.shape == (OBS_SIZE,) and obs1.dtype == np.float32
    kept = obs1.copy()
    obs1[:] = 123.0
    obs2, *_ = env.step(np.zeros(6))
    assert not np.shares_memory(obs1, obs2)
    assert not np.array_equal(obs2, obs1)
    assert not np.array_equal(kept, obs1)


def test_random_actions_no_warnings_or_nan():
    """Random-action episodes end by falls or completion, never by divergence, and stay finite."""
    env = gym.make(envs.ENV_ID)
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        for _ in range(400):
            obs, reward, term, trunc, info = env.step(env.action_space.sample())
            assert np.all(np.isfinite(obs)) and np.isfinite(reward)
            assert info["termination_reason"] in TERMINATION_REASONS
            assert info["termination_reason"] not in ("mujoco_warning", "non_finite_state"), info
            if term or trunc:
                break


def test_zero_action_completes_paper_walk():
    """At zero action the proposed gait completes paper-40-0.8 in physics; ZMP is measured from contacts."""
    env = gym.make(envs.ENV_ID, scenario="paper-40-0.8", reset_noise_scale=0.0)
    env.reset(seed=0)
    errors = []
    while True:
        _, _, term, trunc, info = env.step(np.zeros(6))
        if np.isfinite(info["zmp_error"]):
            errors.append(info["zmp_error"])
        if term or trunc:
            break
    assert trunc and not term and info["walk_complete"]
    assert np.std(errors) > 1e-3  # measured, not copied from the plan


def test_observation_layout_matches_docstring():
    """The docstring's observation table lists exactly OBS_LAYOUT's blocks at their indices."""
    rows = re.findall(r"^\s*\| (\d+)(?:-(\d+))? \| (\w+) \|", ResidualGaitEnv.__doc__, flags=re.M)
    documented = {name: (int(lo), int(hi or lo)) for lo, hi, name in rows}
    assert list(documented) == [name for name, _ in OBS_LAYOUT]
    for name, sl in OBS_SLICES.items():
        assert documented[name] == (sl.start, sl.stop - 1), name
    assert f"({OBS_SIZE},)" in ResidualGaitEnv.__doc__


@pytest.mark.float_paths
def test_observation_contents():
    """Blocks hold what they say: nominal targets, phase on the unit circle, the previous action."""
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    env.reset(seed=0)
    action = np.linspace(-1, 1, 6)
    obs, *_ = env.step(action)
    o = OBS_SLICES
    assert obs[o["phase_cos"]][0] ** 2 + obs[o["phase_sin"]][0] ** 2 == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(obs[o["previous_action"]], action, atol=1e-6)
    np.testing.assert_allclose(obs[o["joint_error"]], obs[o["joint_pos"]] - obs[o["nominal_pos"]], atol=1e-5)
    np.testing.assert_allclose(obs[o["next_step"]], [0.4, 0.8, 0.1], atol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"model": "two_mass"}, "model"),
        ({"scenario": "paper-90-0.1"}, "scenario"),
        ({"scenario": [(0.9, 0.8, 0.1)]}, "scenario"),
        ({"scenario": []}, "scenario"),
        ({"start": "jumping"}, "start"),
        ({"action_mode": "cartesian"}, "action_mode"),
        ({"task_residual_scale": 0.5}, "task_residual_scale"),
        ({"action_filter": 1.0}, "action_filter"),
        ({"residual_scale": -0.1}, "residual_scale"),
        ({"frame_skip": 0}, "frame_skip"),
        ({"zmp_sigma": 0.0}, "zmp_sigma"),
        ({"tracking_joint_sigma": -1.0}, "tracking_joint_sigma"),
        ({"tracking_body_sigma": 0.0}, "tracking_body_sigma"),
        ({"pitch_sigma": 0.0}, "pitch_sigma"),
        ({"zmp_weight": -1.0}, "zmp_weight"),
        ({"tracking_weight": -1.0}, "tracking_weight"),
        ({"pitch_weight": -1.0}, "pitch_weight"),
        ({"action_weight": -1.0}, "action_weight"),
        ({"smoothness_weight": -1.0}, "smoothness_weight"),
        ({"alive_weight": 0.01}, "alive_weight"),
        ({"step_weight": 1.0}, "alive_weight"),  # alive 0.5 must exceed action + smoothness + step
        ({"step_weight": -1.0}, "step_weight"),
        ({"reset_noise_scale": -0.1}, "reset_noise_scale"),
        ({"rest_duration": -1.0}, "rest_duration"),
        ({"render_mode": "ascii"}, "render_mode"),
        ({"width": 0}, "width"),
        ({"height": 0}, "height"),
        ({"push_impulse": (10.0, 5.0)}, "push_impulse"),
        ({"push_impulse": (-1.0, 5.0)}, "push_impulse"),
        ({"push_impulse": 5.0}, "push_impulse"),
        ({"push_probability": 1.5}, "push_probability"),
        ({"push_duration": 0.0}, "push_duration"),
        ({"scenario": [(0.6, 0.3, 0.1)] * 3, "plan_correction": "multibody"}, "step 0 .length 0.6 m, T_ss 0.3 s"),
        ({"scenario": [(0.4, 0.5, 0.1)] * 3 + [(0.8, 0.5, 0.1)] * 2}, "step 3 .length 0.8 m"),
        ({"scenario": [(1.1, 0.5, 0.1)] * 3}, "length"),
        ({"servo_feedforward": "yes"}, "servo_feedforward"),
        ({"zmp_tick_mean": "yes"}, "zmp_tick_mean"),
    ],
)
def test_invalid_kwargs_name_themselves(kwargs, name):
    """Every invalid keyword argument raises ValueError naming it, before any simulation."""
    with pytest.raises(ValueError, match=name):
        ResidualGaitEnv(**kwargs)


def test_bad_action_shape():
    """An action of the wrong shape or with NaN raises a clear ValueError."""
    env = ResidualGaitEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(5))
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(6, np.nan))


def test_rest_start_and_domain_randomization():
    """A rest start stands in the plan's first pose; domain randomisation changes the physics per reset."""
    env = ResidualGaitEnv(start="rest", domain_randomization=True)
    env.reset(seed=0)
    assert env.data.qvel[0] == 0.0
    masses = env.model.body_mass.copy()
    env.reset(seed=1)
    assert not np.array_equal(masses, env.model.body_mass)
    info = {}
    for _ in range(20):
        _, _, term, _, info = env.step(np.zeros(6))
        assert not term
    assert info["step_index"] == -1  # still standing during rest_duration


def test_randomised_masses_leave_the_com_sensors_true():
    """Under domain randomisation the CoM sensors read the mass-weighted mean of the randomised bodies (and its
    rate), not that mass moment over the nominal total mass, which drifts from it with the distance walked."""
    env = ResidualGaitEnv(domain_randomization=True, scenario=[StepCommand(0.3, 0.9, 0.1)] * 4)
    env.reset(seed=7)
    model, data = env.model, env.data
    robot = model.body_rootid == model.body_rootid[env._torso]
    mass = model.body_mass[robot]
    assert abs(mass.sum() / model.body_mass.sum() - 1.0) < 1e-12  # the floor has no mass
    assert abs(mass.sum() / env._nominal_physics["body_mass"][robot].sum() - 1.0) > 0.01  # this draw moved it
    position = model.sensor(names.COM_POSITION_SENSOR).adr[0]
    for _ in range(300):  # 3 s, about 1 m walked: the unfixed sensors read about 4 cm off by then
        env.step(np.zeros(6))
    expected = mass @ data.xipos[robot, 0] / mass.sum()
    assert data.sensordata[position] == pytest.approx(expected, abs=1e-9)  # 1 nm on metres walked


def _standing_zmp_error_rms(env_id: str) -> float:
    """RMS [m] of the measured minus planned ZMP over a rest start's standing, after 0.1 s of settling."""
    env = gym.make(env_id, scenario="paper-40-0.8", start="rest")
    env.reset(seed=0)
    errors = []
    for _ in range(50):  # the 0.5 s of standing
        _, _, _, _, info = env.step(np.zeros(6))
        errors.append(info["zmp_measured"] - info["zmp_desired"])
    return float(np.sqrt(np.mean(np.square(errors[10:]))))


def test_a_rest_start_begins_in_the_plans_standing_pose():
    """Without reset noise, a rest start's hip and joints are the nominal's first tick: on the corrected plan the hip
    stands standing_hip_offset behind the ankles, at rest."""
    env = ResidualGaitEnv(start="rest", plan_correction="multibody", reset_noise_scale=0.0)
    env.reset(seed=0)
    nominal = env._nominal.at(0)
    assert env.data.qpos[0] == standing_hip_offset(env.robot)
    np.testing.assert_array_equal(env.data.qpos[env._qpos_joints], nominal.q)
    assert not env.data.qvel.any()


def test_a_corrected_rest_start_stands_with_its_zmp_where_the_plan_puts_it():
    """The corrected plan stands with the hip behind the ankles, so that the CoM is above them: the measured ZMP
    stays within 2 cm RMS of the plan's (it was 6 cm when it stood above them). The plain plan's own model puts the
    CoM at the hip, about 6 cm behind the real one, and so stands that far off."""
    assert _standing_zmp_error_rms("ResidualGait-v1") < 0.02
    assert _standing_zmp_error_rms("ResidualGait-v0") > 0.04


def test_random_start_draws_rest_and_walking_starts():
    """start="random": each episode starts at rest or walking, drawn by the seed; a rest episode stands first and its
    walk is the rest start's."""
    env = ResidualGaitEnv(start="random", scenario="random-v2", plan_correction="multibody")
    starts = {}
    for seed in range(8):
        _, info = env.reset(seed=seed)
        starts[seed] = env.episode_start
        assert (info["step_index"] == -1) == (env.episode_start == "rest")
        if env.episode_start == "rest":
            assert env._generator.start_time == 0.5  # the default rest_duration
    assert set(starts.values()) == {"rest", "walking"}
    env.reset(seed=3)
    assert env.episode_start == starts[3]
    walking = ResidualGaitEnv(start="walking")
    walking.reset(seed=0)
    assert walking.episode_start == "walking"


def test_rgb_array_render():
    """rgb_array gives an (height, width, 3) uint8 image (headless EGL)."""
    env = ResidualGaitEnv(render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0)
    try:
        image = env.render()
    except Exception as err:  # no GL on this machine
        pytest.skip(f"no OpenGL context: {err}")
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    env.close()


def _servo_targets(env, row, action, joints=None):
    """act and ctrl that step_kernels.command_servos writes for ``action`` at nominal ``row``, and its status."""
    if joints is None:
        joints = np.empty(nominal.N_JOINT_VALUES)
        env._nominal.joints(row, joints)
    act, ctrl = np.zeros(6), np.zeros(6)
    status = step_kernels.command_servos(np.asarray(action, float), row, joints, env._params,
                                         np.zeros(step_kernels.N_STATE), env._stabilizer_state, act, ctrl)  # fmt: skip
    return act, ctrl, status


@pytest.mark.float_paths
def test_servo_targets_are_nominal_plus_residual():
    """Joint mode: servo_nom + scale * a; task mode: servo_nom + IK(offset plan) - q_nom, as leg_ik_point gives."""
    joint = ResidualGaitEnv(scenario="paper-40-0.8", residual_scale=0.1)
    joint.reset(seed=0)
    row = joint._nominal.row(0)
    action = np.array([0.3, -0.2, 0.1, 0.5, -1.0, 0.0])
    act, ctrl, status = _servo_targets(joint, row, action)
    tick = joint._nominal.at(0)
    # the compiled kernel against numpy's IK: the same formulas, but not bitwise on every CPU [rad], [rad/s]
    np.testing.assert_allclose(act, np.add(tick.servo, 0.1 * action), atol=1e-12)
    np.testing.assert_allclose(ctrl, tick.qd, atol=1e-12)
    assert status == step_kernels.OK

    task = ResidualGaitEnv(scenario="paper-40-0.8", action_mode="task", task_residual_scale=0.03)
    task.reset(seed=0)
    row, tick = task._nominal.row(0), task._nominal.at(0)
    act, _, status = _servo_targets(task, row, action)
    hip, ankles = row[[nominal.BODY_X, nominal.BODY_Z]], row[nominal.ANKLES : nominal.ANKLES + 4].reshape(2, 2)
    target_hip = (hip[0] + 0.03 * action[0], hip[1] + 0.03 * action[1])
    for foot in range(2):
        ankle = (ankles[foot, 0] + 0.03 * action[2 + 2 * foot], ankles[foot, 1] + 0.03 * action[3 + 2 * foot])
        expected = np.add(
            tick.servo[3 * foot : 3 * foot + 3],
            np.subtract(leg_ik_point(target_hip, ankle, task.robot), tick.q[3 * foot : 3 * foot + 3]),
        )
        np.testing.assert_allclose(act[3 * foot : 3 * foot + 3], expected, atol=1e-12)  # fmt: skip
    assert status == step_kernels.OK


def test_task_residual_clamps_unreachable_leg():
    """A leg whose offset target is out of reach keeps its nominal target; the other leg still moves."""
    env = ResidualGaitEnv(scenario="paper-40-0.8", action_mode="task", task_residual_scale=0.1)
    env.reset(seed=0)
    joints = np.empty(nominal.N_JOINT_VALUES)
    env._nominal.joints(env._nominal.row(0), joints)
    row = env._nominal.row(0).copy()
    row[nominal.ANKLES] = row[nominal.BODY_X] + 0.65  # right ankle already near the edge of reach
    action = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0]  # right ankle 10 cm further, left ankle 10 cm up
    act, _, status = _servo_targets(env, row, action, joints)
    assert status == step_kernels.IK_CLAMPED
    servo = joints[nominal.SERVO : nominal.SERVO + 6]
    np.testing.assert_array_equal(act[:3], servo[:3])  # exact: the kernel copies the nominal target
    assert np.abs(act[3:] - servo[3:]).max() > 0.01


def test_action_filter_low_passes_the_residual():
    """With action_filter f, the applied action (observed as previous_action) is the EMA of the actions."""
    env = ResidualGaitEnv(scenario="paper-40-0.8", action_filter=0.5)
    env.reset(seed=0)
    ones = np.ones(6)
    obs, *_ = env.step(ones)
    np.testing.assert_allclose(obs[OBS_SLICES["previous_action"]], 0.5, atol=1e-6)  # float32 observation
    obs, *_ = env.step(ones)
    np.testing.assert_allclose(obs[OBS_SLICES["previous_action"]], 0.75, atol=1e-6)


def test_diverged_physics_ends_the_episode_and_says_why():
    """A blown-up state makes MuJoCo warn (and reset silently); the env terminates and names the warning."""
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    env.reset(seed=0)
    env.data.qvel[4] = 1e12  # right knee spinning absurdly fast
    obs, reward, terminated, truncated, info = env.step(np.zeros(6))
    assert terminated and not truncated
    assert info["termination_reason"] in ("non_finite_state", "mujoco_warning")
    assert info["mujoco_warning"].startswith("mjWARN_")
    assert np.all(np.isfinite(obs)) and reward == 0.0


def test_a_sole_with_more_contacts_than_its_sensor_ends_the_episode():
    """More floor contacts on a sole than its sensor reports (seen once on unknown ground in training, where it used
    to raise): the step is measured as a diverged one (reward terms 0, observation finite) and the episode ends as
    ``contact_overflow``."""
    from residual_gait.envs.contact import MAX_CONTACTS

    env = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita")
    env.reset(seed=0)
    for _ in range(20):
        env.step(np.zeros(6))
    env._sensordata[env._addresses[layout.SOLES]] = MAX_CONTACTS + 1  # the right sole's `found` count
    reward, reason, warning, _ = env._advance(env.data.time, ("none", ""))
    assert (reward, reason, warning) == (0.0, "contact_overflow", "")
    assert np.all(np.isfinite(env._obs)) and "contact_overflow" in TERMINATION_REASONS
    info = env._info(reason, env.data.time)
    assert info["termination_reason"] == "contact_overflow" and np.isnan(info["zmp_measured"])
    assert all(info[f"reward_{name}"] == 0.0 for name in REWARD_TERMS)


def test_unreachable_nominal_row_raises_not_nan():
    """If a tick's plan put an ankle out of reach, the step raises UnreachableError instead of commanding NaN."""
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    env.reset(seed=0)
    row = env._row.copy()
    row[nominal.ANKLES] = row[nominal.BODY_X] + 2.0
    env._row = row
    with pytest.raises(UnreachableError, match="out of the leg's reach"):
        env._measure(failed=False)



def _feedforward_rollout(servo_feedforward) -> tuple[gym.Env, list[np.ndarray]]:
    """The observations of 60 zero-residual ticks of v1 on 0.6 m steps at T_ss 0.7 s, and the env."""
    env = gym.make("ResidualGait-v1", scenario=[StepCommand(0.6, 0.7, 0.1)] * 3, servo_feedforward=servo_feedforward)
    observations = [env.reset(seed=0)[0]]
    observations += [env.step(np.zeros(6))[0] for _ in range(60)]
    return env, observations


def test_servo_feedforward_true_is_legs_and_stance_hip_reaches_the_nominal():
    """``servo_feedforward=True`` is "legs", bitwise; "stance_hip" feeds the nominal's stance hips and changes the
    walk (what it feeds: tests/test_nominal.py)."""
    legs, legs_obs = _feedforward_rollout(True)
    named, named_obs = _feedforward_rollout("legs")
    held, held_obs = _feedforward_rollout("stance_hip")
    assert legs.unwrapped.servo_feedforward == named.unwrapped.servo_feedforward == "legs"
    assert all(np.array_equal(a, b) for a, b in zip(legs_obs, named_obs, strict=True))
    assert held.unwrapped._nominal.stance_hip and not legs.unwrapped._nominal.stance_hip
    assert not np.array_equal(legs_obs[-1], held_obs[-1])
