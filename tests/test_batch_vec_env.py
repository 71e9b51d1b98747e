"""training.batch_vec_env: SB3 on the batched envs trains exactly as on DummyVecEnv, with SB3's info conventions."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from residual_gait.training.batch_vec_env import BatchVecEnv
from residual_gait.training.config import load_config
from residual_gait.training.train import make_envs, make_model

pytestmark = pytest.mark.float_paths


def _trained_parameters(vec_env: str) -> list[torch.Tensor]:
    config = load_config(None, total_timesteps=1024, n_envs=4, seed=3)
    config["vec_env"] = vec_env
    config["env_kwargs"] = {"scenario": "random", "domain_randomization": True}
    config["ppo"].update(n_steps=128, batch_size=256, n_epochs=2)
    venv = make_envs(config)
    try:
        model = make_model(config, venv, None)
        model.learn(1024)
        return [p.detach().clone() for p in model.policy.parameters()]
    finally:
        venv.close()


def test_ppo_on_batch_is_bitwise_ppo_on_dummy():
    """Two PPO updates with VecNormalize on 4 randomised envs give the same network, to the last bit, whether the
    envs step in a DummyVecEnv or in one mujoco.batch (same machine)."""
    torch.set_num_threads(1)
    dummy, batch = _trained_parameters("dummy"), _trained_parameters("batch")
    assert all(torch.equal(a, b) for a, b in zip(dummy, batch))


def test_episode_ends_carry_sb3s_info():
    """An ended episode's info has terminal_observation and TimeLimit.truncated; its reset info goes to
    reset_infos, as DummyVecEnv does."""
    venv = BatchVecEnv.make("ResidualGait-v1", 2, seed=0, max_episode_steps=5)
    obs = venv.reset()
    assert obs.shape == (2, 55) and venv.reset_infos[0]["reward_zmp"] == 0.0
    for _ in range(5):
        obs, rewards, dones, infos = venv.step(np.zeros((2, 6), dtype=np.float32))
    assert dones.all() and rewards.dtype == np.float32
    for info in infos:
        assert info["TimeLimit.truncated"] and info["terminal_observation"].shape == (55,)
        assert info["termination_reason"] == "none"
    assert not np.array_equal(obs[0], infos[0]["terminal_observation"])  # obs is the next episode's first
    assert venv.get_attr("frame_skip") == [10, 10] and venv.env_method("__len__", indices=[]) == []
    venv.close()
