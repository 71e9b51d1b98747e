"""Random walks for training (``scenario="random"``).

A walk has :data:`N_STEPS` steps. It starts at one step length and timing and
changes to another after a random step, so every episode contains a change of
step length and speed mid-walk, as in the paper's scenarios. Ranges:

* step length: uniform in :data:`STEP_LENGTH_RANGE` [m];
* T_ss: uniform in :data:`SINGLE_SUPPORT_RANGE` [s];
* T_ds: :data:`DOUBLE_SUPPORT` [s];
* the change happens at a step drawn uniformly from 2 to N_STEPS - 3.
"""

from __future__ import annotations

import numpy as np

from pattern.params import StepCommand

N_STEPS = 10
STEP_LENGTH_RANGE = (0.1, 0.5)
SINGLE_SUPPORT_RANGE = (0.6, 0.9)
DOUBLE_SUPPORT = 0.1


def sample_walk(rng: np.random.Generator) -> list[StepCommand]:
    """Draw one random walk with a mid-walk change of step length and timing."""
    before, after = (
        StepCommand(float(rng.uniform(*STEP_LENGTH_RANGE)), float(rng.uniform(*SINGLE_SUPPORT_RANGE)), DOUBLE_SUPPORT)
        for _ in range(2)
    )
    change = int(rng.integers(2, N_STEPS - 2))
    return [before] * change + [after] * (N_STEPS - change)
