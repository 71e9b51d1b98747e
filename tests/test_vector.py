"""envs.vector: the native vector env is Gymnasium's vector API over N single envs, bitwise, in one mujoco.batch."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from residual_gait import envs
from residual_gait.envs import step_kernels
from residual_gait.envs.vector import ResidualGaitVectorEnv

pytestmark = pytest.mark.float_paths

N = 3
PERTURBED = {"domain_randomization": True, "push_impulse": (30.0, 90.0), "push_probability": 0.02}
"""Randomised masses, friction and gains, and pushes large enough that some walks fall: resets and autoresets."""


def make_vector(num_envs: int = N, **kwargs) -> ResidualGaitVectorEnv:
    venv = gym.make_vec(envs.ENV_ID_V1, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
    assert isinstance(venv, ResidualGaitVectorEnv)
    return venv


def assert_same(value, expected, where) -> None:
    a, b = np.asarray(value), np.asarray(expected)
    if a.dtype.kind in "fc" or b.dtype.kind in "fc":
        assert np.array_equal(a.astype(float), b.astype(float), equal_nan=True), (where, value, expected)
    else:
        assert np.array_equal(a, b), (where, value, expected)


def assert_info_row(vector_info: dict, i: int, info: dict, where) -> None:
    """Sub-env i's entries of a vector info are exactly a single env's info: the same keys and values."""
    keys = {k for k in vector_info if not k.startswith("_") and k not in ("final_obs", "final_info")
            and vector_info[f"_{k}"][i]}  # fmt: skip
    assert keys == set(info), (where, keys ^ set(info))
    for key in keys:
        assert_same(vector_info[key][i], info[key], (where, key))


def test_make_vec_builds_the_batched_env_with_gymnasiums_api():
    """Spaces are the single env's, batched; reset and step return Gymnasium's vector types; the autoreset mode is
    declared; observations stay in the observation space."""
    venv = make_vector(threads=2)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert venv.single_observation_space == gym.make(envs.ENV_ID_V1).observation_space
    assert venv.action_space.shape == (N, 6) and venv.observation_space.shape == (N, 55)
    obs, info = venv.reset(seed=0)
    assert obs.dtype == np.float32 and obs in venv.observation_space
    obs, reward, terminated, truncated, info = venv.step(venv.action_space.sample())
    assert obs in venv.observation_space
    assert reward.shape == terminated.shape == truncated.shape == (N,)
    assert terminated.dtype == truncated.dtype == np.bool_
    assert all(info[f"_{k}"].shape == (N,) for k in info if not k.startswith("_"))
    for key in ("zmp_measured", "reward_zmp", "termination_reason", "walk_complete", "foot_cop"):
        assert key in info and info[f"_{key}"].all()
    venv.close()


def test_sub_env_i_is_bitwise_the_single_env_through_resets_and_autoresets():
    """With domain randomisation and pushes on, sub-env i steps exactly as a single env seeded seed + i under the
    same actions: observations, rewards, termination, truncation and every info value, across falls, time limits and
    the resets after them (bitwise on one machine: the batch's physics is the same mj_step)."""
    steps, limit = 300, 120
    venv = make_vector(max_episode_steps=limit, **PERTURBED)
    singles = [gym.make(envs.ENV_ID_V1, max_episode_steps=limit, **PERTURBED) for _ in range(N)]
    obs, info = venv.reset(seed=11)
    for i, single in enumerate(singles):
        expected, expected_info = single.reset(seed=11 + i)
        assert_same(obs[i], expected, ("reset", i))
        assert_info_row(info, i, expected_info, ("reset", i))
    rng = np.random.default_rng(0)
    ends = {"terminated": 0, "truncated": 0}
    for k in range(steps):
        actions = rng.uniform(-1, 1, (N, 6)).astype(np.float32)
        obs, reward, terminated, truncated, info = venv.step(actions)
        for i, single in enumerate(singles):
            expected, expected_reward, term, trunc, expected_info = single.step(actions[i])
            assert (terminated[i], truncated[i], reward[i]) == (term, trunc, expected_reward), (k, i)
            if term or trunc:
                ends["terminated" if term else "truncated"] += 1
                assert_same(info["final_obs"][i], expected, (k, i, "final_obs"))
                assert_info_row(info["final_info"], i, expected_info, (k, i, "final_info"))
                expected, expected_info = single.reset()
            assert_same(obs[i], expected, (k, i))
            assert_info_row(info, i, expected_info, (k, i))
    assert ends["terminated"] >= 1 and ends["truncated"] >= 1, ends  # both kinds of autoreset were exercised
    venv.close()


def test_info_keys_follow_the_plan_without_a_com_reference():
    """v0 has neither stabilizer nor stepper, so no ``dcm_error``: a sub-env's info keys are still the single env's."""
    venv = gym.make_vec(envs.ENV_ID, num_envs=2, vectorization_mode="vector_entry_point")
    single = gym.make(envs.ENV_ID)
    info, expected = venv.reset(seed=3)[1], single.reset(seed=3)[1]
    assert_info_row(info, 0, expected, "reset")
    info, expected = venv.step(np.zeros((2, 6), dtype=np.float32))[4], single.step(np.zeros(6, dtype=np.float32))[4]
    assert_info_row(info, 0, expected, "step")
    assert "dcm_error" not in info
    v1 = make_vector()  # with the stabilizer, the plan has its CoM reference
    v1.reset(seed=3)
    assert "dcm_error" in v1.step(np.zeros((N, 6), dtype=np.float32))[4]
    venv.close()
    v1.close()


def test_a_contact_overflow_ends_that_sub_env_only(monkeypatch):
    """A sub-env whose measurement reports more sole contacts than the sensor holds terminates as
    ``contact_overflow``; the others step on."""
    from residual_gait.envs import vector

    measure_all = step_kernels.measure_all

    def overflowing(*args):
        measure_all(*args)
        args[-1][1] = step_kernels.TOO_MANY_CONTACTS  # statuses: sub-env 1's

    venv = make_vector()
    venv.reset(seed=0)
    monkeypatch.setattr(vector.step_kernels, "measure_all", overflowing)
    _, _, terminated, _, info = venv.step(np.zeros((N, 6), dtype=np.float32))
    assert terminated.tolist() == [False, True, False]
    assert info["final_info"]["termination_reason"][1] == "contact_overflow"
    venv.close()


def test_same_seed_same_rollout():
    """Two vector envs with one seed roll out identically; another seed differs."""
    rollouts = []
    for seed in (5, 5, 6):
        venv = make_vector(2)
        obs, _ = venv.reset(seed=seed)
        trace = [obs]
        for _ in range(20):
            trace.append(venv.step(np.full((2, 6), 0.2, dtype=np.float32))[0])
        rollouts.append(np.stack(trace))
        venv.close()
    assert np.array_equal(rollouts[0], rollouts[1]) and not np.array_equal(rollouts[0], rollouts[2])


def test_diverged_physics_ends_that_episode_and_says_why():
    """A blown-up simulation of the batch terminates its sub-env, names MuJoCo's warning, and autoresets; the others
    walk on."""
    venv = make_vector(2, scenario="paper-40-0.8")
    venv.reset(seed=0)
    for _ in range(5):  # under way: MuJoCo's silent reset then sets the time back
        venv.step(np.zeros((2, 6), dtype=np.float32))
    venv.batch.bind("qvel")[1, 4] = 1e12  # sub-env 1's right knee spinning absurdly fast
    obs, reward, terminated, truncated, info = venv.step(np.zeros((2, 6), dtype=np.float32))
    assert list(terminated) == [False, True] and not truncated.any()
    assert info["final_info"]["termination_reason"][1] in ("non_finite_state", "mujoco_warning")
    assert info["final_info"]["mujoco_warning"][1].startswith("mjWARN_")
    assert np.all(np.isfinite(obs)) and reward[1] == 0.0
    venv.close()


def test_render_draws_the_chosen_sub_env():
    """rgb_array renders sub-env render_env, as the single env renders itself."""
    venv = make_vector(2, render_mode="rgb_array", render_env=1)
    venv.reset(seed=0)
    venv.step(np.zeros((2, 6), dtype=np.float32))
    try:
        frame = venv.render()
    except Exception as err:  # no GL on this machine
        if "GL" not in str(err) and "EGL" not in str(err):
            raise
        pytest.skip(f"no OpenGL context: {err}")
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    venv.close()


@pytest.mark.parametrize(("kwargs", "name"), [({"num_envs": 0}, "num_envs"), ({"num_envs": 2, "threads": 0}, "threads"),
                                              ({"num_envs": 2, "render_env": 2}, "render_env"),
                                              ({"num_envs": 2, "zmp_wieght": 1.0}, "zmp_wieght"),
                                              ({"num_envs": 2, "zmp_tick_mean": True}, "zmp_tick_mean")])  # fmt: skip
def test_bad_keywords_name_themselves(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ResidualGaitVectorEnv(**kwargs)


def test_bad_action_shape_is_named():
    venv = make_vector(2)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros(6))
    venv.close()
