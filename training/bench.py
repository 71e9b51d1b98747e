"""``resgait bench``: where the time goes, as ratios measured in one run on the project's own model.

Every timing is the median of several repetitions, in microseconds. Ratios
compare like with like from the same process: the env's step against raw
``mujoco.mj_step`` on states taken from the same walk, and PPO on our env
against PPO on Gymnasium's Walker2d-v5 with the same settings.
"""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import mujoco
import numba
import numpy as np

from residual_gait import envs
from residual_gait.envs import step_kernels
from residual_gait.envs.mjcf import ActuatorGains
from residual_gait.envs.nominal import N_JOINT_VALUES, NominalTrajectory, tick_joints
from residual_gait.envs.plan_kernels import compiled_corrector
from residual_gait.envs.residual_gait import OBS_SIZE, ResidualGaitEnv
from residual_gait.pattern.generator import WalkingPatternGenerator
from residual_gait.pattern.params import GaitParams, RobotParams, StepCommand
from residual_gait.pattern.plan_correction import PlanCorrector
from residual_gait.training.output import write_json

TARGETS = {
    "env_efficiency": (">=", 0.85),
    "replan_per_mj_step": ("<=", 5.0),
    "replan_corrected_per_mj_step": ("<=", 10.0),
    "step_adjust_corrected_per_mj_step": ("<=", 10.0),
    "traj_eval_per_mj_step": ("<=", 0.5),
    "ppo_fps_ratio": (">=", 1.0),
    "train_fps_ratio": (">=", 0.5),
    "batch_speedup": (">=", 2.0),
    "batch_efficiency": (">=", 0.95),
    "train_fps_batch_ratio": (">=", 1.6),
}


def _median_us(fn: Callable[[], Any], repeats: int = 5, number: int = 200) -> float:
    """Median over ``repeats`` of the mean time of ``number`` calls [us]."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        samples.append((time.perf_counter() - start) / number * 1e6)
    return float(np.median(samples))


class _Timer:
    """Accumulates the time spent in wrapped callables, and how many calls it timed."""

    def __init__(self) -> None:
        self.total: dict[str, float] = {}
        self.calls: dict[str, int] = {}

    def wrap(self, name: str, fn: Callable) -> Callable:
        def timed(*args: Any, **kwargs: Any) -> Any:
            start = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.total[name] = self.total.get(name, 0.0) + time.perf_counter() - start
                self.calls[name] = self.calls.get(name, 0) + 1

        return timed

    @staticmethod
    def overhead(n: int = 20000) -> tuple[float, float]:
        """What wrapping adds to one call [s]: inside the timed window, and in all (measured on a no-op)."""

        def noop() -> None:
            return None

        probe = _Timer()
        wrapped = probe.wrap("noop", noop)
        start = time.perf_counter()
        for _ in range(n):
            noop()
        bare = time.perf_counter() - start
        start = time.perf_counter()
        for _ in range(n):
            wrapped()
        full = time.perf_counter() - start
        return max(probe.total["noop"] - bare, 0.0) / n, max(full - bare, 0.0) / n


def snapshots(env: gym.Env, n: int, action: np.ndarray) -> list[tuple[np.ndarray, ...]]:
    """Physics states met by the env along a walk at ``action``, with MuJoCo's solver warm start."""
    env.reset(seed=0)
    d = env.unwrapped.data
    states = []
    for _ in range(n):
        states.append((d.qpos.copy(), d.qvel.copy(), d.act.copy(), d.ctrl.copy(), d.qacc_warmstart.copy()))
        _, _, term, trunc, _ = env.step(action)
        if term or trunc:
            env.reset(seed=0)
    return states


def raw_mj_step_us(model: mujoco.MjModel, data: mujoco.MjData, states: list, frame_skip: int) -> float:
    """Raw mujoco.mj_step [us], run as the env runs it: ``frame_skip`` steps from each recorded state."""

    def restore_only() -> None:
        for state in states:
            _restore(data, state)

    def restore_and_step() -> None:
        for state in states:
            _restore(data, state)
            mujoco.mj_step(model, data, nstep=frame_skip)

    total = _median_us(restore_and_step, number=3) - _median_us(restore_only, number=3)
    return total / (len(states) * frame_skip)


def _restore(data: mujoco.MjData, state: tuple[np.ndarray, ...]) -> None:
    data.qpos[:], data.qvel[:], data.act[:], data.ctrl[:], data.qacc_warmstart[:] = state


def paired_step_costs(
    env: gym.Env, steps: int, blocks: int = 7, action: np.ndarray | None = None
) -> tuple[float, float, float]:
    """Raw ``mj_step`` [us], ``env.step`` [us] and their efficiency, timed in alternating blocks.

    ``action`` (default zero) is applied at every step, and the raw physics is timed on states of that walk.

    Raw physics and env steps alternate block by block, so a slow spell of the machine hits both; the efficiency
    ``frame_skip * mj_step_us / env_step_us`` is the median of the per-block ratios.
    """
    inner = env.unwrapped
    action = np.zeros(env.action_space.shape) if action is None else action
    states = snapshots(env, 300, action)

    def run_steps() -> float:
        inner.reset(seed=0)
        total = 0.0
        for _ in range(steps):
            start = time.perf_counter()
            _, _, term, trunc, _ = inner.step(action)
            total += time.perf_counter() - start
            if term or trunc:
                inner.reset(seed=0)
        return total / steps * 1e6

    pairs = [(raw_mj_step_us(inner.model, inner.data, states, inner.frame_skip), run_steps()) for _ in range(blocks)]
    mj_step_us = float(np.median([raw for raw, _ in pairs]))
    env_step_us = float(np.median([step for _, step in pairs]))
    efficiency = float(np.median([inner.frame_skip * raw / step for raw, step in pairs]))
    return mj_step_us, env_step_us, efficiency


def bench_env(steps: int = 2000) -> dict[str, float]:
    """env.step at zero action against raw mj_step, with a breakdown of the step's cost."""
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    zero = np.zeros(6)
    mj_step_us, env_step_us, efficiency = paired_step_costs(env, steps)

    # Breakdown: wrap the pieces of env.step in timers (this run is slower; only its shares are used, with the
    # timers' own cost taken out). "measure" is one compiled call: the nominal joints of the tick, contact sensors
    # and ZMP, reward terms, fall checks and observation.
    timer = _Timer()
    wrapped = {
        (mujoco, "mj_step"): "physics",
        (NominalTrajectory, "row"): "planner",
        (step_kernels, "command_servos"): "action_servos",
        (step_kernels, "measure"): "measure",
    }
    originals = {key: getattr(*key) for key in wrapped}
    for (owner, name), label in wrapped.items():
        setattr(owner, name, timer.wrap(label, originals[owner, name]))
    try:
        env.reset(seed=0)
        timer.total.clear()
        start = time.perf_counter()
        for _ in range(steps):
            _, _, term, trunc, _ = env.step(zero)
            if term or trunc:
                env.reset(seed=0)
        total = time.perf_counter() - start
    finally:
        for (owner, name), original in originals.items():
            setattr(owner, name, original)
    inside, full = _Timer.overhead()
    total -= full * sum(timer.calls.values())
    shares = {k: (v - inside * timer.calls[k]) / total for k, v in timer.total.items()}
    shares["other"] = 1.0 - sum(shares.values())
    breakdown = {f"breakdown_{k}_us": share * env_step_us for k, share in shares.items()}
    # Per tick: the walking steps' evaluation and the row lookups (replans included), plus the tick's IK, which runs
    # compiled inside "measure" and is timed on its own.
    traj_eval_us = breakdown["breakdown_planner_us"] + _tick_joints_us()
    # The shipped policy's settings: task-space residuals (IK every step) at a constant non-zero action.
    task_env = ResidualGaitEnv(scenario="paper-40-0.8", action_mode="task", action_filter=0.7)
    _, task_step_us, task_efficiency = paired_step_costs(task_env, steps, blocks=3, action=np.full(6, 0.2))
    # The comparators: the stabilizer, and the stabilizer on the corrected plan (replans included), zero residual.
    stabilized = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita")
    _, stabilized_us, stabilized_efficiency = paired_step_costs(stabilized, steps, blocks=3)
    both = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita", plan_correction="multibody")
    _, both_us, both_efficiency = paired_step_costs(both, steps, blocks=3)
    # The same under the realism preset (residual_gait.envs.realism): the sensed copy, the split physics of the
    # delays and the terrain boxes, against raw mj_step on that model.
    realism = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita", plan_correction="multibody",
                              realism="default")  # fmt: skip
    _, realism_us, realism_efficiency = paired_step_costs(realism, steps, blocks=3)
    # The stepping comparator on an unpushed walk: the stepper's check every tick of single support.
    stepping = ResidualGaitEnv(scenario="paper-40-0.8", stabilizer="kajita", plan_correction="multibody",
                               stepping="capture_point")  # fmt: skip
    _, stepping_us, stepping_efficiency = paired_step_costs(stepping, steps, blocks=3)
    return {
        "mj_step_us": mj_step_us,
        "env_step_us": env_step_us,
        "frame_skip": env.frame_skip,
        "env_efficiency": efficiency,
        "traj_eval_us": traj_eval_us,
        "traj_eval_per_mj_step": traj_eval_us / mj_step_us,
        **breakdown,
        "env_step_task_us": task_step_us,
        "env_efficiency_task": task_efficiency,
        "env_step_stabilized_us": stabilized_us,
        "env_efficiency_stabilized": stabilized_efficiency,
        "env_step_corrected_stabilized_us": both_us,
        "env_efficiency_corrected_stabilized": both_efficiency,
        "env_step_realism_us": realism_us,
        "env_efficiency_realism": realism_efficiency,
        "env_step_stepping_us": stepping_us,
        "env_efficiency_stepping": stepping_efficiency,
    }


@numba.njit
def _tick_joints_loop(row: np.ndarray, params: np.ndarray, joints: np.ndarray, n: int) -> None:
    feedforward = params[step_kernels.FEEDFORWARD : step_kernels.FEEDFORWARD + 6]
    for _ in range(n):
        tick_joints(row, params[step_kernels.THIGH], params[step_kernels.SHANK], feedforward, joints)


def _tick_joints_us(n: int = 100_000) -> float:
    """One compiled :func:`residual_gait.envs.nominal.tick_joints` call, as ``measure`` makes it [us]."""
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    env.reset(seed=0)
    row, joints = env._nominal.row(0), np.empty(N_JOINT_VALUES)
    _tick_joints_loop(row, env._params, joints, 1)  # compile
    return _median_us(lambda: _tick_joints_loop(row, env._params, joints, n), number=1) / n


def _paired_with_physics(
    measure: Callable[[], float], raw_mj_step: Callable[[], float], pairs: int = 5
) -> tuple[float, float]:
    """Median of ``measure()`` [us] and of its ratio to a raw ``mj_step`` timed right after it, over ``pairs``."""
    values, ratios = [], []
    for _ in range(pairs):
        value = measure()
        values.append(value)
        ratios.append(value / raw_mj_step())
    return float(np.median(values)), float(np.median(ratios))


def _replan_us(robot: RobotParams, plan_correction: str | PlanCorrector = "none", steps: int = 400) -> float:
    """One receding-horizon replan of a long walk (factorisation reused), the generator's construction taken out."""
    commands = [StepCommand(0.3, 0.7, 0.1)] * steps

    def build() -> WalkingPatternGenerator:
        return WalkingPatternGenerator(robot, "proposed", commands, plan_correction=plan_correction)

    def one_walk() -> None:
        gen = build()
        for k in range(steps - 1):
            gen.plan(k)

    walk_us = _median_us(one_walk, repeats=3, number=1)
    build_us = _median_us(build, repeats=3, number=5)
    return (walk_us - build_us) / (steps - 1)


def bench_replan(raw_mj_step: Callable[[], float]) -> dict[str, float]:
    """One receding-horizon replan (factorisation reused), a cold one that builds the gains, and a replan with the
    multibody correction as the env runs it (compiled kernel, default passes), by fixed-point and by Newton passes
    (``correction_solver="newton"``)."""
    robot = RobotParams()
    replan, per_mj_step = _paired_with_physics(lambda: _replan_us(robot), raw_mj_step)
    corrector = compiled_corrector(robot, GaitParams())
    _replan_us(robot, corrector, steps=3)  # compile the kernel
    corrected, corrected_per_mj_step = _paired_with_physics(lambda: _replan_us(robot, corrector, 200), raw_mj_step)
    newton = compiled_corrector(robot, GaitParams(), solver="newton")
    newton_us, newton_per_mj_step = _paired_with_physics(lambda: _replan_us(robot, newton, 200), raw_mj_step)
    from residual_gait.pattern.horizon import horizon_gains
    from residual_gait.pattern.models import make_model

    model = make_model("proposed", robot)
    cold_us = _median_us(lambda: horizon_gains.__wrapped__(model, (0.7, 0.7, 0.7), (0.1, 0.1, 0.1)), number=20)
    return {
        "replan_us": replan,
        "replan_per_mj_step": per_mj_step,
        "replan_cold_us": cold_us,
        "replan_corrected_us": corrected,
        "replan_corrected_per_mj_step": corrected_per_mj_step,
        "replan_newton_us": newton_us,
        "replan_newton_per_mj_step": newton_per_mj_step,
    }


def _step_adjust_us(robot: RobotParams, plan_correction: str | PlanCorrector = "none", number: int = 40) -> float:
    """One mid-swing step adjustment (``adjust_step``: 10 cm longer, 50 ms sooner), the generator's construction and
    its plans up to the adjusted step taken out; the horizon's gains already cached, as the env's tick-rounded
    touchdowns keep them."""
    commands = [StepCommand(0.4, 0.6, 0.1)] * 8

    def build() -> WalkingPatternGenerator:
        gen = WalkingPatternGenerator(robot, "proposed", commands, plan_correction=plan_correction)
        gen.plan(3)
        return gen

    def adjust(gen: WalkingPatternGenerator) -> None:
        time = gen.step_start(2) + 0.2
        plan = gen.plan(2)
        gen.adjust_step(time, plan.footprints[2] + 0.1, plan.touchdown_time - 0.05)

    adjust(build())  # the gains of the adjusted horizon, once
    both = _median_us(lambda: adjust(build()), repeats=5, number=number)
    return both - _median_us(build, repeats=5, number=number)


def bench_step_adjust(raw_mj_step: Callable[[], float]) -> dict[str, float]:
    """A mid-swing step adjustment, on the plain plan and on the corrected one as the env runs it (compiled
    correction), in raw ``mj_step`` s. It includes the re-planned horizon, its correction, the reach checks and the
    replan of the next step that the adjustment checks (which the walk would otherwise make at that step's start)."""
    robot = RobotParams()
    plain, plain_ratio = _paired_with_physics(lambda: _step_adjust_us(robot), raw_mj_step)
    corrector = compiled_corrector(robot, GaitParams())
    _step_adjust_us(robot, corrector, number=2)  # compile the kernel
    corrected, corrected_ratio = _paired_with_physics(lambda: _step_adjust_us(robot, corrector), raw_mj_step)
    newton = compiled_corrector(robot, GaitParams(), solver="newton")
    newton_us, newton_ratio = _paired_with_physics(lambda: _step_adjust_us(robot, newton), raw_mj_step)
    return {"step_adjust_us": plain, "step_adjust_per_mj_step": plain_ratio, "step_adjust_corrected_us": corrected,
            "step_adjust_corrected_per_mj_step": corrected_ratio, "step_adjust_newton_us": newton_us,
            "step_adjust_newton_per_mj_step": newton_ratio}  # fmt: skip


def bench_traj_eval(raw_mj_step: Callable[[], float], servo_feedforward: bool = False) -> dict[str, float]:
    """The nominal evaluation per control tick in isolation: a long walk's steps evaluated back to back, plus the
    tick's compiled IK (with ``servo_feedforward``, also the legs' inverse dynamics and the targets' rate:
    keys ``traj_eval_feedforward_isolated_*``).

    Measured like ``replan_us`` (replans included); ``traj_eval_us`` is the same work inside env.step, where it
    runs with caches cooled by the physics.
    """
    robot = RobotParams()
    commands = [StepCommand(0.4, 0.8, 0.1)] * 40
    feedforward = np.full(6, 0.02)
    compliance = ActuatorGains().compliance() if servo_feedforward else None

    def build() -> NominalTrajectory:
        return NominalTrajectory(WalkingPatternGenerator(robot, "proposed", commands), robot, 0.01, feedforward,
                                 leg_compliance=compliance)  # fmt: skip

    ticks = int(build().generator.end_time / 0.01)

    def one_walk() -> None:
        nominal = build()
        for k in range(ticks):
            nominal.row(k)

    tick_joints_us = _tick_joints_us()  # the tick's IK, compiled inside env.step's "measure"

    def per_tick_us() -> float:
        walk_us = _median_us(one_walk, repeats=3, number=1) - _median_us(build, repeats=3, number=5)
        return walk_us / ticks + tick_joints_us

    one_walk()  # warm-up: the first walk also solves the horizon gains for these timings
    per_tick, per_mj_step = _paired_with_physics(per_tick_us, raw_mj_step)
    name = "traj_eval_feedforward_isolated" if servo_feedforward else "traj_eval_isolated"
    return {f"{name}_us": per_tick, f"{name}_per_mj_step": per_mj_step}


def bench_walker2d(steps: int = 3000) -> dict[str, float]:
    """Walker2d-v5 measured as our env is: the outside reference for ``env_efficiency``."""
    env = gym.make("Walker2d-v5")
    mj_step_us, env_step_us, efficiency = paired_step_costs(env, steps)
    return {
        "walker2d_mj_step_us": mj_step_us,
        "walker2d_env_step_us": env_step_us,
        "walker2d_frame_skip": env.unwrapped.frame_skip,
        "walker2d_env_efficiency": efficiency,
    }


class _ZeroCostEnv(gym.Env):
    """An env whose step costs next to nothing, with the observation and action sizes of another env.

    PPO on it measures PPO's own cost for those sizes: what a free env would reach.
    """

    def __init__(self, observation_size: int, action_size: int, episode_steps: int = 1000) -> None:
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (observation_size,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (action_size,), np.float32)
        self._zeros = np.zeros(observation_size, dtype=np.float32)
        self._episode_steps, self._t = episode_steps, 0

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self._t = 0
        return self._zeros.copy(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        self._t += 1
        return self._zeros.copy(), 0.0, False, self._t >= self._episode_steps, {}


def _ppo_fps(env_id: str | Callable[[], gym.Env], kwargs: dict, timesteps: int) -> tuple[float, float]:
    """Steps/s of a short PPO run, and the share of its wall time spent stepping the envs."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    steps = make_vec_env(env_id, n_envs=2, seed=0, env_kwargs=kwargs)
    timer = _Timer()
    steps.step_wait = timer.wrap("env", steps.step_wait)  # type: ignore[method-assign]
    venv = VecNormalize(steps)
    model = PPO("MlpPolicy", venv, n_steps=1024, batch_size=256, n_epochs=10, seed=0, device="cpu",
                policy_kwargs={"net_arch": [256, 256]})  # fmt: skip
    start = time.perf_counter()
    model.learn(timesteps)
    wall = time.perf_counter() - start
    venv.close()
    return timesteps / wall, timer.total["env"] / wall


def bench_training(
    timesteps: int, config_path: str | None = None, overrides: dict[str, Any] | None = None
) -> dict[str, float]:
    """The shipped config's training rate (``resgait train``'s envs and model, no evaluation callbacks), where the
    learner's time goes, and ``train_fps_ratio``: that rate over the raw steps per second of one of its envs.

    ``overrides`` replace top-level config keys, or keys of a section given as a dict (``{"ppo": {"n_epochs": 10}}``).

    The breakdown wraps SB3's methods in timers: ``collect_rollouts`` less the vec env's ``step_wait`` is the rollout
    inference (policy forward passes, VecNormalize, buffer writes), ``compute_returns_and_advantage`` is the GAE and
    ``train`` the gradient epochs. The raw env rate is one env stepping zero actions, timed in the same run.
    """
    import torch
    from stable_baselines3.common.buffers import RolloutBuffer

    from residual_gait.training.config import load_config, validate_config
    from residual_gait.training.train import make_envs, make_model

    config = load_config(config_path)
    for key, value in (overrides or {}).items():
        if isinstance(value, dict):
            config[key] = {**config[key], **value}
        else:
            config[key] = value
    validate_config(config)
    threads = torch.get_num_threads()
    if config.get("torch_threads"):
        torch.set_num_threads(int(config["torch_threads"]))
    try:
        venv = make_envs(config)
        model = make_model(config, venv, None)
        timer = _Timer()
        inner = venv.venv
        inner.step_wait = timer.wrap("env", inner.step_wait)  # type: ignore[method-assign]
        model.collect_rollouts = timer.wrap("collect", model.collect_rollouts)  # type: ignore[method-assign]
        model.train = timer.wrap("gradient", model.train)  # type: ignore[method-assign]
        original_gae = RolloutBuffer.compute_returns_and_advantage
        RolloutBuffer.compute_returns_and_advantage = timer.wrap("gae", original_gae)  # type: ignore[method-assign]
        try:
            model.learn(config["n_envs"] * config["ppo"]["n_steps"])  # warm-up: compile, first update
            timer.total.clear()
            start = time.perf_counter()
            model.learn(timesteps, reset_num_timesteps=False)
            wall = time.perf_counter() - start
        finally:
            RolloutBuffer.compute_returns_and_advantage = original_gae  # type: ignore[method-assign]
        venv.close()
    finally:
        torch.set_num_threads(threads)
    env = gym.make(config["env_id"], **config["env_kwargs"])
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape)

    def env_steps(n: int = 2000) -> float:
        start = time.perf_counter()
        for _ in range(n):
            _, _, term, trunc, _ = env.step(zero)
            if term or trunc:
                env.reset(seed=0)
        return n / (time.perf_counter() - start)

    raw_sps = float(np.median([env_steps() for _ in range(3)]))
    t = timer.total
    return {
        "train_fps": timesteps / wall,
        "train_env_raw_steps_per_s": raw_sps,
        "train_fps_ratio": timesteps / wall / raw_sps,
        "train_share_env": t["env"] / wall,
        "train_share_inference": (t["collect"] - t["env"] - t.get("gae", 0.0)) / wall,
        "train_share_gae": t.get("gae", 0.0) / wall,
        "train_share_gradient": t["gradient"] / wall,
    }


TRAINING_LEVERS: dict[str, dict[str, Any]] = {
    "4 envs, 256x256, 10 epochs of 256, 2 threads (the v0 settings)": {
        "n_envs": 4, "torch_threads": 2, "policy": {"net_arch": [256, 256]},
        "ppo": {"n_steps": 1024, "batch_size": 256, "n_epochs": 10},
    },
    "the same, 1 thread": {
        "n_envs": 4, "torch_threads": 1, "policy": {"net_arch": [256, 256]},
        "ppo": {"n_steps": 1024, "batch_size": 256, "n_epochs": 10},
    },
    "8 envs, 128x128, 5 epochs of 512, 1 thread": {
        "n_envs": 8, "policy": {"net_arch": [128, 128]}, "ppo": {"n_steps": 512, "batch_size": 512},
    },
    "8 envs, 64x64, 5 epochs of 1024, 1 thread": {"n_envs": 8, "ppo": {"n_steps": 512}},
    "16 envs, 64x64, 5 epochs of 1024, 1 thread (the v1 config)": {},
}  # fmt: skip
"""The training-speed settings compared on the v1 config (each a set of overrides of it)."""


def training_levers(timesteps: int = 16384) -> dict[str, float]:
    """``train_fps`` [steps/s] of each of :data:`TRAINING_LEVERS`, one after the other in one process."""
    return {label: bench_training(timesteps, overrides=o)["train_fps"] for label, o in TRAINING_LEVERS.items()}


def bench_ppo(timesteps: int, pairs: int) -> dict[str, float]:
    """PPO on our env against PPO on Walker2d-v5 with the same settings, in alternating pairs of short runs.

    The ratio is the median of the per-pair ratios, so a slow spell of the machine hits both envs of a pair.
    ``ppo_fps_ratio_free_envs`` is the same ratio for two zero-cost envs with the two envs' observation and action
    sizes: PPO's own cost grows with the observation size (ours has 55 entries, Walker2d's 17), so this is the
    ratio our env would reach if its step cost nothing.
    """

    def free(observation_size: int) -> Callable[[], gym.Env]:
        return lambda: _ZeroCostEnv(observation_size, 6)

    runs = [(_ppo_fps(envs.ENV_ID, {}, timesteps), _ppo_fps("Walker2d-v5", {}, timesteps)) for _ in range(pairs)]
    free_runs = [(_ppo_fps(free(OBS_SIZE), {}, timesteps), _ppo_fps(free(17), {}, timesteps)) for _ in range(pairs)]
    ours, walker = [r[0] for r in runs], [r[1] for r in runs]
    return {
        "ppo_fps": float(np.median([fps for fps, _ in ours])),
        "walker2d_ppo_fps": float(np.median([fps for fps, _ in walker])),
        "ppo_fps_ratio": float(np.median([a[0] / b[0] for a, b in runs])),
        "ppo_env_share": float(np.median([share for _, share in ours])),
        "walker2d_ppo_env_share": float(np.median([share for _, share in walker])),
        "ppo_fps_ratio_free_envs": float(np.median([a[0] / b[0] for a, b in free_runs])),
    }


BATCH_ENVS = 16
"""Sub-envs of the batched env in ``resgait bench`` (the v1 config's ``n_envs``)."""


def bench_batch(steps: int = 100, blocks: int = 3) -> dict[str, float]:
    """The batched vector env (``residual_gait.envs.vector``) against one single env and against its own physics.

    ``batch_speedup``: env steps per second of :data:`BATCH_ENVS` batched ResidualGait-v1 envs on all threads, over
    one single env's, both at zero action. ``batch_efficiency``: a raw ``Batch.step`` from each state the batched env
    met, over the batched env's whole step (the physics' share of it). Both are medians over ``blocks`` alternating
    blocks of ``steps`` batched steps, so that a slow spell of the machine hits both sides.
    """
    from residual_gait.envs.vector import ResidualGaitVectorEnv

    vector = gym.make_vec(envs.ENV_ID_V1, num_envs=BATCH_ENVS, vectorization_mode="vector_entry_point")
    assert isinstance(vector, ResidualGaitVectorEnv)
    single = gym.make(envs.ENV_ID_V1)
    vector.reset(seed=0)
    single.reset(seed=0)
    actions, zero = np.zeros((BATCH_ENVS, 6), dtype=np.float32), np.zeros(6, dtype=np.float32)
    for _ in range(20):  # warm-up: compiled kernels, the first replans
        vector.step(actions)
        single.step(zero)

    def batched_block() -> tuple[float, float]:
        states = []
        start = time.perf_counter()
        for _ in range(steps):
            states.append(vector.batch.state.copy())
            vector.step(actions)
        env_us = (time.perf_counter() - start) / steps * 1e6
        kept, raw = vector.batch.state.copy(), 0.0
        for state in states:
            vector.batch.state[:] = state
            tic = time.perf_counter()
            vector.batch.step(nstep=vector.envs[0].frame_skip)
            raw += time.perf_counter() - tic
        vector.batch.state[:] = kept  # the envs continue from where they were
        return env_us, raw / steps * 1e6

    def single_block(n: int) -> float:
        start = time.perf_counter()
        for _ in range(n):
            _, _, term, trunc, _ = single.step(zero)
            if term or trunc:
                single.reset()
        return n / (time.perf_counter() - start)

    rows = []
    for _ in range(blocks):
        env_us, raw_us = batched_block()
        rows.append((BATCH_ENVS / env_us * 1e6, single_block(steps * BATCH_ENVS // 2), env_us, raw_us))
    threads = vector.threads
    vector.close()
    batch_sps, single_sps, env_us, raw_us = (float(np.median(column)) for column in zip(*rows))
    return {
        "batch_env_steps_per_s": batch_sps,
        "batch_single_env_steps_per_s": single_sps,
        "batch_speedup": float(np.median([b / s for b, s, _, _ in rows])),
        "batch_raw_step_us": raw_us,
        "batch_env_step_us": env_us,
        "batch_efficiency": float(np.median([r / e for _, _, e, r in rows])),
        "batch_threads": threads,
    }


def bench_training_batch(timesteps: int, pairs: int = 3) -> dict[str, float]:
    """``train_fps`` of the v1 config on ``vec_env: dummy`` and on ``batch`` (same PPO settings), in ``pairs``
    alternating pairs of runs; ``train_fps_batch_ratio`` is the median of the pairs' ratios. The other
    ``train_*`` keys are the median dummy run's."""
    runs = [(bench_training(timesteps, overrides={"vec_env": "dummy"}),
             bench_training(timesteps, overrides={"vec_env": "batch"})) for _ in range(pairs)]  # fmt: skip
    ratios = [batch["train_fps"] / dummy["train_fps"] for dummy, batch in runs]
    dummies = sorted((dummy for dummy, _ in runs), key=lambda r: r["train_fps"])
    batches = [batch for _, batch in runs]
    return {**dummies[len(dummies) // 2],
            "train_fps_batch": float(np.median([b["train_fps"] for b in batches])),
            "train_share_env_batch": float(np.median([b["train_share_env"] for b in batches])),
            "train_fps_batch_ratio": float(np.median(ratios))}  # fmt: skip


def _vec_scaling(steps: int = 2000) -> dict[str, float]:
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from residual_gait.training.train import _make_env

    out = {}
    for n, cls in ((1, DummyVecEnv), (2, SubprocVecEnv)):
        import functools

        venv = make_vec_env(functools.partial(_make_env, envs.ENV_ID), n_envs=n, seed=0, vec_env_cls=cls)
        venv.reset()
        actions = np.zeros((n, 6), dtype=np.float32)
        start = time.perf_counter()
        for _ in range(steps // n):
            venv.step(actions)
        out[f"{n}_env{'s' if n > 1 else ''}_steps_per_s"] = (steps // n) * n / (time.perf_counter() - start)
        venv.close()
    return out


_FIRST_RESET = """
import time
from residual_gait.envs.residual_gait import ResidualGaitEnv
env = ResidualGaitEnv(scenario="paper-40-0.8")
start = time.perf_counter(); env.reset(seed=0); first = time.perf_counter() - start
start = time.perf_counter(); env.reset(seed=0); print(first - (time.perf_counter() - start))
"""


def kernel_compile_s() -> float:
    """What the first reset of a fresh process costs over a second one [s]: compiling
    ``residual_gait.envs.step_kernels``."""
    done = subprocess.run([sys.executable, "-c", _FIRST_RESET], capture_output=True, text=True, check=True)
    return float(done.stdout.split()[-1])


def run_bench(quick: bool = False) -> dict[str, Any]:
    """Every measurement; ``quick`` shortens the PPO runs (for tests)."""
    results: dict[str, Any] = bench_env(steps=500 if quick else 2000)
    env = ResidualGaitEnv(scenario="paper-40-0.8")
    states = snapshots(env, 300, np.zeros(6))

    def raw_mj_step() -> float:
        return raw_mj_step_us(env.model, env.data, states, env.frame_skip)

    results.update(bench_replan(raw_mj_step))
    results.update(bench_step_adjust(raw_mj_step))
    results.update(bench_traj_eval(raw_mj_step))
    results.update(bench_traj_eval(raw_mj_step, servo_feedforward=True))
    results.update(bench_ppo(timesteps=2048 if quick else 8192, pairs=1 if quick else 3))
    results.update(bench_training_batch(timesteps=4096 if quick else 16384, pairs=1 if quick else 3))
    results.update(bench_batch(steps=30 if quick else 100, blocks=1 if quick else 3))
    results["vec_scaling"] = _vec_scaling(500 if quick else 2000)
    results.update(bench_walker2d(500 if quick else 3000))
    results["kernel_compile_s"] = kernel_compile_s()
    return results


def format_table(results: dict[str, Any]) -> str:
    """Aligned key / value / target rows."""
    lines = [f"{'key':<32} {'value':>12}  target"]
    for key, value in results.items():
        if isinstance(value, dict):
            for sub, v in value.items():
                lines.append(f"{key + '.' + sub:<32} {v:>12.1f}")
            continue
        target = TARGETS.get(key)
        mark = ""
        if target:
            op, bound = target
            ok = value >= bound if op == ">=" else value <= bound
            mark = f"{op} {bound}  {'ok' if ok else 'MISSED'}"
        lines.append(f"{key:<32} {value:>12.3f}  {mark}")
    return "\n".join(lines)


def main(json_path: str | None, quick: bool = False) -> int:
    """The CLI."""
    results = run_bench(quick)
    print(format_table(results))
    if json_path:
        write_json(results, json_path)
    return 0
