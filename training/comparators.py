"""The model-based comparators, named once.

Evaluation (``resgait evaluate --comparators``), the envelope, the stabilizer's tuning, the CLI help, the docs tables
and the tests all take their rows from :data:`COMPARATORS`. Each is a zero-residual row on the proposed model's
nominal, with the committed stabilizer gains of that nominal (``envs/assets/stabilizer_kajita.yaml``); ``stepping``
adds the capture-point stepper to corrected+stabilized, with its committed gains (``envs/assets/stepping.yaml``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

BASELINE = "baseline"
"""The open-loop nominal gait with a zero residual."""
COMPARATORS: dict[str, dict[str, Any]] = {
    "corrected": {"plan_correction": "multibody"},
    "stabilized": {"stabilizer": "kajita"},
    "corrected+stabilized": {"plan_correction": "multibody", "stabilizer": "kajita"},
    "stepping": {"plan_correction": "multibody", "stabilizer": "kajita", "stepping": "capture_point"},
}
"""Comparator name -> its env keywords over the baseline's."""
BEST_NOMINAL = "corrected+stabilized"
"""The comparator the v1 residual runs on (``ResidualGait-v1``), against which the envelope's ratios are taken."""
COMPARATOR_LIST = ", ".join(COMPARATORS)
"""The names for help texts."""
ComparatorSelection = bool | Sequence[str] | None
"""Which comparators to add (``--comparators [NAME ...]``): True or an empty list for all of them, names for those,
False or None for none."""


def comparator_names(selection: ComparatorSelection) -> list[str]:
    """The comparators that ``selection`` adds, in :data:`COMPARATORS`' order.

    Raises:
        ValueError: a name that is not a comparator.
    """
    if selection is None or selection is False:
        return []
    if selection is True or len(selection) == 0:
        return list(COMPARATORS)
    unknown = [name for name in selection if name not in COMPARATORS]
    if unknown:
        raise ValueError(f"comparators: {', '.join(map(repr, unknown))} unknown; valid comparators are "
                         f"{COMPARATOR_LIST}")  # fmt: skip
    return [name for name in COMPARATORS if name in selection]


def stabilized_comparator(plan_correction: str) -> str:
    """The name of the comparator that runs the stabilizer on the nominal of ``plan_correction``."""
    for name, kwargs in COMPARATORS.items():
        if kwargs.get("stabilizer") == "kajita" and kwargs.get("plan_correction", "none") == plan_correction:
            return name
    raise ValueError(f"plan_correction={plan_correction!r}: no stabilized comparator runs on that nominal")
