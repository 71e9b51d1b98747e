"""training.config: defaults, overrides and validation."""

import pytest

from training.config import DEFAULT_CONFIG, load_config


def test_default_config_loads_and_overrides():
    """The shipped config loads; None overrides are ignored, others replace the file's values."""
    config = load_config(None, total_timesteps=None, seed=7)
    assert config["seed"] == 7
    assert config["env_id"] == "ResidualGait-v0"
    assert load_config(DEFAULT_CONFIG)["total_timesteps"] == config["total_timesteps"]


@pytest.mark.parametrize(
    ("override", "name"),
    [({"total_timesteps": 0}, "total_timesteps"), ({"n_envs": 0}, "n_envs"), ({"vec_env": "ray"}, "vec_env"),
     ({"seed": "x"}, "seed")],
)  # fmt: skip
def test_invalid_values_named(override, name):
    """Invalid values raise ValueError naming the key."""
    with pytest.raises(ValueError, match=name):
        load_config(None, **override)


def test_missing_file():
    """A missing config file is a clear error."""
    with pytest.raises(ValueError, match="does not exist"):
        load_config("/nonexistent.yaml")


def test_experiment_configs_load_and_build_envs():
    """Every committed experiment config is valid and its env arguments build the env."""
    from envs.residual_gait import ResidualGaitEnv

    paths = sorted((DEFAULT_CONFIG.parent / "experiments").glob("*.yaml"))
    assert paths
    for path in paths:
        config = load_config(path)
        ResidualGaitEnv(**config["env_kwargs"])
