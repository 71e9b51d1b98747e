"""Warm starts (config key ``init_from``): a new PPO run whose policy begins as a trained run's.

The trained run may see a prefix of the new run's observation and act on a prefix of its action. That is how the
v2 stack extends v1: ``action_mode="task+step"`` appends :data:`~residual_gait.envs.residual_gait.STEP_OBSERVATIONS`
entries to v1's 55-entry observation and two step residuals to its six task-space ones. After :func:`warm_start`:

* on the shared entries, the new policy's mean action and value are the trained run's, to float32 rounding;
* the new observation entries enter both networks with zero weight, and so do the shared entries that were constant
  in the source's training (:func:`~residual_gait.training.policy.constant_inputs`): their weights never learned
  anything;
* the new actions' mean starts at exactly zero (their last-layer rows are zero), with the fresh model's initial log
  std (``policy.log_std_init``);
* the VecNormalize statistics of the shared entries and of the return are the trained run's. The new entries' mean
  and variance are measured on one rollout of the warm-started policy (``rollout_steps`` control steps of every
  env, without updating the rest), and the trained run's sample count is kept, so no statistic jumps in the first
  updates. The constant shared entries are measured in the same rollout.
  With ``normalize.keep_source_statistics``, the shared entries that were not constant keep the source's
  statistics for the whole run (:class:`PartlyFrozenRunningMeanStd`), so the policy's shared weights go on reading
  the raw observation as the source did, whatever the new run's episodes look like.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
import yaml
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env import VecNormalize

from residual_gait.training.policy import CONFIG_FILE, MODEL_FILE, VECNORMALIZE_FILE, constant_inputs, resolve_run

INPUT_LAYERS = ("mlp_extractor.policy_net.0.weight", "mlp_extractor.value_net.0.weight")
"""Parameters whose columns are the observation's entries."""
OUTPUT_PARAMETERS = ("action_net.weight", "action_net.bias", "log_std")
"""Parameters whose rows are the action's entries."""
MIN_VARIANCE = 1e-4
"""Floor of a new entry's measured variance (1 cm or 10 ms squared), so that an entry the rollout saw constant is not
normalised by a zero variance. A shift of 0.1 m or more is still clipped (±10) until the statistics catch up, which
the kept sample count makes slow."""


def check_source(source: str | Path) -> Path:
    """The run directory ``source`` names (a folder or a shipped policy's name), checked before anything is built.

    Raises:
        ValueError: it lacks a file a warm start reads, or it is not a PPO run.
    """
    run = resolve_run(source)
    for required in (MODEL_FILE, VECNORMALIZE_FILE, CONFIG_FILE):
        if not (run / required).is_file():
            raise ValueError(f"init_from={str(source)!r} has no {required}; give a run directory written by resgait "
                             "train, or a shipped policy's name")  # fmt: skip
    algo = yaml.safe_load((run / CONFIG_FILE).read_text()).get("algo", "ppo")
    if algo != "ppo":
        raise ValueError(f"init_from={str(source)!r} is a {algo} run; warm starts take PPO runs only")
    return run


def action_mode(config: dict[str, Any]) -> str:
    """The ``action_mode`` a config's env runs with: its ``env_kwargs``, else its id's registered default."""
    kwargs = {**(gym.spec(config["env_id"]).kwargs or {}), **config["env_kwargs"]}
    return str(kwargs.get("action_mode", "task"))


def warm_start(model: BaseAlgorithm, venv: VecNormalize, config: dict[str, Any], source: str | Path,
               rollout_steps: int = 256) -> int:  # fmt: skip
    """Load the trained run ``source`` into the fresh PPO ``model`` and its training ``venv`` (see the module), and
    return the source's number of actions (the rows an ``anchor`` holds).

    Args:
        config: the new run's config (its env's ``action_mode`` must extend the source's).
        rollout_steps: control steps per env of the rollout that measures the new observation entries' statistics.

    Raises:
        ValueError: the source's networks, observation or action do not fit the new run's.
    """
    from stable_baselines3 import PPO

    run = check_source(source)  # the new run's algo is PPO: validate_config checks it with init_from
    source_mode, target_mode = action_mode(yaml.safe_load((run / CONFIG_FILE).read_text())), action_mode(config)
    if target_mode.split("+")[: len(source_mode.split("+"))] != source_mode.split("+"):
        raise ValueError(f"init_from={str(source)!r} acts in action_mode={source_mode!r}, which "  # fmt: skip
                         f"action_mode={target_mode!r} does not extend; valid: the same mode or task -> task+step")
    trained = PPO.load(str(run / MODEL_FILE), device="cpu").policy.state_dict()
    fresh = model.policy.state_dict()
    n_obs, n_act = trained[INPUT_LAYERS[0]].shape[1], trained["log_std"].shape[0]
    if n_obs > fresh[INPUT_LAYERS[0]].shape[1] or n_act > fresh["log_std"].shape[0]:
        raise ValueError(f"init_from={str(source)!r} has {n_obs} observations and {n_act} actions; the new run has "
                         f"{fresh[INPUT_LAYERS[0]].shape[1]} and {fresh['log_std'].shape[0]}: valid are at most as "
                         "many")  # fmt: skip
    with (run / VECNORMALIZE_FILE).open("rb") as f:
        trained_norm: VecNormalize = pickle.load(f)
    constant = np.array(sorted(constant_inputs(trained_norm)), dtype=int)  # v1's T_ds: 0.1 s in every walk
    loaded = {}
    for name, value in fresh.items():
        if name not in trained:
            raise ValueError(f"init_from={str(source)!r} has no parameter {name}: another network")
        old, new = trained[name], value.clone()
        if name in INPUT_LAYERS:  # the observation's columns may grow
            fits = old.shape[0] == new.shape[0]
        elif name in OUTPUT_PARAMETERS:  # the action's rows may grow
            fits = old.shape[1:] == new.shape[1:]
        else:
            fits = old.shape == new.shape
        if not fits:
            raise ValueError(f"init_from={str(source)!r}: {name} has shape {tuple(old.shape)}, the new run's "
                             f"{tuple(new.shape)}; policy.net_arch must be the source's")  # fmt: skip
        if name in INPUT_LAYERS:
            new[:, :n_obs], new[:, n_obs:] = old, 0.0
            new[:, constant] = 0.0
        elif name in OUTPUT_PARAMETERS:
            new[:n_act] = old
            if name != "log_std":
                new[n_act:] = 0.0  # the new actions start at exactly zero: the source's policy on the new env
        else:
            new = old.clone()
        loaded[name] = new
    model.policy.load_state_dict(loaded)
    _load_normalization(venv, model, trained_norm, n_obs, constant, rollout_steps,
                        bool(config["normalize"].get("keep_source_statistics", False)))
    return int(n_act)


def _load_normalization(venv: VecNormalize, model: BaseAlgorithm, trained: VecNormalize, n_obs: int,
                        constant: np.ndarray, rollout_steps: int, keep_source_statistics: bool) -> None:  # fmt: skip
    """The source's observation and return statistics; the new and the constant entries' measured on one
    warm-started rollout; with ``keep_source_statistics``, the other shared entries frozen at the source's."""
    if trained.clip_obs != venv.clip_obs or trained.gamma != venv.gamma:
        raise ValueError(f"init_from's VecNormalize has clip_obs={trained.clip_obs}, gamma={trained.gamma}; the new "
                         f"run's normalize section has {venv.clip_obs}, {venv.gamma}: valid is the same")  # fmt: skip
    obs_rms = venv.obs_rms
    assert isinstance(obs_rms, RunningMeanStd)  # a Box observation: one statistic, not a dict of them
    obs_rms.mean[:n_obs], obs_rms.var[:n_obs] = trained.obs_rms.mean, trained.obs_rms.var
    obs_rms.count = trained.obs_rms.count
    venv.ret_rms = trained.ret_rms
    measured = np.concatenate([constant, np.arange(n_obs, obs_rms.mean.shape[0])])
    if measured.size and rollout_steps > 0:
        samples = _rollout(venv, model, rollout_steps)[:, measured]
        obs_rms.mean[measured] = samples.mean(axis=0)
        obs_rms.var[measured] = np.maximum(samples.var(axis=0), MIN_VARIANCE)
    if keep_source_statistics:
        kept = np.setdiff1d(np.arange(n_obs), constant)
        venv.obs_rms = PartlyFrozenRunningMeanStd(obs_rms.mean, obs_rms.var, obs_rms.count, kept)


class PartlyFrozenRunningMeanStd(RunningMeanStd):
    """SB3's running mean and variance, except at the ``frozen`` entries, which keep their values.

    A run's ``vecnormalize.pkl`` then holds this class, so loading it needs ``residual_gait`` installed.
    """

    def __init__(self, mean: np.ndarray, var: np.ndarray, count: float, frozen: np.ndarray) -> None:
        super().__init__(shape=mean.shape)
        self.mean, self.var, self.count = mean.copy(), var.copy(), count
        self.frozen = np.asarray(frozen, dtype=int)

    def update_from_moments(self, batch_mean: np.ndarray, batch_var: np.ndarray, batch_count: float) -> None:
        mean, var = self.mean[self.frozen].copy(), self.var[self.frozen].copy()
        super().update_from_moments(batch_mean, batch_var, batch_count)
        self.mean[self.frozen], self.var[self.frozen] = mean, var

    def copy(self) -> PartlyFrozenRunningMeanStd:
        return PartlyFrozenRunningMeanStd(self.mean, self.var, float(self.count), self.frozen)


def _rollout(venv: VecNormalize, model: BaseAlgorithm, steps: int) -> np.ndarray:
    """Raw observations of ``steps`` deterministic control steps of every env, with the statistics frozen."""
    training, venv.training = venv.training, False
    obs = venv.reset()
    raw = [np.asarray(venv.get_original_obs())]
    with torch.no_grad():
        for _ in range(steps - 1):
            action, _ = model.predict(obs, deterministic=True)
            obs = venv.step(action)[0]
            raw.append(np.asarray(venv.get_original_obs()))
    venv.training = training
    return np.concatenate(raw).astype(np.float64)
