"""Running evaluation episodes and recording what the metrics need."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from residual_gait import envs  # noqa: F401  (registers the envs)
from residual_gait.envs.residual_gait import DEFAULT_FRAME_SKIP
from residual_gait.training.metrics import Episode
from residual_gait.training.policy import Policy

RECORDED = ("zmp_error", "zmp_measured", "zmp_desired", "support_min", "support_max", "support_progress", "time",
            "commanded_speed")  # fmt: skip
TICK_MEAN = "zmp_tick_mean_error"
"""The ``info`` entry recorded too when the env measures it (``zmp_tick_mean=True``)."""


GAIN_FILES = "gain_files"
"""The key of ``overrides`` (:func:`make_eval_env`) that holds gains files' contents: ``{"stabilizer_gains" or
"stepping_gains": {nominal plan: {gain: value}}}`` (``residual_gait.training.evaluate.gain_file_overrides``)."""
GAIN_SWITCHES = {"stabilizer_gains": "stabilizer", "stepping_gains": "stepping"}
"""Each gains keyword and the env keyword that turns its controller on (off: ``"none"``)."""


def eval_env_kwargs(policy: Policy, scenario: Any, overrides: dict | None = None) -> dict[str, Any]:
    """The keywords of the policy's env on ``scenario`` with ``overrides`` over its own.

    ``overrides[GAIN_FILES]`` is not a keyword: an env whose stabilizer (stepper) is on, on a nominal plan the file
    names, gets that file's gains over its own; the others keep theirs.
    """
    overrides = dict(overrides or {})
    gain_files: dict[str, dict[str, dict[str, float]]] = overrides.pop(GAIN_FILES, {})
    kwargs = {**policy.env_kwargs, **overrides, "scenario": scenario}
    effective = {**gym.spec(policy.env_id).kwargs, **kwargs}
    for keyword, by_nominal in gain_files.items():
        gains = by_nominal.get(effective.get("plan_correction", "none"))
        if gains and effective.get(GAIN_SWITCHES[keyword], "none") != "none":
            kwargs[keyword] = {**(effective.get(keyword) or {}), **gains}
    return kwargs


def make_eval_env(policy: Policy, scenario: Any, render: bool = False, overrides: dict | None = None) -> gym.Env:
    """The env the policy was trained in, on ``scenario`` (a name or steps), with ``overrides`` applied
    (:func:`eval_env_kwargs`). Its time limit is the id's in seconds: another ``frame_skip`` scales the id's
    ``max_episode_steps`` (control steps), so that a walk is not cut short."""
    kwargs = eval_env_kwargs(policy, scenario, overrides)
    if render:
        kwargs.update(render_mode="rgb_array", width=320, height=240)
    spec = gym.spec(policy.env_id)
    frame_skip = {**spec.kwargs, **kwargs}.get("frame_skip", DEFAULT_FRAME_SKIP)
    if spec.max_episode_steps is not None and frame_skip != DEFAULT_FRAME_SKIP:
        kwargs["max_episode_steps"] = round(spec.max_episode_steps * DEFAULT_FRAME_SKIP / frame_skip)
    return gym.make(policy.env_id, **kwargs)


def run_episode(
    env: gym.Env,
    policy: Policy,
    seed: int,
    frames: list[np.ndarray] | None = None,
    frame_every: int = 4,
    options: dict[str, Any] | None = None,
) -> Episode:
    """One episode with ``seed`` and reset ``options``; appends rendered frames to ``frames`` if given."""
    obs, _ = env.reset(seed=seed, options=options)
    start_x = float(env.unwrapped.data.qpos[0])
    rows: dict[str, list[float]] = {name: [] for name in RECORDED}
    double, action_abs, tick_mean = [], [], []
    info: dict[str, Any] = {}
    terminated = truncated = False
    k = 0
    while not (terminated or truncated):
        action = policy.act(obs)
        obs, _, terminated, truncated, info = env.step(action)
        for name in RECORDED:
            rows[name].append(info[name])
        double.append(info["support_phase"] == "double")
        if TICK_MEAN in info:
            tick_mean.append(info[TICK_MEAN])
        action_abs.append(float(np.mean(np.abs(action))))
        if frames is not None and k % frame_every == 0:
            frames.append(env.render())
        k += 1
    arrays = {name: np.asarray(values, dtype=float) for name, values in rows.items()}
    return Episode(
        **arrays,
        double_support=np.asarray(double),
        action_abs=np.asarray(action_abs),
        distance=float(env.unwrapped.data.qpos[0]) - start_x,
        fell=bool(terminated),
        termination_reason=str(info.get("termination_reason", "none")),
        zmp_tick_mean_error=np.asarray(tick_mean, dtype=float) if TICK_MEAN in info else None,
    )


def run_episodes(policy: Policy, scenario: str, episodes: int, first_seed: int = 0) -> list[Episode]:
    """``episodes`` episodes of ``scenario`` with seeds first_seed, first_seed + 1, ..."""
    env = make_eval_env(policy, scenario)
    try:
        return [run_episode(env, policy, seed) for seed in range(first_seed, first_seed + episodes)]
    finally:
        env.close()
