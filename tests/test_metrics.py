"""training.metrics on synthetic signals with known answers."""

import numpy as np
import pytest

from residual_gait.training.metrics import (
    PHASE_BINS,
    Episode,
    edge_fraction,
    phase_bin,
    phase_profile_cm,
    rms_cm,
    summarize,
    support_margin_cm,
)

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)


def _episode(error, ds=None, progress=None, fell=False, n=None):
    n = len(error) if n is None else n
    error = np.asarray(error, dtype=float)
    return Episode(
        zmp_error=error,
        zmp_measured=np.zeros(n),
        zmp_desired=np.zeros(n) - error,
        support_min=np.full(n, -0.1),
        support_max=np.full(n, 0.2),
        double_support=np.zeros(n, dtype=bool) if ds is None else np.asarray(ds),
        support_progress=np.linspace(0, 0.999, n) if progress is None else np.asarray(progress),
        time=0.01 * np.arange(1, n + 1),
        action_abs=np.full(n, 0.25),
        commanded_speed=np.full(n, 0.5),
        distance=0.004 * n,
        fell=fell,
        termination_reason="torso_pitch" if fell else "none",
    )


def test_rms_of_constant_and_nan():
    """A constant 3 cm error has RMSE 3 cm; NaN samples (flight) are left out."""
    assert rms_cm(np.array([0.03, -0.03, np.nan])) == pytest.approx(3.0)
    assert np.isnan(rms_cm(np.array([np.nan])))


def test_support_margin_sign():
    """Margin is the distance to the nearer edge, negative outside."""
    low, high = np.array([-0.1, -0.1]), np.array([0.2, 0.2])
    assert support_margin_cm(np.array([0.0, 0.15]), low, high) == pytest.approx(5.0)
    assert support_margin_cm(np.array([0.25, 0.0]), low, high) == pytest.approx(-5.0)


def test_edge_fraction_counts_samples_at_the_edge():
    """Two of four samples sit within 5 mm of an edge; NaN (flight) samples are left out."""
    zmp = np.array([0.0, 0.198, -0.097, 0.1, np.nan])
    low, high = np.full(5, -0.1), np.full(5, 0.2)
    assert edge_fraction(zmp, low, high) == pytest.approx(0.5)


def test_phase_bins_cover_ss_then_ds():
    """8 equal bins across single support, 2 across double support."""
    assert list(phase_bin(np.zeros(3, bool), np.array([0.0, 0.5, 0.999]))) == [0, 4, 7]
    assert list(phase_bin(np.ones(3, bool), np.array([0.0, 0.49, 1.0]))) == [8, 8, 9]


def test_phase_profile_locates_a_mid_ss_peak():
    """An error only at mid single support shows up in bins 3-4 and nowhere else."""
    progress = np.linspace(0, 0.999, 800)
    error = np.where((progress >= 0.375) & (progress < 0.625), 0.1, 0.0)
    profile = phase_profile_cm(error, np.zeros(800, bool), progress)
    assert profile[3] == pytest.approx(10.0) and profile[4] == pytest.approx(10.0)
    assert all(v == pytest.approx(0.0) for i, v in enumerate(profile[:8]) if i not in (3, 4))
    assert profile[8] is None and profile[9] is None
    assert len(profile) == PHASE_BINS


def test_tick_mean_rmse_only_when_every_episode_measured_it():
    """The tick-mean RMSE keys pool every episode's ``zmp_tick_mean_error``, split by phase; an episode without it
    leaves them out."""
    ds = np.array([False, False, True, True])
    a = _episode([0.02, 0.02, 0.04, 0.04], ds=ds)
    assert "zmp_rmse_tick_mean_cm" not in summarize([a])
    a.zmp_tick_mean_error = np.array([0.01, 0.01, 0.03, np.nan])
    b = _episode([0.02, 0.02, 0.04, 0.04], ds=ds)
    m = summarize([a])
    assert m["zmp_rmse_tick_mean_cm"] == pytest.approx(np.sqrt((1 + 1 + 9) / 3))
    assert m["zmp_rmse_tick_mean_ss_cm"] == pytest.approx(1.0)
    assert m["zmp_rmse_tick_mean_ds_cm"] == pytest.approx(3.0)
    assert m["zmp_rmse_cm"] == pytest.approx(np.sqrt(10))
    assert "zmp_rmse_tick_mean_cm" not in summarize([a, b])


def test_summarize_pools_episodes():
    """Pooled metrics: RMSE over all samples, SS/DS split, fall rate, speeds, mean |action|."""
    ds = np.array([False, False, True, True])
    a = _episode([0.02, 0.02, 0.04, 0.04], ds=ds, progress=[0.1, 0.6, 0.2, 0.8])
    b = _episode([0.02, 0.02, 0.04, 0.04], ds=ds, progress=[0.1, 0.6, 0.2, 0.8], fell=True)
    m = summarize([a, b])
    assert m["zmp_rmse_cm"] == pytest.approx(np.sqrt((4 + 16) / 2))
    assert m["zmp_rmse_ss_cm"] == pytest.approx(2.0)
    assert m["zmp_rmse_ds_cm"] == pytest.approx(4.0)
    assert m["max_abs_zmp_err_cm"] == pytest.approx(4.0)
    assert m["fall_rate"] == 0.5
    assert m["episodes"] == 2
    assert m["mean_speed"] == pytest.approx(0.4)  # 0.016 m over 0.04 s
    assert m["commanded_speed"] == pytest.approx(0.5)
    assert m["mean_abs_action"] == pytest.approx(0.25)
    assert m["termination_reasons"] == ["torso_pitch"]
