"""Gain sets given as keyword overrides (``stabilizer_gains={...}``, ``stepping_gains={...}``), and gains files."""

from __future__ import annotations

from dataclasses import asdict, fields
from pathlib import Path
from typing import Any, TypeVar

import yaml

from residual_gait.pattern.errors import InvalidParameterError
from residual_gait.pattern.plan_correction import CORRECTIONS

G = TypeVar("G")


def override_gains(cls: type[G], values: dict[str, float] | None, base: G, keyword: str) -> G:
    """``base`` (a dataclass of gains that validates itself) with ``values`` replacing some of its fields.

    Raises:
        ValueError: an unknown gain name (the message names ``keyword`` and the valid names) or a value out of range.
    """
    current: dict[str, Any] = asdict(base)  # type: ignore[call-overload]
    unknown = sorted(set(values or {}) - set(current))
    if unknown:
        valid = ", ".join(f.name for f in fields(cls))  # type: ignore[arg-type]
        raise InvalidParameterError(f"{keyword}: unknown gains {unknown}; valid gains are {valid}")
    current.update({k: float(v) for k, v in (values or {}).items()})
    return cls(**current)


def read_gain_file(path: str | Path, keyword: str) -> dict[str, dict[str, float]]:
    """A gains file of the committed form (``envs/assets/stabilizer_kajita.yaml``, ``stepping.yaml``, or one that
    ``resgait tune-stabilizer --gains-out`` / ``tune-stepping --gains-out`` wrote): nominal plan -> gain -> value.

    Each gain is a ``{value, unit}`` entry or a bare number. Names and values are checked by the caller's dataclass.

    Raises:
        FileNotFoundError: no such file.
        ValueError: a document that is not a mapping of nominals to mappings of gains, or an unknown nominal (the
            message names ``keyword`` and the valid nominals).
    """
    document = yaml.safe_load(Path(path).read_text())
    if not isinstance(document, dict) or not all(isinstance(v, dict) for v in document.values()):
        raise InvalidParameterError(f"{keyword}: {path} is not a mapping of nominal plans to gains")
    unknown = sorted(set(document) - set(CORRECTIONS))
    if unknown:
        raise InvalidParameterError(f"{keyword}: {path} names unknown nominal plans {unknown}; valid nominals are "
                                    f"{', '.join(CORRECTIONS)}")  # fmt: skip
    return {nominal: {name: float(entry["value"] if isinstance(entry, dict) else entry)
                      for name, entry in gains.items()} for nominal, gains in document.items()}  # fmt: skip
