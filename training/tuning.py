"""Coordinate descent over a grid of gains: the search behind ``resgait tune-stabilizer`` and ``tune-stepping``.

Each round sweeps one gain at a time over its grid, the others held, and keeps the best value by ``key`` (smaller
is better). Every evaluated point is kept; the last round's sweep of each gain is what the docs tables show.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import yaml
from tqdm import tqdm


def coordinate_descent(score: Callable[[dict[str, float]], dict[str, float]], start: dict[str, float],
                       grid: dict[str, tuple[float, ...]], rounds: int, workers: int,
                       key: Callable[[dict[str, float]], tuple[float, ...]], desc: str) -> dict[str, Any]:  # fmt: skip
    """Sweep ``grid`` from ``start`` for ``rounds`` rounds, ``workers`` processes scoring the candidates of a sweep.

    Args:
        score: gains -> results (a picklable module-level function when ``workers`` > 1).
        start: the first point (every gain of ``grid`` and any others ``score`` needs).
        grid: values tried per gain.
        rounds: rounds of sweeps, >= 1.
        workers: processes.
        key: results -> sort key, smaller is better.
        desc: the progress bar's label.

    Returns:
        ``{"gains": the best point, "sweeps": {gain: [{"value", **results}, ...]} of the last round, "tried": every
        point with its round and gain}``.
    """
    best = dict(start)
    tried: list[dict[str, Any]] = []
    sweeps: dict[str, list[dict[str, Any]]] = {}
    pool = ProcessPoolExecutor(workers) if workers > 1 else None
    mapper = pool.map if pool is not None else map
    try:
        for round_index in range(rounds):
            for name, values in tqdm(grid.items(), desc=f"{desc} round {round_index + 1}", unit="gain"):
                results = list(mapper(score, [{**best, name: value} for value in values]))
                rows = [{"value": v, **r} for v, r in zip(values, results)]
                tried += [{"round": round_index + 1, "gain": name, **row} for row in rows]
                sweeps[name] = rows
                best[name] = min(rows, key=key)["value"]
    finally:
        if pool is not None:
            pool.shutdown()
    return {"gains": best, "sweeps": sweeps, "tried": tried}


def tune_nominals(corrections: list[str] | None, rounds: int, tune: Callable[[str, int], dict[str, Any]],
                  settings: dict[str, Any]) -> dict[str, Any]:  # fmt: skip
    """Validate the CLI's nominals and rounds, then ``tune(correction, rounds)`` for each one.

    Returns:
        ``{**settings, "nominals": {correction: tune's result}}``.

    Raises:
        ValueError: an unknown plan correction, or ``rounds`` < 1.
    """
    from residual_gait.pattern.plan_correction import CORRECTIONS

    corrections = corrections or list(CORRECTIONS)
    for correction in corrections:
        if correction not in CORRECTIONS:
            raise ValueError(f"plan_corrections: {correction!r} is unknown; valid values are {', '.join(CORRECTIONS)}")
    if rounds < 1:
        raise ValueError(f"rounds={rounds}; valid range is integers >= 1")
    return {**settings, "nominals": {correction: tune(correction, rounds) for correction in corrections}}


def write_gains(path: str | Path, header: str, entries: dict[str, dict[str, Any]]) -> None:
    """Replace the entries of these nominals in the YAML gains file ``path`` (keeping the others; a new file holds
    only these), under ``header``."""
    path = Path(path)
    document = yaml.safe_load(path.read_text()) if path.exists() else {}
    document.update(entries)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(header + yaml.safe_dump(document, sort_keys=False))
    print(f"wrote {path}")


TRAINING_REALISM_DRAW = {"realism_randomization": True, "realism_probability": 0.5}
"""How the v2-v5 policies meet the realism preset in training (their configs): every magnitude drawn per episode in
[0, the preset's], and half the episodes clean."""


def realism_tuning_options(preset: str | None) -> dict[str, Any]:
    """The env keywords of a tuner's ``--realism PRESET``: the tuning walks under the preset, drawn as the policies
    train on it (:data:`TRAINING_REALISM_DRAW`); none without a preset.

    Raises:
        ValueError: an unknown preset (before any simulation).
    """
    if preset is None:
        return {}
    from residual_gait.envs.realism import resolve_realism

    resolve_realism(preset, {})
    return {"realism": preset, **TRAINING_REALISM_DRAW}


def refuse_options_with_write(write: bool, options: Iterable[str], gains_file: str) -> None:
    """``--write`` replaces the committed gains, which every id runs without env options: refused with them.

    Raises:
        ValueError: ``write`` with any of ``options`` (the names of the env options or gains files given).
    """
    names = list(options)
    if write and names:
        raise ValueError(f"--write with {', '.join(names)}: envs/assets/{gains_file} holds the gains without env "
                         "options; write them with --gains-out FILE")  # fmt: skip


def options_header(header: str, options: dict[str, Any], command: str, tuning: dict[str, Any] | None = None) -> str:
    """The header of a ``--gains-out`` file: the first line of the committed file's ``header``, then the command, its
    env options (and gains files) and, if any, its ``tuning`` settings (``--pushed-walks``, ``--start-gains``)."""
    settings = f"; tuning: {tuning}" if tuning else ""
    written = f"# Written by `resgait {command} --gains-out`, env options: {options or 'none'}{settings}."
    return f"{header.splitlines()[0]}\n{written}\n"
