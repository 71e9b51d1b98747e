"""Evaluation metrics on recorded episodes: pure functions of arrays, in SI units unless the name says cm."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

SS_BINS = 8
DS_BINS = 2
PHASE_BINS = SS_BINS + DS_BINS
"""Phase profile: 8 equal bins across single support, then 2 across double support."""


@dataclass
class Episode:
    """One recorded episode, one entry per control step.

    Attributes:
        zmp_error: measured minus desired ZMP [m] (NaN in flight).
        zmp_measured, zmp_desired: [m].
        support_min, support_max: x extent of the loaded soles [m] (NaN in flight).
        double_support: True in double support.
        support_progress: fraction of the current support phase elapsed, [0, 1].
        time: [s].
        action_abs: mean |action| of each step.
        commanded_speed: [m/s].
        distance: hip x travelled [m].
        fell: the episode terminated (any termination counts as a fall).
        termination_reason: the env's reason.
        zmp_tick_mean_error: the env's ``zmp_tick_mean_error`` [m] (the centre of pressure of each control step's
            contact impulse against the desired ZMP), None unless the env measured it (``zmp_tick_mean=True``).
    """

    zmp_error: np.ndarray
    zmp_measured: np.ndarray
    zmp_desired: np.ndarray
    support_min: np.ndarray
    support_max: np.ndarray
    double_support: np.ndarray
    support_progress: np.ndarray
    time: np.ndarray
    action_abs: np.ndarray
    commanded_speed: np.ndarray
    distance: float
    fell: bool
    termination_reason: str
    zmp_tick_mean_error: np.ndarray | None = None


def rms_cm(error_m: np.ndarray) -> float:
    """Root mean square of the finite entries, in cm (NaN if there are none)."""
    finite = error_m[np.isfinite(error_m)]
    return float(100.0 * np.sqrt(np.mean(finite**2))) if finite.size else float("nan")


def support_margin_cm(zmp: np.ndarray, low: np.ndarray, high: np.ndarray) -> float:
    """Smallest distance of the ZMP inside ``[low, high]`` [cm]; negative if it left the support."""
    margin = np.minimum(zmp - low, high - zmp)
    finite = margin[np.isfinite(margin)]
    return float(100.0 * finite.min()) if finite.size else float("nan")


EDGE_MARGIN = 0.005
"""A centre of pressure closer than this to the support polygon's edge [m] counts as the foot tipping."""


def edge_fraction(zmp: np.ndarray, low: np.ndarray, high: np.ndarray) -> float:
    """Fraction of the samples in contact whose centre of pressure is within EDGE_MARGIN of the support edge.

    The measured centre of pressure never leaves the support polygon, so its minimum margin is 0 whenever the
    foot tips even once; this fraction says how often it does.
    """
    margin = np.minimum(zmp - low, high - zmp)
    finite = margin[np.isfinite(margin)]
    return float(np.mean(finite < EDGE_MARGIN)) if finite.size else float("nan")


def phase_bin(double_support: np.ndarray, progress: np.ndarray) -> np.ndarray:
    """Phase-profile bin of each sample: 0-7 across single support, 8-9 across double support."""
    ss = np.minimum((progress * SS_BINS).astype(int), SS_BINS - 1)
    ds = SS_BINS + np.minimum((progress * DS_BINS).astype(int), DS_BINS - 1)
    return np.where(double_support, ds, ss)


def phase_profile_cm(error_m: np.ndarray, double_support: np.ndarray, progress: np.ndarray) -> list[float | None]:
    """ZMP RMSE [cm] in each of the 10 phase bins (None for an empty bin)."""
    bins = phase_bin(double_support, progress)
    out: list[float | None] = []
    for b in range(PHASE_BINS):
        value = rms_cm(error_m[bins == b])
        out.append(None if np.isnan(value) else value)
    return out


def summarize(episodes: Sequence[Episode]) -> dict[str, object]:
    """Pool the episodes' samples into the evaluation metrics (the keys of ``resgait evaluate --json``)."""
    cat = {name: np.concatenate([getattr(e, name) for e in episodes]) for name in
           ("zmp_error", "zmp_measured", "support_min", "support_max", "double_support", "support_progress",
            "action_abs", "commanded_speed")}  # fmt: skip
    err, ds = cat["zmp_error"], cat["double_support"].astype(bool)
    finite = np.isfinite(err)
    duration = sum(float(e.time[-1]) for e in episodes if e.time.size)  # episodes start at t = 0
    return {
        "episodes": len(episodes),
        "zmp_rmse_cm": rms_cm(err),
        "zmp_rmse_ss_cm": rms_cm(err[~ds]),
        "zmp_rmse_ds_cm": rms_cm(err[ds]),
        "max_abs_zmp_err_cm": float(100.0 * np.max(np.abs(err[finite]))) if finite.any() else float("nan"),
        "min_support_margin_cm": support_margin_cm(cat["zmp_measured"], cat["support_min"], cat["support_max"]),
        "edge_fraction": edge_fraction(cat["zmp_measured"], cat["support_min"], cat["support_max"]),
        "fall_rate": float(np.mean([e.fell for e in episodes])),
        "mean_speed": float(sum(e.distance for e in episodes) / duration) if duration > 0 else float("nan"),
        "commanded_speed": float(np.mean(cat["commanded_speed"])),
        "mean_abs_action": float(np.mean(cat["action_abs"])),
        "flight_fraction": float(np.mean(~finite)),
        "phase_rmse_cm": phase_profile_cm(err, ds, cat["support_progress"]),
        "termination_reasons": sorted({e.termination_reason for e in episodes if e.fell}),
        **tick_mean_summary(episodes),
    }


TICK_MEAN_RMSE = "zmp_rmse_tick_mean_cm"
"""The summary key of the RMSE of the control steps' mean centre of pressure [cm] (:func:`tick_mean_summary`)."""


def tick_mean_summary(episodes: Sequence[Episode]) -> dict[str, float]:
    """The RMSE of the control steps' mean centre of pressure [cm], whole, single and double support
    (``zmp_rmse_tick_mean_cm``, ``..._ss_cm``, ``..._ds_cm``); empty unless every episode measured it."""
    if not episodes or any(e.zmp_tick_mean_error is None for e in episodes):
        return {}
    err = np.concatenate([e.zmp_tick_mean_error for e in episodes if e.zmp_tick_mean_error is not None])
    ds = np.concatenate([e.double_support for e in episodes]).astype(bool)
    return {TICK_MEAN_RMSE: rms_cm(err), "zmp_rmse_tick_mean_ss_cm": rms_cm(err[~ds]),
            "zmp_rmse_tick_mean_ds_cm": rms_cm(err[ds])}  # fmt: skip

