"""Loading and running residual policies: an SB3 model with its VecNormalize statistics, or the zero residual."""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml

from residual_gait.envs.realism import REALISM_PARAMETERS

PRETRAINED = Path(__file__).parent / "pretrained"
"""The shipped policies, installed with the package: ``--policy ppo_residual_v1`` finds them by name."""
MODEL_FILE = "model.zip"
VECNORMALIZE_FILE = "vecnormalize.pkl"
CONFIG_FILE = "config.yaml"
METADATA_FILE = "metadata.json"
TRAINING_ONLY_KWARGS = ("scenario", "start", "push_impulse", "push_probability", "realism",
                        "realism_randomization", "realism_probability", *REALISM_PARAMETERS)  # fmt: skip
"""Env keywords of a training config that evaluation leaves out: evaluations walk the scenario they name, started
already walking, with no random pushes (``resgait envelope`` pushes on purpose) and clean sensors and ground
(``--realism PRESET`` asks for them)."""


def evaluation_kwargs(env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """A training config's env keywords without :data:`TRAINING_ONLY_KWARGS`."""
    return {k: v for k, v in env_kwargs.items() if k not in TRAINING_ONLY_KWARGS}


ACTION_PARTS = {"task": slice(0, 6), "step": slice(6, 8)}
"""The parts of a policy's action: the six task-space (or joint) residuals, and the step residual (landing,
touchdown) of ``action_mode="task+step"``."""


@dataclass
class Policy:
    """What acts in an evaluation episode.

    Attributes:
        name: label in tables and plots.
        env_kwargs: the env arguments it was trained with, less :data:`TRAINING_ONLY_KWARGS`.
        env_id: the registered env it was trained on (``ResidualGait-v0`` or ``-v1``; their defaults differ).
        model: an SB3 model, or None for the zero residual (the nominal baseline).
        normalizer: the run's VecNormalize, in evaluation mode (no updates).
        constant_inputs: observation entries that never varied in the run's training: {index: value}. The first
            time one of them differs, :meth:`act` warns (the policy's weights for it never learned anything).
        zeroed: parts of the action :meth:`act` sets to zero (:data:`ACTION_PARTS`), for an ablation.
    """

    name: str
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    env_id: str = "ResidualGait-v0"
    model: Any = None
    normalizer: Any = None
    constant_inputs: dict[int, float] = field(default_factory=dict)
    zeroed: tuple[str, ...] = ()
    _warned: bool = field(default=False, repr=False)

    @property
    def is_baseline(self) -> bool:
        """True for the zero residual."""
        return self.model is None

    def act(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic action for one observation."""
        if self.model is None:
            return np.zeros(6, dtype=np.float32)
        if self.constant_inputs and not self._warned:
            self._check_inputs(obs)
        norm = self.normalizer.normalize_obs(obs[None]) if self.normalizer is not None else obs[None]
        action, _ = self.model.predict(norm, deterministic=True)
        action = np.asarray(action[0], dtype=np.float32)
        for part in self.zeroed:
            action[ACTION_PARTS[part]] = 0.0
        return action

    def ablated(self, part: str) -> Policy:
        """A copy of this policy with ``part`` of its action (:data:`ACTION_PARTS`) at zero, named ``NAME-no-PART``.

        Raises:
            ValueError: an unknown part, or ``step`` for a policy without a step residual (6 actions).
        """
        if part not in ACTION_PARTS:
            raise ValueError(f"ablate={part!r} is unknown; valid parts are {', '.join(ACTION_PARTS)}")
        size = 6 if self.model is None else int(self.model.action_space.shape[0])
        if ACTION_PARTS[part].start >= size:
            raise ValueError(f"ablate={part!r}: policy {self.name!r} has {size} actions, no {part} residual "
                             "(that needs action_mode='task+step', 8 actions)")  # fmt: skip
        return replace(self, name=f"{self.name}-no-{part}", zeroed=(*self.zeroed, part), _warned=False)

    def _check_inputs(self, obs: np.ndarray) -> None:
        """Warn once if an entry that was constant in training differs by more than :data:`CONSTANT_TOLERANCE`."""
        for index, value in self.constant_inputs.items():
            if abs(float(obs[index]) - value) > CONSTANT_TOLERANCE:
                self._warned = True
                name = observation_name(index)
                hint = " (the next step's T_ds: every v1 training walk had 0.1 s)" if name == "next_step[2]" else ""
                warnings.warn(f"policy {self.name!r}: observation entry {name} is {obs[index]:.4g}, but it was "
                              f"{value:.4g} throughout the policy's training{hint}; its weights for that entry never "
                              "learned anything, so its actions here are outside its training", RuntimeWarning,
                              stacklevel=3)  # fmt: skip
                return


CONSTANT_VARIANCE = 1e-8
"""An observation entry whose variance in a run's VecNormalize statistics is below this (VecNormalize's epsilon) was
constant in its training: normalised, any other value is amplified 10^4 times and hits the clip."""
CONSTANT_TOLERANCE = 1e-4
"""How far a constant entry may move before :meth:`Policy.act` warns (float32 rounding is far below it)."""


def observation_name(index: int) -> str:
    """The name of observation entry ``index``: its block in ``OBS_LAYOUT`` and the index in it, e.g.
    ``next_step[2]`` (the next step's T_ds); entries past the layout are ``step_observation[k]``."""
    from residual_gait.envs.observation import OBS_LAYOUT

    start = 0
    for name, size in OBS_LAYOUT:
        if index < start + size:
            return f"{name}[{index - start}]"
        start += size
    return f"step_observation[{index - start}]"


def constant_inputs(normalizer: Any) -> dict[int, float]:
    """The entries a run's VecNormalize statistics saw constant: {index: value} (:data:`CONSTANT_VARIANCE`)."""
    var, mean = normalizer.obs_rms.var, normalizer.obs_rms.mean
    return {int(i): float(mean[i]) for i in np.flatnonzero(var < CONSTANT_VARIANCE)}


def baseline(model: str = "proposed") -> Policy:
    """The zero residual on ``model``'s nominal gait."""
    return Policy(name="baseline", env_kwargs={"model": model})


def load_policy(run_dir: str | Path, name: str = "residual") -> Policy:
    """Load ``model.zip`` and ``vecnormalize.pkl`` from a run directory.

    Raises:
        ValueError: a file is missing, or the run's policy does not fit the env its config makes now (a run trained
            with an older version of the env: another observation or action size).
    """
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from residual_gait import envs  # noqa: F401  (registers the env)
    from residual_gait.training.algorithms import algorithm_class

    run = resolve_run(run_dir)
    for required in (MODEL_FILE, VECNORMALIZE_FILE, CONFIG_FILE):
        if not (run / required).is_file():
            shipped = ", ".join(sorted(p.name for p in PRETRAINED.iterdir() if p.is_dir()))
            raise ValueError(f"policy={str(run_dir)!r} has no {required}; give a run directory written by resgait "
                             f"train, or a shipped policy: {shipped}")  # fmt: skip
    config = yaml.safe_load((run / CONFIG_FILE).read_text())
    env_kwargs = evaluation_kwargs(config["env_kwargs"])
    venv = DummyVecEnv([lambda: gym.make(config["env_id"], **env_kwargs)])
    model = algorithm_class(config.get("algo", "ppo")).load(str(run / MODEL_FILE), device="cpu")
    for space in ("observation_space", "action_space"):
        trained, now = getattr(model, space).shape, getattr(venv, space).shape
        if trained != now:
            raise ValueError(f"policy={str(run_dir)!r} was trained with a {space} of shape {trained}, but "
                             f"{config['env_id']} with its config's keywords now has {now}: a run of an older "
                             "version of the env; train it again")  # fmt: skip
    normalizer = VecNormalize.load(str(run / VECNORMALIZE_FILE), venv)
    normalizer.training = False
    normalizer.norm_reward = False
    return Policy(name=name, env_kwargs=env_kwargs, env_id=config["env_id"], model=model, normalizer=normalizer,
                  constant_inputs=constant_inputs(normalizer))  # fmt: skip


def resolve_run(run_dir: str | Path) -> Path:
    """``run_dir`` itself, or the shipped policy of that name (:data:`PRETRAINED`) when no such folder exists."""
    run = Path(run_dir)
    if not run.is_dir() and len(run.parts) == 1 and (PRETRAINED / run).is_dir():
        return PRETRAINED / run
    return run


def read_metadata(run_dir: str | Path) -> dict[str, Any]:
    """The run's metadata.json."""
    return json.loads((Path(run_dir) / METADATA_FILE).read_text())
