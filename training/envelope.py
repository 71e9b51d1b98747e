"""``resgait envelope``: where each controller stops walking, by speed and by push.

Two sweeps per controller (the open-loop ``baseline``, the model-based comparators, each policy), every episode with
domain randomisation unless asked otherwise:

* **speed grid**: step length x T_ss (T_ds 0.1 s). Each cell is a steady walk of :data:`SPEED_WALK_STEPS` steps,
  started already walking at that command, for ``episodes`` seeds. Reported per cell: fall rate, ZMP RMSE [cm],
  commanded and achieved speed [m/s]; a cell the legs cannot reach with that controller's plan is ``reachable:
  false``.
* **pushes**: a steady walk of :data:`PUSH_WALK` (0.4 m, T_ss 0.6 s: 0.57 m/s), pushed once in step
  :data:`PUSH_STEP` at three onsets (:data:`PUSH_PHASES`: early single support, mid single support, double
  support), forward and backward, for each impulse; a trial survives if the walk completes without a fall.

Summary figures per controller:

* ``max_speed_no_falls`` [m/s]: the fastest commanded speed of a reachable grid cell with no falls;
* ``speed_no_falls_below`` [m/s]: the fastest commanded speed such that no reachable cell at or below it falls
  (``max_speed_no_falls`` alone can hide falls at slower cells: a controller may fall at long slow steps and not at
  short fast ones);
* ``speed_tracked_below`` [m/s]: the fastest commanded speed such that every reachable cell at or below it is
  walked without falls, with a ZMP RMSE of at most :data:`TRACKING_RMSE_CM` and an achieved speed within
  :data:`SPEED_TOLERANCE` of the commanded one (surviving is not tracking: a controller may walk fast cells with a
  large ZMP error, or faster than asked); with ``--zmp-tick-mean`` also ``speed_tracked_below_tick_mean``, the same
  on the RMSE of each control step's mean centre of pressure (``zmp_rmse_tick_mean_cm`` in the cells);
* ``push_survived_ns`` [N s], forward and backward: the largest impulse such that it and every smaller impulse of the
  sweep were survived in at least :data:`SURVIVAL_THRESHOLD` of the trials (all three phases pooled); 0 if the
  smallest fails;
* ``push_half_survived_ns``: the same at a 50 % survival rate (:data:`HALF_SURVIVAL`), which still separates
  controllers when one already falls in more than 10 % of the unpushed walks.

The limit: ``capture_bound_ns`` (:func:`capture_bounds`), per direction and push phase, the largest push the
linear inverted pendulum can absorb with one step and with any number of steps (Koolen et al., IJRR 2012;
``residual_gait.pattern.capturability``), from this robot's foot (centre of pressure up to the toe, or the heel),
its legs' reach, the shortest steps the planner makes and the walk's own DCM at the push; ``bound`` pools the phases
as the survival figures do, by their weakest. Each controller's push figure is also given as a fraction of it.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from tqdm import tqdm

from residual_gait.envs.push import DEFAULT_DURATION, MAX_IMPULSE
from residual_gait.pattern.capturability import push_bound
from residual_gait.pattern.errors import require_range
from residual_gait.pattern.generator import MIN_REMAINING_SWING, WalkingPatternGenerator
from residual_gait.pattern.models import make_model
from residual_gait.pattern.params import MAX_STEP_LENGTH, RobotParams, StepCommand
from residual_gait.training.comparators import ComparatorSelection
from residual_gait.training.evaluate import build_policies, policy_name
from residual_gait.training.metrics import TICK_MEAN_RMSE, summarize
from residual_gait.training.output import write_json
from residual_gait.training.policy import Policy, load_policy
from residual_gait.training.rollout import make_eval_env, run_episode

DOUBLE_SUPPORT = 0.1
"""T_ds of every envelope walk [s]."""
SPEED_WALK_STEPS = 10
PUSH_WALK = StepCommand(0.4, 0.6, DOUBLE_SUPPORT)
PUSH_WALK_STEPS = 8
PUSH_STEP = 4
"""The pushed step (0-based); three steps follow it to recover."""
PUSH_PHASES = {"early-ss": 0.1, "mid-ss": 0.5, "ds": 1.0}
"""Push onset within the pushed step, as a fraction of its T_ss (1.0: the start of double support)."""
DIRECTIONS = {"forward": 1.0, "backward": -1.0}
SURVIVAL_THRESHOLD = 0.9
HALF_SURVIVAL = 0.5
TRACKING_RMSE_CM = 6.0
"""``speed_tracked_below``: the largest ZMP RMSE of a tracked cell [cm]."""
SPEED_TOLERANCE = 0.05
"""``speed_tracked_below``: the largest relative error of a tracked cell's achieved speed against its command."""
VIDEO_PUSH = ("mid-ss", 40.0)
"""The push of ``--video`` by default: 40 N s forward at mid single support."""


@dataclass(frozen=True)
class Grid:
    """What the sweeps cover."""

    step_lengths: tuple[float, ...] = (0.3, 0.4, 0.5, 0.55, 0.6, 0.65)
    single_supports: tuple[float, ...] = (0.9, 0.7, 0.6, 0.5, 0.4, 0.35, 0.3)
    impulses: tuple[float, ...] = (0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0)
    episodes: int = 10

    def __post_init__(self) -> None:
        for length in self.step_lengths:
            require_range("step_lengths", length, 0.0, 1.0, low_open=True)  # [m]
        for single in self.single_supports:
            require_range("single_supports", single, 0.2, 3.0)  # [s]
        for impulse in self.impulses:
            require_range("impulses", impulse, 0.0, MAX_IMPULSE)  # [N s]
        if list(self.impulses) != sorted(self.impulses):
            raise ValueError(f"impulses: {self.impulses} must be increasing")
        if not self.step_lengths or not self.single_supports or not self.impulses:
            raise ValueError("step_lengths, single_supports and impulses each need at least one value")
        if self.episodes < 1:
            raise ValueError(f"episodes={self.episodes}; valid range is integers >= 1")


QUICK_GRID = Grid(step_lengths=(0.3, 0.5, 0.6), single_supports=(0.8, 0.5, 0.35), impulses=(0.0, 20.0, 40.0),
                  episodes=2)  # fmt: skip
"""``--quick``: a coarse grid, under 2 minutes for the baseline, the comparators and a policy on 2 cores."""


@dataclass(frozen=True)
class Controller:
    """A controller as the worker processes rebuild it: a zero-residual nominal, or a run directory."""

    name: str
    env_id: str
    env_kwargs: dict[str, Any]
    run: str | None = None
    ablated: str | None = None
    """A part of the run's action held at zero (``Policy.ablated``; the name then carries it)."""


_POLICIES: dict[str, Policy] = {}  # per worker process


def controller_policy(controller: Controller) -> Policy:
    """The controller's policy, built once per worker process."""
    if controller.name not in _POLICIES:
        if controller.run is not None:
            policy = load_policy(controller.run, controller.name)
            if controller.ablated is not None:
                policy = replace(policy, zeroed=(controller.ablated,))
            _POLICIES[controller.name] = policy
        else:
            _POLICIES[controller.name] = Policy(controller.name, controller.env_kwargs, controller.env_id)
    return _POLICIES[controller.name]


def init_worker() -> None:
    """A worker process of the sweeps: one torch thread (the processes share the cores)."""
    import torch

    torch.set_num_threads(1)


def worker_count(workers: int | None) -> int:
    """``workers``, or the machine's cores (at most 8) when None.

    Raises:
        ValueError: fewer than 1.
    """
    workers = workers if workers is not None else min(os.cpu_count() or 1, 8)
    if workers < 1:
        raise ValueError(f"workers={workers}; valid range is integers >= 1")
    return workers


def run_tasks(function: Callable[[tuple], Any], tasks: list[tuple], workers: int, desc: str,
              progress: bool = True) -> Iterator[Any]:  # fmt: skip
    """``function`` of each task, in order, on ``workers`` processes (:func:`init_worker`; in this process if 1),
    with a progress bar."""
    pool = ProcessPoolExecutor(workers, initializer=init_worker) if workers > 1 else None
    try:
        results = pool.map(function, tasks, chunksize=1) if pool is not None else map(function, tasks)
        yield from tqdm(results, total=len(tasks), desc=desc, unit="cell", disable=not progress)
    finally:
        if pool is not None:
            pool.shutdown()


def speed_cell(controller: Controller, length: float, single_support: float, episodes: int, overrides: dict) -> dict:
    """One cell of the speed grid."""
    command = StepCommand(length, single_support, DOUBLE_SUPPORT)
    cell: dict[str, Any] = {"step_length": length, "single_support": single_support,
                            "commanded_speed": command.speed}  # fmt: skip
    policy = controller_policy(controller)
    try:
        env = make_eval_env(policy, [command] * SPEED_WALK_STEPS, overrides=overrides)
    except ValueError as err:
        return {**cell, "reachable": False, "error": str(err), "fall_rate": None, "zmp_rmse_cm": None,
                "achieved_speed": None}  # fmt: skip
    try:
        summary = summarize([run_episode(env, policy, seed) for seed in range(episodes)])
    finally:
        env.close()
    tick_mean = {TICK_MEAN_RMSE: summary[TICK_MEAN_RMSE]} if TICK_MEAN_RMSE in summary else {}
    return {**cell, "reachable": True, "fall_rate": summary["fall_rate"], "zmp_rmse_cm": summary["zmp_rmse_cm"],
            "achieved_speed": summary["mean_speed"], **tick_mean}  # fmt: skip


def push_onset(phase: str) -> float:
    """Time of a push at ``phase`` of the pushed step [s] (the walk starts at t = 0 already walking)."""
    return PUSH_STEP * PUSH_WALK.period + PUSH_PHASES[phase] * PUSH_WALK.single_support


def push_cell(controller: Controller, direction: str, phase: str, impulse: float, trials: int, overrides: dict) -> dict:
    """Survival of ``trials`` pushes of one size, direction and phase."""
    policy = controller_policy(controller)
    env = make_eval_env(policy, [PUSH_WALK] * PUSH_WALK_STEPS, overrides=overrides)
    pushes = {"pushes": [(push_onset(phase), DIRECTIONS[direction] * impulse)]}
    try:
        survived = [not run_episode(env, policy, seed, options=pushes).fell for seed in range(trials)]
    finally:
        env.close()
    return {"direction": direction, "phase": phase, "impulse": impulse, "trials": trials,
            "survival_rate": sum(survived) / trials}  # fmt: skip


def _run(task: tuple) -> tuple[str, str, dict]:
    kind, controller, *args = task
    function = speed_cell if kind == "speed" else push_cell
    return controller.name, kind, function(controller, *args)


def max_speed_no_falls(speed_grid: list[dict]) -> float | None:
    """The fastest commanded speed among reachable cells with no falls [m/s]; None if there is none."""
    speeds = [c["commanded_speed"] for c in speed_grid if c["reachable"] and c["fall_rate"] == 0.0]
    return max(speeds) if speeds else None


def speed_no_falls_below(speed_grid: list[dict]) -> float | None:
    """The fastest commanded speed [m/s] at or below which no reachable cell falls; None if the slowest falls."""
    return _speed_below(speed_grid, lambda cell: cell["fall_rate"] == 0.0)


def tracks(cell: dict, rmse_limit_cm: float = TRACKING_RMSE_CM, speed_tolerance: float = SPEED_TOLERANCE,
           rmse_key: str = "zmp_rmse_cm") -> bool:  # fmt: skip
    """A reachable cell is walked without falls, with a ZMP RMSE (``rmse_key``) of at most ``rmse_limit_cm`` [cm] and
    an achieved speed within ``speed_tolerance`` (a fraction) of the commanded one."""
    return (cell["fall_rate"] == 0.0 and cell[rmse_key] <= rmse_limit_cm
            and abs(cell["achieved_speed"] / cell["commanded_speed"] - 1.0) <= speed_tolerance)  # fmt: skip


def speed_tracked_below(speed_grid: list[dict], rmse_key: str = "zmp_rmse_cm") -> float | None:
    """The fastest commanded speed [m/s] at or below which every reachable cell :func:`tracks` on the ZMP RMSE
    ``rmse_key``; None if the slowest does not."""
    return _speed_below(speed_grid, lambda cell: tracks(cell, rmse_key=rmse_key))


def tracked_below_entries(speed_grid: list[dict]) -> dict[str, float | None]:
    """``speed_tracked_below``, and with the tick-mean ZMP measured (``--zmp-tick-mean``) the same on its RMSE:
    ``speed_tracked_below_tick_mean``."""
    entries = {"speed_tracked_below": speed_tracked_below(speed_grid)}
    if speed_grid and all(TICK_MEAN_RMSE in c for c in speed_grid if c["reachable"]):
        entries["speed_tracked_below_tick_mean"] = speed_tracked_below(speed_grid, TICK_MEAN_RMSE)
    return entries


SAME_SPEED = 1e-9
"""Commanded speeds [m/s] closer than this are one speed (0.6 m at T_ss 0.5 s and 0.5 m at T_ss 0.4 s, both 1 m/s,
differ in the last bit)."""


def _speed_below(speed_grid: list[dict], good: Callable[[dict], bool]) -> float | None:
    """The fastest commanded speed [m/s] at or below which every reachable cell is ``good``: cells of one speed (to
    :data:`SAME_SPEED`) count together, so a bad cell is not hidden by a good one at its speed sorted before it."""
    cells = sorted((c for c in speed_grid if c["reachable"]), key=lambda c: c["commanded_speed"])
    safe = None
    for i, cell in enumerate(cells):
        same = [c for c in cells[i:] if c["commanded_speed"] - cell["commanded_speed"] < SAME_SPEED]
        if not all(good(c) for c in same):
            break
        safe = cell["commanded_speed"]
    return safe


def push_survived_ns(push_grid: list[dict], direction: str, threshold: float = SURVIVAL_THRESHOLD) -> float:
    """The largest impulse survived at ``threshold`` with every smaller one, phases pooled [N s]."""
    survived = 0.0
    for impulse in sorted({c["impulse"] for c in push_grid}):
        cells = [c for c in push_grid if c["impulse"] == impulse and c["direction"] == direction]
        if not cells:
            continue
        rate = sum(c["survival_rate"] * c["trials"] for c in cells) / sum(c["trials"] for c in cells)
        if rate < threshold:
            break
        survived = impulse
    return survived


def controllers_for(policy_args: list[str], comparators: ComparatorSelection,
                    ablate: tuple[str, ...] = ()) -> list[Controller]:  # fmt: skip
    """The baseline, the comparators ``comparators`` selects, then each run: ``RUN`` (named as ``resgait evaluate``
    names it) or ``NAME=RUN``, each followed by its copies with a part of its action at zero, one per part in ``ablate``
    (``Policy.ablated``: named ``NAME-no-PART``)."""
    runs = [p for p in policy_args if p != "none"]
    policies = build_policies([], None, comparators)
    out = [Controller(p.name, p.env_id, p.env_kwargs) for p in policies]
    for arg in runs:
        name, _, run = arg.rpartition("=")
        name = name or policy_name(run, len(runs))
        policy = load_policy(run, name)  # fails here, before the sweep, on a bad run directory
        out.append(Controller(name, policy.env_id, policy.env_kwargs, str(run)))
        for part in ablate:  # fails here on a part the policy does not have
            out.append(Controller(policy.ablated(part).name, policy.env_id, policy.env_kwargs, str(run), part))
    return out


def capture_bounds(robot: RobotParams | None = None, model: str = "proposed") -> dict[str, Any]:
    """The capturability bound of the push walk [N s], per direction and push phase (see the module docstring).

    Assumptions, all stated in the result: the LIPM with the planner model's omega; the walk's own DCM from the
    model's CoM on the plain plan at the push onset; the centre of pressure up to the toe (forward) or the heel
    (backward) of the stance foot (in double support: of the front foot forward, of the rear foot backward); steps up
    to the legs' reach either way (twice ``max_hip_ankle_offset``, at most a step command's longest: the robot's
    reach, although the planner steps behind the stance ankle only in an adjustment, up to ``max_backward_step``);
    steps every ``swing`` [s] (the fastest single support of the speed grid, a swing the servos are seen to follow)
    plus T_ds, the first one when the swing in the air lands (at most ``swing`` away, at least
    :data:`~residual_gait.pattern.generator.MIN_REMAINING_SWING`) or, in double support, a swing after it.
    """
    robot = robot or RobotParams()
    reduced = make_model(model, robot)
    omega = reduced.time_constant
    generator = WalkingPatternGenerator(robot, reduced, [PUSH_WALK] * PUSH_WALK_STEPS)
    reach = min(2 * robot.max_hip_ankle_offset, MAX_STEP_LENGTH)
    swing = min(Grid().single_supports)
    later = swing + PUSH_WALK.double_support
    bounds: dict[str, Any] = {d: {} for d in DIRECTIONS}
    for phase, fraction in PUSH_PHASES.items():
        s = generator.sample(push_onset(phase))
        com = reduced.b * s.body_x[0] + reduced.alpha * s.ankle_x[0].sum()
        com_rate = reduced.b * s.body_xd[0] + reduced.alpha * s.ankle_xd[0].sum()
        xi = com + com_rate / omega
        single = fraction < 1.0
        remaining = (1.0 - fraction) * PUSH_WALK.single_support
        first = max(MIN_REMAINING_SWING, min(remaining, swing)) if single else PUSH_WALK.double_support + swing
        for direction, sign in DIRECTIONS.items():
            cop = robot.ankle_to_toe if sign > 0 else robot.ankle_to_heel
            stance = s.rear[0] if single or sign < 0 else s.front[0]
            offset = sign * (xi - stance)
            one, many = (push_bound(robot.total_mass, omega, cop, reach, first, later, offset, steps)
                         for steps in (1, None))  # fmt: skip
            inputs = {k: float(v) for k, v in asdict(many).items() if k not in ("impulse", "steps")}
            bounds[direction][phase] = {"one_step": one.impulse, "any_steps": many.impulse, **inputs}
    pooled = {d: float(min(b[p]["any_steps"] for p in PUSH_PHASES)) for d, b in bounds.items()}
    return {"omega": omega, "mass": robot.total_mass, "swing": swing, "per_phase": bounds, "bound": pooled}


def envelope(
    controllers: list[Controller], grid: Grid, workers: int = 2, domain_randomization: bool = True,
    progress: bool = True, realism: str | None = None, servo_feedforward: bool | str = False,
    touchdown_adaptation: bool = False, newton_correction: bool = False, stabilizer_gains: str | None = None,
    stepping_gains: str | None = None, zmp_tick_mean: bool = False, frame_skip: int | None = None,
    sole: str | None = None,
) -> dict[str, Any]:  # fmt: skip
    """Run both sweeps for every controller (``realism``: a preset of ``residual_gait.envs.realism`` on every env;
    ``servo_feedforward``, ``touchdown_adaptation``, ``newton_correction``, ``zmp_tick_mean``, ``frame_skip``, ``sole``:
    those env options on every env,
    ``residual_gait.training.evaluate.option_overrides``; ``stabilizer_gains``, ``stepping_gains``: gains files,
    ``residual_gait.training.evaluate.gain_file_overrides``). Returns the JSON-ready result (see the module
    docstring)."""
    from residual_gait.training.evaluate import (
        gain_file_overrides,
        gain_files_record,
        option_overrides,
        realism_overrides,
    )

    gain_files = gain_file_overrides(stabilizer_gains, stepping_gains)
    overrides = {"domain_randomization": domain_randomization, **realism_overrides(False, realism),
                 **option_overrides(servo_feedforward, touchdown_adaptation, newton_correction, zmp_tick_mean,
                                    frame_skip, sole),
                 **gain_files}  # fmt: skip
    tasks: list[tuple] = []
    for c in controllers:
        tasks += [("speed", c, length, single, grid.episodes, overrides) for single in grid.single_supports
                  for length in grid.step_lengths]  # fmt: skip
        tasks += [("push", c, direction, phase, impulse, grid.episodes, overrides) for direction in DIRECTIONS
                  for phase in PUSH_PHASES for impulse in grid.impulses]  # fmt: skip
    grids: dict[str, dict[str, list]] = {c.name: {"speed": [], "push": []} for c in controllers}
    for name, kind, cell in run_tasks(_run, tasks, workers, "envelope", progress):
        grids[name][kind].append(cell)
    bounds = capture_bounds()
    return {
        "capture_bound_ns": bounds,
        "settings": {
            **asdict(grid),
            "double_support": DOUBLE_SUPPORT,
            "speed_walk_steps": SPEED_WALK_STEPS,
            "push_walk": asdict(PUSH_WALK),
            "push_walk_steps": PUSH_WALK_STEPS,
            "push_step": PUSH_STEP,
            "push_phases": PUSH_PHASES,
            "push_duration": controllers[0].env_kwargs.get("push_duration", DEFAULT_DURATION),
            "survival_threshold": SURVIVAL_THRESHOLD,
            "tracking_rmse_cm": TRACKING_RMSE_CM,
            "speed_tolerance": SPEED_TOLERANCE,
            "domain_randomization": domain_randomization,
            "realism": realism,
            "servo_feedforward": servo_feedforward,
            "touchdown_adaptation": touchdown_adaptation,
            "newton_correction": newton_correction,
            "zmp_tick_mean": zmp_tick_mean,
            "frame_skip": frame_skip,
            "sole": sole,
            "gain_files": gain_files_record(gain_files, stabilizer_gains, stepping_gains),
        },  # fmt: skip
        "controllers": {
            name: {
                "max_speed_no_falls": max_speed_no_falls(g["speed"]),
                "speed_no_falls_below": speed_no_falls_below(g["speed"]),
                **tracked_below_entries(g["speed"]),
                "push_survived_ns": {d: push_survived_ns(g["push"], d) for d in DIRECTIONS},
                "push_half_survived_ns": {d: push_survived_ns(g["push"], d, HALF_SURVIVAL) for d in DIRECTIONS},
                "push_fraction_of_bound": {d: push_survived_ns(g["push"], d) / bounds["bound"][d] for d in DIRECTIONS},
                "speed_grid": g["speed"],
                "push_grid": g["push"],
            }
            for name, g in grids.items()
        },
    }


def format_summary(result: dict[str, Any]) -> str:
    """One line per controller: the fastest walk without falls and the pushes survived."""
    bound = result["capture_bound_ns"]["bound"]
    lines = [f"{'controller':<22} {'fastest, no falls':>18} {'no falls below':>15} {'tracked below':>14} "
             f"{'push fwd [N s]':>15} {'push bwd [N s]':>15}"]  # fmt: skip
    for name, c in result["controllers"].items():
        top, safe, tracked = (f"{v:.2f} m/s" if v is not None else "none" for v in (
            c["max_speed_no_falls"], c["speed_no_falls_below"], c.get("speed_tracked_below")))  # fmt: skip
        pushes = c["push_survived_ns"]
        fwd, bwd = (f"{pushes[d]:g} ({pushes[d] / bound[d]:.2f})" for d in ("forward", "backward"))
        lines.append(f"{name:<22} {top:>18} {safe:>15} {tracked:>14} {fwd:>15} {bwd:>15}")
    lines.append(f"{'limit (capturability)':<22} {'':>18} {'':>15} {'':>14} {bound['forward']:>15.0f} "
                 f"{bound['backward']:>15.0f}")  # fmt: skip
    lines.append("(push figures: survived at 90 %, phases pooled; in brackets the fraction of the limit: the LIPM's "
                 "bound with any number of steps, weakest phase)")
    tick_mean = {n: c["speed_tracked_below_tick_mean"] for n, c in result["controllers"].items()
                 if "speed_tracked_below_tick_mean" in c}  # fmt: skip
    if tick_mean:
        lines.append("tracked below on each control step's mean centre of pressure: " + ", ".join(
            f"{n} {'none' if v is None else f'{v:.2f} m/s'}" for n, v in tick_mean.items()))  # fmt: skip
    return "\n".join(lines)


def main(
    policy_args: list[str], comparators: ComparatorSelection, episodes: int | None, json_path: str | None,
    out: str | None, quick: bool = False, step_lengths: list[float] | None = None,
    single_supports: list[float] | None = None,
    impulses: list[float] | None = None, workers: int | None = None, domain_randomization: bool = True,
    video: bool = False, realism: str | None = None, video_impulse: float | None = None,
    video_phase: str | None = None, servo_feedforward: bool | str = False, touchdown_adaptation: bool = False,
    newton_correction: bool = False, stabilizer_gains: str | None = None, stepping_gains: str | None = None,
    zmp_tick_mean: bool = False, frame_skip: int | None = None, sole: str | None = None,
    ablate: tuple[str, ...] = (),
) -> int:  # fmt: skip
    """The CLI: validate everything, run the sweeps, print the summary, write JSON and heat maps (and, with
    ``video``, a GIF of each controller under a push of ``video_impulse`` [N s] at ``video_phase``; None:
    :data:`VIDEO_PUSH`'s). ``ablate``: parts of each run's action to sweep at zero too (:func:`controllers_for`)."""
    video_phase = VIDEO_PUSH[0] if video_phase is None else video_phase
    video_impulse = VIDEO_PUSH[1] if video_impulse is None else video_impulse
    require_range("video_impulse", video_impulse, -MAX_IMPULSE, MAX_IMPULSE)
    if video_phase not in PUSH_PHASES:
        raise ValueError(f"video_phase={video_phase!r} is unknown; valid phases are {', '.join(PUSH_PHASES)}")
    base = QUICK_GRID if quick else Grid()
    grid = Grid(
        step_lengths=tuple(step_lengths or base.step_lengths),
        single_supports=tuple(single_supports or base.single_supports),
        impulses=tuple(impulses if impulses is not None else base.impulses),
        episodes=episodes if episodes is not None else base.episodes,
    )
    controllers = controllers_for(policy_args, comparators, tuple(ablate))
    workers = worker_count(workers)
    result = envelope(controllers, grid, workers, domain_randomization, realism=realism,
                      servo_feedforward=servo_feedforward, touchdown_adaptation=touchdown_adaptation,
                      newton_correction=newton_correction, stabilizer_gains=stabilizer_gains,
                      stepping_gains=stepping_gains, zmp_tick_mean=zmp_tick_mean,
                      frame_skip=frame_skip, sole=sole)  # fmt: skip
    print(format_summary(result))
    if json_path:
        write_json(result, json_path)
    if out:
        from residual_gait.training.plots import plot_push_survival, plot_speed_grid

        out_dir = Path(out)
        out_dir.mkdir(parents=True, exist_ok=True)
        plot_speed_grid(result, out_dir / "envelope_speed.png")
        plot_push_survival(result, out_dir / "envelope_push.png")
        if video:
            write_push_videos(controllers, out_dir, video_impulse, video_phase)
        print(f"heat maps written to {out_dir}/")
    elif video:
        print("--video needs --out DIR; no video written")
    return 0


def write_push_videos(controllers: list[Controller], out_dir: Path, impulse: float = VIDEO_PUSH[1],
                      phase: str = VIDEO_PUSH[0]) -> list[Path]:  # fmt: skip
    """A GIF of each controller on the push walk, pushed by ``impulse`` [N s] at ``phase`` (:data:`PUSH_PHASES`;
    seed 0, nominal physics)."""
    from residual_gait.training.evaluate import write_videos

    policies = [controller_policy(c) for c in controllers]
    options = {"pushes": [(push_onset(phase), impulse)]}
    return write_videos(policies, [PUSH_WALK] * PUSH_WALK_STEPS, out_dir, options, f"push_{impulse:g}Ns_{phase}")


def push_ratio(result: dict[str, Any], controller: str, reference: str = "baseline",
               key: str = "push_survived_ns") -> float:  # fmt: skip
    """``key`` (``push_survived_ns`` or ``push_half_survived_ns``) of ``controller`` over ``reference``'s, the smaller
    of the two directions (inf if the reference survives nothing)."""
    ours, theirs = (result["controllers"][n][key] for n in (controller, reference))
    return min(ours[d] / theirs[d] if theirs[d] > 0 else math.inf for d in DIRECTIONS)
