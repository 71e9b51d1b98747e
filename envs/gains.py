"""Gain sets given as keyword overrides (``stabilizer_gains={...}``, ``stepping_gains={...}``)."""

from __future__ import annotations

from dataclasses import asdict, fields
from typing import Any, TypeVar

from residual_gait.pattern.errors import InvalidParameterError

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
