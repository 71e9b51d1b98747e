"""training.config: defaults, overrides and validation."""

import pytest

from residual_gait.training.config import DEFAULT_CONFIG, load_config


def test_default_config_loads_and_overrides():
    """The shipped config loads; None overrides are ignored, others replace the file's values."""
    config = load_config(None, total_timesteps=None, seed=7)
    assert config["seed"] == 7
    assert config["env_id"] == "ResidualGait-v1"
    assert load_config(DEFAULT_CONFIG)["total_timesteps"] == config["total_timesteps"]


@pytest.mark.parametrize(
    ("override", "name"),
    [({"total_timesteps": -1}, "total_timesteps"), ({"n_envs": 0}, "n_envs"), ({"vec_env": "ray"}, "vec_env"),
     ({"seed": "x"}, "seed")],
)  # fmt: skip
def test_invalid_values_named(override, name):
    """Invalid values raise ValueError naming the key."""
    with pytest.raises(ValueError, match=name):
        load_config(None, **override)


@pytest.mark.parametrize(
    ("section", "key"),
    [(None, "learnig_rate"), ("env_kwargs", "zmp_sigmaa"), ("ppo", "n_step"), ("policy", "net"), ("normalize", "clip")],
)  # fmt: skip
def test_unknown_keys_named(tmp_path, section, key):
    """An unknown key at the top level or in any section fails before training, naming the key."""
    import yaml

    config = yaml.safe_load(DEFAULT_CONFIG.read_text())
    (config if section is None else config[section])[key] = 1
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    with pytest.raises(ValueError, match=key):
        load_config(path)


@pytest.mark.parametrize(
    ("change", "name"),
    [({"ppo": {"learning_rate": 3.0}}, "learning_rate"), ({"ppo": {"n_epochs": 0}}, "n_epochs"),
     ({"torch_threads": 0}, "torch_threads"), ({"env_id": "Walker2d-v5"}, "env_id"),
     ({"max_wall_time_s": 0}, "max_wall_time_s"), ({"max_wall_time_s": "5m"}, "max_wall_time_s")],
)  # fmt: skip
def test_out_of_range_values_named(tmp_path, change, name):
    """Values out of range fail before training, naming the key and its valid range."""
    import yaml

    config = yaml.safe_load(DEFAULT_CONFIG.read_text())
    for key, value in change.items():
        if isinstance(value, dict):
            config[key].update(value)
        else:
            config[key] = value
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    with pytest.raises(ValueError, match=name):
        load_config(path)


def test_missing_file():
    """A missing config file is a clear error."""
    with pytest.raises(ValueError, match="does not exist"):
        load_config("/nonexistent.yaml")


def test_experiment_configs_load_and_build_envs():
    """Every committed config (shipped and experiments) is valid and its env id and arguments build the env."""
    import gymnasium as gym

    from residual_gait import envs  # noqa: F401

    folder = DEFAULT_CONFIG.parent
    paths = sorted((folder / "experiments").glob("*.yaml")) + sorted(folder.glob("*.yaml"))
    assert len(paths) > 10
    for path in paths:
        config = load_config(path)
        gym.make(config["env_id"], **config["env_kwargs"])


def test_configs_and_gains_files_that_write_out_stepper_gains_name_every_gain():
    """A config's ``stepping_gains`` and a results gains file name every stepper gain, so that a re-tuned committed
    value (``envs/assets/stepping.yaml``) never leaks into a recorded run through a gain they leave out."""
    from dataclasses import fields
    from pathlib import Path

    import yaml

    from residual_gait.envs.stepping import SteppingGains

    every = {f.name for f in fields(SteppingGains)}
    folder = DEFAULT_CONFIG.parent
    for path in sorted((folder / "experiments").glob("*.yaml")) + sorted(folder.glob("*.yaml")):
        gains = load_config(path)["env_kwargs"].get("stepping_gains")
        if isinstance(gains, dict):
            assert set(gains) == every, path.name
    results = sorted((Path(__file__).parents[1] / "training/results").rglob("stepping_gains*.yaml"))
    assert len(results) >= 4
    for path in results:
        for nominal, entry in yaml.safe_load(path.read_text()).items():
            assert set(entry) == every, f"{path.name}: {nominal}"
