"""Random walks for training and evaluation (``scenario="random"`` and ``scenario="random-envelope"``).

A walk has :data:`N_STEPS` steps. It starts at one step length and timing and changes to another after a random
step, so every episode contains a change of step length and speed mid-walk, as in the paper's scenarios. Two
distributions (:data:`WALKS`):

* ``"random"``: step length uniform in [0.1, 0.5] m, T_ss in [0.6, 0.9] s (0.1-0.71 m/s, around the paper's
  scenarios), T_ds 0.1 s. Every such walk is within the legs' reach.
* ``"random-envelope"``: step length in [0.1, 0.55] m, T_ss in [0.35, 0.9] s (0.1-1.22 m/s), T_ds 0.1 s, for the
  walking envelope. The env redraws a walk whose plan the legs cannot follow (``WalkDistribution.check_reach``).
* ``"random-v2"``: the envelope's lengths and T_ss, and T_ds in [0.05, 0.3] s, for the stepping policy (issue 21).
  A length, T_ss or T_ds inside ``residual_gait.pattern.scenarios.HELD_OUT_BANDS`` is drawn again, so the held-out
  scenarios' values never appear in these walks.
* ``"random-v2-fast"``: ``random-v2`` with a third of the commands' timings drawn from its fast corner, T_ss in
  [0.35, 0.5] s and T_ds in [0.05, 0.1] s (:data:`FAST_CORNER`), where a uniform draw puts about 7 % of them; the
  lengths, the bands and the stops as ``random-v2``.

The change happens at a step drawn uniformly from 2 to N_STEPS - 3. A ``random-v2`` walk ends in a stop with odds
``stop_probability`` (a half: :func:`stopping_steps`): its last steps halve their length, down to at most 0.15 m,
and a closing step of length 0 brings the feet together; the planner, whose horizon repeats the last command,
brings the body to rest over them. (Starts from rest are the env's ``start``.) A stop replaces up to three final
steps, so with a late change (about 5 % of the walks) the stop begins at the change.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from residual_gait.pattern.errors import require_range
from residual_gait.pattern.params import StepCommand
from residual_gait.pattern.scenarios import HELD_OUT_BANDS

N_STEPS = 10
DOUBLE_SUPPORT = 0.1
STOP_STEP = 0.15
"""A stop halves the step length until it is at most this [m] (:func:`stopping_steps`)."""
CLOSING_SINGLE_SUPPORT = 0.6
"""A stop's closing step, which brings the feet together, has a single support at least this long [s]."""
FAST_CORNER = ((0.35, 0.5), (0.05, 0.1))
"""The fast corner of ``random-v2``'s timings: (T_ss, T_ds) ranges [s] (``"random-v2-fast"``)."""


@dataclass(frozen=True)
class WalkDistribution:
    """Ranges of a random walk's two commands.

    Attributes:
        step_length: (low, high) [m].
        single_support: (low, high) T_ss [s].
        double_support: T_ds [s], or its (low, high) range.
        check_reach: the env checks each drawn walk against the legs' reach and redraws it if needed.
        held_out: draw again a value inside ``HELD_OUT_BANDS``.
        stop_probability: the odds that the walk ends in a stop (:func:`stopping_steps`), in [0, 1]; drawn after
            the commands and the change step, and only when above 0.
        fast_share: the odds, in [0, 1], that a command's T_ss and T_ds come from ``fast_corner`` instead of their
            ranges; drawn after the length, and only when above 0 (which needs a ranged T_ds).
        fast_corner: (T_ss, T_ds) ranges [s] of the fast draws, inside the T_ss and T_ds ranges.
    """

    step_length: tuple[float, float]
    single_support: tuple[float, float]
    double_support: float | tuple[float, float] = DOUBLE_SUPPORT
    check_reach: bool = False
    held_out: bool = False
    stop_probability: float = 0.0
    fast_share: float = 0.0
    fast_corner: tuple[tuple[float, float], tuple[float, float]] = FAST_CORNER

    def __post_init__(self) -> None:
        require_range("stop_probability", self.stop_probability, 0.0, 1.0)
        require_range("fast_share", self.fast_share, 0.0, 1.0)
        if self.fast_share > 0.0:
            if isinstance(self.double_support, float):
                raise ValueError(f"fast_share={self.fast_share!r} needs a (low, high) double_support, not "
                                 f"{self.double_support!r}")  # fmt: skip
            for name, fast, full in zip(("single_support", "double_support"), self.fast_corner,
                                        (self.single_support, self.double_support)):  # fmt: skip
                if not full[0] <= fast[0] <= fast[1] <= full[1]:
                    raise ValueError(f"fast_corner's {name} {fast!r}; valid is a range inside {full!r}")

    @property
    def max_speed(self) -> float:
        """Fastest commanded speed [m/s]."""
        shortest = self.double_support if isinstance(self.double_support, float) else self.double_support[0]
        return self.step_length[1] / (self.single_support[0] + shortest)


WALKS: dict[str, WalkDistribution] = {
    "random": WalkDistribution((0.1, 0.5), (0.6, 0.9)),
    "random-envelope": WalkDistribution((0.1, 0.55), (0.35, 0.9), check_reach=True),
    "random-v2": WalkDistribution((0.1, 0.55), (0.35, 0.9), (0.05, 0.3), check_reach=True, held_out=True,
                                  stop_probability=0.5),
    "random-v2-fast": WalkDistribution((0.1, 0.55), (0.35, 0.9), (0.05, 0.3), check_reach=True, held_out=True,
                                       stop_probability=0.5, fast_share=1 / 3),
}
"""Random-walk scenarios by name."""

MAX_REDRAWS = 20
"""A random-envelope walk is redrawn at most this many times before the env gives up."""


def _command(rng: np.random.Generator, walk: WalkDistribution) -> StepCommand:
    """One command: its length, then its T_ss (the draw order the committed results were made with), then a ranged
    T_ds; with ``fast_share``, a draw between the length and the T_ss picks the fast corner's ranges."""
    length = _draw(rng, walk.step_length, walk.held_out and HELD_OUT_BANDS["length"])
    singles, doubles = walk.single_support, walk.double_support
    if walk.fast_share > 0.0 and rng.random() < walk.fast_share:
        singles, doubles = walk.fast_corner
    single = _draw(rng, singles, walk.held_out and HELD_OUT_BANDS["single_support"])
    if isinstance(doubles, float):
        return StepCommand(length, single, doubles)
    return StepCommand(length, single, _draw(rng, doubles, walk.held_out and HELD_OUT_BANDS["double_support"]))


def _draw(rng: np.random.Generator, bounds: tuple[float, float], band: tuple[float, float] | bool) -> float:
    """Uniform in ``bounds``, drawn again while inside ``band`` (False: no band)."""
    while True:
        value = float(rng.uniform(*bounds))
        if not band or not band[0] <= value <= band[1]:  # type: ignore[index]
            return value


def stopping_steps(steps: list[StepCommand]) -> list[StepCommand]:
    """``steps`` ending in a stop: the last ones become steps of half the length before, while longer than
    :data:`STOP_STEP`, and a closing step of length 0 (feet together) with a single support of at least
    :data:`CLOSING_SINGLE_SUPPORT`; the timing otherwise is the last step's. The planner's horizon, which repeats the
    last command, then brings the body to rest over the feet: its plan's velocity at the walk's end is 0.4 cm/s for
    0.3 m steps at T_ss 0.7 s and 2 cm/s from 1.2 m/s (0.55 m, T_ss 0.35 s, T_ds 0.05 s), measured with the
    multibody-corrected plan (``tests/test_random_walk.py``)."""
    last = steps[-1]
    tail, length = [], last.length
    while length > STOP_STEP:
        length /= 2
        tail.append(StepCommand(length, last.single_support, last.double_support))
    tail.append(StepCommand(0.0, max(last.single_support, CLOSING_SINGLE_SUPPORT), last.double_support))
    if len(tail) >= len(steps):
        raise ValueError(f"steps has {len(steps)} commands; this stop needs more than {len(tail)}")
    return [*steps[: len(steps) - len(tail)], *tail]


def sample_walk(rng: np.random.Generator, walk: WalkDistribution = WALKS["random"]) -> list[StepCommand]:
    """Draw one random walk with a mid-walk change of step length and timing (and a stop at the end, with odds
    ``walk.stop_probability``)."""
    before, after = (_command(rng, walk) for _ in range(2))
    change = int(rng.integers(2, N_STEPS - 2))
    steps = [before] * change + [after] * (N_STEPS - change)
    if walk.stop_probability > 0.0 and rng.random() < walk.stop_probability:
        return stopping_steps(steps)
    return steps
