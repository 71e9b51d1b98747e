"""``resgait train``: PPO (or SAC, TQC, CrossQ) on ResidualGait, with VecNormalize statistics saved next to every
model."""

from __future__ import annotations

import functools
import json
import platform
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import torch
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv, VecMonitor, VecNormalize

from residual_gait import envs  # noqa: F401  (registers the env in this process)
from residual_gait.training.algorithms import algorithm_class, start_at_nominal
from residual_gait.training.anchor import REFERENCE_FILE, AnchoredPPO
from residual_gait.training.batch_vec_env import BatchVecEnv
from residual_gait.training.callbacks import PaperScenarioEvalCallback, RewardTermsCallback, WallTimeBudgetCallback
from residual_gait.training.config import dump_config, load_config, validate_config
from residual_gait.training.policy import CONFIG_FILE, METADATA_FILE, MODEL_FILE, VECNORMALIZE_FILE, evaluation_kwargs
from residual_gait.training.warm_start import check_source, warm_start

ACTIVATIONS = {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU, "elu": torch.nn.ELU}


def _make_env(env_id: str, **kwargs: Any) -> gym.Env:
    """Module-level env factory, so subprocess workers import ``envs`` (which registers the env) by themselves."""

    return gym.make(env_id, **kwargs)


def make_envs(config: dict[str, Any]) -> VecNormalize:
    """The vectorised, observation-normalised training envs: ``vec_env: batch`` steps them in one ``mujoco.batch``
    (``residual_gait.training.batch_vec_env``), ``dummy`` one after another, ``subproc`` in processes."""
    venv: VecEnv
    if config["vec_env"] == "batch":
        threads = {"threads": config["batch_threads"]} if config.get("batch_threads") else {}
        venv = VecMonitor(BatchVecEnv.make(config["env_id"], config["n_envs"], config["seed"], **threads,
                                           **config["env_kwargs"]))  # fmt: skip
    else:
        vec_cls = SubprocVecEnv if config["vec_env"] == "subproc" else DummyVecEnv
        factory = functools.partial(_make_env, config["env_id"], **config["env_kwargs"])
        venv = make_vec_env(factory, n_envs=config["n_envs"], seed=config["seed"], vec_env_cls=vec_cls)
    norm = config["normalize"]
    return VecNormalize(venv, norm_obs=norm["norm_obs"], norm_reward=norm["norm_reward"], clip_obs=norm["clip_obs"],
                        gamma=norm["gamma"])  # fmt: skip


def make_model(config: dict[str, Any], venv: VecEnv, tensorboard_dir: Path | None,
               verbose: int = 0) -> BaseAlgorithm:  # fmt: skip
    """The config's algorithm (``algo``, default PPO) with a policy that starts at the nominal gait: near-zero mean
    action, small std."""
    pol = config["policy"]
    if pol["activation"] not in ACTIVATIONS:
        raise ValueError(f"policy.activation={pol['activation']!r}; valid values are {', '.join(ACTIVATIONS)}")
    algo = config.get("algo", "ppo")
    model = training_class(config)(
        "MlpPolicy",
        venv,
        seed=config["seed"],
        device="cpu",
        verbose=verbose,
        tensorboard_log=str(tensorboard_dir) if tensorboard_dir else None,
        policy_kwargs={
            "net_arch": list(pol["net_arch"]),
            "activation_fn": ACTIVATIONS[pol["activation"]],
            "log_std_init": float(pol["log_std_init"]),
        },
        **config[algo],
    )
    start_at_nominal(model, float(pol.get("last_layer_gain", 0.01)), float(pol["log_std_init"]))
    return model


def training_class(config: dict[str, Any]) -> type[BaseAlgorithm]:
    """The class that trains ``config``: its ``algo``, or :class:`AnchoredPPO` with an ``anchor`` section."""
    return AnchoredPPO if config.get("anchor") is not None else algorithm_class(config.get("algo", "ppo"))


def metadata(config: dict[str, Any], model: BaseAlgorithm, wall_time: float, previous: dict | None) -> dict[str, Any]:
    """What the run directory records about how the model was made."""
    import importlib.metadata as im

    spec = gym.spec(config["env_id"])
    packages = {
        p: im.version(p) for p in ("residual-gait", "gymnasium", "mujoco", "stable-baselines3", "torch", "numpy")
    }
    return {
        "env_id": config["env_id"],
        "env_version": spec.version,
        "max_episode_steps": spec.max_episode_steps,
        "timesteps": int(model.num_timesteps),
        "wall_time_s": round(wall_time + (previous or {}).get("wall_time_s", 0.0), 1),
        "seed": config["seed"],
        "n_envs": config["n_envs"],
        "vec_env": config["vec_env"],
        "torch_threads": torch.get_num_threads(),
        "python": platform.python_version(),
        "packages": packages,
        "finished": time.strftime("%Y-%m-%dT%H:%M:%S"),
    }


def train(
    config_path: str | None = None,
    timesteps: int | None = None,
    n_envs: int | None = None,
    seed: int | None = None,
    out: str | None = None,
    resume: str | None = None,
    progress_bar: bool = True,
    verbose: int = 1,
    config: dict[str, Any] | None = None,
    on_evaluation: Callable[[dict[str, Any]], None] | None = None,
) -> Path:
    """Train (or resume) a run and return its directory.

    A run directory holds ``model.zip``, ``vecnormalize.pkl``, the resolved
    ``config.yaml``, ``metadata.json``, ``checkpoints/``, ``best/`` and
    TensorBoard logs in ``tb/``.

    Args:
        config: a config mapping to use instead of ``config_path`` (validated the same way).
        on_evaluation: called with each periodic evaluation's record (``metadata.json``'s ``eval_history``
            entries), for example to report it to Ray Tune (``resgait sweep``).
    """
    if resume:
        run = Path(resume)
        if not (run / MODEL_FILE).is_file():
            raise ValueError(f"resume={resume!r} has no {MODEL_FILE}")
        config = load_config(run / CONFIG_FILE, n_envs=n_envs, seed=seed)
        if config.get("anchor") is not None and not (run / REFERENCE_FILE).is_file():
            raise ValueError(f"resume={resume!r} has an anchor section but no {REFERENCE_FILE}: an anchor is set "
                             "when a run starts from init_from, and cannot be added on resume")  # fmt: skip
        previous = json.loads((run / METADATA_FILE).read_text()) if (run / METADATA_FILE).is_file() else None
    elif config is not None:
        config = dict(config)
        for key, value in (("total_timesteps", timesteps), ("n_envs", n_envs), ("seed", seed)):
            if value is not None:
                config[key] = value
        validate_config(config)
        run = Path(out) if out else Path("runs") / time.strftime("ppo_residual_%Y%m%d_%H%M%S")
        previous = None
    else:
        config = load_config(config_path, total_timesteps=timesteps, n_envs=n_envs, seed=seed)
        run = Path(out) if out else Path("runs") / time.strftime("ppo_residual_%Y%m%d_%H%M%S")
        previous = None
    if not resume and config.get("init_from") is not None:
        check_source(config["init_from"])  # before any env is built
    run.mkdir(parents=True, exist_ok=True)
    steps = timesteps if timesteps is not None else config["total_timesteps"]
    if config.get("torch_threads"):
        torch.set_num_threads(int(config["torch_threads"]))  # a small MLP on 2 cores: one thread is faster

    venv = make_envs(config)
    if resume:
        venv = VecNormalize.load(str(run / VECNORMALIZE_FILE), venv.venv)
        model = training_class(config).load(str(run / MODEL_FILE), env=venv, device="cpu",
                                            tensorboard_log=str(run / "tb"))  # fmt: skip
        if isinstance(model, AnchoredPPO):
            model.load_reference(run, float(config["anchor"]["kl_coef"]))
    else:
        model = make_model(config, venv, run / "tb", verbose=0 if progress_bar else verbose)
        if config.get("init_from") is not None:
            rows = warm_start(model, venv, config, config["init_from"])
            if isinstance(model, AnchoredPPO):
                model.set_anchor(float(config["anchor"]["kl_coef"]), rows)  # the warm start, frozen
                model.save_reference(run)
    dump_config(config, run / CONFIG_FILE)

    eval_cfg = config.get("eval", {})
    callbacks = [RewardTermsCallback()]
    if eval_cfg.get("freq"):
        env_kwargs = evaluation_kwargs(config["env_kwargs"])
        callbacks.append(PaperScenarioEvalCallback(env_kwargs, eval_cfg["scenarios"], int(eval_cfg["freq"]),
                                                   int(eval_cfg.get("episodes", 1)), run / "best",
                                                   config["env_id"],
                                                   (previous or {}).get("wall_time_s", 0.0),
                                                   on_evaluation))  # fmt: skip
    if config.get("checkpoint_freq"):
        every = max(int(config["checkpoint_freq"]) // config["n_envs"], 1)
        callbacks.append(
            CheckpointCallback(every, str(run / "checkpoints"), name_prefix="model", save_vecnormalize=True)
        )
    budget = None
    if config.get("max_wall_time_s"):
        budget = WallTimeBudgetCallback(float(config["max_wall_time_s"]), (previous or {}).get("wall_time_s", 0.0))
        callbacks.append(budget)
    for cb in callbacks:
        cb.verbose = verbose

    start = time.perf_counter()
    model.learn(steps, callback=CallbackList(callbacks), progress_bar=progress_bar, reset_num_timesteps=not resume,
                tb_log_name=config.get("algo", "ppo"))  # fmt: skip
    eval_cb = next((cb for cb in callbacks if isinstance(cb, PaperScenarioEvalCallback)), None)
    evaluated_last = eval_cb is not None and eval_cb.history and eval_cb.history[-1]["timesteps"] == model.num_timesteps
    if budget is not None and budget.stopped and eval_cb is not None and not evaluated_last:
        eval_cb.evaluate()  # the run's last policy, at the end of its budget, is on the learning curve too
    wall = time.perf_counter() - start
    model.save(run / MODEL_FILE)
    venv.save(str(run / VECNORMALIZE_FILE))
    meta = metadata(config, model, wall, previous)
    meta["stopped_by_wall_time_budget"] = bool(budget is not None and budget.stopped)
    if eval_cb is not None:
        meta["eval_history"] = (previous or {}).get("eval_history", []) + eval_cb.history
    (run / METADATA_FILE).write_text(json.dumps(meta, indent=2))
    venv.close()
    if verbose:
        print(f"run saved to {run}/ ({model.num_timesteps} timesteps, {wall:.0f} s)")
    return run
