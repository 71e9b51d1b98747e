"""resgait sweep (training.sweep): grid parsing before Ray, a 2-trial sweep on local Ray, failures, resume."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from residual_gait.training import sweep as sw
from residual_gait.training.config import load_config

pytest.importorskip("ray.tune", reason="resgait sweep needs the [sweep] extra")

TINY = {
    "env_id": "ResidualGait-v1", "env_kwargs": {"scenario": "random"}, "seed": 0, "total_timesteps": 2048,
    "n_envs": 1, "vec_env": "dummy", "torch_threads": 1,
    "normalize": {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0, "gamma": 0.99},
    "ppo": {"learning_rate": 0.0003, "n_steps": 512, "batch_size": 256, "n_epochs": 2},
    "policy": {"net_arch": [16, 16], "activation": "tanh", "log_std_init": -2.3, "last_layer_gain": 0.01},
    "eval": {"freq": 1024, "episodes": 1, "scenarios": ["paper-40-0.6"]},
}  # fmt: skip


@pytest.fixture
def tiny_config(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return path


@pytest.mark.parametrize(
    "items, match",
    [(["ppo.learning_rate"], "KEY=V1,V2"), (["ppo.learning_rate="], "KEY=V1,V2"), (["seed=1,2"], "--seeds"),
     (["ppo.learnin_rate=1e-4"], "learnin_rate"), (["ppo.learning_rate=3.0"], "learning_rate"),
     (["nosection.key=1"], "nosection"), (["env_kwargs.zmp_sigma=-1"], "zmp_sigma"),
     (["env_kwargs.scenario=[[0.9, 0.3, 0.1]]"], "scenario"), (["n_envs=1", "n_envs=2"], "twice")],
)  # fmt: skip
def test_bad_grid_fails_before_ray_naming_it(items, match):
    """Every bad --grid key or value raises ValueError naming it (an unknown key, a value out of range, an env the
    value breaks), without Ray."""
    with pytest.raises(ValueError, match=match):
        sw.parse_grid(items, load_config(None))


def test_grid_values_parse_as_yaml():
    grid = sw.parse_grid(["ppo.learning_rate=1e-4,3e-4", "policy.net_arch=[32,32],[64,64]"], load_config(None))
    assert grid == {"ppo.learning_rate": [1e-4, 3e-4], "policy.net_arch": [[32, 32], [64, 64]]}
    space = sw.search_space({"ppo.learning_rate": [1e-5, 1e-3], "ppo.n_epochs": [3, 10], "policy.activation": ["tanh"]})
    assert type(space["ppo.learning_rate"]).__name__ == "Float" and space["ppo.n_epochs"].lower == 3


def test_two_trial_sweep_and_a_failing_trial(tiny_config, tmp_path):
    """Two seeds of one config finish with the table, the aggregate, the CSV and the plot; a config that crashes in
    training (SB3 refuses n_steps * n_envs = 1) is reported failed, with its error, and the sweep goes on."""
    out = tmp_path / "sweep"
    code = sw.main(str(tiny_config), 2, ["ppo.n_steps=512,1"], "grid", None, None, 1.0, None, str(out), None)
    assert code == 0
    table = json.loads((out / "sweep.json").read_text())
    ok = [t for t in table["trials"] if t["overrides"]["ppo.n_steps"] == 512]
    failed = [t for t in table["trials"] if t["overrides"]["ppo.n_steps"] == 1]
    assert sorted(t["seed"] for t in ok) == [0, 1] and all(t["status"] == "ok" for t in ok)
    for t in ok:
        assert t["timesteps"] == 2048 and [p["timesteps"] for p in t["curve"]] == [0, 1024, 2048]
        assert t["final_rmse_cm"] == t["curve"][-1]["zmp_rmse_cm"] and t["best_rmse_cm"] <= t["final_rmse_cm"]
        assert (Path(t["run_dir"]) / "model.zip").is_file() and (Path(t["run_dir"]) / "vecnormalize.pkl").is_file()
    assert len(failed) == 2 and all(t["status"].startswith("failed") and "n_steps" in t["status"] for t in failed)
    rows = {r["overrides"]["ppo.n_steps"]: r for r in table["aggregate"]}
    finals = [t["final_rmse_cm"] for t in ok]
    assert rows[512]["ok"] == 2 and rows[512]["final_rmse_cm"]["min"] == min(finals)
    assert rows[512]["final_rmse_cm"]["mean"] == pytest.approx(sum(finals) / 2)
    assert rows[1]["ok"] == 0 and rows[1]["final_rmse_cm"] is None
    assert len((out / "sweep.csv").read_text().splitlines()) == 5
    assert (out / "learning_curves.png").stat().st_size > 0
    with pytest.raises(ValueError, match="--resume"):  # the folder holds a sweep already
        sw.main(str(tiny_config), 1, [], "grid", None, None, 1.0, None, str(out), None)


def test_interrupted_sweep_resumes_without_rerunning_finished_trials(tiny_config, tmp_path):
    """A sweep interrupted (Ctrl-C) after its first trial resumes with --resume and runs only the other one."""
    out = tmp_path / "sweep"
    command = [sys.executable, "-m", "residual_gait.training.cli", "sweep", "--config", str(tiny_config), "--grid",
               "total_timesteps=2048,6144", "--max-concurrent", "1", "--out", str(out)]  # fmt: skip
    first = out / "runs" / "total_timesteps=2048_seed0"
    log = (tmp_path / "sweep.log").open("w")
    process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=os.environ.copy())
    try:
        deadline = time.monotonic() + 240
        while not (first / "metadata.json").is_file():
            assert process.poll() is None and time.monotonic() < deadline, "the first trial did not finish"
            time.sleep(0.5)
        time.sleep(1.0)
        process.send_signal(signal.SIGINT)
        process.wait(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
    log.close()
    assert (out / "sweep.json").is_file(), (tmp_path / "sweep.log").read_text()[-3000:]
    interrupted = json.loads((out / "sweep.json").read_text())
    assert [t["status"] for t in interrupted["trials"]] == ["ok", "unfinished"]
    finished_at = (first / "metadata.json").stat().st_mtime_ns
    assert sw.main(None, 1, [], "grid", None, None, 1.0, None, None, str(out)) == 0
    resumed = json.loads((out / "sweep.json").read_text())
    assert [t["status"] for t in resumed["trials"]] == ["ok", "ok"]
    assert (first / "metadata.json").stat().st_mtime_ns == finished_at  # not rerun
    assert resumed["trials"][1]["timesteps"] == 6144


def test_optuna_search_with_asha(tiny_config, tmp_path):
    """--search optuna samples the grid's range; ASHA stops laggards, and a trial that runs to the end keeps its
    model (its last evaluation is reported after the model is saved)."""
    out = tmp_path / "sweep"
    assert sw.main(str(tiny_config), 1, ["ppo.learning_rate=1e-4,1e-3"], "optuna", 3, None, 1.0, None, str(out),
                   None) == 0  # fmt: skip
    table = json.loads((out / "sweep.json").read_text())
    assert len(table["trials"]) == 3 and {t["status"] for t in table["trials"]} <= {"ok", "stopped early"}
    for t in table["trials"]:
        assert 1e-4 <= t["overrides"]["ppo.learning_rate"] <= 1e-3
        assert (Path(t["run_dir"]) / "model.zip").is_file() == (t["status"] == "ok")
    assert any(t["status"] == "ok" for t in table["trials"])
