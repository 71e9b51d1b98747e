"""training.realism_study: the cells, the table, the plot; evaluate and envelope take a realism preset."""

import json

import pytest

from residual_gait.training import realism_study
from residual_gait.training.envelope import controllers_for
from residual_gait.training.evaluate import main as evaluate_main
from residual_gait.training.realism_study import Axis, format_table, study


def test_study_runs_clean_every_axis_level_and_the_preset(monkeypatch, tmp_path):
    """One controller, one short axis: the clean cell, the axis's levels and the preset, each with its metrics."""
    monkeypatch.setattr(realism_study, "axes", lambda preset: {
        "latency": Axis((40.0,), "ms", lambda ms: {"observation_delay": ms / 2000, "action_delay": ms / 2000})})
    result = study(controllers_for([], False), "default", episodes=1, workers=1, progress=False)
    cells = result["controllers"]["baseline"]
    assert [(c["axis"], c["level"]) for c in cells] == [("clean", 0.0), ("latency", 40.0), ("preset", 1.0)]
    for c in cells:
        assert c["zmp_rmse_cm"] > 0 and 0 <= c["fall_rate"] <= 1 and 0 <= c["edge_fraction"] <= 1
    assert cells[1]["zmp_rmse_cm"] != cells[0]["zmp_rmse_cm"]  # the perturbation does something
    table = format_table(result)
    assert "| latency | 40 ms |" in table and "| preset | default |" in table
    from residual_gait.training.plots import plot_realism

    plot_realism(result, tmp_path / "realism.png")
    assert (tmp_path / "realism.png").stat().st_size > 10_000


def test_study_and_evaluate_reject_an_unknown_preset_before_simulating():
    with pytest.raises(ValueError, match="realism"):
        study(controllers_for([], False), "harsh", episodes=1, workers=1)
    with pytest.raises(ValueError, match="realism"):
        evaluate_main(["none"], None, ["paper-40-0.6"], 1, None, None, False, realism="harsh")


def test_evaluate_under_the_preset_records_it_and_changes_the_result(tmp_path):
    clean, realistic = tmp_path / "clean.json", tmp_path / "realism.json"
    evaluate_main(["none"], None, ["paper-40-0.6"], 1, str(clean), None, False)
    evaluate_main(["none"], None, ["paper-40-0.6"], 1, str(realistic), None, False, realism="default")
    a, b = json.loads(clean.read_text()), json.loads(realistic.read_text())
    assert a["realism"] is None and b["realism"] == "default"
    rmse = [r["scenarios"]["paper-40-0.6"]["baseline"]["zmp_rmse_cm"] for r in (a, b)]
    assert rmse[0] != rmse[1]
