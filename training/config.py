"""Training configuration: a plain YAML file, with command-line overrides."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import yaml

from residual_gait.training.algorithms import ALGORITHMS, configurable

DEFAULT_CONFIG = Path(__file__).parent / "configs" / "ppo_residual_v1.yaml"
"""``resgait train``'s config without --config: the shipped v1 residual's (the v0 one is ``ppo_residual.yaml``)."""
VEC_ENVS = ("batch", "dummy", "subproc")


def load_config(path: str | Path | None = None, **overrides: Any) -> dict[str, Any]:
    """Read a config (the default one if ``path`` is None) and apply top-level overrides that are not None.

    Raises:
        ValueError: the file is missing required keys or has invalid values.
    """
    path = Path(path) if path else DEFAULT_CONFIG
    if not path.is_file():
        raise ValueError(f"config={str(path)!r} does not exist")
    config = yaml.safe_load(path.read_text())
    if not isinstance(config, dict):
        raise ValueError(f"config={str(path)!r} is not a YAML mapping")
    config = copy.deepcopy(config)
    for key, value in overrides.items():
        if value is not None:
            config[key] = value
    validate_config(config)
    return config


TOP_LEVEL_KEYS = {"env_id", "env_kwargs", "seed", "total_timesteps", "n_envs", "vec_env", "normalize", "algo", "ppo",
                  "sac", "tqc", "crossq", "policy", "eval", "checkpoint_freq", "torch_threads",
                  "batch_threads", "max_wall_time_s", "init_from", "anchor"}  # fmt: skip
NORMALIZE_KEYS = {"norm_obs", "norm_reward", "clip_obs", "gamma", "keep_source_statistics"}
POLICY_KEYS = {"net_arch", "activation", "log_std_init", "last_layer_gain"}
EVAL_KEYS = {"freq", "episodes", "scenarios"}
ANCHOR_KEYS = {"kl_coef"}


def validate_config(config: dict[str, Any]) -> None:
    """Check every key the trainer reads, before any env or model is built: unknown keys at any level and values
    out of range are errors that name the key and its valid range."""
    algo = config.get("algo", "ppo")
    if algo not in ALGORITHMS:
        raise ValueError(f"algo={algo!r} is unknown; valid values are {', '.join(ALGORITHMS)}")
    required = ("env_id", "env_kwargs", "seed", "total_timesteps", "n_envs", "vec_env", "normalize", algo, "policy")
    missing = [k for k in required if k not in config]
    if missing:
        raise ValueError(f"config is missing keys: {', '.join(missing)}")
    _known("config", config, TOP_LEVEL_KEYS)
    if not isinstance(config["total_timesteps"], int) or config["total_timesteps"] < 0:
        raise ValueError(f"total_timesteps={config['total_timesteps']!r}; valid range is integers >= 0 (0 saves the "
                         "initial policy: with init_from, the warm start)")  # fmt: skip
    if not isinstance(config["n_envs"], int) or not 1 <= config["n_envs"] <= 64:
        raise ValueError(f"n_envs={config['n_envs']!r}; valid range is integers [1, 64]")
    if config["vec_env"] not in VEC_ENVS:
        raise ValueError(f"vec_env={config['vec_env']!r}; valid values are {', '.join(VEC_ENVS)}")
    if not isinstance(config["seed"], int):
        raise ValueError(f"seed={config['seed']!r}; valid values are integers")
    for key in ("torch_threads", "batch_threads"):
        threads = config.get(key)
        if threads is not None and (not isinstance(threads, int) or not 1 <= threads <= 64):
            raise ValueError(f"{key}={threads!r}; valid range is integers [1, 64]")
    budget = config.get("max_wall_time_s")
    if budget is not None and (isinstance(budget, bool) or not isinstance(budget, (int, float)) or budget <= 0):
        raise ValueError(f"max_wall_time_s={budget!r}; valid values are null or a number of seconds > 0")
    from gymnasium.envs.registration import registry

    from residual_gait import envs  # noqa: F401  (registers the ResidualGait ids)

    if config["env_id"] not in registry or not str(config["env_id"]).startswith("ResidualGait-"):
        valid = ", ".join(sorted(k for k in registry if k.startswith("ResidualGait-")))
        raise ValueError(f"env_id={config['env_id']!r} is unknown; valid ids are {valid}")
    from residual_gait.envs.residual_gait import env_keywords

    _known("env_kwargs", config["env_kwargs"], env_keywords())
    _known("normalize", config["normalize"], NORMALIZE_KEYS)
    _known("policy", config["policy"], POLICY_KEYS)
    _known("eval", config.get("eval") or {}, EVAL_KEYS)
    _known(algo, config[algo], configurable(algo))
    for key in ("learning_rate", "gamma", "gae_lambda", "clip_range", "tau"):
        value = config[algo].get(key)
        if value is not None and not (isinstance(value, (int, float)) and 0 < value <= 1):
            raise ValueError(f"{algo}.{key}={value!r} is out of range; valid range is (0, 1]")
    for key in ("n_steps", "batch_size", "n_epochs", "buffer_size", "gradient_steps"):
        value = config[algo].get(key)
        if value is not None and (not isinstance(value, int) or value < 1):
            raise ValueError(f"{algo}.{key}={value!r} is out of range; valid range is integers >= 1")
    if config.get("init_from") is not None:  # the run it names is checked when a run starts (not on resume)
        if not isinstance(config["init_from"], str):
            raise ValueError(f"init_from={config['init_from']!r}; valid values are null or a run directory")
        if algo != "ppo":
            raise ValueError(f"init_from is set, but algo={algo!r}; warm starts train PPO only (algo: ppo)")
        if not config["normalize"].get("norm_obs", True):
            raise ValueError("init_from is set, but normalize.norm_obs is false; a warm start loads the source's "
                             "observation statistics (norm_obs: true)")  # fmt: skip
        if config[algo].get("use_sde"):
            raise ValueError("init_from is set with ppo.use_sde: true; warm starts take a state-independent std "
                             "(use_sde: false)")  # fmt: skip
    keep = config["normalize"].get("keep_source_statistics", False)
    if not isinstance(keep, bool) or (keep and config.get("init_from") is None):
        raise ValueError(f"normalize.keep_source_statistics={keep!r}; valid values are false, or true with init_from")
    if config.get("anchor") is not None:
        _known("anchor", config["anchor"], ANCHOR_KEYS)
        coef = config["anchor"].get("kl_coef")
        if isinstance(coef, bool) or not isinstance(coef, (int, float)) or not 0 <= coef < math.inf:
            raise ValueError(f"anchor.kl_coef={coef!r}; valid range is finite numbers >= 0")
        if config.get("init_from") is None:
            raise ValueError("anchor is set, but init_from is not: the anchor holds a warm start's actions")
    eval_cfg = config.get("eval") or {}
    if eval_cfg.get("freq") is not None and (not isinstance(eval_cfg["freq"], int) or eval_cfg["freq"] < 0):
        raise ValueError(f"eval.freq={eval_cfg['freq']!r}; valid range is integers >= 0")


def _known(section: str, values: dict[str, Any], valid: set[str]) -> None:
    if not isinstance(values, dict):
        raise ValueError(f"{section} must be a mapping, got {values!r}")
    unknown = sorted(set(values) - valid)
    if unknown:
        raise ValueError(f"{section}: unknown keys {unknown}; valid keys are {', '.join(sorted(valid))}")


def dump_config(config: dict[str, Any], path: Path) -> None:
    """Write the resolved config next to a model."""
    path.write_text(yaml.safe_dump(config, sort_keys=False))
