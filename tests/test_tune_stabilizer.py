"""training.tune_stabilizer: the coordinate-descent sweep behind the committed stabilizer gains."""

import json

import pytest

from residual_gait.envs.stabilizer import committed_gains
from residual_gait.training import tune_stabilizer
from residual_gait.training.tune_stabilizer import main, score


def test_score_keys_and_values():
    """A score pools walks into a finite RMSE, a fall rate and a foot-tipping fraction."""
    result = score("multibody", {"force_gain": 3e-4}, seeds=range(1000, 1001))
    assert set(result) == {"zmp_rmse_cm", "fall_rate", "edge_fraction"}
    assert 0.0 < result["zmp_rmse_cm"] < 20.0 and 0.0 <= result["fall_rate"] <= 1.0


def test_sweep_keeps_the_best_value(monkeypatch, tmp_path):
    """One round over a two-value grid records both points and keeps the value with fewer falls, then lower RMSE,
    without touching the committed gains file (no --write)."""
    monkeypatch.setattr(tune_stabilizer, "GRID", {"force_gain": (0.0, 3e-4)})
    monkeypatch.setattr(tune_stabilizer, "TUNING_SEEDS", range(1000, 1002))
    before = tune_stabilizer.GAINS_FILE.read_text()
    path = tmp_path / "tune.json"
    main(["multibody"], rounds=1, workers=1, json_path=str(path), write=False)
    entry = json.loads(path.read_text())["nominals"]["multibody"]
    rows = entry["sweeps"]["force_gain"]
    assert [r["value"] for r in rows] == [0.0, 3e-4]
    best = min(rows, key=lambda r: (r["fall_rate"], r["zmp_rmse_cm"]))
    assert entry["gains"]["force_gain"] == best["value"]
    assert tune_stabilizer.GAINS_FILE.read_text() == before
    assert committed_gains("multibody").force_gain == 3e-4


def test_bad_arguments():
    """Unknown nominals and zero rounds fail before any simulation, naming the parameter."""
    with pytest.raises(ValueError, match="plan_corrections"):
        main(["kajita2003"], rounds=1, workers=1, json_path=None, write=False)
    with pytest.raises(ValueError, match="rounds"):
        main(None, rounds=0, workers=1, json_path=None, write=False)


def test_env_options_reach_the_walks_and_refuse_write():
    """With env options the walks run with them (the score changes) and the JSON records them; ``--write`` is refused
    then, before any simulation, since the gains file holds the gains without options."""
    seeds = range(1000, 1001)
    plain = score("multibody", {}, seeds=seeds)
    options = {"servo_feedforward": True, "correction_solver": "newton"}
    with_options = score("multibody", {}, seeds=seeds, options=options)
    assert with_options["zmp_rmse_cm"] != plain["zmp_rmse_cm"]
    with pytest.raises(ValueError, match="--write"):
        main(["multibody"], rounds=1, workers=1, json_path=None, write=True, servo_feedforward=True)


def test_gains_out_writes_a_gains_file_the_evaluation_reads(monkeypatch, tmp_path):
    """``--gains-out FILE`` with env options writes the chosen gains in the committed form, the options in its header;
    ``resgait evaluate --stabilizer-gains FILE`` reads it back as those gains. The committed file is not touched."""
    from residual_gait.envs.gains import read_gain_file
    from residual_gait.envs.stabilizer import GAINS_FILE

    committed = GAINS_FILE.read_text()
    monkeypatch.setattr(tune_stabilizer, "GRID", {"force_gain": (0.0, 3e-4)})
    monkeypatch.setattr(tune_stabilizer, "TUNING_SEEDS", range(1000, 1001))
    out, json_path = tmp_path / "gains.yaml", tmp_path / "tune.json"
    main(["multibody"], rounds=1, workers=1, json_path=str(json_path), write=False, servo_feedforward=True,
         gains_out=str(out))  # fmt: skip
    chosen = json.loads(json_path.read_text())["nominals"]["multibody"]["gains"]
    assert read_gain_file(out, "stabilizer_gains") == {"multibody": chosen}
    assert "servo_feedforward" in out.read_text().splitlines()[1]
    assert GAINS_FILE.read_text() == committed
    with pytest.raises(ValueError, match="--gains-out"):
        main(["multibody"], rounds=1, workers=1, json_path=None, write=True, newton_correction=True)


def test_a_realism_preset_reaches_the_walks_as_training_draws_it():
    """``--realism PRESET``: the walks under the preset, drawn per walk as the policies train on it (the score
    changes); an unknown preset and ``--write`` are refused before any simulation."""
    from residual_gait.training.tuning import TRAINING_REALISM_DRAW, realism_tuning_options

    assert realism_tuning_options(None) == {}
    options = realism_tuning_options("default")
    assert options == {"realism": "default", **TRAINING_REALISM_DRAW}
    seeds = range(1000, 1002)
    assert score("multibody", {}, seeds=seeds, options=options)["zmp_rmse_cm"] != score(
        "multibody", {}, seeds=seeds)["zmp_rmse_cm"]
    with pytest.raises(ValueError, match="realism"):
        main(["multibody"], rounds=1, workers=1, json_path=None, write=False, realism="harsh")
    with pytest.raises(ValueError, match="--write"):
        main(["multibody"], rounds=1, workers=1, json_path=None, write=True, realism="default")
