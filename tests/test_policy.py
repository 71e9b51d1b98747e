"""training.policy: what evaluation keeps of a training config's env keywords, and loading a run."""

import gymnasium as gym
import pytest
import yaml

from residual_gait import envs
from residual_gait.training.policy import evaluation_kwargs, load_policy


def test_evaluation_leaves_out_the_scenario_start_and_random_pushes():
    kwargs = {"scenario": "random-envelope", "start": "random", "push_impulse": [10, 50], "push_probability": 0.003,
              "zmp_sigma": 0.06, "push_duration": 0.1}  # fmt: skip
    assert evaluation_kwargs(kwargs) == {"zmp_sigma": 0.06, "push_duration": 0.1}


def test_a_run_of_an_older_env_is_named_with_both_shapes(tmp_path):
    """A model trained on v1's 55 observations, in a run whose config says ResidualGait-v2 (59): a clear ValueError
    before any rollout, not SB3's assertion."""
    from stable_baselines3 import PPO

    model = PPO("MlpPolicy", gym.make(envs.ENV_ID_V1), n_steps=64, batch_size=64, device="cpu")
    model.save(tmp_path / "model.zip")
    (tmp_path / "vecnormalize.pkl").write_bytes(b"")
    (tmp_path / "config.yaml").write_text(yaml.safe_dump({"env_id": envs.ENV_ID_V2, "env_kwargs": {}}))
    with pytest.raises(ValueError, match=r"observation_space of shape \(55,\).*\(59,\)"):
        load_policy(tmp_path)


def test_an_input_constant_in_training_warns_once_when_it_moves():
    """Every v1 training walk had T_ds = 0.1 s: the loaded v1 policy knows that entry was constant, acts silently
    at 0.1 s, and warns once, naming the entry, on a walk with T_ds = 0.19 s."""
    import warnings

    import numpy as np

    from residual_gait.envs.observation import NEXT_STEP
    from residual_gait.training.policy import observation_name

    v1 = load_policy("ppo_residual_v1")
    assert list(v1.constant_inputs) == [NEXT_STEP + 2] and observation_name(NEXT_STEP + 2) == "next_step[2]"
    obs = v1.normalizer.obs_rms.mean.astype(np.float32)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v1.act(obs)
    obs[NEXT_STEP + 2] = 0.19
    with pytest.warns(RuntimeWarning, match=r"next_step\[2\] is 0.19"):
        v1.act(obs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v1.act(obs)  # once per policy
