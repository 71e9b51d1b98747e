"""training.tune_stepping: the sweep behind the committed stepper gains, scored on pushed and unpushed walks."""

import json
import shutil
from dataclasses import asdict

import pytest

from residual_gait.envs import stepping
from residual_gait.training import tune_stepping
from residual_gait.training.tune_stepping import main


def test_sweep_keeps_the_best_value_and_writes_only_when_asked(monkeypatch, tmp_path):
    """One round over a two-value grid on two seeds: both points recorded, the best kept (fewest falls pooled, then
    the unpushed RMSE); ``--write`` rewrites that nominal's entry of the gains file and keeps the other."""
    monkeypatch.setattr(tune_stepping, "GRID", {"ankle_share": (0.25, 0.5)})
    monkeypatch.setattr(tune_stepping, "TUNING_SEEDS", range(1000, 1002))
    monkeypatch.setattr(tune_stepping, "PUSHED_SEEDS", range(1000, 1003))
    gains_file = tmp_path / "stepping.yaml"
    shutil.copy(stepping.GAINS_FILE, gains_file)
    monkeypatch.setattr(tune_stepping, "GAINS_FILE", gains_file)
    path = tmp_path / "tune.json"
    main(["multibody"], rounds=1, workers=1, json_path=str(path), write=True)
    result = json.loads(path.read_text())
    entry = result["nominals"]["multibody"]
    rows = entry["sweeps"]["ankle_share"]
    assert [r["value"] for r in rows] == [0.25, 0.5] and result["seeds"] == [1000, 1001]
    assert result["pushed_seeds"] == [1000, 1002]
    best = min(rows, key=lambda r: (r["fall_rate_pushed"] + r["fall_rate_unpushed"], r["zmp_rmse_cm_unpushed"]))
    assert entry["gains"]["ankle_share"] == best["value"]
    assert set(entry["reference"]) == set(entry["result"])  # the same walks without the stepper
    monkeypatch.setattr(stepping, "GAINS_FILE", gains_file)
    assert stepping.committed_gains("multibody").ankle_share == best["value"]
    assert stepping.committed_gains("none") == stepping.SteppingGains.from_mapping(
        None, stepping.committed_gains("none")
    )


def test_bad_arguments():
    with pytest.raises(ValueError, match="plan_corrections"):
        main(["kajita2003"], rounds=1, workers=1, json_path=None, write=False)
    with pytest.raises(ValueError, match="rounds"):
        main(None, rounds=0, workers=1, json_path=None, write=False)
    with pytest.raises(ValueError, match="gains: bias unknown"):
        main(["multibody"], rounds=1, workers=1, json_path=None, write=False, gains=["bias"])
    for walks in (0, 1001, 2.5):
        with pytest.raises(ValueError, match=r"pushed_walks=.*valid is an integer in \[1, 1000\]"):
            main(["multibody"], rounds=1, workers=1, json_path=None, write=False, pushed_walks=walks)


def test_pushed_walks_take_seeds_from_1000_on_below_the_realism_study():
    assert tune_stepping.pushed_seeds(None) == tune_stepping.PUSHED_SEEDS == range(1000, 1180)
    assert tune_stepping.pushed_seeds(540) == range(1000, 1540)
    assert tune_stepping.pushed_seeds(tune_stepping.MAX_PUSHED_WALKS).stop <= 2000


def test_a_sweep_of_some_gains_keeps_their_order():
    assert list(tune_stepping.grid_for(["dcm_bias_time", "ankle_share"])) == ["dcm_bias_time", "ankle_share"]
    assert tune_stepping.grid_for(None) == tune_stepping.GRID
    with pytest.raises(ValueError, match="twice"):
        tune_stepping.grid_for(["ankle_share", "ankle_share"])


def test_the_cli_passes_the_gains_on(monkeypatch):
    from residual_gait.training import cli

    seen = {}
    monkeypatch.setattr(tune_stepping, "main", lambda *args: seen.update(args=args) or 0)
    cli.main(["tune-stepping", "--plan-corrections", "multibody", "--gains", "dcm_bias_time", "ankle_share"])
    assert seen["args"][0] == ["multibody"] and seen["args"][5] == ["dcm_bias_time", "ankle_share"]
    cli.main(["tune-stepping", "--newton-correction", "--stabilizer-gains", "s.yaml", "--gains-out", "o.yaml"])
    assert seen["args"][6:] == (False, True, "s.yaml", "o.yaml", None, None, None)
    cli.main(["tune-stepping", "--sole", "compliant", "--start-gains", "start.yaml", "--pushed-walks", "540"])
    assert seen["args"][-3:] == ("compliant", "start.yaml", 540)


def test_options_and_a_stabilizer_gains_file_reach_the_walks(monkeypatch, tmp_path):
    """With env options and ``--stabilizer-gains FILE`` the walks run with them: the JSON records both, and the
    committed gains' score there (``start_result``) differs from the one without them; ``--gains-out`` writes the
    chosen gains; ``--write`` is refused with either, before any simulation."""
    from residual_gait.envs.gains import read_gain_file

    monkeypatch.setattr(tune_stepping, "GRID", {"ankle_share": (0.5,)})
    monkeypatch.setattr(tune_stepping, "TUNING_SEEDS", range(1000, 1001))
    monkeypatch.setattr(tune_stepping, "PUSHED_SEEDS", range(1000, 1001))
    stabilizer_file, out, json_path = tmp_path / "stabilizer.yaml", tmp_path / "stepping.yaml", tmp_path / "t.json"
    stabilizer_file.write_text("multibody:\n  dcm_gain: 4.0\n")
    main(["multibody"], rounds=1, workers=1, json_path=str(json_path), write=False, servo_feedforward=True,
         stabilizer_gains=str(stabilizer_file), gains_out=str(out))  # fmt: skip
    result = json.loads(json_path.read_text())
    assert result["options"] == {"servo_feedforward": True}
    assert result["stabilizer_gains"] == {"multibody": {"dcm_gain": 4.0}}
    entry = result["nominals"]["multibody"]
    plain = tune_stepping.score("multibody", entry["gains"], range(1000, 1001))
    assert entry["start_result"]["zmp_rmse_cm_unpushed"] != plain["zmp_rmse_cm_unpushed"]
    assert read_gain_file(out, "stepping_gains") == {"multibody": entry["gains"]}
    for kwargs in ({"newton_correction": True}, {"stabilizer_gains": str(stabilizer_file)}, {"start_gains": str(out)}):
        with pytest.raises(ValueError, match="--write with"):
            main(["multibody"], rounds=1, workers=1, json_path=None, write=True, **kwargs)


def test_the_gains_out_header_keeps_tuning_settings_apart_from_env_options():
    """``--pushed-walks`` is a tuning setting, not an env option: the header names it on its own."""
    from residual_gait.training.tuning import options_header

    header = options_header("# Gains.\n# more", {"servo_feedforward": True}, "tune-stepping", {"pushed_walks": 540})
    assert header == ("# Gains.\n# Written by `resgait tune-stepping --gains-out`, env options: "
                      "{'servo_feedforward': True}; tuning: {'pushed_walks': 540}.\n")  # fmt: skip
    assert options_header("# Gains.", {}, "tune-stabilizer").endswith("env options: none.\n")


def test_the_sweep_starts_from_a_start_gains_file(monkeypatch, tmp_path):
    """``--start-gains FILE``: the nominals it names start from its gains over the committed ones, the others from
    the committed ones, and ``--gains-out`` names it as a tuning setting; a gain out of range is refused before any
    simulation."""
    from residual_gait.envs.stepping import SteppingGains, committed_gains

    starts = {}
    monkeypatch.setattr(tune_stepping, "tune", lambda correction, start, *args: starts.update({correction: start})
                        or {"gains": asdict(start), "sweeps": {}, "result": {}})  # fmt: skip
    start_file = tmp_path / "start.yaml"
    start_file.write_text("multibody:\n  refused_replan_fraction: 0.5\n  ankle_share: 0.0\n")
    out = tmp_path / "gains.yaml"
    main(["none", "multibody"], rounds=1, workers=1, json_path=None, write=False, start_gains=str(start_file),
         gains_out=str(out))  # fmt: skip
    assert f"env options: none; tuning: {{'start_gains': '{start_file}'}}." in out.read_text()  # not an env option
    assert starts["multibody"] == SteppingGains.from_mapping({"refused_replan_fraction": 0.5, "ankle_share": 0.0},
                                                             committed_gains("multibody"))  # fmt: skip
    assert starts["none"] == committed_gains("none")
    start_file.write_text("multibody:\n  refused_replan_fraction: 2.0\n")
    with pytest.raises(ValueError, match="refused_replan_fraction"):
        main(["multibody"], rounds=1, workers=1, json_path=None, write=False, start_gains=str(start_file))


def test_ties_on_falls_and_unpushed_rmse_go_to_the_lower_pushed_rmse() -> None:
    from residual_gait.training.tune_stepping import _key

    rows = [{"fall_rate_pushed": 0.2, "fall_rate_unpushed": 0.0, "zmp_rmse_cm_unpushed": 3.5, "zmp_rmse_cm_pushed": p}
            for p in (9.0, 7.0, 8.0)]
    assert min(rows, key=_key)["zmp_rmse_cm_pushed"] == 7.0
    rows.append({"fall_rate_pushed": 0.1, "fall_rate_unpushed": 0.0, "zmp_rmse_cm_unpushed": 3.6,
                 "zmp_rmse_cm_pushed": 12.0})
    assert min(rows, key=_key)["fall_rate_pushed"] == 0.1  # falls first
