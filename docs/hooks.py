"""MkDocs hooks: the docs pages link the repository's result files as GitHub shows them, and the API reference
reads the source under its installed names.

* The pages link plots and GIFs under ``../training/`` (right on GitHub, where ``docs/`` sits beside
  ``training/``). The site has no parent of its docs folder, so those files are added to the site under
  ``training/`` and the links lose their ``../``.
* The folders ``envs/``, ``pattern/`` and ``training/`` install as ``residual_gait.envs`` and so on. The API
  reference (mkdocstrings, which reads the source statically) finds them through ``build/docs_src/residual_gait/``,
  links to the folders made here.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("envs", "pattern", "training")
SOURCE_TREE = ROOT / "build" / "docs_src" / "residual_gait"
LINKED = ("training/results", "training/pretrained")
MEDIA = (".png", ".gif", ".json", ".csv", ".txt", ".yaml")
PARENT_LINK = re.compile(r"\]\(\.\./(training/[^)\s]+)\)")


def on_startup(**_: Any) -> None:
    """Lay out ``build/docs_src/residual_gait/`` (symlinks, or copies where the system has none)."""
    SOURCE_TREE.mkdir(parents=True, exist_ok=True)
    for name in PACKAGES:
        link = SOURCE_TREE / name
        if link.is_symlink() or link.is_file():
            link.unlink()
        elif link.is_dir():
            shutil.rmtree(link)
        try:
            link.symlink_to(ROOT / name, target_is_directory=True)
        except OSError:
            shutil.copytree(ROOT / name, link)


def on_files(files: Files, config: Any) -> Files:
    """Add the result files the pages link to the site, under their repository paths."""
    for folder in LINKED:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in MEDIA and path.is_file():
                files.append(File.generated(config, path.relative_to(ROOT).as_posix(), abs_src_path=str(path)))
    return files


def on_page_markdown(markdown: str, page: Any, **_: Any) -> str:
    """Links to ``../training/...`` point at the files :func:`on_files` added (pages sit at the docs root)."""
    return PARENT_LINK.sub(r"](\1)", markdown)
