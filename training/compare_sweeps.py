"""``resgait compare-sweeps``: several ``resgait sweep`` results side by side, for example one per algorithm.

Each sweep is one config over its seeds (a sweep with several grid points is split into one entry per point). From
every seed's learning curve (the periodic paper-scenario evaluations, with their timesteps and wall time) it reports:

- **steps and minutes to a threshold** (4.5 and 4.0 cm by default): the first evaluation at or below it, for the
  median seed (a seed that never gets there counts as infinitely slow, so the median is "not reached" when most
  seeds miss), and how many seeds got there;
- **the RMSE after the same wall time**: each seed's last evaluation at or before the common time (by default the
  shortest run's last evaluation, so that every config is scored at a time all of them reached), mean and min-max;
- the final and best RMSE, the steps reached and the wall time, mean over seeds.

Results: ``OUT/comparison.json``, ``OUT/comparison.md`` (the table), ``OUT/curves.png`` (RMSE against wall time
and against steps, the mean over seeds as a line, min-max shaded), and the table on the terminal.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from residual_gait.training.output import write_json

THRESHOLDS_CM = (4.5, 4.0)
METRIC = "zmp_rmse_cm"
Curve = Sequence[Mapping[str, float]]
"""A learning curve: evaluations with ``timesteps``, ``wall_time_s`` [s] and ``zmp_rmse_cm`` [cm], in order."""


# ------------------------------------------------------------------ one curve
def first_reaching(curve: Curve, threshold_cm: float) -> Mapping[str, float] | None:
    """The first evaluation whose RMSE is at or below ``threshold_cm``, or None."""
    return next((point for point in curve if point[METRIC] <= threshold_cm), None)


def rmse_at_wall_time(curve: Curve, wall_time_s: float) -> float | None:
    """The RMSE of the last evaluation made at or before ``wall_time_s`` [s], or None if there is none."""
    before = [point[METRIC] for point in curve if point["wall_time_s"] <= wall_time_s]
    return before[-1] if before else None


def median_seed(values: Sequence[float | None]) -> float | None:
    """The median of per-seed times, a missing one (None: never reached) counting as infinite; None if the median
    seed never reached it."""
    ordered = sorted(math.inf if v is None else v for v in values)
    if not ordered:
        return None
    middle = len(ordered) // 2
    value = ordered[middle] if len(ordered) % 2 else 0.5 * (ordered[middle - 1] + ordered[middle])
    return None if math.isinf(value) else value


# ------------------------------------------------------------------ sweeps
def load_entries(sweep_dirs: Sequence[str | Path], labels: Sequence[str] | None = None) -> dict[str, list[dict]]:
    """{label: the finished trials of one config} from each sweep folder's ``sweep.json``.

    A sweep with several configs (grid points) gives one entry each, labelled ``LABEL key=value``. Trials without
    an ``ok`` status are left out.

    Raises:
        ValueError: ``labels`` not one per sweep, a repeated label, or a folder without ``sweep.json``, or whose
            curves have no wall times (a sweep made before they were recorded: ``resgait sweep --resume DIR``
            collects them again).
    """
    if labels is not None and len(labels) != len(sweep_dirs):
        raise ValueError(f"--labels: {len(labels)} labels for {len(sweep_dirs)} sweeps; give one per sweep")
    entries: dict[str, list[dict]] = {}
    for index, folder in enumerate(sweep_dirs):
        path = Path(folder) / "sweep.json"
        if not path.is_file():
            raise FileNotFoundError(f"{folder}: no sweep.json (is it a `resgait sweep` folder?)")
        table = json.loads(path.read_text())
        name = labels[index] if labels is not None else Path(folder).resolve().name
        groups: dict[str, list[dict]] = {}
        for trial in table["trials"]:
            if trial["status"] != "ok":
                continue
            if any("wall_time_s" not in point for point in trial["curve"]):
                raise ValueError(f"{folder}: its curves have no wall times; run `resgait sweep --resume {folder}`")
            overrides = ", ".join(f"{k}={v}" for k, v in trial["overrides"].items())
            key = name if _single_config(table) else f"{name} {overrides}"
            groups.setdefault(key, []).append(trial)
        for key, trials in groups.items():
            if key in entries:
                raise ValueError(f"label {key!r} is given twice")
            entries[key] = trials
    return entries


def _single_config(table: Mapping[str, Any]) -> bool:
    return all(len(values) == 1 for values in table["grid"].values())


def compare(entries: Mapping[str, Sequence[Mapping[str, Any]]], wall_time_s: float | None = None,
            thresholds_cm: Sequence[float] = THRESHOLDS_CM) -> dict[str, Any]:  # fmt: skip
    """The comparison table (see the module's docstring) of ``entries`` ({label: trials with curves}).

    Args:
        wall_time_s: the common wall time [s] at which every config's RMSE is read; None: the shortest run's last
            evaluation.
        thresholds_cm: the RMSE thresholds [cm] for the steps and minutes to reach them.
    """
    curves = {label: [t["curve"] for t in trials if t["curve"]] for label, trials in entries.items()}
    if not any(curves.values()):
        raise ValueError("no finished trial with a learning curve to compare")
    if wall_time_s is None:
        wall_time_s = min(c[-1]["wall_time_s"] for cs in curves.values() for c in cs)
    rows = []
    for label, seeds in curves.items():
        row: dict[str, Any] = {"label": label, "seeds": len(seeds)}
        for threshold in thresholds_cm:
            hits = [first_reaching(curve, threshold) for curve in seeds]
            steps = median_seed([None if h is None else h["timesteps"] for h in hits])
            seconds = median_seed([None if h is None else h["wall_time_s"] for h in hits])
            row[f"to_{threshold:g}"] = {"seeds_reached": sum(h is not None for h in hits), "median_steps": steps,
                                        "median_minutes": None if seconds is None else seconds / 60.0}  # fmt: skip
        at_time = [rmse_at_wall_time(curve, wall_time_s) for curve in seeds]
        row["rmse_at_wall_time"] = _spread([v for v in at_time if v is not None])
        row["final_rmse"] = _spread([curve[-1][METRIC] for curve in seeds])
        row["best_rmse"] = _spread([min(p[METRIC] for p in curve) for curve in seeds])
        row["steps"] = _spread([curve[-1]["timesteps"] for curve in seeds])
        row["wall_time_s"] = _spread([curve[-1]["wall_time_s"] for curve in seeds])
        rows.append(row)
    return {"wall_time_s": wall_time_s, "thresholds_cm": list(thresholds_cm), "rows": rows,
            "curves": {label: [list(c) for c in cs] for label, cs in curves.items()}}  # fmt: skip


def _spread(values: Sequence[float]) -> dict[str, float] | None:
    if not values:
        return None
    return {"mean": sum(values) / len(values), "min": min(values), "max": max(values)}


# ------------------------------------------------------------------ output
def format_table(result: Mapping[str, Any]) -> str:
    """The comparison as a Markdown table."""
    thresholds = result["thresholds_cm"]
    minutes = result["wall_time_s"] / 60.0
    head = ["config", "seeds"]
    for t in thresholds:
        head += [f"steps to {t:g} cm", f"minutes to {t:g} cm"]
    head += [f"RMSE at {minutes:.1f} min", "final RMSE", "best RMSE", "steps", "minutes"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in result["rows"]:
        cells = [row["label"], str(row["seeds"])]
        for t in thresholds:
            hit = row[f"to_{t:g}"]
            reached = f" ({hit['seeds_reached']}/{row['seeds']})"
            cells.append(_or_dash(hit["median_steps"], lambda v: f"{v / 1e6:.2f}M") + reached)
            cells.append(_or_dash(hit["median_minutes"], lambda v: f"{v:.1f}"))
        cells.append(_spread_text(row["rmse_at_wall_time"], "{:.2f}"))
        cells.append(_spread_text(row["final_rmse"], "{:.2f}"))
        cells.append(_spread_text(row["best_rmse"], "{:.2f}"))
        cells.append(_or_dash(row["steps"] and row["steps"]["mean"], lambda v: f"{v / 1e6:.2f}M"))
        cells.append(_or_dash(row["wall_time_s"] and row["wall_time_s"]["mean"], lambda v: f"{v / 60:.1f}"))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _or_dash(value: float | None, fmt: Any) -> str:
    return "not reached" if value is None else fmt(value)


def _spread_text(spread: Mapping[str, float] | None, fmt: str) -> str:
    if spread is None:
        return "-"
    return f"{fmt.format(spread['mean'])} ({fmt.format(spread['min'])}-{fmt.format(spread['max'])})"


def main(sweep_dirs: Sequence[str], labels: Sequence[str] | None, out: str | None,
         wall_time_s: float | None = None) -> int:  # fmt: skip
    """``resgait compare-sweeps``: write comparison.json, comparison.md and curves.png to ``out``; print the
    table."""
    from residual_gait.training.plots import plot_comparison_curves

    result = compare(load_entries(sweep_dirs, labels), wall_time_s)
    folder = Path(out or "runs/comparison")
    folder.mkdir(parents=True, exist_ok=True)
    write_json({**result, "sweeps": [str(d) for d in sweep_dirs]}, folder / "comparison.json", quiet=True)
    table = format_table(result)
    (folder / "comparison.md").write_text(table + "\n")
    plot_comparison_curves(result, folder / "curves.png")
    print(table)
    print(f"results written to {folder}/ (comparison.json, comparison.md, curves.png)")
    return 0
