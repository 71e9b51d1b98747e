"""Random walks for training and evaluation (``scenario="random"`` and ``scenario="random-envelope"``).

A walk has :data:`N_STEPS` steps. It starts at one step length and timing and changes to another after a random
step, so every episode contains a change of step length and speed mid-walk, as in the paper's scenarios. Two
distributions (:data:`WALKS`):

* ``"random"``: step length uniform in [0.1, 0.5] m, T_ss in [0.6, 0.9] s (0.1-0.71 m/s, around the paper's
  scenarios), T_ds 0.1 s. Every such walk is within the legs' reach.
* ``"random-envelope"``: step length in [0.1, 0.55] m, T_ss in [0.35, 0.9] s (0.1-1.22 m/s), T_ds 0.1 s, for the
  walking envelope. The env redraws a walk whose plan the legs cannot follow (``WalkDistribution.check_reach``).

The change happens at a step drawn uniformly from 2 to N_STEPS - 3.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from residual_gait.pattern.params import StepCommand

N_STEPS = 10
DOUBLE_SUPPORT = 0.1


@dataclass(frozen=True)
class WalkDistribution:
    """Ranges of a random walk's two commands.

    Attributes:
        step_length: (low, high) [m].
        single_support: (low, high) T_ss [s].
        double_support: T_ds [s].
        check_reach: the env checks each drawn walk against the legs' reach and redraws it if needed.
    """

    step_length: tuple[float, float]
    single_support: tuple[float, float]
    double_support: float = DOUBLE_SUPPORT
    check_reach: bool = False

    @property
    def max_speed(self) -> float:
        """Fastest commanded speed [m/s]."""
        return self.step_length[1] / (self.single_support[0] + self.double_support)


WALKS: dict[str, WalkDistribution] = {
    "random": WalkDistribution((0.1, 0.5), (0.6, 0.9)),
    "random-envelope": WalkDistribution((0.1, 0.55), (0.35, 0.9), check_reach=True),
}
"""Random-walk scenarios by name."""

MAX_REDRAWS = 20
"""A random-envelope walk is redrawn at most this many times before the env gives up."""


def _command(rng: np.random.Generator, walk: WalkDistribution) -> StepCommand:
    """One command: its length, then its T_ss (the draw order the committed results were made with)."""
    length = float(rng.uniform(*walk.step_length))
    return StepCommand(length, float(rng.uniform(*walk.single_support)), walk.double_support)


def sample_walk(rng: np.random.Generator, walk: WalkDistribution = WALKS["random"]) -> list[StepCommand]:
    """Draw one random walk with a mid-walk change of step length and timing."""
    before, after = (_command(rng, walk) for _ in range(2))
    change = int(rng.integers(2, N_STEPS - 2))
    return [before] * change + [after] * (N_STEPS - change)
