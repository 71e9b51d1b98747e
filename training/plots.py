"""PNG figures. matplotlib runs on the Agg backend, so no display is needed."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pattern.replication import ZmpComparison  # noqa: E402

MODEL_COLOURS = {"one_mass": "tab:red", "three_mass": "tab:orange", "proposed": "tab:blue"}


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
    fig.suptitle("Fig. 9: ZMP error of the three models")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
