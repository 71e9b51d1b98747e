"""``resgait seeds``: one config trained with several seeds, reported as a mean and a spread, and its median seed.

Each run directory is evaluated like ``resgait evaluate`` (deterministic policy, episode seeds 0..N-1) on the paper
scenarios and on random walks with domain randomisation. The report gives, per scenario, every seed's ZMP RMSE,
their mean and min-max, and the learning curve (the runs' periodic paper-scenario evaluations, ``eval_history`` in
``metadata.json``) as mean and min-max per evaluation step. The median seed is the run whose mean RMSE over the
scenarios is the median of the runs': the one to ship, rather than the best.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from residual_gait.pattern.scenarios import PAPER_SCENARIOS
from residual_gait.training.evaluate import evaluate
from residual_gait.training.output import write_json
from residual_gait.training.policy import load_policy, read_metadata

RANDOM_DR = "random + DR"
"""Name of the random-walk, domain-randomised entry."""


def seed_report(runs: list[str], episodes: int, random_episodes: int) -> dict[str, Any]:
    """Evaluate every run; returns per-seed results, the aggregate per scenario, the learning curves and the median.

    Raises:
        ValueError: fewer than two runs, or a run directory without a model.
    """
    if len(runs) < 2:
        raise ValueError(f"runs: {len(runs)} given; valid is at least 2 run directories")
    per_seed: dict[str, dict[str, Any]] = {}
    for run in runs:
        policy = load_policy(run, name="residual")
        paper, _ = evaluate([policy], list(PAPER_SCENARIOS), episodes)
        random_dr, _ = evaluate([policy], ["random"], random_episodes, {"domain_randomization": True})
        scenarios = {name: r["residual"] for name, r in paper["scenarios"].items()}
        scenarios[RANDOM_DR] = random_dr["scenarios"]["random"]["residual"]
        meta = read_metadata(run)
        per_seed[run] = {"seed": meta["seed"], "timesteps": meta["timesteps"], "wall_time_s": meta["wall_time_s"],
                         "scenarios": scenarios, "eval_history": meta.get("eval_history", [])}  # fmt: skip
    aggregate = {}
    for scenario in (*PAPER_SCENARIOS, RANDOM_DR):
        values = {key: [entry["scenarios"][scenario][key] for entry in per_seed.values()]
                  for key in ("zmp_rmse_cm", "fall_rate", "edge_fraction")}  # fmt: skip
        aggregate[scenario] = {key: {"mean": float(np.mean(v)), "min": float(np.min(v)), "max": float(np.max(v)),
                                     "per_seed": v} for key, v in values.items()}  # fmt: skip
    means = {run: float(np.mean([s["zmp_rmse_cm"] for s in entry["scenarios"].values()]))
             for run, entry in per_seed.items()}  # fmt: skip
    order = sorted(means, key=lambda run: means[run])
    return {
        "runs": per_seed,
        "aggregate": aggregate,
        "learning_curve": learning_curve([entry["eval_history"] for entry in per_seed.values()]),
        "mean_rmse_cm": means,
        "median_run": order[(len(order) - 1) // 2],
        "episodes": {"paper": episodes, "random_dr": random_episodes},
    }


def learning_curve(histories: list[list[dict[str, Any]]]) -> list[dict[str, float]]:
    """Mean and min-max of the evaluation RMSE (and wall time) at the evaluation steps all runs share."""
    shared = set.intersection(*[{h["timesteps"] for h in history} for history in histories]) if histories else set()
    curve = []
    for step in sorted(shared):
        rows = [next(h for h in history if h["timesteps"] == step) for history in histories]
        rmse = [r["zmp_rmse_cm"] for r in rows]
        walls = [r["wall_time_s"] for r in rows if "wall_time_s" in r]
        curve.append({"timesteps": step, "mean": float(np.mean(rmse)), "min": float(np.min(rmse)),
                      "max": float(np.max(rmse)),
                      "wall_time_s": float(np.mean(walls)) if walls else float("nan")})  # fmt: skip
    return curve


def time_to_target(curve: list[dict[str, float]], target_cm: float) -> dict[str, float] | None:
    """The first shared evaluation at which the seeds' mean RMSE is at most ``target_cm``, or None."""
    for point in curve:
        if point["mean"] <= target_cm:
            return point
    return None


def format_report(report: dict[str, Any]) -> str:
    """Per scenario: each seed's RMSE, the mean and the min-max; then the median run."""
    runs = list(report["runs"])
    head = " ".join(f"{'seed ' + str(report['runs'][r]['seed']):>8}" for r in runs)
    lines = [f"{'scenario':<14} {head} {'mean':>6} {'min-max':>12}  (ZMP RMSE, cm)"]
    for scenario, entry in report["aggregate"].items():
        rmse = entry["zmp_rmse_cm"]
        cells = " ".join(f"{v:>8.2f}" for v in rmse["per_seed"])
        lines.append(f"{scenario:<14} {cells} {rmse['mean']:>6.2f} {rmse['min']:>5.2f}-{rmse['max']:<5.2f}")
    lines.append(f"median seed (mean RMSE over the scenarios): {report['median_run']}")
    return "\n".join(lines)


def main(runs: list[str], episodes: int, random_episodes: int, json_path: str | None, out: str | None) -> int:
    """The CLI: evaluate, print, and write the JSON and the learning-curve plot."""
    report = seed_report(runs, episodes, random_episodes)
    print(format_report(report))
    if json_path:
        write_json(report, json_path)
    if out:
        from residual_gait.training.plots import plot_learning_curves

        Path(out).mkdir(parents=True, exist_ok=True)
        plot_learning_curves(report, Path(out) / "learning_curve.png")
        print(f"plot written to {out}/learning_curve.png")
    return 0
