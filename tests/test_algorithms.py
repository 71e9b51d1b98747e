"""training.algorithms: resgait train runs PPO, SAC, TQC and CrossQ from a config, and evaluation loads each."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from residual_gait.training.algorithms import ALGORITHMS, action_mean_layer, algorithm_class
from residual_gait.training.config import load_config
from residual_gait.training.policy import load_policy
from residual_gait.training.rollout import make_eval_env, run_episode
from residual_gait.training.train import make_envs, make_model, train

ROOT = Path(__file__).resolve().parent.parent
OFF_POLICY = [a for a in ALGORITHMS if a != "ppo"]


def tiny(algo: str) -> dict:
    """The algorithm's committed config, shrunk to a few hundred steps on 2 batched envs."""
    config = load_config(ROOT / "training/configs/algorithms" / f"{algo}_v1.yaml")
    config.update(n_envs=2, total_timesteps=300, eval={"freq": 0}, checkpoint_freq=0)
    config[algo].update(buffer_size=5000, learning_starts=100, batch_size=32, gradient_steps=1)
    config["policy"]["net_arch"] = [16, 16]
    return config


@pytest.mark.parametrize("algo", OFF_POLICY)
def test_off_policy_run_trains_saves_and_evaluates(algo, tmp_path):
    """A short run of each off-policy algorithm writes model, VecNormalize and config; evaluation loads it with its
    class and walks a paper scenario."""
    run = train(config=tiny(algo), out=str(tmp_path / algo), progress_bar=False, verbose=0)
    assert yaml.safe_load((run / "config.yaml").read_text())["algo"] == algo
    policy = load_policy(run)
    assert isinstance(policy.model, algorithm_class(algo))
    env = make_eval_env(policy, "paper-40-0.8")
    try:
        episode = run_episode(env, policy, seed=0)
    finally:
        env.close()
    assert np.isfinite(episode.zmp_error).any()


@pytest.mark.parametrize("algo", ALGORITHMS)
def test_every_algorithm_starts_at_the_nominal_gait(algo):
    """The action-mean layer starts near zero: the policy's first mean actions are small residuals."""
    config = tiny(algo) if algo != "ppo" else load_config(None, n_envs=4)
    if algo == "ppo":
        config["ppo"].update(n_steps=64, batch_size=256)
    venv = make_envs(config)
    try:
        model = make_model(config, venv, None)
        assert float(action_mean_layer(model).weight.detach().abs().max()) < 0.05
        actions, _ = model.predict(venv.reset(), deterministic=True)
        assert np.abs(actions).max() < 0.1
    finally:
        venv.close()


def test_unknown_algorithm_is_named():
    config = load_config(None)
    config["algo"] = "dqn"
    with pytest.raises(ValueError, match="algo"):
        from residual_gait.training.config import validate_config

        validate_config(config)
