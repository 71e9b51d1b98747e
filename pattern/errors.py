"""The library's own exceptions.

Every error raised for bad user input is a :class:`ValueError`, so callers can
catch the standard type; the subclasses only say which part of the library
raised it.
"""

from __future__ import annotations

import numpy as np


class InvalidParameterError(ValueError):
    """A parameter is outside its valid range. The message names the parameter."""


class UnreachableError(ValueError):
    """A kinematic target lies outside the leg's workspace."""


def require_bool(name: str, value: object) -> None:
    """Raise :class:`InvalidParameterError` naming ``name`` unless ``value`` is a bool (Python's or numpy's)."""
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidParameterError(f"{name}={value!r} is invalid; valid values are True and False")


def require_range(name: str, value: float, low: float, high: float, *, low_open: bool = False) -> None:
    """Raise :class:`InvalidParameterError` unless ``low <= value <= high``.

    Args:
        name: The parameter's name, quoted in the message.
        value: The value to check.
        low: Lower bound (inclusive unless ``low_open``).
        high: Upper bound (inclusive).
        low_open: Exclude ``low`` itself.
    """
    ok = (value > low if low_open else value >= low) and value <= high
    if not ok:  # NaN fails every comparison, so it lands here too
        bracket = "(" if low_open else "["
        raise InvalidParameterError(f"{name}={value!r} is out of range; valid range is {bracket}{low}, {high}]")
