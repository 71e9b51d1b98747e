"""Latency: servo commands that reach the servos late, and a sensed state that is old.

The delays are :mod:`residual_gait.envs.realism`'s ``action_delay`` and ``observation_delay``.

Both delays are whole physics steps. A control step of ``frame_skip`` physics steps is split where something
happens inside it:

* a command computed at control tick ``t`` reaches the servos at physics step ``t * frame_skip + action_steps``:
  that many steps after it was computed, the servos' targets (MuJoCo's ``act``, and ``ctrl``, their rate) become
  the command's, and the servos run on the previous command until then;
* the observation after tick ``t`` (and everything the stabilizer reads then) is the state at physics step
  ``(t + 1) * frame_skip - observation_steps``: a snapshot of ``qpos``, ``qvel`` and ``sensordata`` taken at that
  step.

Before the episode's first command or snapshot, the delay lines hold the reset's.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

APPLY, SNAPSHOT = 0, 1
"""The events inside a control step: a delayed command reaches the servos; the state is recorded."""


class Latency:
    """The delay lines of one env.

    Args:
        action_steps: the servo commands' delay [physics steps], >= 0.
        observation_steps: the sensed state's age [physics steps], >= 0.
        frame_skip: physics steps per control step.
        sizes: (nu, nq, nv, nsensordata) of the model.
    """

    def __init__(self, action_steps: int, observation_steps: int, frame_skip: int,
                 sizes: tuple[int, int, int, int]) -> None:  # fmt: skip
        nu, nq, nv, nsensor = sizes
        self.action_steps, self.observation_steps = action_steps, observation_steps
        self.action_ticks, apply_at = divmod(action_steps, frame_skip)
        self.observation_ticks, back = divmod(observation_steps, frame_skip)
        events = []
        if action_steps:
            events.append((apply_at, APPLY))
        if observation_steps:
            events.append((frame_skip - back, SNAPSHOT))
        self.events: tuple[tuple[int, int], ...] = tuple(sorted(events))
        """(substep, event) inside every control step, in order; substep in [0, frame_skip]."""
        self._act = np.zeros((self.action_ticks + 1, nu))
        self._ctrl = np.zeros((self.action_ticks + 1, nu))
        self._qpos = np.zeros((self.observation_ticks + 1, nq))
        self._qvel = np.zeros((self.observation_ticks + 1, nv))
        self._sensordata = np.zeros((self.observation_ticks + 1, nsensor))

    def reset(self, act: np.ndarray, ctrl: np.ndarray, qpos: np.ndarray, qvel: np.ndarray,
              sensordata: np.ndarray) -> None:  # fmt: skip
        """Fill both delay lines with the reset's command and state."""
        self._act[:], self._ctrl[:] = act, ctrl
        self._qpos[:], self._qvel[:], self._sensordata[:] = qpos, qvel, sensordata

    def command(self, tick: int) -> tuple[np.ndarray, np.ndarray]:
        """The (act, ctrl) rows where tick ``tick``'s command is written (it reaches the servos later)."""
        slot = tick % self._act.shape[0]
        return self._act[slot], self._ctrl[slot]

    def apply(self, tick: int, act: np.ndarray, ctrl: np.ndarray) -> None:
        """In control step ``tick``: the command that reaches the servos now, into ``act`` and ``ctrl``."""
        slot = (tick - self.action_ticks) % self._act.shape[0]
        act[:], ctrl[:] = self._act[slot], self._ctrl[slot]

    def snapshot(self, tick: int, qpos: np.ndarray, qvel: np.ndarray, sensordata: np.ndarray) -> None:
        """In control step ``tick``: record the state for a later observation."""
        slot = tick % self._qpos.shape[0]
        self._qpos[slot], self._qvel[slot], self._sensordata[slot] = qpos, qvel, sensordata

    def observed(self, tick: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """After control step ``tick``: the (qpos, qvel, sensordata) the controllers read; the true arrays are
        needed only without an observation delay, when the caller reads them itself."""
        slot = (tick - self.observation_ticks) % self._qpos.shape[0]
        return self._qpos[slot], self._qvel[slot], self._sensordata[slot]


def schedule(latencies: Sequence[Latency | None]) -> list[tuple[int, list[tuple[int, int]]]]:
    """The split points of a control step shared by several envs (a batch): [(substep, [(env, event), ...])], in
    order of substep; envs without latency have no events."""
    points: dict[int, list[tuple[int, int]]] = {}
    for index, latency in enumerate(latencies):
        for substep, event in () if latency is None else latency.events:
            points.setdefault(substep, []).append((index, event))
    return sorted(points.items())


def step_split(frame_skip: int, points: Sequence[tuple[int, Sequence[tuple[int, int]]]], step: Callable[[int], None],
               event: Callable[[int, int], None]) -> None:  # fmt: skip
    """One control step of ``frame_skip`` physics steps, ``step(n)`` at a time, calling ``event(env, event)`` at
    each split point of :func:`schedule` (one env: its index is 0)."""
    done = 0
    for substep, events in points:
        if substep > done:
            step(substep - done)
            done = substep
        for index, kind in events:
            event(index, kind)
    if done < frame_skip:
        step(frame_skip - done)
