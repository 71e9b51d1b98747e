"""envs.realism, envs.sensing, envs.latency, envs.terrain: every perturbation at 0 is the clean env, noise has its
documented spread, a delay of k physics steps is exactly k steps, and a step in the ground makes the foot land early."""

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

from residual_gait.envs import sensing, step_kernels
from residual_gait.envs.layout import COM_X, COM_XD, JOINT0, LEFT_ANKLE_X, RIGHT_ANKLE_X, ROOT_PITCH
from residual_gait.envs.observation import OBS_SLICES
from residual_gait.envs.realism import PRESETS, REALISM_PARAMETERS, Realism, delay_steps, resolve_realism
from residual_gait.envs.residual_gait import ResidualGaitEnv
from residual_gait.envs.terrain import Ground

pytestmark = pytest.mark.float_paths


def rollout(env, steps, seed=0, action_seed=1):
    """(observations, rewards, info values) of ``steps`` random-action steps, resetting at episode ends."""
    rng = np.random.default_rng(action_seed)
    obs, _ = env.reset(seed=seed)
    observations, rewards, zmp = [obs], [], []
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 6))
        observations.append(obs)
        rewards.append(reward)
        zmp.append(info["zmp_measured"])
        if terminated or truncated:
            obs, _ = env.reset()
            observations.append(obs)
    return np.array(observations), np.array(rewards), np.array(zmp)


# ------------------------------------------------------------------ settings
def test_every_perturbation_at_zero_is_bitwise_the_clean_env():
    """All realism keywords given as 0 (and the "none" preset, with randomisation) change nothing, bit for bit."""
    common = dict(domain_randomization=True, push_impulse=(20.0, 60.0), push_probability=0.02)
    clean = gym.make("ResidualGait-v1", **common)
    zero = gym.make("ResidualGait-v1", realism="none", realism_randomization=True,
                    **{name: 0.0 for name in REALISM_PARAMETERS}, **common)  # fmt: skip
    for a, b in zip(rollout(clean, 300), rollout(zero, 300)):
        np.testing.assert_array_equal(a, b)
    assert zero.unwrapped.model.nbody == clean.unwrapped.model.nbody  # no terrain bodies either


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"realism": "harsh"}, "realism"), ({"action_delay": 0.5}, "action_delay"),
     ({"joint_position_noise": -0.01}, "joint_position_noise"), ({"ground_step": 0.02, "ground_slope": 3.0},
     "ground_step"), ({"force_filter_hz": 0.5}, "force_filter_hz"), ({"ground_bumps": "big"}, "ground_bumps")],
)  # fmt: skip
def test_bad_realism_values_are_named_before_any_simulation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ResidualGaitEnv(**kwargs)


def test_preset_and_overrides():
    """The default preset turns on every kind of perturbation; keywords given with it override it."""
    default = PRESETS["default"]
    assert default.sensor_noise and default.force_sensor and default.delayed and default.ground
    realism = resolve_realism("default", {"action_delay": 0.02})
    assert realism.action_delay == 0.02 and realism.joint_position_noise == default.joint_position_noise
    assert not resolve_realism(None, {}).active


def test_randomisation_draws_within_the_setting():
    """Per episode: magnitudes in [0, setting], signed ground in [-|v|, |v|], delays in whole physics steps."""
    rng = np.random.default_rng(0)
    setting = dataclasses.replace(PRESETS["default"], observation_delay=0.013)
    draws = [setting.drawn(rng, 0.001) for _ in range(300)]
    for name, value in setting.as_dict().items():
        values = np.array([getattr(d, name) for d in draws])
        if name == "force_filter_hz":
            assert (values == value).all()  # a property of the sensor: not drawn
            continue
        low = -abs(value) if name in ("ground_step", "ground_slope") else 0.0
        assert values.min() >= low and values.max() <= abs(value) + 1e-12, name
        if value:
            assert np.ptp(values) > 0.5 * abs(value), name  # they do vary
    delays = np.array([d.observation_delay for d in draws]) / 0.001
    np.testing.assert_allclose(delays, np.round(delays), atol=1e-9)
    assert set(np.round(delays).astype(int)) == set(range(14))
    assert delay_steps(0.0104, 0.001) == 10


def _episodes(n, **kwargs):
    """(episode realism, ground) of ``n`` episodes of ResidualGait-v1 under the randomised default preset."""
    env = gym.make("ResidualGait-v1", realism="default", realism_randomization=True, **kwargs)
    env.reset(seed=3)
    out = []
    for _ in range(n):
        env.reset()
        out.append((env.unwrapped.episode_realism, env.unwrapped.ground))
    return out


def test_realism_probability_leaves_some_episodes_clean():
    """Under randomisation, ``realism_probability`` p perturbs an episode with odds p and leaves it clean (every
    magnitude 0, flat ground) otherwise; p = 1 draws exactly as without the keyword; a bad p is named."""
    assert all(not r.active and g == Ground() for r, g in _episodes(8, realism_probability=0.0))
    clean = sum(not r.active for r, _ in _episodes(60, realism_probability=0.5))
    assert 15 <= clean <= 45  # binomial(60, 0.5): outside this range with odds below 1e-4
    assert _episodes(6, realism_probability=1.0) == _episodes(6)
    assert all(r.active for r, _ in _episodes(6))
    with pytest.raises(ValueError, match="realism_probability"):
        ResidualGaitEnv(realism="default", realism_randomization=True, realism_probability=1.5)
    with pytest.raises(ValueError, match="realism_probability.*realism_randomization"):
        ResidualGaitEnv(realism="default", realism_probability=0.5)  # nothing drawn, so nothing to leave clean


# ------------------------------------------------------------------ sensing
def _sensed_samples(realism: Realism, n: int = 4000):
    """The sense kernel on one real state, ``n`` times with fresh draws: (true arrays, sensed arrays per draw)."""
    env = ResidualGaitEnv(scenario="paper-40-0.8", **realism.as_dict())
    env.reset(seed=0)
    for _ in range(30):
        env.step(np.zeros(6))
    q, v, sd = env.data.qpos.copy(), env.data.qvel.copy(), env.data.sensordata.copy()
    params = sensing.sensing_params(realism, env.control_dt)
    rng = np.random.default_rng(0)
    out = []
    for _ in range(n):
        state = np.zeros(sensing.N_STATE)
        draws = rng.standard_normal(sensing.N_DRAWS)
        sq, sv, ssd = np.zeros_like(q), np.zeros_like(v), np.zeros_like(sd)
        sensing.sense(q, v, sd, env._addresses, params, draws, state, sq, sv, ssd)
        out.append((sq, sv, ssd))
    return env, (q, v, sd), out


def test_state_noise_has_the_documented_mean_and_spread():
    realism = Realism(joint_position_noise=0.01, joint_velocity_noise=0.2, torso_pitch_noise=0.02,
                      torso_rate_noise=0.1, com_position_noise=0.005, com_velocity_noise=0.05)  # fmt: skip
    env, (q, v, sd), samples = _sensed_samples(realism)
    a = env._addresses
    checks = [(0, a[JOINT0], 0.01), (1, a[JOINT0] + 5, 0.2), (0, a[ROOT_PITCH], 0.02), (1, a[ROOT_PITCH], 0.1),
              (2, a[COM_X], 0.005), (2, a[COM_XD], 0.05)]  # fmt: skip
    true = (q, v, sd)
    for array, index, std in checks:
        errors = np.array([s[array][index] for s in samples]) - true[array][index]
        assert abs(errors.mean()) < 4 * std / np.sqrt(errors.size)
        assert errors.std() == pytest.approx(std, rel=0.05)
    for s in samples[:10]:  # what has no noise is copied exactly
        assert s[2][a[RIGHT_ANKLE_X]] == sd[a[RIGHT_ANKLE_X]] and s[2][a[LEFT_ANKLE_X]] == sd[a[LEFT_ANKLE_X]]


def test_force_sensor_noise_and_bias_move_the_sensed_zmp_as_documented():
    """Noise on a sole's normal force has its std; a moment bias b on each sole moves the sensed ZMP by
    2 b / (total normal force), exactly."""
    env, (_, _, sd), samples = _sensed_samples(Realism(force_noise=5.0, torque_noise=0.5), n=3000)
    a = env._addresses
    _, zmp, right, left, *_ = step_kernels.contact_reading(sd, a)
    sensed_right = np.array([step_kernels.contact_reading(s[2], a)[2] for s in samples])
    assert (sensed_right - right).std() == pytest.approx(5.0, rel=0.05)

    bias = Realism(torque_bias=2.0)
    params = sensing.sensing_params(bias, env.control_dt)
    state = np.zeros(sensing.N_STATE)
    state[sensing.BIAS + 1] = state[sensing.BIAS + 3] = 2.0  # (F, M) per sole: a moment bias on both
    sq, sv, ssd = np.zeros_like(env.data.qpos), np.zeros_like(env.data.qvel), np.zeros_like(sd)
    sensing.sense(env.data.qpos, env.data.qvel, sd, a, params, np.zeros(sensing.N_DRAWS), state, sq, sv, ssd)
    sensed_zmp = step_kernels.contact_reading(ssd, a)[1]
    assert sensed_zmp - zmp == pytest.approx(4.0 / (right + left), abs=1e-12)


def test_force_filter_is_first_order_at_its_cutoff():
    """A constant reading after a start at 0: the filtered force approaches it as 1 - a^k, a = exp(-2 pi f dt)."""
    realism = Realism(force_filter_hz=20.0)
    env = ResidualGaitEnv(scenario="paper-40-0.8", force_filter_hz=20.0)
    env.reset(seed=0)
    sd = env.data.sensordata.copy()
    a = env._addresses
    right = step_kernels.contact_reading(sd, a)[2]
    params = sensing.sensing_params(realism, env.control_dt)
    factor = np.exp(-2 * np.pi * 20.0 * env.control_dt)
    assert params[sensing.FILTER] == pytest.approx(factor, rel=1e-12)
    state = np.zeros(sensing.N_STATE)
    state[sensing.STARTED] = 1.0  # the filter starts from 0 N
    buffers = np.zeros_like(env.data.qpos), np.zeros_like(env.data.qvel), np.zeros_like(sd)
    for k in range(1, 6):
        sensing.sense(env.data.qpos, env.data.qvel, sd, a, params, np.zeros(sensing.N_DRAWS), state, *buffers)
        assert state[sensing.FILTERED] == pytest.approx(right * (1 - factor**k), rel=1e-9)


def test_env_observation_noise_and_sensed_zmp_in_info():
    """In the env, the observed joint angles differ from the true ones by the noise; the score stays the true ZMP."""
    env = gym.make("ResidualGait-v0", scenario="paper-40-0.8", joint_position_noise=0.01, torque_noise=2.0)
    obs, _ = env.reset(seed=0)
    errors, sensed_minus_true = [], []
    for _ in range(300):
        obs, _, terminated, truncated, info = env.step(np.zeros(6))
        true = env.unwrapped.data.qpos[env.unwrapped._qpos_joints]
        errors.append(obs[OBS_SLICES["joint_pos"]] - true)
        sensed_minus_true.append(info["zmp_sensed"] - info["zmp_measured"])
        if terminated or truncated:
            break
    assert np.std(errors) == pytest.approx(0.01, rel=0.1)
    assert np.nanstd(sensed_minus_true) > 1e-4  # 2 N m on ~800 N: millimetres


# ------------------------------------------------------------------ latency
def _act_and_obs(env, steps, seed=0):
    rng = np.random.default_rng(3)
    env.reset(seed=seed)
    acts, observations = [], []
    for _ in range(steps):
        obs, *_ = env.step(rng.uniform(-1, 1, 6))
        acts.append(env.unwrapped.data.act.copy())
        observations.append(obs[OBS_SLICES["joint_pos"]].copy())
    return np.array(acts), np.array(observations)


@pytest.mark.parametrize(("frame_skip", "delay_steps_"), [(1, 1), (1, 3), (1, 12), (10, 10), (10, 20)])
def test_action_delay_of_k_physics_steps_delays_the_servo_targets_by_exactly_k(frame_skip, delay_steps_):
    """Open loop (joint residuals, no stabilizer), the servo targets of the delayed env are the clean env's k
    physics steps earlier, bit for bit."""
    kwargs = dict(scenario="paper-40-0.8", frame_skip=frame_skip, reset_noise_scale=0.0)
    clean, _ = _act_and_obs(gym.make("ResidualGait-v0", **kwargs), 60)
    delayed, _ = _act_and_obs(gym.make("ResidualGait-v0", action_delay=delay_steps_ * 1e-3, **kwargs), 60)
    shift = delay_steps_ // frame_skip
    np.testing.assert_array_equal(delayed[shift + 1 :], clean[1 : len(clean) - shift])


@pytest.mark.parametrize(("frame_skip", "delay_steps_"), [(1, 4), (10, 10), (10, 30)])
def test_observation_delay_of_k_physics_steps_shows_the_state_of_k_steps_ago(frame_skip, delay_steps_):
    """Open loop, the physics is the clean env's and the observed joints are the clean ones k steps earlier."""
    kwargs = dict(scenario="paper-40-0.8", frame_skip=frame_skip, reset_noise_scale=0.0)
    clean_act, clean = _act_and_obs(gym.make("ResidualGait-v0", **kwargs), 60)
    act, delayed = _act_and_obs(gym.make("ResidualGait-v0", observation_delay=delay_steps_ * 1e-3, **kwargs), 60)
    np.testing.assert_array_equal(act, clean_act)
    shift = delay_steps_ // frame_skip
    np.testing.assert_array_equal(delayed[shift:], clean[: len(clean) - shift])


# ------------------------------------------------------------------ terrain
def _touchdowns(env, steps):
    """(time [s], foot) of each sole's touchdown: its normal force crossing 1 N upward."""
    u = env.unwrapped
    previous, events = None, []
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(np.zeros(6))
        _, _, right, left, *_ = step_kernels.contact_reading(u.data.sensordata, u._addresses)
        loaded = (right > 1.0, left > 1.0)
        if previous is not None:
            events += [(u.data.time, f) for f in range(2) if loaded[f] and not previous[f]]
        previous = loaded
        if terminated or truncated:
            break
    return events


def test_a_step_up_makes_the_swing_foot_land_early_by_the_planned_time():
    """With a step of h up, the landing foot touches down when its planned ankle height is h higher than when it
    touches the flat floor: earlier by the plan's time to descend those h. Within 5 ms: 1 cm higher the foot
    descends faster, and the servos' lag behind the plan, which grows with speed, takes about 3 ms of it (measured
    here: 63 ms early against 66 planned)."""
    height = 0.01
    kwargs = dict(scenario=[(0.4, 0.6, 0.1)] * 8, frame_skip=1, reset_noise_scale=0.0)
    stepped = gym.make("ResidualGait-v0", ground_step=height, max_episode_steps=10_000, **kwargs)
    generator = stepped.unwrapped._generator if stepped.reset(seed=0) else None
    footholds = np.cumsum([0.0, *(c.length for c in generator.commands)])

    def landing_on_the_step(start: float) -> int | None:
        """A foothold (not the last) whose sole lies entirely on the step, the other sole entirely below it."""
        return next((i for i in range(1, len(footholds) - 1)
                     if footholds[i - 1] + 0.15 < start < footholds[i] - 0.15), None)  # fmt: skip

    seed = next(s for s in range(50) if stepped.reset(seed=s) and landing_on_the_step(stepped.unwrapped.ground.start))
    k = landing_on_the_step(stepped.unwrapped.ground.start)
    times = np.arange(0.0, generator.end_time, 1e-4)
    sample = generator.sample(times)
    ground_z = sample.ankle_z[0].min()
    lifted = sample.ankle_z > ground_z + 1e-9
    landings = [(i, f) for f in range(2) for i in np.flatnonzero(lifted[:-1, f] & ~lifted[1:, f])]
    index, foot = min(landings, key=lambda p: abs(sample.ankle_x[p[0] + 1, p[1]] - footholds[k]))
    landing_time = times[index + 1]

    flat = gym.make("ResidualGait-v0", max_episode_steps=10_000, **kwargs)
    flat.reset(seed=seed)
    steps = int((landing_time + 0.2) / 1e-3)

    def first_touchdown(events: list[tuple[float, int]]) -> float:
        """The landing foot's first loading near the planned landing (its sole may rock and load again)."""
        return min(t for t, f in events if f == foot and landing_time - 0.3 < t < landing_time + 0.1)

    t_clean = first_touchdown(_touchdowns(flat, steps))
    # On the flat floor the foot lands when its planned ankle height is still `offset` above the ground (the stance
    # leg's sag and the servos' lag); with the step, when the plan is `offset + height` above it.
    offset = np.interp(t_clean, times, sample.ankle_z[:, foot]) - ground_z
    above = np.flatnonzero(sample.ankle_z[: index + 1, foot] > ground_z + offset + height)
    expected = t_clean - times[above[-1] + 1]
    stepped.reset(seed=seed)
    t_step = first_touchdown(_touchdowns(stepped, steps))
    assert abs(t_clean - landing_time) < 0.1 and expected > 0.01
    assert t_clean - t_step == pytest.approx(expected, abs=0.005)


def test_ground_heights_are_where_the_soles_stand():
    """A sole resting on the raised part of the ground stands at the step's height."""
    env = gym.make("ResidualGait-v0", scenario="paper-40-0.8", ground_step=0.02)
    env.reset(seed=0)
    u = env.unwrapped
    assert u.ground.height(u.ground.start - 0.01) == 0.0 and u.ground.height(u.ground.start + 0.01) == 0.02
    flat = gym.make("ResidualGait-v0", scenario="paper-40-0.8", ground_bumps=0.01)
    flat.reset(seed=0)
    assert all(0.0025 <= h <= 0.01 for _, h in flat.unwrapped.ground.bumps)


# ------------------------------------------------------------------ vector env
@pytest.mark.parametrize("touchdown_adaptation", [False, True])
def test_vector_env_with_the_preset_is_bitwise_the_single_env(touchdown_adaptation):
    """Sub-env i under the randomised default preset is the single env with seed + i, bit for bit (with and without
    the touchdown adaptation, whose state the batch carries per env)."""
    kwargs = dict(realism="default", realism_randomization=True, push_impulse=(20.0, 60.0), push_probability=0.02,
                  touchdown_adaptation=touchdown_adaptation)  # fmt: skip
    n, steps = 3, 150
    vec = gym.make_vec("ResidualGait-v1", num_envs=n, vectorization_mode="vector_entry_point", **kwargs)
    singles = [gym.make("ResidualGait-v1", **kwargs) for _ in range(n)]
    rng = np.random.default_rng(4)
    actions = rng.uniform(-1, 1, (steps, n, 6))
    obs, _ = vec.reset(seed=10)
    single_obs = [env.reset(seed=10 + i)[0] for i, env in enumerate(singles)]
    np.testing.assert_array_equal(obs, np.array(single_obs))
    for t in range(steps):
        obs, rewards, terminated, truncated, infos = vec.step(actions[t])
        for i, env in enumerate(singles):
            o, r, te, tr, info = env.step(actions[t, i])
            if te or tr:
                o, _ = env.reset()
            np.testing.assert_array_equal(obs[i], o)
            assert rewards[i] == r and terminated[i] == te and truncated[i] == tr
            if not (te or tr):  # else the vector info is the next episode's first
                np.testing.assert_array_equal(infos["zmp_sensed"][i], info["zmp_sensed"])
                if touchdown_adaptation:
                    assert infos["ground_body"][i] == info["ground_body"]


def test_a_seed_gives_the_clean_envs_walk_start_and_masses_under_realism():
    """Realism draws come after the clean env's: the same walk, initial state and randomised masses per seed."""
    clean = gym.make("ResidualGait-v1", domain_randomization=True)
    realistic = gym.make("ResidualGait-v1", domain_randomization=True, realism="default")
    for seed in (0, 1):
        clean.reset(seed=seed)
        realistic.reset(seed=seed)
        a, b = clean.unwrapped, realistic.unwrapped
        assert a._generator.commands == b._generator.commands
        np.testing.assert_array_equal(a.data.qpos, b.data.qpos)
        np.testing.assert_array_equal(a.model.body_mass, b.model.body_mass[: a.model.nbody])
