"""How far apart two result JSON files of the same command are: ``python tests/compare_json.py A.json B.json``.

Prints how many numbers differ, the largest relative difference, and how many differ when rounded to the two
decimals the docs tables print. Keys with "time" in their name (wall times) are skipped. Used to measure what a run
on another CPU should expect (docs/development.md, "Reproducibility").
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from typing import Any


def numbers(value: Any, path: str = "") -> Iterator[tuple[str, float]]:
    """Every number in ``value`` with its path, skipping keys about time."""
    if isinstance(value, dict):
        for key, item in value.items():
            if "time" not in key:
                yield from numbers(item, f"{path}/{key}")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from numbers(item, f"{path}[{i}]")
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield path, float(value)


FLOOR = 1e-6
"""Values below this in size (cm, cm², m/s: far below anything printed) count as this size for the relative
difference, so that two zeros a rounding apart (-1e-14 against -2e-14) do not read as 50 % apart."""


def _printed(value: float) -> str:
    """``value`` as the tables print it, with -0.00 read as 0.00."""
    return f"{value:.2f}".replace("-0.00", "0.00")


def compare(a: Any, b: Any) -> dict[str, Any]:
    """Counts and the largest relative difference between the numbers of ``a`` and ``b`` (same structure)."""
    left, right = dict(numbers(a)), dict(numbers(b))
    if left.keys() != right.keys():
        raise ValueError(f"the files differ in structure: {sorted(left.keys() ^ right.keys())[:5]}")
    differ = [(k, left[k], right[k]) for k in left if left[k] != right[k]]
    relative = [(abs(x - y) / max(abs(x), abs(y), FLOOR), k) for k, x, y in differ]
    printed = [k for k, x, y in differ if _printed(x) != _printed(y)]
    largest = max(relative, default=(0.0, ""))
    return {"numbers": len(left), "differ": len(differ), "max_relative": largest[0], "at": largest[1],
            "differ_printed": len(printed)}  # fmt: skip


if __name__ == "__main__":
    first, second = (json.loads(open(path).read()) for path in sys.argv[1:3])
    result = compare(first, second)
    print(f"{result['differ']} of {result['numbers']} numbers differ; largest relative difference "
          f"{result['max_relative']:.2g} at {result['at'] or '-'}; "
          f"{result['differ_printed']} differ at 2 decimals")  # fmt: skip
