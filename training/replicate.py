"""``resgait replicate``: the paper's Tables 2-5 and Figs. 5-9, recomputed."""

from __future__ import annotations

from pathlib import Path

from residual_gait.pattern.models import MODEL_NAMES
from residual_gait.pattern.params import GaitParams, RobotParams, StepCommand
from residual_gait.pattern.plan_correction import SOLVERS, PlanCorrector
from residual_gait.pattern.replication import ZmpComparison, compare_zmp
from residual_gait.pattern.scenarios import FAST_SCENARIOS, HELD_OUT_SCENARIOS, PAPER_SCENARIOS, Scenario
from residual_gait.training.output import write_json
from residual_gait.training.paper_results import PAPER_MSE_CM2

METRIC_KEYS = ("mse_cm2", "mse_ss_cm2", "mse_ds_cm2", "max_abs_err_cm")
CORRECTED = "corrected"
"""The proposed model's plan corrected by its multibody ZMP (``residual_gait.pattern.plan_correction``, default
passes)."""
PASSES = (1, 2, 3, 4)
"""Correction passes whose kinematic error ``corrected_passes`` reports."""


def _steady(length: float, single_support: float) -> Scenario:
    steps = (StepCommand(length, single_support, 0.1),) * 10
    description = f"10 steps of {length} m, T_ss {single_support} s ({steps[0].speed:.2f} m/s), from step 4"
    return Scenario(f"steady-{round(length * 100)}-{single_support}", steps, length, 3 * steps[0].period, description)


STEADY_WALKS: dict[str, Scenario] = {s.name: s for s in (_steady(0.4, 0.6), _steady(0.55, 0.6), _steady(0.5, 0.5),
                                                         _steady(0.4, 0.4), _steady(0.4, 0.35), _steady(0.3, 0.3))}
"""Steady walks of the envelope's cells (a walking start, evaluated from the fourth step on)."""
SOLVER_WALKS: dict[str, Scenario] = {**PAPER_SCENARIOS, **HELD_OUT_SCENARIOS, **STEADY_WALKS, **FAST_SCENARIOS}
"""The walks on which ``solvers`` compares the correction's solvers (``residual_gait.pattern.plan_correction``)."""


def run_replication() -> tuple[dict, dict[str, dict[str, ZmpComparison]]]:
    """All scenarios x models, and the corrected plan. Returns (the JSON-ready results, the raw comparisons)."""
    results: dict = {"scenarios": {}}
    comparisons: dict[str, dict[str, ZmpComparison]] = {}
    robot, gait = RobotParams(), GaitParams()
    for name, scenario in PAPER_SCENARIOS.items():
        comparisons[name] = {model: compare_zmp(scenario, model) for model in MODEL_NAMES}
        comparisons[name][CORRECTED] = compare_zmp(scenario, "proposed", plan_correction="multibody")
        entry = {model: comp.metrics() for model, comp in comparisons[name].items()}
        for model, comp in comparisons[name].items():
            entry[model]["min_support_margin_cm"] = comp.support_margin_cm()
        entry["corrected_passes"] = {
            str(n): compare_zmp(scenario, "proposed", plan_correction=PlanCorrector(robot, gait, n)).metrics()
            for n in PASSES
        }
        entry["paper"] = PAPER_MSE_CM2[name]
        results["scenarios"][name] = entry
    results["solvers"] = {
        name: {solver: compare_zmp(scenario, "proposed", plan_correction=PlanCorrector(robot, gait, solver=solver))
               .metrics() for solver in SOLVERS}
        for name, scenario in SOLVER_WALKS.items()
    }  # fmt: skip
    return results, comparisons


def format_table(results: dict) -> str:
    """Our mean-square errors next to the paper's, one block per scenario."""
    lines = []
    header = f"{'model':<11} {'MSE whole':>10} {'(paper)':>8} {'MSE SS':>8} {'(paper)':>8} {'MSE DS':>8} {'(paper)':>8}"
    header += f" {'max|e| cm':>10} {'margin cm':>10}"
    for name, entry in results["scenarios"].items():
        lines += ["", f"{name}: {PAPER_SCENARIOS[name].description}   [mean-square ZMP error, cm^2]", header]
        for model in (*MODEL_NAMES, CORRECTED):
            ours, paper = entry[model], entry["paper"].get(model, {})
            theirs = [f"{paper[k]:>8.2f}" if k in paper else f"{'-':>8}" for k in METRIC_KEYS[:3]]
            lines.append(
                f"{model:<11} {ours['mse_cm2']:>10.2f} {theirs[0]} {ours['mse_ss_cm2']:>8.2f} "
                f"{theirs[1]} {ours['mse_ds_cm2']:>8.2f} {theirs[2]} "
                f"{ours['max_abs_err_cm']:>10.2f} {ours['min_support_margin_cm']:>10.2f}"
            )
        passes = ", ".join(f"{n}: {m['mse_cm2']:.3f}" for n, m in entry["corrected_passes"].items())
        lines.append(f"corrected plan, MSE whole [cm^2] after each number of passes: {passes}")
        order = sorted(MODEL_NAMES, key=lambda m: -entry[m]["mse_cm2"])
        holds = order == ["one_mass", "three_mass", "proposed"]
        lines.append(f"ordering one_mass > three_mass > proposed: {'holds' if holds else 'DOES NOT hold'}")
    lines += ["", "corrected plan by solver (2 passes), RMS ZMP error [cm] / max |error| [cm]:",
              f"{'walk':<24}" + "".join(f"{solver:>18}" for solver in SOLVERS)]  # fmt: skip
    for name, entry in results["solvers"].items():
        cells = "".join(f"{entry[s]['mse_cm2'] ** 0.5:>10.2f} / {entry[s]['max_abs_err_cm']:>5.1f}" for s in SOLVERS)
        lines.append(f"{name:<24}{cells}")
    return "\n".join(lines)


def main(out: str | None, json_path: str | None) -> int:
    """Run, print, and optionally write figures and JSON."""
    results, comparisons = run_replication()
    print(format_table(results))
    if out:
        from residual_gait.training.plots import plot_model_errors, plot_replication

        out_dir = Path(out)
        out_dir.mkdir(parents=True, exist_ok=True)
        for fig_no, (name, comps) in enumerate(comparisons.items(), start=5):
            plot_replication(
                comps, f"Fig. {fig_no}: {PAPER_SCENARIOS[name].description}", out_dir / f"fig{fig_no}_{name}.png"
            )
        plot_model_errors(comparisons, out_dir / "fig9_model_errors.png")
        print(f"\nfigures written to {out_dir}/")
    if json_path:
        write_json(results, json_path)
    return 0
