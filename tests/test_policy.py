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


def test_an_ablated_policy_zeroes_its_part_of_the_action_only():
    import numpy as np

    from residual_gait.training.envelope import controllers_for

    v4 = load_policy("ppo_residual_v4", "v4")
    obs = np.random.default_rng(0).normal(size=v4.model.observation_space.shape).astype(np.float32)
    full, no_task, no_step = v4.act(obs), v4.ablated("task").act(obs), v4.ablated("step").act(obs)
    assert np.count_nonzero(full) == 8
    assert np.array_equal(no_task, np.concatenate([np.zeros(6), full[6:]]))
    assert np.array_equal(no_step, np.concatenate([full[:6], np.zeros(2)]))
    assert v4.ablated("task").name == "v4-no-task" and np.array_equal(v4.act(obs), full)  # the original unchanged
    names = [c.name for c in controllers_for(["v4=ppo_residual_v4"], False, ("task", "step"))]
    assert names == ["baseline", "v4", "v4-no-task", "v4-no-step"]


@pytest.mark.parametrize("policy, part", [("ppo_residual_v1", "step"), ("ppo_residual_v4", "joint")])
def test_a_part_the_policy_lacks_is_named(policy, part):
    with pytest.raises(ValueError, match="ablate"):
        load_policy(policy).ablated(part)
