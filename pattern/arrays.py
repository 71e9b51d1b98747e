"""Array helpers for the planner's per-step evaluation, which runs inside the env's control loop."""

from __future__ import annotations

import numpy as np


def stack_last(*arrays: np.ndarray) -> np.ndarray:
    """``np.stack(arrays, axis=-1)`` for same-shaped float arrays, without ``np.stack``'s Python-level checks.

    The planner stacks small arrays a few dozen times per walking step; this is about three times faster.
    """
    out = np.empty(np.shape(arrays[0]) + (len(arrays),))
    for i, array in enumerate(arrays):
        out[..., i] = array
    return out
