"""training.train and training.evaluate: a smoke run saves, reloads with VecNormalize, resumes and evaluates."""

import json

import numpy as np
import pytest
import yaml

from residual_gait.training.cli import main as cli_main
from residual_gait.training.comparators import COMPARATORS
from residual_gait.training.config import DEFAULT_CONFIG
from residual_gait.training.evaluate import main as evaluate_main
from residual_gait.training.policy import load_policy, read_metadata
from residual_gait.training.train import train

METRIC_KEYS = {"zmp_rmse_cm", "zmp_rmse_ss_cm", "zmp_rmse_ds_cm", "max_abs_zmp_err_cm", "min_support_margin_cm",
               "fall_rate", "episodes", "mean_speed", "commanded_speed", "phase_rmse_cm"}  # fmt: skip


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("smoke")
    config = yaml.safe_load(DEFAULT_CONFIG.read_text())
    config.update(n_envs=1, vec_env="dummy", total_timesteps=512, checkpoint_freq=256)
    config["ppo"].update(n_steps=256, batch_size=64, n_epochs=2)
    config["policy"]["net_arch"] = [32, 32]
    config["eval"] = {"freq": 256, "episodes": 1, "scenarios": ["paper-40-0.6"]}
    path = tmp / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    return train(str(path), out=str(tmp / "run"), progress_bar=False, verbose=0)


def test_run_directory_contents(run_dir):
    """model, VecNormalize stats, resolved config, metadata, checkpoints and the best model are saved."""
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "metadata.json"):
        assert (run_dir / name).is_file(), name
    assert any((run_dir / "checkpoints").glob("*vecnormalize*.pkl"))
    assert (run_dir / "best" / "vecnormalize.pkl").is_file()
    meta = read_metadata(run_dir)
    assert meta["env_id"] == "ResidualGait-v1" and meta["env_version"] == 1
    assert meta["timesteps"] == 512 and meta["seed"] == 0
    assert {"gymnasium", "mujoco", "stable-baselines3", "torch"} <= set(meta["packages"])
    assert meta["eval_history"]


def test_reload_uses_saved_normalisation(run_dir):
    """The reloaded policy normalises with the saved statistics and starts near the nominal gait."""
    policy = load_policy(run_dir)
    assert policy.normalizer.obs_rms.count > 100
    assert not policy.normalizer.training
    obs = np.zeros(55, dtype=np.float32)
    action = policy.act(obs)
    assert action.shape == (6,) and np.all(np.abs(action) < 0.5)


def test_resume_continues_timesteps(run_dir):
    """--resume continues the same run: timesteps and the evaluations' wall-time clock add up."""
    before = read_metadata(run_dir)["wall_time_s"]
    train(resume=str(run_dir), timesteps=256, progress_bar=False, verbose=0)
    meta = read_metadata(run_dir)
    assert meta["timesteps"] == 768
    assert meta["eval_history"][-1]["wall_time_s"] >= before  # the resumed evaluations continue the run's clock


def test_wall_time_budget_stops_the_run_and_evaluates_its_last_policy(tmp_path):
    """max_wall_time_s ends training early; the run is saved and its learning curve ends at the stopping step."""
    config = yaml.safe_load(DEFAULT_CONFIG.read_text())
    config.update(n_envs=1, vec_env="dummy", total_timesteps=10**6, max_wall_time_s=1.0, checkpoint_freq=None)
    config["ppo"].update(n_steps=64, batch_size=64, n_epochs=1)
    config["policy"]["net_arch"] = [16]
    config["eval"] = {"freq": 10**6, "episodes": 1, "scenarios": ["paper-40-0.6"]}
    run = train(config=config, out=str(tmp_path / "run"), progress_bar=False, verbose=0)
    meta = read_metadata(run)
    assert meta["stopped_by_wall_time_budget"]
    assert 0 < meta["timesteps"] < 10**6
    assert [e["timesteps"] for e in meta["eval_history"]] == [0, meta["timesteps"]]
    assert (run / "model.zip").is_file()


def test_evaluate_json_schema(run_dir, tmp_path):
    """evaluate writes {"scenarios": {NAME: {"baseline": {...}, "residual": {...}}}} with every metric key."""
    path = tmp_path / "eval.json"
    code = evaluate_main(["none", str(run_dir)], None, ["paper-40-0.6"], 1, str(path), str(tmp_path / "plots"), False)
    assert code == 0
    data = json.loads(path.read_text())
    entry = data["scenarios"]["paper-40-0.6"]
    assert set(entry) == {"baseline", "residual"}
    for metrics in entry.values():
        assert METRIC_KEYS <= set(metrics)
        assert len(metrics["phase_rmse_cm"]) == 10
    assert {"summary.png", "phase_profile.png", "zmp_paper-40-0.6.png"} <= {
        p.name for p in (tmp_path / "plots").iterdir()
    }


def test_evaluate_always_has_the_baseline_and_the_comparators_on_request(run_dir, tmp_path):
    """--policy RUN alone still gets the zero-residual baseline row; --comparators adds exactly the three named
    model-based rows, with the same keys."""
    path = tmp_path / "eval.json"
    evaluate_main([str(run_dir)], None, ["paper-40-0.6"], 1, str(path), None, False, comparators=True)
    entry = json.loads(path.read_text())["scenarios"]["paper-40-0.6"]
    assert list(entry) == ["baseline", *COMPARATORS, "residual"]
    for metrics in entry.values():
        assert METRIC_KEYS <= set(metrics)
    assert entry["stabilized"]["zmp_rmse_cm"] != entry["baseline"]["zmp_rmse_cm"]


def test_evaluate_v0_and_v1_policies_side_by_side(run_dir, tmp_path):
    """The shipped v0 policy and a v1 run evaluate together, each in its own env version."""
    from residual_gait.training.evaluate import build_policies

    shipped = "training/pretrained/ppo_task_residual"
    policies = build_policies([shipped, str(run_dir)], None)
    assert [p.env_id for p in policies] == ["ResidualGait-v0", "ResidualGait-v0", "ResidualGait-v1"]
    path = tmp_path / "eval.json"
    evaluate_main([shipped, str(run_dir)], None, ["paper-40-0.8"], 1, str(path), None, False)
    entry = json.loads(path.read_text())["scenarios"]["paper-40-0.8"]
    assert set(entry) == {"baseline", "residual_ppo_task_residual", f"residual_{run_dir.name}"}


def test_evaluate_rejects_bad_input():
    """Unknown models and scenarios raise ValueError naming them."""
    with pytest.raises(ValueError, match="models"):
        evaluate_main(["none"], ["lipm"], None, 1, None, None, False)
    with pytest.raises(ValueError, match="scenarios"):
        evaluate_main(["none"], None, ["paper-1-1"], 1, None, None, False)
    with pytest.raises(ValueError, match="episodes"):
        evaluate_main(["none"], None, ["paper-40-0.8"], 0, None, None, False)


def test_a_user_error_is_one_line_and_status_2(capsys, monkeypatch):
    """resgait with a bad value prints `resgait: error: <message>` alone and exits 2; --debug raises instead."""
    monkeypatch.delenv("RESGAIT_DEBUG", raising=False)
    with pytest.raises(SystemExit) as exit_info:
        cli_main(["evaluate", "--scenarios", "bogus"])
    err = capsys.readouterr().err
    assert exit_info.value.code == 2
    assert err.startswith("resgait: error: ") and "bogus" in err and err.count("\n") == 1
    with pytest.raises(ValueError, match="bogus"):
        cli_main(["--debug", "evaluate", "--scenarios", "bogus"])
    monkeypatch.setenv("RESGAIT_DEBUG", "1")
    with pytest.raises(ValueError, match="bogus"):
        cli_main(["evaluate", "--scenarios", "bogus"])
