"""Training configuration: a plain YAML file, with command-line overrides."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

DEFAULT_CONFIG = Path(__file__).parent / "configs" / "ppo_residual.yaml"
VEC_ENVS = ("subproc", "dummy")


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


def validate_config(config: dict[str, Any]) -> None:
    """Check the keys the trainer relies on, with messages naming the key and its valid range."""
    required = ("env_id", "env_kwargs", "seed", "total_timesteps", "n_envs", "vec_env", "normalize", "ppo", "policy")
    missing = [k for k in required if k not in config]
    if missing:
        raise ValueError(f"config is missing keys: {', '.join(missing)}")
    if not isinstance(config["total_timesteps"], int) or config["total_timesteps"] < 1:
        raise ValueError(f"total_timesteps={config['total_timesteps']!r}; valid range is integers >= 1")
    if not isinstance(config["n_envs"], int) or not 1 <= config["n_envs"] <= 64:
        raise ValueError(f"n_envs={config['n_envs']!r}; valid range is integers [1, 64]")
    if config["vec_env"] not in VEC_ENVS:
        raise ValueError(f"vec_env={config['vec_env']!r}; valid values are {', '.join(VEC_ENVS)}")
    if not isinstance(config["seed"], int):
        raise ValueError(f"seed={config['seed']!r}; valid values are integers")


def dump_config(config: dict[str, Any], path: Path) -> None:
    """Write the resolved config next to a model."""
    path.write_text(yaml.safe_dump(config, sort_keys=False))
