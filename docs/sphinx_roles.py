"""A griffe extension for the API reference: the docstrings' Sphinx roles (``:func:`name```) shown as code.

The docstrings are written for reading in an editor and in ``help()``; mkdocstrings renders Markdown, where a role
would show as literal ``:func:``.
"""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:mod|func|class|meth|data|attr|obj|exc):`~?([^`]+)`")


class SphinxRoles(griffe.Extension):
    """Rewrites ``:role:`target``` as ```target``` in every docstring."""

    def on_instance(self, *, obj: griffe.Object, **_: Any) -> None:
        if obj.docstring is not None:
            obj.docstring.value = ROLE.sub(r"`\1`", obj.docstring.value)
