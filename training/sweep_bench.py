"""What ``resgait sweep`` costs over plain trainings: ``python -m residual_gait.training.sweep_bench [--timesteps N]``.

Runs, on this machine and in one go, two ``resgait train`` runs of the v1 config (seeds 0 and 1) back to back, then
the same two as one sweep with one trial at a time (``--cpus-per-trial`` = all cores: like for like), then as one
sweep with the trials side by side (one core each). Each is a fresh process, as a user would run it; the wall times
include start-up (Ray's, for the sweeps). Prints the wall times and their ratios to the back-to-back runs as JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from residual_gait.training.config import load_config


def _timed(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def measure(timesteps: int) -> dict[str, float]:
    """Wall times [s] of the three ways of running the two trainings, and the sweeps' ratios to back to back."""
    cli = [sys.executable, "-m", "residual_gait.training.cli"]
    cores = os.cpu_count() or 1
    with tempfile.TemporaryDirectory() as tmp:
        config = load_config(None, total_timesteps=timesteps)
        path = Path(tmp) / "config.yaml"
        path.write_text(yaml.safe_dump(config, sort_keys=False))
        back_to_back = sum(
            _timed([*cli, "train", "--config", str(path), "--seed", str(seed), "--out", f"{tmp}/train{seed}",
                    "--no-progress"])  # fmt: skip
            for seed in (0, 1)
        )
        sweep = [*cli, "sweep", "--config", str(path), "--seeds", "2"]
        serial = _timed([*sweep, "--cpus-per-trial", str(cores), "--out", f"{tmp}/serial"])
        parallel = _timed([*sweep, "--cpus-per-trial", "1", "--out", f"{tmp}/parallel"])
    return {
        "timesteps_per_trial": timesteps,
        "cores": cores,
        "back_to_back_s": round(back_to_back, 1),
        "sweep_one_at_a_time_s": round(serial, 1),
        "sweep_side_by_side_s": round(parallel, 1),
        "one_at_a_time_over_back_to_back": round(serial / back_to_back, 3),
        "side_by_side_over_back_to_back": round(parallel / back_to_back, 3),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=100_000, help="timesteps per training (default: 100000)")
    args = parser.parse_args(argv)
    if args.timesteps < 1:
        raise ValueError(f"--timesteps {args.timesteps}; valid range is integers >= 1")
    print(json.dumps(measure(args.timesteps), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
