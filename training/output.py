"""Writing results: one place for how JSON files are written and announced."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def write_json(data: Any, path: str | Path, quiet: bool = False) -> Path:
    """Write ``data`` as indented JSON, creating the folder, and say where (unless ``quiet``)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2))
    if not quiet:
        print(f"results written to {path}")
    return path
