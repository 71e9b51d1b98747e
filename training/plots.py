"""PNG figures. matplotlib runs on the Agg backend, so no display is needed."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from residual_gait.pattern.replication import ZmpComparison  # noqa: E402
from residual_gait.training.metrics import Episode  # noqa: E402

MODEL_COLOURS = {"one_mass": "tab:red", "three_mass": "tab:orange", "proposed": "tab:blue", "corrected": "tab:green"}


def shade_support(ax: plt.Axes, time: np.ndarray, low: np.ndarray, high: np.ndarray, scale: float = 100.0) -> None:
    """Grey band of the support polygon [x scale]."""
    ax.fill_between(time, scale * low, scale * high, color="0.88", label="support polygon", step="mid")


def plot_replication(comparisons: Mapping[str, ZmpComparison], title: str, path: Path) -> None:
    """Designed vs actual ZMP for each model, in the style of the paper's Figs. 5-8."""
    fig, axes = plt.subplots(len(comparisons), 1, figsize=(8, 2.6 * len(comparisons)), sharex=True)
    for ax, (model, comp) in zip(np.atleast_1d(axes), comparisons.items()):
        shade_support(ax, comp.time, comp.support_min, comp.support_max)
        ax.plot(comp.time, 100 * comp.designed, "k--", lw=1.2, label="designed ZMP")
        ax.plot(comp.time, 100 * comp.actual, color=MODEL_COLOURS.get(model, "tab:blue"), lw=1.4, label="actual ZMP")
        m = comp.metrics()
        ax.set_title(
            f"{model}: MSE {m['mse_cm2']:.1f} cm$^2$ (SS {m['mse_ss_cm2']:.1f}, DS {m['mse_ds_cm2']:.1f})", fontsize=9
        )
        ax.set_ylabel("x [cm]")
        ax.legend(fontsize=7, loc="upper left")
    np.atleast_1d(axes)[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_model_errors(comparisons: Mapping[str, Mapping[str, ZmpComparison]], path: Path) -> None:
    """The three models' ZMP side by side (the paper's Fig. 9), one panel per scenario.

    All models plan nearly the same ZMP (the free single-support ZMP of the
    receding horizon barely moves when the commands are known in advance), so
    the panels show what differs: actual minus planned ZMP.
    """
    fig, axes = plt.subplots(len(comparisons), 1, figsize=(8, 2.4 * len(comparisons)))
    for ax, (name, comps) in zip(np.atleast_1d(axes), comparisons.items()):
        for model, comp in comps.items():
            colour = MODEL_COLOURS.get(model)
            ax.plot(comp.time, comp.error_cm, color=colour, lw=1.3, label=f"{model}: actual - planned")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("ZMP error [cm]")
        ax.legend(fontsize=7, loc="upper left")
    np.atleast_1d(axes)[-1].set_xlabel("time [s]")
    fig.suptitle("Fig. 9: ZMP error of the three models" + (" and the corrected plan" if len(comps) > 3 else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


POLICY_COLOURS = ["tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown"]


def plot_zmp_traces(by_policy: Mapping[str, Sequence[Episode]], scenario: str, path: Path) -> None:
    """Desired vs measured ZMP over time for each policy (episode 0), support bounds shaded (Figs. 5-8 style)."""
    fig, axes = plt.subplots(len(by_policy), 1, figsize=(8, 2.8 * len(by_policy)), sharex=True, squeeze=False)
    for ax, colour, (name, episodes) in zip(axes[:, 0], POLICY_COLOURS, by_policy.items()):
        ep = episodes[0]
        shade_support(ax, ep.time, ep.support_min, ep.support_max)
        ax.plot(ep.time, 100 * ep.zmp_desired, "k--", lw=1.1, label="desired ZMP")
        ax.plot(ep.time, 100 * ep.zmp_measured, color=colour, lw=1.2, label="measured ZMP (contact forces)")
        err = 100 * ep.zmp_error[np.isfinite(ep.zmp_error)]
        rmse = float(np.sqrt(np.mean(err**2))) if err.size else float("nan")
        status = f"fell ({ep.termination_reason})" if ep.fell else "completed"
        ax.set_title(f"{name}: RMSE {rmse:.1f} cm, {status}", fontsize=9)
        ax.set_ylabel("x [cm]")
        ax.legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{scenario}: ZMP in physics")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_phase_profiles(results: Mapping, path: Path) -> None:
    """ZMP RMSE in 10 phase bins (8 across SS, 2 across DS) per scenario, policies side by side."""
    scenarios = list(results["scenarios"])
    fig, axes = plt.subplots(1, len(scenarios), figsize=(3.6 * len(scenarios), 3.2), sharey=True, squeeze=False)
    for ax, scenario in zip(axes[0], scenarios):
        by_policy = results["scenarios"][scenario]
        width = 0.8 / max(len(by_policy), 1)
        for i, (name, metrics) in enumerate(by_policy.items()):
            values = [np.nan if v is None else v for v in metrics["phase_rmse_cm"]]
            ax.bar(np.arange(len(values)) + i * width, values, width, label=name, color=POLICY_COLOURS[i % 6])
        ax.axvspan(7.6, 10, color="0.9", zorder=0)
        ax.set_xticks(
            np.arange(10) + 0.4 - width / 2, ["SS0", "", "", "mid", "", "", "", "SS7", "DS0", "DS1"], fontsize=7
        )
        ax.set_title(scenario, fontsize=9)
    axes[0, 0].set_ylabel("ZMP RMSE [cm]")
    axes[0, -1].legend(fontsize=7)
    fig.suptitle("Where the ZMP error lives: single support (white) and double support (grey)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_summary(results: Mapping, path: Path) -> None:
    """ZMP RMSE per scenario and policy, with the fall rate written on each bar."""
    scenarios = list(results["scenarios"])
    names = list(next(iter(results["scenarios"].values())))
    fig, ax = plt.subplots(figsize=(1.9 * len(scenarios) + 2, 3.6))
    width = 0.8 / len(names)
    for i, name in enumerate(names):
        values = [results["scenarios"][s][name]["zmp_rmse_cm"] for s in scenarios]
        falls = [results["scenarios"][s][name]["fall_rate"] for s in scenarios]
        bars = ax.bar(np.arange(len(scenarios)) + i * width, values, width, label=name, color=POLICY_COLOURS[i % 6])
        for bar, fall in zip(bars, falls):
            ax.annotate(f"falls {fall:.0%}", (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                        ha="center", va="bottom", fontsize=7)  # fmt: skip
    ax.set_xticks(np.arange(len(scenarios)) + 0.4 - width / 2, scenarios)
    ax.set_ylabel("measured ZMP RMSE [cm]")
    ax.legend(fontsize=8)
    ax.set_title("ZMP tracking in physics")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def save_gif(frames: Sequence[np.ndarray], path: Path, fps: int = 25) -> None:
    """Write RGB frames as an animated GIF (Pillow, which matplotlib already needs)."""
    from PIL import Image

    images = [Image.fromarray(frame) for frame in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)


def plot_learning_curves(report: Mapping, path: Path) -> None:
    """Evaluation ZMP RMSE (mean of the paper scenarios) against timesteps: each seed, their mean, min-max shaded."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for i, entry in enumerate(report["runs"].values()):
        history = entry["eval_history"]
        ax.plot([h["timesteps"] for h in history], [h["zmp_rmse_cm"] for h in history], lw=0.8, alpha=0.6,
                color=POLICY_COLOURS[i % 6], label=f"seed {entry['seed']}")  # fmt: skip
    curve = report["learning_curve"]
    steps = [p["timesteps"] for p in curve]
    ax.fill_between(steps, [p["min"] for p in curve], [p["max"] for p in curve], color="0.8", label="min-max")
    ax.plot(steps, [p["mean"] for p in curve], "k", lw=1.6, label="mean")
    ax.set_xlabel("timesteps")
    ax.set_ylabel("eval ZMP RMSE [cm]")
    ax.set_title("Learning curve over seeds (paper scenarios, one episode each)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _panels(count: int, width: float, height: float) -> tuple[plt.Figure, np.ndarray]:
    columns = min(count, 3)
    rows = -(-count // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, height * rows), squeeze=False,
                             layout="constrained")  # fmt: skip
    for ax in axes.ravel()[count:]:
        ax.set_visible(False)
    return fig, axes.ravel()


def _finish_panels(fig: plt.Figure, axes: np.ndarray, image: Any, label: str, title: str, path: Path) -> None:
    """One colour bar for all panels, the title, and the file."""
    if image is not None:
        fig.colorbar(image, ax=list(axes), label=label, shrink=0.8)
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_speed_grid(result: Mapping, path: Path) -> None:
    """``resgait envelope``'s speed grid: fall rate per step length x T_ss, one panel per controller.

    Each cell shows the commanded speed [m/s] over the ZMP RMSE [cm]; a grey cell is out of the legs' reach for that
    controller's plan.
    """
    settings, controllers = result["settings"], result["controllers"]
    lengths, singles = settings["step_lengths"], settings["single_supports"]
    fig, axes = _panels(len(controllers), 4.6, 3.6)
    image = None
    for ax, (name, c) in zip(axes, controllers.items()):
        falls = np.full((len(singles), len(lengths)), np.nan)
        for cell in c["speed_grid"]:
            i, j = singles.index(cell["single_support"]), lengths.index(cell["step_length"])
            if cell["reachable"]:
                falls[i, j] = cell["fall_rate"]
                text = f"{cell['commanded_speed']:.2f}\n{cell['zmp_rmse_cm']:.0f}"
            else:
                text = "n/r"
            ax.text(j, i, text, ha="center", va="center", fontsize=6.5)
        ax.set_facecolor("0.8")
        image = ax.imshow(falls, cmap="RdYlGn_r", vmin=0.0, vmax=1.0, aspect="auto")
        ax.set_xticks(range(len(lengths)), [f"{v:g}" for v in lengths])
        ax.set_yticks(range(len(singles)), [f"{v:g}" for v in singles])
        ax.set_xlabel("step length [m]")
        ax.set_ylabel("T_ss [s]")
        safe, top = c["speed_no_falls_below"], c["max_speed_no_falls"]
        safe_text = f"{safe:.2f}" if safe is not None else "-"
        top_text = f"{top:.2f}" if top is not None else "-"
        ax.set_title(f"{name}\nno falls below {safe_text} m/s; fastest without falls {top_text} m/s", fontsize=8)
    title = "Speed envelope (cells: commanded speed [m/s] / ZMP RMSE [cm]; n/r: out of reach)"
    _finish_panels(fig, axes, image, "fall rate", title, path)


def plot_push_survival(result: Mapping, path: Path) -> None:
    """``resgait envelope``'s push sweep: survival rate per impulse, direction and phase, one panel per controller."""
    settings, controllers = result["settings"], result["controllers"]
    impulses, phases = settings["impulses"], list(settings["push_phases"])
    rows = [(d, p) for d in ("forward", "backward") for p in phases]
    fig, axes = _panels(len(controllers), 4.6, 3.0)
    image = None
    for ax, (name, c) in zip(axes, controllers.items()):
        survival = np.full((len(rows), len(impulses)), np.nan)
        for cell in c["push_grid"]:
            survival[rows.index((cell["direction"], cell["phase"])), impulses.index(cell["impulse"])] = cell[
                "survival_rate"
            ]
        image = ax.imshow(survival, cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
        ax.set_xticks(range(len(impulses)), [f"{v:g}" for v in impulses], fontsize=7)
        ax.set_yticks(range(len(rows)), [f"{d[:3]} {p}" for d, p in rows], fontsize=7)
        ax.set_xlabel("push impulse [N s]")
        s = c["push_survived_ns"]
        ax.set_title(f"{name}: survives {s['forward']:g} fwd / {s['backward']:g} bwd N s", fontsize=9)
    _finish_panels(fig, axes, image, "survival rate", "Push recovery (0.1 s pushes on the torso)", path)


def _seed_band(ax: plt.Axes, curves: Sequence[Sequence[Mapping]], x_key: str, x_scale: float, colour: str,
               label: str) -> None:  # fmt: skip
    """The mean over seeds of learning curves as a line against ``x_key`` (times ``x_scale``), their min-max
    shaded, up to where the first seed's curve ends (so that the mean never jumps as seeds drop out)."""
    grid = sorted({p[x_key] for curve in curves for p in curve})
    values = np.array([np.interp(grid, [p[x_key] for p in c], [p["zmp_rmse_cm"] for p in c], right=np.nan)
                       for c in curves])  # fmt: skip
    every = ~np.isnan(values).any(axis=0)
    x, values = np.array(grid)[every] * x_scale, values[:, every]
    ax.plot(x, values.mean(axis=0), color=colour, lw=1.6, label=f"{label} ({len(curves)} seeds)")
    if len(curves) > 1:
        ax.fill_between(x, values.min(axis=0), values.max(axis=0), color=colour, alpha=0.2)


def plot_sweep_curves(table: Mapping, path: Path) -> None:
    """``resgait sweep``'s learning curves: evaluation RMSE against timesteps, one colour per config, the mean over
    its seeds as a line and their min-max shaded."""
    fig, ax = plt.subplots(figsize=(7.5, 4.2), layout="constrained")
    groups: dict[str, list[Sequence[Mapping]]] = {}
    for trial in table["trials"]:
        label = ", ".join(f"{k}={v}" for k, v in trial["overrides"].items()) or "config"
        if trial["curve"]:
            groups.setdefault(label, []).append(trial["curve"])
    for index, (label, curves) in enumerate(groups.items()):
        _seed_band(ax, curves, "timesteps", 1e-6, f"C{index % 10}", label)
    ax.set_xlabel("timesteps [M]")
    ax.set_ylabel("evaluation ZMP RMSE [cm]")
    ax.set_title("resgait sweep: mean over seeds, min-max shaded", fontsize=10)
    if groups:
        ax.legend(fontsize=7)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_comparison_curves(result: Mapping, path: Path) -> None:
    """``resgait compare-sweeps``: evaluation RMSE against wall time and against timesteps, one colour per config,
    the mean over its seeds as a line and their min-max shaded; the thresholds dotted and the common wall time
    dashed."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True, layout="constrained")
    for index, (label, curves) in enumerate(result["curves"].items()):
        _seed_band(axes[0], curves, "wall_time_s", 1 / 60, f"C{index % 10}", label)
        _seed_band(axes[1], curves, "timesteps", 1e-6, f"C{index % 10}", label)
    for ax in axes:
        for threshold in result["thresholds_cm"]:
            ax.axhline(threshold, color="0.5", lw=0.8, ls=":")
    axes[0].axvline(result["wall_time_s"] / 60, color="0.3", lw=0.8, ls="--")
    axes[0].set_xlabel("wall time [min]")
    axes[1].set_xlabel("timesteps [M]")
    axes[0].set_ylabel("evaluation ZMP RMSE [cm] (paper scenarios)")
    axes[0].legend(fontsize=7)
    fig.suptitle("resgait compare-sweeps: mean over seeds, min-max shaded", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_realism(result: Mapping, path: Path) -> None:
    """``resgait realism``: each controller's ZMP RMSE as each perturbation grows (one panel per perturbation, the
    clean env at 0; a cross and the fall rate where walks fell), and clean against the preset."""
    controllers = result["controllers"]
    axes_settings = result["settings"]["axes"]
    fig, axes = _panels(len(axes_settings) + 1, 4.2, 3.2)
    for ax, (axis, setting) in zip(axes, axes_settings.items()):
        for index, (name, cells) in enumerate(controllers.items()):
            rows = sorted([c for c in cells if c["axis"] in ("clean", axis)], key=lambda c: c["level"])
            x = [c["level"] for c in rows]
            y = [c["zmp_rmse_cm"] for c in rows]
            ax.plot(x, y, "o-", color=f"C{index}", ms=3.5, lw=1.3, label=name)
            for c in rows:
                if c["fall_rate"]:
                    ax.plot(c["level"], c["zmp_rmse_cm"], "x", color=f"C{index}", ms=8, mew=2)
                    ax.annotate(f"{c['fall_rate']:.0%}", (c["level"], c["zmp_rmse_cm"]), fontsize=6,
                                xytext=(3, 3), textcoords="offset points", color=f"C{index}")  # fmt: skip
        ax.set_xlabel(f"{axis} [{setting['unit']}]")
        ax.set_ylabel("ZMP RMSE [cm]")
        ax.grid(alpha=0.3)
    ax = axes[len(axes_settings)]
    names = list(controllers)
    for offset, axis in ((-0.2, "clean"), (0.2, "preset")):
        values = [next(c for c in controllers[n] if c["axis"] == axis) for n in names]
        bars = ax.bar(np.arange(len(names)) + offset, [v["zmp_rmse_cm"] for v in values], 0.4,
                      color="0.7" if axis == "clean" else "tab:red", label=axis)  # fmt: skip
        for bar, v in zip(bars, values):
            if v["fall_rate"]:
                ax.text(bar.get_x() + bar.get_width() / 2, bar.get_height(), f"{v['fall_rate']:.0%}", ha="center",
                        va="bottom", fontsize=6)  # fmt: skip
    ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("ZMP RMSE [cm]")
    ax.set_title(f"clean vs realism={result['settings']['preset']!r} (labels: fall rate)", fontsize=8)
    ax.legend(fontsize=7)
    axes[0].legend(fontsize=6)
    fig.suptitle(f"resgait realism: {result['settings']['episodes']} random walks per point, true-CoP ZMP RMSE; "
                 "crosses: walks fell", fontsize=10)  # fmt: skip
    fig.savefig(path, dpi=110)
    plt.close(fig)
