"""``resgait sweep``: many ``resgait train`` runs as one Ray Tune experiment, and one table back.

Each trial is a training run of the config with some keys overridden (``--grid KEY=V1,V2``, dotted keys such as
``ppo.learning_rate``) and a seed (``--seeds N``: the config's seed, +1, ..., +N-1). The run directory is the usual
one (``model.zip``, ``vecnormalize.pkl``, ``config.yaml``, ``metadata.json``), under ``OUT/runs/``. Every periodic
paper-scenario evaluation of the run (``eval`` in the config) is reported to Tune as ``zmp_rmse_cm``,
``fall_rate``, ``timesteps`` and ``wall_time_s``.

Ray starts embedded on this machine and stops at the end, unless ``--address`` joins a running cluster. With
``--search optuna``, Tune's Optuna searcher samples ``--trials`` configs from the grid's ranges (numbers: from the
smallest to the largest value given, log-uniform when they span a factor of 10 or more; other values: a choice),
and ASHA stops the trials whose evaluation RMSE lags.

Results (``OUT/sweep.json``, ``OUT/sweep.csv``, ``OUT/learning_curves.png`` and the terminal): every trial's
overrides, seed, final and best evaluation RMSE, final fall rate, wall time, run directory and status (``ok``,
``failed: <error>``, ``stopped early`` by ASHA, ``unfinished``), then per config the mean and min-max over its seeds.
A trial that raises, or whose evaluation is not finite (diverged physics), fails with its error and the sweep goes on.
``--resume OUT`` continues an interrupted sweep without rerunning the finished trials.
"""

from __future__ import annotations

import copy
import csv
import itertools
import json
import math
import os
from pathlib import Path
from typing import Any

import yaml

from residual_gait.training.config import load_config, validate_config
from residual_gait.training.output import write_json

SPEC_FILE = "sweep_spec.json"
TUNE_DIR = "tune"
"""Tune's experiment state, under the sweep's folder (``--resume`` reads it)."""
METRIC = "zmp_rmse_cm"
SEARCHES = ("grid", "optuna")
EXTRA_HINT = "resgait sweep needs Ray Tune and Optuna: pip install 'residual-gait[sweep]'"


# ------------------------------------------------------------------ the grid
def parse_value_list(text: str) -> list[Any]:
    """``1e-4,3e-4`` -> [0.0001, 0.0003]; YAML values (``[64,64],[128,128]``, ``true``, names) are accepted."""
    values = yaml.safe_load(f"[{text}]")
    return [_number(v) for v in values]


def _number(value: Any) -> Any:
    if isinstance(value, str):  # PyYAML reads 1e-4 (no dot) as a string
        try:
            return float(value)
        except ValueError:
            return value
    return value


def set_key(config: dict[str, Any], key: str, value: Any) -> None:
    """Set a dotted ``key`` (``ppo.learning_rate``) in ``config``; the sections above it must exist."""
    *path, last = key.split(".")
    node = config
    for part in path:
        if not isinstance(node.get(part), dict):
            raise ValueError(f"--grid {key}: the config has no section {part!r}")
        node = node[part]
    node[last] = value


def parse_grid(items: list[str], config: dict[str, Any]) -> dict[str, list[Any]]:
    """``["ppo.learning_rate=1e-4,3e-4", ...]`` -> {key: values}, every combination checked against the config.

    Raises:
        ValueError: a malformed item, a repeated key, ``seed`` (use ``--seeds``), or a key or value that the config
            validation rejects (its message names it). Raised before Ray starts.
    """
    grid: dict[str, list[Any]] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key or not text.strip():
            raise ValueError(f"--grid {item!r}: give KEY=V1,V2,... (for example ppo.learning_rate=1e-4,3e-4)")
        if key == "seed":
            raise ValueError("--grid seed=...: give --seeds N instead; the seeds are a sweep axis of their own")
        if key in grid:
            raise ValueError(f"--grid {key}: given twice")
        try:
            grid[key] = parse_value_list(text)
        except yaml.YAMLError as err:
            raise ValueError(f"--grid {item!r}: the values are not valid YAML ({err})") from err
        if not grid[key]:
            raise ValueError(f"--grid {key}: no values")
    built: set[str] = set()
    for combination in itertools.product(*grid.values()):
        overrides = dict(zip(grid, combination))
        try:
            trial = apply_overrides(config, overrides)
            validate_config(trial)
            _check_env(trial, built)
        except ValueError as err:
            raise ValueError(f"--grid {_label(overrides)}: {err}") from err
    return grid


def _check_env(config: dict[str, Any], built: set[str]) -> None:
    """Build the trial's env once per distinct env config, so that a bad env value (an unreachable walk, say) fails
    here, before Ray starts."""
    import gymnasium as gym

    from residual_gait import envs  # noqa: F401  (registers the env ids)

    key = json.dumps([config["env_id"], config["env_kwargs"]], sort_keys=True, default=str)
    if key not in built:
        gym.make(config["env_id"], **config["env_kwargs"]).close()
        built.add(key)


def apply_overrides(config: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """A deep copy of ``config`` with the dotted ``overrides`` set."""
    out = copy.deepcopy(config)
    for key, value in overrides.items():
        set_key(out, key, value)
    return out


def _label(overrides: dict[str, Any]) -> str:
    return ",".join(f"{k}={_short(v)}" for k, v in overrides.items()) or "config"


def _short(value: Any) -> str:
    """Floats to 4 significant digits (Optuna's samples have 17)."""
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def search_space(grid: dict[str, list[Any]]) -> dict[str, Any]:
    """Optuna's ranges from the grid: numbers from min to max (log-uniform over a factor >= 10), else a choice."""
    from ray import tune

    space: dict[str, Any] = {}
    for key, values in grid.items():
        numbers = [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]
        if len(numbers) == len(values) and len(set(numbers)) > 1:
            low, high = min(numbers), max(numbers)
            if all(isinstance(v, int) for v in numbers):
                space[key] = tune.randint(low, high + 1)
            elif low > 0 and high / low >= 10:
                space[key] = tune.loguniform(low, high)
            else:
                space[key] = tune.uniform(low, high)
        else:
            space[key] = tune.choice(values)
    return space


# ------------------------------------------------------------------ a trial
def run_trial(params: dict[str, Any], base_config: dict[str, Any], runs_dir: str, unique: bool = False) -> None:
    """Tune's trainable: one ``resgait train`` run, each evaluation reported to Tune. With ``unique`` (searched
    configs, whose rounded values may coincide) the run directory's name ends with Tune's trial id.

    Raises:
        RuntimeError: an evaluation was not finite (the physics diverged); Tune records the trial as failed.
    """
    from ray import tune

    from residual_gait.training.train import train

    overrides = {k: v for k, v in params.items() if k != "seed"}
    config = apply_overrides(base_config, overrides)
    config["seed"] = int(params["seed"])
    name = trial_directory_name(overrides, config["seed"])
    run = Path(runs_dir) / (f"{name}_{tune.get_context().get_trial_id()}" if unique else name)

    # Each evaluation is reported when the next one arrives, the last once the model is saved: Tune may end the
    # trial on its last report (the end of the steps or of the wall-time budget), before the run is written.
    pending: list[dict[str, Any]] = []

    def report(entry: dict[str, Any]) -> None:
        if not math.isfinite(entry["zmp_rmse_cm"]):
            raise RuntimeError(f"evaluation at {entry['timesteps']} timesteps is not finite: the env diverged")
        if pending:
            tune.report(_metrics(pending.pop(), run))
        pending.append(entry)

    train(config=config, out=str(run), progress_bar=False, verbose=0, on_evaluation=report)
    for entry in pending:
        tune.report(_metrics(entry, run))


def _metrics(entry: dict[str, Any], run: Path) -> dict[str, Any]:
    return {METRIC: entry["zmp_rmse_cm"], "fall_rate": entry["fall_rate"], "timesteps": entry["timesteps"],
            "wall_time_s": entry["wall_time_s"], "run_dir": str(run)}  # fmt: skip


def trial_directory_name(overrides: dict[str, Any], seed: int) -> str:
    """``ppo.learning_rate=0.0001_seed1``: readable, filesystem-safe."""
    parts = [f"{k}={_short(v)}" for k, v in overrides.items()] + [f"seed{seed}"]
    return "_".join(parts).replace("/", "-").replace(" ", "").replace("[", "").replace("]", "").replace(",", "-")


# -------------------------------------------------------------- the sweep
def _trainable(spec: dict[str, Any]) -> Any:
    from ray import tune

    runs_dir = str(Path(spec["out"]) / "runs")
    trainable = tune.with_parameters(run_trial, base_config=spec["config"], runs_dir=runs_dir,
                                     unique=spec["search"] != "grid")  # fmt: skip
    return tune.with_resources(trainable, {"cpu": spec["cpus_per_trial"]})


def _tune_config(spec: dict[str, Any]) -> Any:
    from ray import tune

    if spec["search"] == "grid":
        return tune.TuneConfig(max_concurrent_trials=spec["max_concurrent"])
    from ray.tune.schedulers import ASHAScheduler
    from ray.tune.search.optuna import OptunaSearch

    total = int(spec["config"]["total_timesteps"])
    # max_t past the run's end: at max_t ASHA stops a trial at once, which would kill it before it saves its model.
    scheduler = ASHAScheduler(time_attr="timesteps", max_t=total + 1, grace_period=max(total // 8, 1),
                              reduction_factor=3)  # fmt: skip
    return tune.TuneConfig(metric=METRIC, mode="min", search_alg=OptunaSearch(seed=spec["config"]["seed"]),
                           scheduler=scheduler, num_samples=spec["trials"],
                           max_concurrent_trials=spec["max_concurrent"])  # fmt: skip


def _param_space(spec: dict[str, Any]) -> dict[str, Any]:
    from ray import tune

    seed = int(spec["config"]["seed"])
    if spec["search"] == "grid":
        space = {key: tune.grid_search(values) for key, values in spec["grid"].items()}
        return {**space, "seed": tune.grid_search([seed + i for i in range(spec["seeds"])])}
    return {**search_space(spec["grid"]), "seed": seed}


def _start_ray(address: str | None) -> None:
    import ray

    if address:
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    else:  # embedded: this machine's cores, a small object store (trials pass only metrics)
        ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False,
                 object_store_memory=256 * 1024**2)  # fmt: skip


def run_sweep(spec: dict[str, Any], resume: bool = False) -> dict[str, Any]:
    """Start (or resume) the Tune experiment of ``spec`` and return the sweep's table (see :func:`collect`)."""
    import ray
    from ray import tune

    out = Path(spec["out"]).resolve()
    _start_ray(spec.get("address"))
    try:
        if resume:
            tuner = tune.Tuner.restore(str(out / TUNE_DIR), trainable=_trainable(spec), resume_unfinished=True,
                                       resume_errored=False, restart_errored=False)  # fmt: skip
        else:
            tuner = tune.Tuner(
                _trainable(spec),
                param_space=_param_space(spec),
                tune_config=_tune_config(spec),
                run_config=tune.RunConfig(name=TUNE_DIR, storage_path=str(out),
                                          failure_config=tune.FailureConfig(max_failures=0), verbose=1),
            )  # fmt: skip
        results = tuner.fit()
    finally:
        ray.shutdown()
    return collect(results, spec)


def collect(results: Any, spec: dict[str, Any]) -> dict[str, Any]:
    """Every trial's row and the per-config aggregate over seeds, from Tune's ResultGrid.

    A grid's trials that never started (an interrupted sweep) are listed as ``unfinished``; rows follow the grid's
    order, seeds within a config.
    """
    keys = list(spec["grid"])
    total = int(spec["config"]["total_timesteps"])
    trials = []
    for result in results:
        if result.config is None:  # never started: no config recorded yet
            continue
        history = result.metrics_dataframe
        curve = [] if history is None or METRIC not in history else [
            {"timesteps": int(t), METRIC: float(r), "wall_time_s": float(w)}
            for t, r, w in zip(history["timesteps"], history[METRIC], history["wall_time_s"])
        ]  # fmt: skip
        metrics = result.metrics or {}
        reached = int(metrics.get("timesteps", 0))
        if result.error is not None:
            status = "failed: " + (str(result.error).strip().splitlines() or ["error"])[-1][:300]
        elif curve and _run_finished(metrics.get("run_dir")):
            status = "ok"
        elif curve and spec["search"] == "optuna" and reached < total:
            status = "stopped early"
        else:
            status = "unfinished"
        trials.append({
            "overrides": {k: result.config.get(k) for k in keys},
            "seed": result.config.get("seed"),
            "status": status,
            "final_rmse_cm": curve[-1][METRIC] if curve else None,
            "best_rmse_cm": min(p[METRIC] for p in curve) if curve else None,
            "fall_rate": metrics.get("fall_rate"),
            "timesteps": reached,
            "wall_time_s": round(float(metrics["time_total_s"]), 1) if "time_total_s" in metrics else None,
            "run_dir": metrics.get("run_dir"),
            "curve": curve,
        })  # fmt: skip
    if spec["search"] == "grid":
        seen = {_trial_key(t["overrides"], t["seed"]) for t in trials}
        for overrides, seed in grid_trials(spec):
            if _trial_key(overrides, seed) not in seen:
                trials.append({"overrides": overrides, "seed": seed, "status": "unfinished", "final_rmse_cm": None,
                               "best_rmse_cm": None, "fall_rate": None, "timesteps": 0, "wall_time_s": None,
                               "run_dir": None, "curve": []})  # fmt: skip
        order = {_trial_key(o, s): i for i, (o, s) in enumerate(grid_trials(spec))}
        trials.sort(key=lambda t: order.get(_trial_key(t["overrides"], t["seed"]), len(order)))
    return {"grid": spec["grid"], "search": spec["search"], "trials": trials, "aggregate": aggregate(trials)}


def grid_trials(spec: dict[str, Any]) -> list[tuple[dict[str, Any], int]]:
    """A grid sweep's (overrides, seed) pairs in the grid's order, seeds within a config."""
    seed = int(spec["config"]["seed"])
    combos = [dict(zip(spec["grid"], values)) for values in itertools.product(*spec["grid"].values())]
    return [(overrides, seed + i) for overrides in combos for i in range(spec["seeds"])]


def _trial_key(overrides: dict[str, Any], seed: Any) -> str:
    return json.dumps([overrides, seed], sort_keys=True, default=str)


def _run_finished(run_dir: str | None) -> bool:
    return run_dir is not None and (Path(run_dir) / "model.zip").is_file()


def aggregate(trials: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per config (the overrides), over its seeds that finished: mean, min and max of the final and best RMSE and
    the fall rate."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for trial in trials:
        groups.setdefault(json.dumps(trial["overrides"], sort_keys=True, default=str), []).append(trial)
    rows = []
    for members in groups.values():
        done = [t for t in members if t["status"] == "ok"]
        row: dict[str, Any] = {"overrides": members[0]["overrides"], "seeds": len(members), "ok": len(done)}
        for key in ("final_rmse_cm", "best_rmse_cm", "fall_rate", "wall_time_s"):
            values = [t[key] for t in done if t[key] is not None]
            row[key] = {"mean": sum(values) / len(values), "min": min(values), "max": max(values)} if values else None
        rows.append(row)
    return rows


# ----------------------------------------------------------------- output
def format_tables(table: dict[str, Any]) -> str:
    """The trials, then the per-config aggregate (RMSE in cm, wall time in s)."""
    lines = [f"{'config':<36} {'seed':>4} {'final':>7} {'best':>7} {'falls':>5} {'wall':>7}  status"]
    for t in table["trials"]:
        final, best, falls = (_fmt(t[k]) for k in ("final_rmse_cm", "best_rmse_cm", "fall_rate"))
        lines.append(f"{_label(t['overrides']):<36} {t['seed']!s:>4} {final:>7} {best:>7} {falls:>5} "
                     f"{_fmt(t['wall_time_s'], '{:.0f}'):>7}  {t['status']}")  # fmt: skip
    lines += ["", f"{'config':<36} {'ok':>5} {'final RMSE mean (min-max)':>27} {'best RMSE mean (min-max)':>26} "
                  f"{'falls':>5}"]  # fmt: skip
    for row in table["aggregate"]:
        cells = [_spread(row[k]) for k in ("final_rmse_cm", "best_rmse_cm")]
        falls = _fmt(row["fall_rate"]["mean"]) if row["fall_rate"] else "-"
        lines.append(f"{_label(row['overrides']):<36} {row['ok']:>2}/{row['seeds']:<2} {cells[0]:>27} "
                     f"{cells[1]:>26} {falls:>5}")  # fmt: skip
    return "\n".join(lines)


def _fmt(value: Any, pattern: str = "{:.2f}") -> str:
    return pattern.format(value) if value is not None else "-"


def _spread(stats: dict[str, float] | None) -> str:
    return f"{stats['mean']:.2f} ({stats['min']:.2f}-{stats['max']:.2f})" if stats else "-"


def write_csv(table: dict[str, Any], path: Path) -> None:
    """One row per trial; the overrides as columns."""
    keys = list(table["grid"])
    columns = [*keys, "seed", "status", "final_rmse_cm", "best_rmse_cm", "fall_rate", "timesteps", "wall_time_s",
               "run_dir"]  # fmt: skip
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(columns)
        for t in table["trials"]:
            writer.writerow([*(t["overrides"][k] for k in keys), *(t[c] for c in columns[len(keys) :])])


def write_outputs(table: dict[str, Any], out: Path) -> None:
    """sweep.json, sweep.csv and learning_curves.png in ``out``."""
    from residual_gait.training.plots import plot_sweep_curves

    write_json(table, out / "sweep.json")
    write_csv(table, out / "sweep.csv")
    plot_sweep_curves(table, out / "learning_curves.png")


# -------------------------------------------------------------------- CLI
def make_spec(
    config_path: str | None, seeds: int, grid_items: list[str], search: str, trials: int | None, address: str | None,
    cpus_per_trial: float, max_concurrent: int | None, out: str,
) -> dict[str, Any]:  # fmt: skip
    """Check every argument and build the sweep's spec, before Ray starts.

    Raises:
        ValueError: a bad argument, named.
    """
    if search not in SEARCHES:
        raise ValueError(f"--search {search!r} is unknown; valid values are {', '.join(SEARCHES)}")
    if seeds < 1:
        raise ValueError(f"--seeds {seeds}; valid range is integers >= 1")
    if search == "optuna" and (trials is None or trials < 1):
        raise ValueError("--search optuna needs --trials N (N >= 1)")
    if search == "optuna" and not grid_items:
        raise ValueError("--search optuna needs --grid KEY=V1,V2 ranges to search")
    if search == "optuna" and seeds != 1:
        raise ValueError("--seeds applies to grid search; with --search optuna every trial uses the config's seed")
    if search == "grid" and trials is not None:
        raise ValueError("--trials applies to --search optuna; a grid runs every combination x --seeds")
    if not cpus_per_trial > 0:
        raise ValueError(f"--cpus-per-trial {cpus_per_trial}; valid range is > 0")
    if max_concurrent is not None and max_concurrent < 1:
        raise ValueError(f"--max-concurrent {max_concurrent}; valid range is integers >= 1")
    config = load_config(config_path)
    grid = parse_grid(grid_items, config)
    return {"config": config, "config_path": config_path, "seeds": seeds, "grid": grid, "search": search,
            "trials": trials, "address": address, "cpus_per_trial": cpus_per_trial,
            "max_concurrent": max_concurrent, "out": str(Path(out).resolve())}  # fmt: skip


def main(
    config_path: str | None, seeds: int, grid_items: list[str], search: str, trials: int | None,
    address: str | None, cpus_per_trial: float, max_concurrent: int | None, out: str | None, resume: str | None,
) -> int:  # fmt: skip
    """The CLI: validate, run (or resume) the sweep, print and write the tables."""
    if resume:
        spec_path = Path(resume) / SPEC_FILE
        if not spec_path.is_file():
            raise ValueError(f"--resume {resume!r} has no {SPEC_FILE}; give the folder of a sweep started by resgait")
        spec = json.loads(spec_path.read_text())
        if address:
            spec["address"] = address
    else:
        out = out or "runs/sweep"
        if (Path(out) / SPEC_FILE).exists():
            raise ValueError(f"--out {out!r} already holds a sweep; resume it with --resume {out}, or pick a new --out")
        spec = make_spec(config_path, seeds, grid_items, search, trials, address, cpus_per_trial, max_concurrent, out)
    try:
        import optuna  # noqa: F401
        import ray  # noqa: F401
    except ImportError as err:
        raise ValueError(f"{EXTRA_HINT} ({err})") from err
    out_dir = Path(spec["out"])
    out_dir.mkdir(parents=True, exist_ok=True)
    write_json(spec, out_dir / SPEC_FILE, quiet=True)
    table = run_sweep(spec, resume=bool(resume))
    print(format_tables(table))
    write_outputs(table, out_dir)
    if any(t["status"] == "unfinished" for t in table["trials"]):
        print(f"some trials did not finish; continue with: resgait sweep --resume {out_dir}")
    return 0
