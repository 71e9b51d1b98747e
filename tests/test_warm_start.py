"""training.warm_start: a v2 (task+step) run warm-started from the shipped v1 residual acts as v1 on the task residuals,
exactly zero on the step residual, and values as v1 does; mismatched sources are named errors."""

import copy
import pickle

import numpy as np
import pytest
import torch
import yaml
from stable_baselines3 import PPO

from residual_gait.envs.observation import NEXT_STEP
from residual_gait.training.config import validate_config
from residual_gait.training.policy import CONSTANT_VARIANCE, PRETRAINED, load_policy, read_metadata
from residual_gait.training.train import make_envs, make_model, train
from residual_gait.training.warm_start import MIN_VARIANCE, PartlyFrozenRunningMeanStd, warm_start

SOURCE = PRETRAINED / "ppo_residual_v1"
CONSTANT = NEXT_STEP + 2
"""The next step's T_ds: 0.1 s in every one of v1's training walks."""
V2_CONFIG = {
    "env_id": "ResidualGait-v2",
    "env_kwargs": {"scenario": "random-v2"},
    "seed": 3,
    "total_timesteps": 512,
    "n_envs": 2,
    "vec_env": "dummy",
    "normalize": {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0, "gamma": 0.99},
    "ppo": {"n_steps": 256, "batch_size": 128, "n_epochs": 1},
    "policy": {"net_arch": [64, 64], "activation": "tanh", "log_std_init": -2.3, "last_layer_gain": 0.01},
    "init_from": str(SOURCE),
}


@pytest.fixture(scope="module")
def warm():
    validate_config(V2_CONFIG)
    venv = make_envs(V2_CONFIG)
    model = make_model(V2_CONFIG, venv, None)
    warm_start(model, venv, V2_CONFIG, SOURCE, rollout_steps=30)
    yield model, venv
    venv.close()


@pytest.fixture(scope="module")
def source():
    with (SOURCE / "vecnormalize.pkl").open("rb") as f:
        normalizer = pickle.load(f)
    return PPO.load(str(SOURCE / "model.zip"), device="cpu"), normalizer


def _normalized(normalizer, raw):
    return np.clip((raw - normalizer.obs_rms.mean) / np.sqrt(normalizer.obs_rms.var + normalizer.epsilon),
                   -normalizer.clip_obs, normalizer.clip_obs).astype(np.float32)  # fmt: skip


def _actions_and_values(model, normalizer, raw):
    with torch.no_grad():
        obs = torch.as_tensor(_normalized(normalizer, raw))
        return model.policy.get_distribution(obs).distribution.mean.numpy(), model.policy.predict_values(obs).numpy()


def _observations(venv, v1_norm, n=64):
    """Raw observations around the warm start's statistics, with v1's constant entry at its one value."""
    rng = np.random.default_rng(0)
    raw = venv.obs_rms.mean + rng.normal(size=(n, venv.obs_rms.mean.size)) * np.sqrt(venv.obs_rms.var)
    raw[:, CONSTANT] = v1_norm.obs_rms.mean[CONSTANT]
    return raw


def test_acts_and_values_as_the_source(warm, source):
    """On 64 observations around the source's statistics (the new entries anywhere in their range), the task action
    and the value are the source's to float32 rounding, and the step action is exactly zero."""
    (model, venv), (v1, v1_norm) = warm, source
    raw = _observations(venv, v1_norm)
    with torch.no_grad():
        new_obs = torch.as_tensor(_normalized(venv, raw))
        old_obs = torch.as_tensor(_normalized(v1_norm, raw[:, :55]))
        new_action = model.policy.get_distribution(new_obs).distribution.mean.numpy()
        old_action = v1.policy.get_distribution(old_obs).distribution.mean.numpy()
        new_value, old_value = model.policy.predict_values(new_obs).numpy(), v1.policy.predict_values(old_obs).numpy()
    assert np.abs(old_action).max() > 0.05  # the check sees a policy that acts, not zeros
    np.testing.assert_allclose(new_action[:, :6], old_action, atol=1e-5)
    assert np.all(new_action[:, 6:] == 0.0)
    np.testing.assert_allclose(new_value, old_value, atol=1e-4 * max(1.0, np.abs(old_value).max()))


def test_log_std_and_statistics(warm, source):
    """The task actions' log std and the shared statistics are the source's; the step residual's log std is the
    config's, and the new entries' variances are measured (floored), with the source's sample count."""
    (model, venv), (v1, v1_norm) = warm, source
    log_std = model.policy.log_std.detach().numpy()
    np.testing.assert_array_equal(log_std[:6], v1.policy.log_std.detach().numpy())
    np.testing.assert_allclose(log_std[6:], -2.3)
    shared = np.arange(55) != CONSTANT
    np.testing.assert_array_equal(venv.obs_rms.mean[:55][shared], v1_norm.obs_rms.mean[shared])
    np.testing.assert_array_equal(venv.obs_rms.var[:55][shared], v1_norm.obs_rms.var[shared])
    assert venv.obs_rms.count == v1_norm.obs_rms.count and venv.ret_rms.var == v1_norm.ret_rms.var
    assert np.all(venv.obs_rms.var[55:] >= MIN_VARIANCE) and not np.allclose(venv.obs_rms.mean[55:], 0.0)
    assert venv.training  # the rollout froze the statistics only while it ran


def test_entry_constant_in_the_source_is_a_new_entry(warm, source):
    """v1 trained with T_ds = 0.1 s in every walk: its normalised next double-support time is 0 there, and hits the
    clip (±10) at any other value. The warm start gives that entry zero weight and measured statistics, so T_ds =
    0.2 s leaves the warm-started policy as it is at 0.1 s, while v1's own action moves."""
    (model, venv), (v1, v1_norm) = warm, source
    assert v1_norm.obs_rms.var[CONSTANT] < CONSTANT_VARIANCE and venv.obs_rms.var[CONSTANT] >= MIN_VARIANCE
    raw = _observations(venv, v1_norm, 8)
    other = raw.copy()
    other[:, CONSTANT] = 0.2
    np.testing.assert_array_equal(_actions_and_values(model, venv, other)[0], _actions_and_values(model, venv, raw)[0])
    moved = _actions_and_values(v1, v1_norm, other[:, :55])[0] - _actions_and_values(v1, v1_norm, raw[:, :55])[0]
    assert np.abs(moved).max() > 0.05


def _config(**changes):
    config = copy.deepcopy(V2_CONFIG)
    for key, value in changes.items():
        if key in ("action_mode",):
            config["env_kwargs"][key] = value
        elif key == "net_arch":
            config["policy"]["net_arch"] = value
        else:
            config[key] = value
    return config


@pytest.mark.parametrize("changes, named", [
    ({"action_mode": "joint"}, "action_mode"),
    ({"net_arch": [32, 32]}, "net_arch"),
])  # fmt: skip
def test_source_that_does_not_fit_is_named(changes, named):
    config = _config(**changes)
    venv = make_envs(config)
    try:
        model = make_model(config, venv, None)
        with pytest.raises(ValueError, match=named):
            warm_start(model, venv, config, SOURCE, rollout_steps=2)
    finally:
        venv.close()


def test_missing_source_named_before_any_env(tmp_path, monkeypatch):
    """A missing source, or a warm start of another algorithm, is named before any env is built."""
    import residual_gait.training.train as train_module

    def no_envs(config):
        raise AssertionError("an env was built")

    monkeypatch.setattr(train_module, "make_envs", no_envs)
    with pytest.raises(ValueError, match="init_from"):
        train(config=_config(init_from=str(tmp_path / "nothing")), out=str(tmp_path / "run"), progress_bar=False)
    with pytest.raises(ValueError, match="algo='sac'"):
        validate_config({**_config(algo="sac"), "sac": {}})


def test_train_zero_steps_saves_the_warm_start(tmp_path):
    """``resgait train --timesteps 0`` saves the warm-started policy: loaded as a run, it acts as v1 does."""
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(_config(total_timesteps=0)))
    run = train(str(path), out=str(tmp_path / "run"), progress_bar=False, verbose=0)
    warm, v1 = load_policy(run), load_policy(SOURCE)
    obs = warm.normalizer.obs_rms.mean + 0.5 * np.sqrt(warm.normalizer.obs_rms.var)
    obs[CONSTANT] = v1.normalizer.obs_rms.mean[CONSTANT]
    np.testing.assert_allclose(warm.act(obs.astype(np.float32))[:6], v1.act(obs[:55].astype(np.float32)), atol=1e-5)
    assert read_metadata(run)["timesteps"] == 0


def test_train_warm_started(tmp_path):
    """``resgait train`` with ``init_from`` trains from the source and records it in the run's config."""
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(_config()))
    run = train(str(path), out=str(tmp_path / "run"), progress_bar=False, verbose=0)
    assert yaml.safe_load((run / "config.yaml").read_text())["init_from"] == str(SOURCE)
    assert read_metadata(run)["timesteps"] == 512


def test_partly_frozen_statistics_keep_their_entries():
    stats = PartlyFrozenRunningMeanStd(np.zeros(3), np.ones(3), 10.0, frozen=np.array([0, 2]))
    stats.update(np.full((5, 3), 4.0))
    stats.combine(stats.copy())
    np.testing.assert_array_equal(stats.mean[[0, 2]], 0.0)
    np.testing.assert_array_equal(stats.var[[0, 2]], 1.0)
    assert stats.mean[1] == pytest.approx(4.0 * 5 / 15) and stats.count == 30


def test_train_keeps_the_source_statistics(tmp_path):
    """With normalize.keep_source_statistics the shared entries keep v1's statistics through training (all but
    v1's constant T_ds, which is measured); the new entries and the sample count move on."""
    config = _config()
    config["normalize"] = {**config["normalize"], "keep_source_statistics": True}
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    run = train(str(path), out=str(tmp_path / "run"), progress_bar=False, verbose=0)
    with (run / "vecnormalize.pkl").open("rb") as f:
        trained = pickle.load(f).obs_rms
    with (SOURCE / "vecnormalize.pkl").open("rb") as f:
        v1 = pickle.load(f).obs_rms
    kept = np.setdiff1d(np.arange(55), [CONSTANT])
    np.testing.assert_array_equal(trained.mean[kept], v1.mean[kept])
    np.testing.assert_array_equal(trained.var[kept], v1.var[kept])
    assert isinstance(trained, PartlyFrozenRunningMeanStd) and trained.count > v1.count
    assert trained.var[CONSTANT] > 1e-6  # measured: other walks' T_ds
    new = slice(55, None)  # the step entries move on with training; the kept ones survive --resume
    train(resume=str(run), timesteps=256, progress_bar=False, verbose=0)
    with (run / "vecnormalize.pkl").open("rb") as f:
        resumed = pickle.load(f).obs_rms
    np.testing.assert_array_equal(resumed.mean[kept], v1.mean[kept])
    assert not np.array_equal(resumed.mean[new], trained.mean[new])
    with pytest.raises(ValueError, match="keep_source_statistics"):
        validate_config({**config, "init_from": None})
