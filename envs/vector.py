"""``ResidualGait`` as a native Gymnasium vector env: N robots stepped together in one ``mujoco.batch.Batch``.

``gym.make_vec("ResidualGait-v1", num_envs=16, vectorization_mode="vector_entry_point")`` builds
:class:`ResidualGaitVectorEnv`. Each sub-env is a :class:`~residual_gait.envs.residual_gait.ResidualGaitEnv`
that keeps its own planner, random numbers, pushes and randomised model. Its physics runs as one simulation of
the batch, on the machine's cores.

What a control step does:

1. For each sub-env, the compiled servo command writes its targets straight into the batch's state rows.
2. One ``Batch.step(nstep=frame_skip)`` advances every simulation, on ``threads`` threads.
3. For each sub-env, the compiled measurement reads the batch's rows: ZMP, reward, falls and observation.

``mujoco.batch`` is bit-identical to a loop of ``mj_step`` over one ``MjData`` per simulation. Sub-env i is
therefore bitwise the single env with seed ``seed + i`` and the same actions, through resets and autoresets
(tested). A sub-env resets on its own ``MjData``, exactly as the single env does, and hands the state to the batch.

Autoreset is ``SAME_STEP``: the step that ends an episode returns the next episode's first observation, with
``info["final_obs"]`` and ``info["final_info"]`` for the one that ended. Truncation after ``max_episode_steps``
(15 s by default) is counted here, as ``TimeLimit`` does for the single env.
"""

from __future__ import annotations

import os
from typing import Any

import mujoco
import mujoco.batch
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from residual_gait.envs import nominal, step_kernels
from residual_gait.envs.latency import schedule, step_split
from residual_gait.envs.push import NO_PUSH_TIME
from residual_gait.envs.residual_gait import (
    ResidualGaitEnv,
    check_action_status,
    gated_task_action,
    termination_reason,
)
from residual_gait.envs.rewards import REWARD_TERMS
from residual_gait.envs.step_kernels import OUT
from residual_gait.envs.stepping import INFO_KEYS as STEPPING_INFO_KEYS
from residual_gait.pattern.errors import InvalidParameterError

REWARD_KEYS = [f"reward_{term}" for term in REWARD_TERMS]
REWARD_COLUMNS = [OUT[key] for key in REWARD_KEYS]
SUPPORT_PHASES = np.array(["single", "double"], dtype=object)
STATE = mujoco.mjtState.mjSTATE_INTEGRATION
TIME = 0
"""Where the time is in a state row (mjSTATE_TIME is the first component)."""
"""The state a sub-env hands to the batch after a reset: everything ``mj_step`` integrates from."""


class ResidualGaitVectorEnv(VectorEnv):
    """``num_envs`` ResidualGait robots in one ``mujoco.batch.Batch``.

    Args:
        num_envs: number of sub-envs, >= 1.
        threads: threads of the batch's pool, >= 1 (default: the machine's cores).
        max_episode_steps: truncation after this many steps (the registered id's, 1500, by default); ``None`` for none.
        render_env: the sub-env that ``render`` draws.
        **kwargs: keyword arguments of ``ResidualGaitEnv``, the same for every sub-env (``render_mode`` included).

    The spaces are the single env's, batched: actions (num_envs, 6) in [-1, 1], observations (num_envs, 55). ``info``
    has every key of the single env's ``info``, as arrays with ``_key`` masks (Gymnasium's vector convention).
    """

    metadata = {**ResidualGaitEnv.metadata, "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int, threads: int | None = None, max_episode_steps: int | None = 1500,
                 render_env: int = 0, **kwargs: Any) -> None:  # fmt: skip
        if not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise InvalidParameterError(f"num_envs={num_envs!r}; valid values are integers >= 1")
        threads = (os.cpu_count() or 1) if threads is None else threads
        if not isinstance(threads, (int, np.integer)) or threads < 1:
            raise InvalidParameterError(f"threads={threads!r}; valid values are integers >= 1")
        if max_episode_steps is not None and max_episode_steps < 1:
            raise InvalidParameterError(f"max_episode_steps={max_episode_steps!r}; valid values are >= 1 or None")
        if not 0 <= render_env < num_envs:
            raise InvalidParameterError(f"render_env={render_env!r}; valid range is [0, {num_envs - 1}]")
        self.num_envs = int(num_envs)
        self.threads = int(threads)
        self.max_episode_steps = max_episode_steps
        self.render_env = int(render_env)
        if kwargs.get("zmp_tick_mean"):
            raise InvalidParameterError("zmp_tick_mean=True is invalid in the vector env; valid value here is False "
                                        "(the tick mean needs the single env, gym.make: the batch steps a whole "
                                        "control step at once)")  # fmt: skip
        self.envs = [ResidualGaitEnv(**kwargs) for _ in range(self.num_envs)]
        first = self.envs[0]
        self.render_mode = first.render_mode
        self.metadata = {**self.metadata, "render_fps": first.metadata["render_fps"]}
        self.single_observation_space = first.observation_space
        self.single_action_space = first.action_space
        self.observation_space = batch_space(first.observation_space, self.num_envs)
        self.action_space = batch_space(first.action_space, self.num_envs)

        # Not persistent: the threads' MjData serve every simulation (persistent MjData scale worse on 2 threads:
        # 50 against 34 us per simulation and control step, measured by hand).
        self.batch = mujoco.batch.Batch(first.model, self.num_envs, nthread=self.threads)
        self._randomized = first.domain_randomization or first.realism.ground
        if self._randomized:  # each simulation runs on its sub-env's model (randomised, its ground); else one model
            self.batch.set_models([env.model for env in self.envs])
        b = self.batch
        self._bound = {name: b.bind(name) for name in ("qpos", "qvel", "act", "ctrl", "xfrc_applied", "sensordata")}
        self._time = b.bind("time")
        self._elapsed = np.zeros(self.num_envs, dtype=np.int64)
        # The sub-envs' kernel buffers, stacked: the kernels write row i in place, info reads columns.
        self._observations = np.zeros(self.observation_space.shape, dtype=np.float32)
        n = self.num_envs
        self._out = np.zeros((n, step_kernels.N_OUT))
        self._stabilizer_state = np.zeros((n, first._stabilizer_state.size))
        self._state = np.zeros((n, first._state.size))
        self._joints = np.zeros((n, first._joints.size))
        for i, env in enumerate(self.envs):
            env._obs, env._out, env._stabilizer_state = self._observations[i], self._out[i], self._stabilizer_state[i]
            env._state, env._joints = self._state[i], self._joints[i]
        self._params = np.stack([env._params for env in self.envs])
        self._reward_params = np.stack([env._reward_params for env in self.envs])
        self._stabilizer_params = np.stack([env._stabilizer_params for env in self.envs])
        self._addresses = first._addresses
        self._info_columns = [OUT[name] for name in first._info_values]  # the out entries info reports
        self._rows = np.zeros((n, nominal.WIDTH))  # each sub-env's current nominal row, gathered for the kernels
        self._upcoming = np.zeros((n, 3))
        self._statuses = np.zeros(n, dtype=np.int64)
        self._stepping = first._stepper is not None
        self._steps_by_action = first._steps_by_action
        self._senses = first.realism.sensing  # what the controllers read is a sensed copy, gathered here
        m = first.model
        self._sensed_arrays = (np.zeros((n, m.nq)), np.zeros((n, m.nv)), np.zeros((n, m.nsensordata)))
        for i, env in enumerate(self.envs):  # a sub-env's sensor model writes its row in place
            env._sensed_qpos, env._sensed_qvel, env._sensed_sensordata = (a[i] for a in self._sensed_arrays)
        self._split_points: list = []  # the sub-envs' latency split points, kept from their last resets
        self._delayed_commands = False  # some sub-env's servo commands go to a delay line
        self._frame_skip, self._timestep = first.frame_skip, first.model.opt.timestep
        self._started = False

    # ------------------------------------------------------------------ api
    def reset(self, *, seed: int | list[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:  # fmt: skip
        """Reset every sub-env: sub-env i with ``seed + i`` (or ``seed[i]``), each with ``options``."""
        if seed is None or isinstance(seed, (int, np.integer)):
            seeds = [None if seed is None else int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise InvalidParameterError(f"seed has {len(seeds)} entries; valid: one per sub-env ({self.num_envs})")
        for i in range(self.num_envs):
            self._reset_env(i, seeds[i], options)
        self._sync_models()
        self._started = True
        everyone = np.ones(self.num_envs, dtype=bool)
        return self._observations.copy(), self._infos(["none"] * self.num_envs, self._time.copy(), everyone)

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One control step of every sub-env; an ended episode resets in the same step (``SAME_STEP``)."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != self.action_space.shape:
            raise InvalidParameterError(f"actions have shape {actions.shape}; valid shape is {self.action_space.shape}"
                                        " with values in [-1, 1]")  # fmt: skip
        if not np.isfinite(actions).all():
            check_action_status(step_kernels.NON_FINITE_ACTION)
        bound, rows = self._bound, self._rows
        commanded = actions
        for i, env in enumerate(self.envs):
            gain = env._step_plan(actions[i])
            rows[i] = env._row
            if gain != 1.0:  # task_residual_gate: on a copy, so that the caller's actions stay as they are
                commanded = actions.copy() if commanded is actions else commanded
                commanded[i, :6] = gated_task_action(actions[i], gain)
        self._command(commanded)
        statuses = self._statuses.copy()
        for env in self.envs:
            env._apply_push()
        before = self.batch.state.copy()  # to replay a simulation that diverges (_failure)
        self._physics()
        times = self._time.copy()
        expected = before[:, TIME]
        for _ in range(self._frame_skip):  # mj_step adds the timestep once per substep: the same float sums
            expected = expected + self._timestep
        n = self.num_envs
        failures: dict[int, tuple[str, str]] = {}
        for i, env in enumerate(self.envs):
            if times[i] != expected[i]:
                failures[i] = self._failure(i, before[i])
            env._next_row()
            rows[i] = env._row
            self._upcoming[i] = env._upcoming()
        failed = np.zeros(n, dtype=np.bool_)
        failed[list(failures)] = True
        sensed = self._sensed()
        self._keep_controller_readings(sensed[2])
        step_kernels.measure_all(bound["qpos"], bound["qvel"], bound["sensordata"], *sensed, rows,
                                 self._joints, self._upcoming,
                                 self._params, self._reward_params, self._addresses, self._state, failed,
                                 self._stabilizer_params, self._stabilizer_state, self._observations, self._out,
                                 self._statuses)  # fmt: skip
        for i in np.flatnonzero(self._statuses):
            self.envs[i]._check_measurement(int(self._statuses[i]))
            if self._statuses[i] == step_kernels.TOO_MANY_CONTACTS and i not in failures:
                failures[int(i)] = ("contact_overflow", "")
        if self._steps_by_action:
            for env in self.envs:
                env._step_observation()
        rewards = self._out[:, step_kernels.REWARD].copy()
        codes = self._out[:, step_kernels.FALL]
        reasons = [termination_reason(codes[i], failures.get(i, ("none", ""))[0]) for i in range(n)]
        warnings = {i: warning for i, (_, warning) in failures.items() if warning}
        walk_complete = np.array([env._walk_complete(float(times[i])) for i, env in enumerate(self.envs)])
        self._elapsed += 1
        terminated = np.array([reason != "none" for reason in reasons])
        timed_out = self._elapsed >= self.max_episode_steps if self.max_episode_steps is not None else False
        truncated = ~terminated & (walk_complete | timed_out)
        infos = self._infos(reasons, times, np.zeros(n, dtype=bool))
        infos["walk_complete"], infos["_walk_complete"] = walk_complete, np.ones(n, dtype=bool)
        infos["ik_clamped"] = np.array(statuses) == step_kernels.IK_CLAMPED
        infos["_ik_clamped"] = np.ones(n, dtype=bool)
        if warnings:
            infos["mujoco_warning"] = np.array([warnings.get(i, "") for i in range(n)], dtype=object)
            infos["_mujoco_warning"] = np.array([i in warnings for i in range(n)])
        ended = np.flatnonzero(terminated | truncated)
        if ended.size:
            infos = self._autoreset(ended, infos)
        return self._observations.copy(), rewards, terminated, truncated, infos

    def render(self) -> np.ndarray | None:
        """Draw sub-env ``render_env`` (``render_mode`` as the single env's)."""
        env = self.envs[self.render_env]
        env._values = self._out[self.render_env].tolist()  # the ZMP markers of the last step
        self.batch.get_data(self.render_env, env.data)
        mujoco.mj_forward(env.model, env.data)
        return env.render()

    def close_extras(self, **kwargs: Any) -> None:
        for env in self.envs:
            env.close()

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        """Call (or read) attribute ``name`` of every sub-env."""
        values = [getattr(env, name) for env in self.envs]
        return tuple(v(*args, **kwargs) if callable(v) else v for v in values)

    def get_attr(self, name: str) -> tuple[Any, ...]:
        """Attribute ``name`` of every sub-env."""
        return tuple(getattr(env, name) for env in self.envs)

    def set_attr(self, name: str, values: Any) -> None:
        """Set attribute ``name`` of every sub-env (one value for all, or one each)."""
        if not isinstance(values, (list, tuple)):
            values = [values] * self.num_envs
        for env, value in zip(self.envs, values):
            setattr(env, name, value)

    # ------------------------------------------------------------- internals
    def _command(self, actions: np.ndarray) -> None:
        """Every sub-env's servo command in one compiled call, or one call each where a command goes to a delay
        line (``action_delay``, ``residual_gait.envs.latency``); the statuses into ``_statuses``."""
        if not self._delayed_commands:
            step_kernels.command_servos_all(actions, self._rows, self._joints, self._params, self._state,
                                            self._stabilizer_state, self._bound["act"], self._bound["ctrl"],
                                            self._statuses)  # fmt: skip
            return
        for i, env in enumerate(self.envs):
            act, ctrl = env._command_targets()
            self._statuses[i] = step_kernels.command_servos(actions[i], self._rows[i], self._joints[i],
                                                            self._params[i], self._state[i],
                                                            self._stabilizer_state[i], act, ctrl)  # fmt: skip

    def _physics(self) -> None:
        """One control step of every simulation: one ``Batch.step``, split where a sub-env's delayed command
        arrives or its state is recorded (the union of the sub-envs' split points; ``residual_gait.envs.latency``)."""
        for env in self.envs:
            env._step_tick = env._tick
        step_split(self._frame_skip, self._split_points, lambda n: self.batch.step(nstep=n),
                   lambda i, event: self.envs[i]._latency_event(event))  # fmt: skip

    def _sensed(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What the sub-envs' controllers read after this step, stacked: the batch's own arrays when nothing is
        perturbed, else each sub-env's sensed copy (``ResidualGaitEnv._sensed``)."""
        if not self._senses:
            return self._bound["qpos"], self._bound["qvel"], self._bound["sensordata"]
        qpos, qvel, sensordata = self._sensed_arrays
        for i, env in enumerate(self.envs):
            sensed = env._sensed()
            if sensed[0] is not env._sensed_qpos:  # the true or the delayed state: copied into the row
                qpos[i], qvel[i], sensordata[i] = sensed
        return self._sensed_arrays

    def _keep_controller_readings(self, sensordata: np.ndarray) -> None:
        """Give each stepping sub-env its row of what the controllers read (its stepper's next input)."""
        if self._stepping:
            for i, env in enumerate(self.envs):
                env._controller_sensordata = sensordata[i]

    def _reset_env(self, i: int, seed: int | None, options: dict[str, Any] | None) -> None:
        """Reset sub-env i on its own MjData, as the single env does, then hand its state to the batch."""
        env = self.envs[i]
        env._bind_data_views()
        env.reset(seed=seed, options=options)
        mujoco.mj_getState(env.model, env.data, self.batch.state[i], STATE)
        env._bind_views(**{name: rows[i] for name, rows in self._bound.items()})
        self._elapsed[i] = 0

    def _autoreset(self, ended: np.ndarray, infos: dict[str, Any]) -> dict[str, Any]:
        """Reset the sub-envs ``ended`` in this step: ``final_obs`` and ``final_info`` keep what their episode ended
        with, and their entries of ``infos`` become their reset's, as the single env's ``reset`` gives them."""
        final: dict[str, Any] = {}
        final_obs = np.full(self.num_envs, None, dtype=object)
        for i in ended:
            final_obs[i] = self._observations[i].copy()
            final = self._add_info(final, {key: infos[key][i] for key in infos
                                           if not key.startswith("_") and infos[f"_{key}"][i]}, int(i))  # fmt: skip
            self._reset_env(int(i), None, None)
        self._sync_models()
        mask = np.zeros(self.num_envs, dtype=bool)
        mask[ended] = True
        reset = self._infos(["none"] * self.num_envs, self._time.copy(), mask)
        for key, values in reset.items():
            if not key.startswith("_"):
                infos[key][mask] = values[mask]
        for key in ("walk_complete", "ik_clamped", "mujoco_warning"):  # a reset's info has none of these
            if key in infos:
                infos[f"_{key}"] = infos[f"_{key}"] & ~mask
        infos["final_obs"], infos["_final_obs"] = final_obs, mask
        infos["final_info"], infos["_final_info"] = final, mask.copy()
        return infos

    def _infos(self, reasons: list[str], times: np.ndarray, reset: np.ndarray) -> dict[str, Any]:
        """Every sub-env's ``info`` of the last measurement, as arrays with ``_key`` masks: the single env's keys,
        built by column from the stacked kernel buffers. ``reset`` marks sub-envs whose reward terms are a reset's
        (0)."""
        n = self.num_envs
        values = self._out[:, self._info_columns].T.copy()  # one gather: a row per key
        rewards = self._out[:, REWARD_COLUMNS].T.copy()
        rewards[:, reset] = 0.0
        pushes = [env._push for env in self.envs]
        infos: dict[str, Any] = {
            "time": times,
            "step_index": self._out[:, OUT["step"]].astype(np.int64),
            "support_phase": SUPPORT_PHASES[(self._out[:, OUT["double_support"]] != 0).astype(np.int64)],
            **dict(zip(self.envs[0]._info_values, values)),
            "termination_reason": np.array(reasons, dtype=object),
            "push_impulse": np.array([0.0 if p is None else p.impulse for p in pushes]),
            "push_time": np.array([NO_PUSH_TIME if p is None else p.time for p in pushes]),
            **dict(zip(REWARD_KEYS, rewards)),
        }
        if self._stepping:
            steps = [env._stepper.info() for env in self.envs]
            infos.update({key: np.array([info[key] for info in steps]) for key in STEPPING_INFO_KEYS})
        keys = self.envs[0]._state_info_keys()
        st = self._stabilizer_state.copy() if keys else None
        for scalars, pairs in keys:
            infos.update({key: st[:, index] for key, index in scalars})
            infos.update({key: st[:, index : index + 2] for key, index in pairs})
        masks = np.ones((len(infos), n), dtype=bool)
        return {**infos, **{f"_{key}": mask for key, mask in zip(infos, masks)}}

    def _sync_models(self) -> None:
        """After resets: the batch reads each sub-env's randomised model again, and the sub-envs' new latencies
        give the control step's split points."""
        self._split_points = schedule([env._latency for env in self.envs])
        self._delayed_commands = any(env._latency is not None and env._latency.action_steps for env in self.envs)
        if self._randomized:
            self.batch.set_models([env.model for env in self.envs])

    def _failure(self, i: int, state: np.ndarray) -> tuple[str, str]:
        """Why simulation i diverged in the last step, as the single env's check says it.

        MuJoCo resets a diverged simulation silently and counts a warning. The batch's rows hold no warning counters,
        but the reset sets the time back to 0, so :meth:`step` asks here only for a simulation whose time did not
        advance by the control step's substeps. The step is replayed from ``state`` on the sub-env's own MjData
        (bit-identical to the batch, without the split of a latency: with one, the warning's name may be the
        fallback's), whose warning counters then tell which warning. A simulation that diverges in
        the very first substep of an episode, at time 0, keeps its time and is not seen here: it falls from MuJoCo's
        reset pose instead.
        """
        env = self.envs[i]
        mujoco.mj_setState(env.model, env.data, state, STATE)
        mujoco.mj_step(env.model, env.data, self._frame_skip)
        reason, warning = env._physics_failure()
        return (reason, warning) if reason != "none" else ("mujoco_warning", "the simulation was reset")
