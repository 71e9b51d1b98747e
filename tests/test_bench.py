"""training.bench: the measurements run and report sane ratios (no timing assertions: machines are noisy)."""

import pytest

from residual_gait.training.bench import (
    bench_batch,
    bench_env,
    bench_replan,
    bench_step_adjust,
    bench_training,
    bench_traj_eval,
    format_table,
    run_bench,
)


def test_env_bench_smoke():
    """The env benchmark reports every key, and its breakdown adds up to the step cost."""
    result = bench_env(steps=100)
    assert result["mj_step_us"] > 0 and result["env_step_us"] > 0
    assert 0 < result["env_efficiency"] < 2
    parts = [v for k, v in result.items() if k.startswith("breakdown_")]
    assert sum(parts) == pytest.approx(result["env_step_us"])
    assert result["traj_eval_us"] > result["breakdown_planner_us"] > 0  # plus the tick's compiled IK
    assert result["env_step_task_us"] > 0 and 0 < result["env_efficiency_task"] < 2

    def raw_mj_step() -> float:
        return result["mj_step_us"]

    replan = bench_replan(raw_mj_step)
    assert replan["replan_us"] > 0 and replan["replan_cold_us"] > replan["replan_us"]
    assert replan["replan_per_mj_step"] == pytest.approx(replan["replan_us"] / result["mj_step_us"], rel=0.5)
    assert replan["replan_corrected_us"] > replan["replan_us"]
    assert replan["replan_newton_us"] > 0 and replan["replan_newton_per_mj_step"] > 0
    assert result["env_efficiency_stabilized"] > 0 and result["env_efficiency_corrected_stabilized"] > 0
    assert result["env_efficiency_realism"] > 0 and result["env_efficiency_stepping"] > 0
    traj = bench_traj_eval(raw_mj_step)
    assert traj["traj_eval_isolated_us"] > 0
    assert bench_traj_eval(raw_mj_step, servo_feedforward=True)["traj_eval_feedforward_isolated_us"] > 0
    adjust = bench_step_adjust(raw_mj_step)
    assert adjust["step_adjust_corrected_us"] > 0 and adjust["step_adjust_us"] > 0  # no ordering: timings are noisy
    assert adjust["step_adjust_newton_us"] > 0
    assert adjust["step_adjust_per_mj_step"] == pytest.approx(adjust["step_adjust_us"] / result["mj_step_us"],
                                                              rel=0.5)  # fmt: skip
    assert "env_efficiency" in format_table({**result, **replan, **traj})


def test_training_bench_smoke():
    """The training rate of the shipped config, its ratio to one raw env, and a breakdown whose shares are in [0, 1]
    and add up to at most the whole."""
    result = bench_training(timesteps=4096)
    assert result["train_fps"] > 0 and result["train_env_raw_steps_per_s"] > result["train_fps"] / 16
    assert result["train_fps_ratio"] == pytest.approx(result["train_fps"] / result["train_env_raw_steps_per_s"])
    keys = ("train_share_env", "train_share_inference", "train_share_gae", "train_share_gradient")
    shares = [result[k] for k in keys]
    assert all(0 <= v <= 1 for v in shares) and sum(shares) <= 1.0 + 1e-9


@pytest.mark.slow
def test_full_bench_quick_mode():
    """resgait bench --quick: every key of the issue, PPO on both envs."""
    result = run_bench(quick=True)
    for key in ("mj_step_us", "env_step_us", "env_efficiency", "replan_us", "replan_per_mj_step", "traj_eval_us",
                "step_adjust_corrected_per_mj_step",
                "ppo_fps", "vec_scaling", "walker2d_env_efficiency", "kernel_compile_s"):  # fmt: skip
        assert key in result


def test_batch_bench_smoke():
    """The batched env's speed-up over one env, and its physics' share of its step, are measured and in range."""
    result = bench_batch(steps=20, blocks=1)
    assert result["batch_speedup"] == pytest.approx(
        result["batch_env_steps_per_s"] / result["batch_single_env_steps_per_s"])
    assert 0 < result["batch_efficiency"] < 1.5 and result["batch_threads"] >= 1
