"""Horizontal pushes on the torso: the ``push_*`` keywords of ``ResidualGaitEnv`` and ``reset(options={"pushes"})``.

A push is a constant horizontal force on the torso's centre of mass (MuJoCo's ``xfrc_applied``) for a fixed
duration, sized so that force x duration is the requested impulse. It starts at a control step and lasts a whole
number of control steps, so the impulse is delivered exactly. Positive impulses push forward (+x).

Pushes come from two sources, both per episode:

* random pushes (``push_probability > 0``): at every control step with no push acting, a push starts with that
  probability; its size is uniform in ``push_impulse`` [N s] and its direction forward or backward with equal odds;
* scheduled pushes, given to ``reset(options={"pushes": [(time [s], impulse [N s]), ...]})``, for experiments such as
  ``resgait envelope`` that push at a chosen phase.

The observation does not include the push: a real robot does not see it coming, it feels it through its joints, its
body's motion and its foot forces, which the observation has.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from residual_gait.pattern.errors import InvalidParameterError, require_range

MAX_IMPULSE = 500.0
"""Largest accepted push size [N s] (6 m/s for the 82 kg robot)."""
DEFAULT_DURATION = 0.1
"""Default push duration [s], as in push-recovery studies."""
NO_PUSH_TIME = -1.0
"""``info["push_time"]`` when no push acts (not NaN, so that equal rollouts have equal infos)."""


@dataclass(frozen=True)
class Push:
    """One push.

    Attributes:
        tick: control step at which it starts (time = tick x control_dt).
        impulse: signed impulse [N s], positive forward.
        ticks: duration in control steps.
        control_dt: control period [s].
    """

    tick: int
    impulse: float
    ticks: int
    control_dt: float

    @property
    def time(self) -> float:
        """Onset [s]."""
        return self.tick * self.control_dt

    @property
    def force(self) -> float:
        """The constant force [N] that delivers the impulse over the duration."""
        return self.impulse / (self.ticks * self.control_dt)


class PushSchedule:
    """The pushes of one episode, asked for control step by control step.

    Args:
        control_dt: control period [s].
        duration: push duration [s], rounded to whole control steps (at least one).
        impulse_range: (low, high) size of random pushes [N s], 0 <= low <= high <= MAX_IMPULSE.
        probability: chance per control step that a random push starts, in [0, 1].

    Raises:
        InvalidParameterError: a value out of its range (the message names the env keyword).
    """

    def __init__(self, control_dt: float, duration: float, impulse_range: Sequence[float], probability: float) -> None:
        require_range("push_duration", duration, 0.0, 1.0, low_open=True)
        require_range("push_probability", probability, 0.0, 1.0)
        try:
            low, high = (float(v) for v in impulse_range)
        except (TypeError, ValueError) as err:
            raise InvalidParameterError(
                f"push_impulse={impulse_range!r} is invalid; give (low, high) in N s with 0 <= low <= high"
            ) from err
        require_range("push_impulse[0]", low, 0.0, MAX_IMPULSE)
        require_range("push_impulse[1]", high, low, MAX_IMPULSE)
        self.control_dt = float(control_dt)
        self.ticks = max(1, round(duration / control_dt))
        self.impulse_range = (low, high)
        self.probability = float(probability)
        self._scheduled: dict[int, Push] = {}
        self._active: Push | None = None

    def reset(self, scheduled: Iterable[Sequence[float]] = ()) -> None:
        """Start an episode with these scheduled ``(time [s], impulse [N s])`` pushes and no push acting.

        Raises:
            InvalidParameterError: a time is negative or not finite, an impulse is over MAX_IMPULSE or not finite,
                or two pushes overlap.
        """
        self._active = None
        self._scheduled = {}
        for entry in scheduled:
            try:
                time, impulse = (float(v) for v in entry)
            except (TypeError, ValueError) as err:
                raise InvalidParameterError(
                    f'options["pushes"]: {entry!r} is invalid; give (time [s], impulse [N s]) pairs'
                ) from err
            require_range('options["pushes"] time', time, 0.0, 1e6)
            require_range('options["pushes"] impulse', impulse, -MAX_IMPULSE, MAX_IMPULSE)
            push = Push(round(time / self.control_dt), impulse, self.ticks, self.control_dt)
            if any(abs(push.tick - other) < self.ticks for other in self._scheduled):
                raise InvalidParameterError(
                    f'options["pushes"]: the push at {time} s overlaps another; pushes last {self.ticks} control '
                    "steps and must not overlap"
                )
            self._scheduled[push.tick] = push

    def at(self, tick: int, rng: np.random.Generator) -> Push | None:
        """The push acting during control step ``tick`` (ticks are asked in order), or None.

        Draws from ``rng`` only when random pushes are on and no push is acting. A scheduled push due while a random
        one is acting is dropped.
        """
        scheduled = self._scheduled.pop(tick, None) if self._scheduled else None
        active = self._active
        if active is not None and tick < active.tick + active.ticks:
            return active
        self._active = scheduled
        if self._active is None and self.probability > 0.0 and rng.random() < self.probability:
            size = rng.uniform(*self.impulse_range)
            self._active = Push(tick, math.copysign(size, rng.random() - 0.5), self.ticks, self.control_dt)
        return self._active
