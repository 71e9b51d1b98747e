"""training.realism_study: the cells, the table, the plot; evaluate and envelope take a realism preset."""

import json

import pytest

from residual_gait.training import realism_study
from residual_gait.training.envelope import controllers_for
from residual_gait.training.evaluate import main as evaluate_main
from residual_gait.training.realism_study import Axis, format_table, study


def _one_axis(monkeypatch) -> None:
    """The study on one short axis: the clean cell, 40 ms of latency and the preset."""
    monkeypatch.setattr(realism_study, "axes", lambda preset: {
        "latency": Axis((40.0,), "ms", lambda ms: {"observation_delay": ms / 2000, "action_delay": ms / 2000})})


def test_study_runs_clean_every_axis_level_and_the_preset(monkeypatch, tmp_path):
    """One controller, one short axis: the clean cell, the axis's levels and the preset, each with its metrics."""
    _one_axis(monkeypatch)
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


def test_study_takes_env_options_and_gains_files_and_records_them(monkeypatch, tmp_path):
    """``resgait realism --servo-feedforward --newton-correction --stabilizer-gains FILE``: the settings record them,
    and the file's gains change the stabilized nominal's walks."""
    _one_axis(monkeypatch)
    path = tmp_path / "gains.yaml"
    path.write_text("multibody:\n  dcm_gain: 4.0\n")
    nominal = [c for c in controllers_for([], True) if c.name == "corrected+stabilized"]
    plain = study(nominal, "default", episodes=1, workers=1, progress=False, servo_feedforward=True,
                  newton_correction=True)  # fmt: skip
    tuned = study(nominal, "default", episodes=1, workers=1, progress=False, servo_feedforward=True,
                  newton_correction=True, stabilizer_gains=str(path))  # fmt: skip
    assert plain["settings"]["servo_feedforward"] and plain["settings"]["newton_correction"]
    assert plain["settings"]["gain_files"] == {}
    assert tuned["settings"]["gain_files"] == {
        "stabilizer_gains": {"path": str(path), "gains": {"multibody": {"dcm_gain": 4.0}}}}
    rmse = [[c["zmp_rmse_cm"] for c in r["controllers"]["corrected+stabilized"]] for r in (plain, tuned)]
    assert all(a != b for a, b in zip(*rmse, strict=True))


def test_study_names_a_bad_gains_file_before_simulating(monkeypatch, tmp_path):
    path = tmp_path / "gains.yaml"
    path.write_text("multibody:\n  ankle_share: 2.0\n")
    monkeypatch.setattr(realism_study, "run_tasks", lambda *a, **k: pytest.fail("simulated before the check"))
    with pytest.raises(ValueError, match="ankle_share"):
        study(controllers_for([], False), "default", episodes=1, workers=1, stepping_gains=str(path))
