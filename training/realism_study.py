"""``resgait realism``: every controller under each perturbation alone, as it grows, and under a preset.

The controllers are those of ``resgait envelope`` (the open-loop ``baseline``, the model-based comparators, each
policy). Every cell walks ``episodes`` random walks (``scenario="random"``, seeds from :data:`FIRST_SEED`: walks
that neither training nor the stabilizer's tuning used) with one setting of :mod:`residual_gait.envs.realism` on
top of the controller's own env, no domain randomisation, and reports the ZMP RMSE [cm] against the true centre of
pressure, the fall rate and the tipping (the fraction of contact time with the centre of pressure within 5 mm of
the support edge).

The axes (:data:`AXES`), each from 0 (the clean env, one shared cell):

* ``sensor_noise``: the preset's state-sensor noise, times 0.5 ... 4;
* ``force_sensor``: the preset's sole force/torque noise and bias, times 0.5 ... 4 (its low-pass as it is);
* ``latency`` [ms]: the whole loop's delay, half on the observation and half on the servo commands;
* ``ground_step`` [cm]: a step down (< 0) or up (> 0) at a random place;
* ``ground_slope`` [deg]: downhill or uphill from a random place;
* ``ground_bumps`` [cm]: the bumps' largest height;

then the preset itself, everything at once.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from residual_gait.envs.realism import FORCE_SENSOR, PRESETS, SENSOR_NOISE, Realism
from residual_gait.training.comparators import ComparatorSelection
from residual_gait.training.envelope import Controller, controller_policy, controllers_for, run_tasks, worker_count
from residual_gait.training.metrics import summarize
from residual_gait.training.output import write_json
from residual_gait.training.rollout import make_eval_env, run_episode

FIRST_SEED = 2000
"""The first walk's seed: walks that no training env starts with (``make_vec_env`` uses seed + 0..63) and that the
stabilizer was not tuned on (``residual_gait.training.tune_stabilizer.TUNING_SEEDS``, 1000-1019)."""
METRICS = ("zmp_rmse_cm", "fall_rate", "edge_fraction")


def _scaled(names: tuple[str, ...], preset: Realism) -> Callable[[float], dict[str, float]]:
    values = preset.as_dict()
    return lambda scale: {name: scale * values[name] for name in names if values[name]}


@dataclass(frozen=True)
class Axis:
    """One perturbation's sweep: its levels (in ``unit``) and the env keywords of a level."""

    levels: tuple[float, ...]
    unit: str
    keywords: Callable[[float], dict[str, float]]


def axes(preset: Realism) -> dict[str, Axis]:
    """The sweeps around ``preset`` (see the module docstring)."""
    force = _scaled(tuple(n for n in FORCE_SENSOR if n != "force_filter_hz"), preset)
    return {
        "sensor_noise": Axis((0.5, 1.0, 2.0, 4.0), "x preset", _scaled(SENSOR_NOISE, preset)),
        "force_sensor": Axis((0.5, 1.0, 2.0, 4.0), "x preset",
                             lambda s: {**force(s), "force_filter_hz": preset.force_filter_hz}),  # fmt: skip
        "latency": Axis((10.0, 20.0, 30.0, 40.0), "ms",
                        lambda ms: {"observation_delay": ms / 2000, "action_delay": ms / 2000}),  # fmt: skip
        "ground_step": Axis((-4.0, -2.0, 2.0, 4.0), "cm", lambda cm: {"ground_step": cm / 100}),
        "ground_slope": Axis((-6.0, -3.0, 3.0, 6.0), "deg", lambda deg: {"ground_slope": deg}),
        "ground_bumps": Axis((0.5, 1.0, 1.5, 2.0), "cm", lambda cm: {"ground_bumps": cm / 100}),
    }


AXES = tuple(axes(PRESETS["default"]))


def cell(controller: Controller, axis: str, level: float, keywords: dict[str, Any], episodes: int,
         options: dict[str, Any] | None = None) -> dict:  # fmt: skip
    """One controller under one setting: its metrics over ``episodes`` random walks (``options``: further env
    keywords, on every cell)."""
    policy = controller_policy(controller)
    env = make_eval_env(policy, "random", overrides={**keywords, **(options or {})})
    try:
        summary = summarize([run_episode(env, policy, seed) for seed in range(FIRST_SEED, FIRST_SEED + episodes)])
    finally:
        env.close()
    return {"axis": axis, "level": level, "keywords": keywords, **{m: summary[m] for m in METRICS}}


def _run(task: tuple) -> tuple[str, dict]:
    controller, *args = task
    return controller.name, cell(controller, *args)


def study(controllers: list[Controller], preset: str = "default", episodes: int = 10, workers: int = 2,
          progress: bool = True, touchdown_adaptation: bool = False, servo_feedforward: bool | str = False,
          newton_correction: bool = False, stabilizer_gains: str | None = None,
          stepping_gains: str | None = None, sole: str | None = None) -> dict[str, Any]:  # fmt: skip
    """Every controller on the clean env, along every axis and under ``preset``. ``touchdown_adaptation``,
    ``servo_feedforward``, ``newton_correction``, ``sole``: those env options on every env
    (``residual_gait.training.evaluate.option_overrides``); ``stabilizer_gains``, ``stepping_gains``: gains files
    (``residual_gait.training.evaluate.gain_file_overrides``). Returns the JSON-ready result.

    Raises:
        ValueError: an unknown preset, fewer than one episode, or a bad gains file (before any simulation).
    """
    from residual_gait.training.evaluate import gain_file_overrides, gain_files_record, option_overrides

    if preset not in PRESETS or preset == "none":
        valid = ", ".join(p for p in PRESETS if p != "none")
        raise ValueError(f"realism={preset!r} is unknown; valid presets are {valid}")
    if episodes < 1:
        raise ValueError(f"episodes={episodes}; valid range is integers >= 1")
    gain_files = gain_file_overrides(stabilizer_gains, stepping_gains)
    sweeps = axes(PRESETS[preset])
    settings = [("clean", 0.0, {})]
    settings += [(name, level, axis.keywords(level)) for name, axis in sweeps.items() for level in axis.levels]
    settings.append(("preset", 1.0, {"realism": preset}))
    options = {**option_overrides(servo_feedforward, touchdown_adaptation, newton_correction, sole=sole),
               **gain_files}  # fmt: skip
    tasks = [(c, name, level, keywords, episodes, options) for c in controllers for name, level, keywords in
             settings]  # fmt: skip
    cells: dict[str, list[dict]] = {c.name: [] for c in controllers}
    for name, result in run_tasks(_run, tasks, workers, "realism", progress):
        cells[name].append(result)
    return {
        "settings": {"preset": preset, "preset_values": PRESETS[preset].as_dict(), "episodes": episodes,
                     "first_seed": FIRST_SEED, "scenario": "random", "domain_randomization": False,
                     "touchdown_adaptation": touchdown_adaptation, "servo_feedforward": servo_feedforward,
                     "newton_correction": newton_correction, "sole": sole,
                     "gain_files": gain_files_record(gain_files, stabilizer_gains, stepping_gains),
                     "axes": {name: {"levels": list(a.levels), "unit": a.unit} for name, a in sweeps.items()}},
        "controllers": cells,
    }  # fmt: skip


def _cell_text(result: dict) -> str:
    text = f"{result['zmp_rmse_cm']:.1f}"
    return text + (f" ({result['fall_rate']:.0%} falls)" if result["fall_rate"] else "")


def format_table(result: dict[str, Any]) -> str:
    """A Markdown table: one row per setting, one column per controller, each cell RMSE [cm] (fall rate)."""
    names = list(result["controllers"])
    lines = ["| perturbation | level | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    rows = result["controllers"][names[0]]
    for index, row in enumerate(rows):
        cells = [_cell_text(result["controllers"][n][index]) for n in names]
        lines.append(f"| {row['axis']} | {level_text(row, result['settings'])} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def level_text(row: dict[str, Any], settings: dict[str, Any]) -> str:
    """A cell's level as the table shows it: "-" clean, the preset's name, else the level with its axis' unit."""
    if row["axis"] == "clean":
        return "-"
    if row["axis"] == "preset":
        return settings["preset"]
    return f"{row['level']:g} {settings['axes'][row['axis']]['unit']}"


def main(policy_args: list[str], comparators: ComparatorSelection, preset: str, episodes: int, json_path: str | None,
         out: str | None, workers: int | None = None, touchdown_adaptation: bool = False,
         servo_feedforward: bool | str = False, newton_correction: bool = False, stabilizer_gains: str | None = None,
         stepping_gains: str | None = None, sole: str | None = None) -> int:  # fmt: skip
    """The CLI: run the study, print the table, write JSON and the degradation plot."""
    controllers = controllers_for(policy_args, comparators)
    result = study(controllers, preset, episodes, worker_count(workers), touchdown_adaptation=touchdown_adaptation,
                   servo_feedforward=servo_feedforward, newton_correction=newton_correction,
                   stabilizer_gains=stabilizer_gains, stepping_gains=stepping_gains, sole=sole)  # fmt: skip
    print(format_table(result))
    if json_path:
        write_json(result, json_path)
    if out:
        from residual_gait.training.plots import plot_realism

        out_dir = Path(out)
        out_dir.mkdir(parents=True, exist_ok=True)
        plot_realism(result, out_dir / "realism.png")
        print(f"plot written to {out_dir}/realism.png")
    return 0
