"""training.compare_sweeps: thresholds, the common wall time, the median seed, sweep folders and the output."""

import json

import pytest

from residual_gait.training.compare_sweeps import (
    compare,
    first_reaching,
    format_table,
    load_entries,
    main,
    median_seed,
    rmse_at_wall_time,
)


def curve(points):
    """[(timesteps, wall time [s], RMSE [cm]), ...] -> a learning curve."""
    return [{"timesteps": t, "wall_time_s": w, "zmp_rmse_cm": r} for t, w, r in points]


FAST = curve([(0, 1, 6.0), (100, 10, 4.4), (200, 20, 3.9), (300, 30, 3.8)])
SLOW = curve([(0, 1, 6.0), (100, 40, 5.0), (200, 80, 4.2)])


def test_first_reaching_is_the_first_evaluation_at_or_below():
    assert first_reaching(FAST, 4.5)["timesteps"] == 100
    assert first_reaching(FAST, 3.9)["timesteps"] == 200  # at the threshold counts
    assert first_reaching(SLOW, 4.0) is None


def test_rmse_at_wall_time_is_the_last_evaluation_made_by_then():
    assert rmse_at_wall_time(FAST, 25) == 3.9
    assert rmse_at_wall_time(FAST, 20) == 3.9
    assert rmse_at_wall_time(SLOW, 0.5) is None


def test_median_seed_counts_a_miss_as_infinitely_slow():
    assert median_seed([3.0, 1.0, 2.0]) == 2.0
    assert median_seed([1.0, None, 2.0]) == 2.0
    assert median_seed([1.0, None, None]) is None
    assert median_seed([1.0, 3.0]) == 2.0
    assert median_seed([]) is None


def test_compare_reads_every_config_at_the_shortest_runs_end():
    result = compare({"fast": [{"curve": FAST}] * 3, "slow": [{"curve": SLOW}, {"curve": FAST}, {"curve": SLOW}]})
    assert result["wall_time_s"] == 30  # FAST ends at 30 s, SLOW at 80 s
    fast, slow = result["rows"]
    assert fast["to_4.5"] == {"seeds_reached": 3, "median_steps": 100, "median_minutes": 10 / 60}
    assert slow["to_4"]["seeds_reached"] == 1 and slow["to_4"]["median_steps"] is None
    assert slow["to_4.5"]["median_steps"] == 200  # SLOW reaches 4.5 at 200 steps, FAST at 100: median 200
    # at 30 s SLOW has only its first evaluation (40 s is too late)
    assert slow["rmse_at_wall_time"] == pytest.approx({"mean": (6.0 + 3.8 + 6.0) / 3, "min": 3.8, "max": 6.0})
    assert fast["final_rmse"]["mean"] == pytest.approx(3.8, abs=1e-12)
    table = format_table(result)
    assert "not reached" in table and "RMSE at 0.5 min" in table


def _sweep(folder, trials, grid=None):
    folder.mkdir(parents=True)
    (folder / "sweep.json").write_text(json.dumps({"grid": grid or {"max_wall_time_s": [300]}, "trials": trials}))
    return folder


def test_sweep_folders_labels_and_errors(tmp_path):
    a = _sweep(tmp_path / "a", [{"overrides": {}, "seed": s, "status": "ok", "curve": FAST} for s in range(3)])
    grid = {"ppo.learning_rate": [1e-4, 3e-4]}
    b = _sweep(tmp_path / "b", [{"overrides": {"ppo.learning_rate": lr}, "seed": 0, "status": s, "curve": SLOW}
                                for lr in (1e-4, 3e-4) for s in ("ok", "failed: x")], grid)  # fmt: skip
    entries = load_entries([a, b], ["PPO", "SAC"])
    assert list(entries) == ["PPO", "SAC ppo.learning_rate=0.0001", "SAC ppo.learning_rate=0.0003"]
    assert [len(t) for t in entries.values()] == [3, 1, 1]  # the failed trials are left out
    with pytest.raises(ValueError, match="labels"):
        load_entries([a, b], ["PPO"])
    with pytest.raises(FileNotFoundError, match="sweep.json"):
        load_entries([tmp_path])
    old = _sweep(tmp_path / "old", [{"overrides": {}, "seed": 0, "status": "ok",
                                     "curve": [{"timesteps": 0, "zmp_rmse_cm": 6.0}]}])  # fmt: skip
    with pytest.raises(ValueError, match="--resume"):
        load_entries([old])


def test_main_writes_the_table_json_and_curves(tmp_path, capsys):
    a = _sweep(tmp_path / "a", [{"overrides": {}, "seed": s, "status": "ok", "curve": FAST} for s in range(3)])
    b = _sweep(tmp_path / "b", [{"overrides": {}, "seed": s, "status": "ok", "curve": SLOW} for s in range(3)])
    assert main([str(a), str(b)], None, str(tmp_path / "out"), wall_time_s=60.0) == 0
    out = tmp_path / "out"
    assert json.loads((out / "comparison.json").read_text())["wall_time_s"] == 60.0
    assert (out / "curves.png").stat().st_size > 10_000
    assert "| a | 3 |" in (out / "comparison.md").read_text() and "| b | 3 |" in capsys.readouterr().out
