"""``resgait tune-stepping``: the gain sweep behind ``envs/assets/stepping.yaml``.

The capture-point stepper (``residual_gait.envs.stepping``) is tuned as the stabilizer was, and as the policies are
trained: on random walks (``random-envelope``, up to 1.22 m/s), never on the envelope's push walk or the evaluation's
walks, on seeds of their own (:data:`PUSHED_SEEDS` and :data:`TUNING_SEEDS`, disjoint from the evaluation's 0-19
and the realism study's 2000+), with domain randomisation. Each point is scored on 180 walks (``--pushed-walks N``:
N) with random pushes
(:data:`PUSHES`: uniform 40-100 N s, forward or backward, about one per walk) and on 60 without. Best: fewest falls
(pushed and unpushed pooled), then the lowest ZMP RMSE of the unpushed walks, then of the pushed ones (since
2026-12-23: gains that differ only in how the stepper steps tie on the first two, and the first value in the grid
won). The result records the chosen gains'
score and, as the reference, the same walks without the stepper. Coordinate descent
(``residual_gait.training.tuning``) from the committed gains over :data:`GRID`, two rounds by default, for each
nominal; the stepper runs on top of the nominal with its committed stabilizer.
"""

from __future__ import annotations

import operator
from dataclasses import asdict
from functools import partial
from typing import Any

from residual_gait.envs.stepping import GAINS_FILE, SteppingGains, committed_gains, gains_document
from residual_gait.training.output import write_json
from residual_gait.training.tuning import (
    coordinate_descent,
    options_header,
    refuse_options_with_write,
    tune_nominals,
    write_gains,
)

TUNING_SEEDS = range(1000, 1060)
"""Episode seeds of the unpushed tuning walks: the stabilizer's tuning walks and more (the evaluation uses 0-19, the
realism study 2000+)."""
PUSHED_SEEDS = range(1000, 1180)
"""Episode seeds of the pushed tuning walks. With 60 of them (before 2026-12-17) one fall more or less decided
between gains: two gain sets 50 points apart in the envelope's mid-swing survival scored 40 % and 42 % falls.
``--pushed-walks N`` takes the first N from 1000 on instead (:func:`pushed_seeds`)."""
MAX_PUSHED_WALKS = 1000
"""The most pushed tuning walks: their seeds stay below the realism study's 2000."""


def pushed_seeds(walks: int | None) -> range:
    """The seeds of ``walks`` pushed tuning walks from :data:`PUSHED_SEEDS`' first on (None: :data:`PUSHED_SEEDS`).

    Raises:
        ValueError: ``walks`` not an integer in [1, :data:`MAX_PUSHED_WALKS`].
    """
    if walks is None:
        return PUSHED_SEEDS
    try:
        count = operator.index(walks)  # ints and numpy integers, not floats
    except TypeError:
        count = 0
    if isinstance(walks, bool) or not 1 <= count <= MAX_PUSHED_WALKS:
        raise ValueError(f"pushed_walks={walks!r}; valid is an integer in [1, {MAX_PUSHED_WALKS}]")
    return range(PUSHED_SEEDS.start, PUSHED_SEEDS.start + count)
WALKS = "random-envelope"
"""The tuning walks: random walks up to 1.22 m/s (``residual_gait.envs.random_walk``), as fast as the envelope's speed
grid, so that the gains hold on fast walks too."""
PUSHES = {"push_impulse": (40.0, 100.0), "push_probability": 0.00125}
"""The random pushes of the pushed tuning walks (``residual_gait.envs.push``: a push starts with this probability
at each control step with no push acting, about one per 8 s walk; uniform 40-100 N s, forward or backward): the
range where the ankle alone stops coping."""
GRID: dict[str, tuple[float, ...]] = {
    "dcm_deadband": (0.0, 0.02, 0.04, 0.08, 0.15),
    "offset_weight": (0.0, 0.25, 0.5, 1.0, 2.0),
    "backward_offset_share": (0.0, 0.25, 0.5, 0.75, 1.0),
    "timing_weight": (0.0, 1.0, 5.0, 20.0, 100.0),
    "ankle_share": (0.0, 0.25, 0.5, 0.75, 1.0),
    "replan_fraction": (0.0, 0.25, 0.5, 1.0),
    "refused_replan_fraction": (0.0, 0.25, 0.5, 0.75, 1.0),
    "max_backward_step": (0.0, 0.1, 0.2, 0.3, 0.4, 0.5),  # the committed tune.json swept 0-0.3, 0.4-0.5 by hand
    "dcm_bias_time": (0.0, 0.5, 1.0, 2.0, 4.0),
    "dcm_bias_window": (0.0, 0.02, 0.04, 0.08),
}
"""Values tried per gain (units as in :class:`residual_gait.envs.stepping.SteppingGains`)."""


def grid_for(gains: list[str] | None) -> dict[str, tuple[float, ...]]:
    """The sweep over ``gains`` only, in that order (None: every gain of :data:`GRID`).

    Raises:
        ValueError: a gain :data:`GRID` does not have, or one named twice.
    """
    if not gains:
        return dict(GRID)
    unknown = [g for g in gains if g not in GRID]
    if unknown:
        raise ValueError(f"gains: {', '.join(unknown)} unknown; valid gains are {', '.join(GRID)}")
    if len(set(gains)) < len(gains):
        raise ValueError(f"gains: {' '.join(gains)} names a gain twice; name each at most once")
    return {g: GRID[g] for g in gains}


def score(plan_correction: str, gains: dict[str, float] | None, seeds: range | None = None,
          options: dict[str, Any] | None = None, pushed: range | None = None) -> dict[str, float]:  # fmt: skip
    """Zero-residual random walks of the stepping nominal (``gains=None``: the stabilized nominal without the stepper,
    the reference), pushed and unpushed: fall rates and ZMP RMSE [cm]. ``seeds`` (both kinds) defaults to
    :data:`PUSHED_SEEDS` pushed and :data:`TUNING_SEEDS` unpushed; ``options``: env keywords on every walk (env
    options, and the stabilizer's gains under them); ``pushed``: the pushed walks' seeds where ``seeds`` is None."""
    from residual_gait.training.metrics import summarize
    from residual_gait.training.policy import Policy
    from residual_gait.training.rollout import make_eval_env, run_episode

    kwargs: dict[str, Any] = {"model": "proposed", "plan_correction": plan_correction, "stabilizer": "kajita",
                              "domain_randomization": True, **(options or {})}  # fmt: skip
    if gains is not None:
        kwargs.update(stepping="capture_point", stepping_gains=gains)
    policy = Policy("stepping", kwargs)
    results: dict[str, float] = {}
    pushed = PUSHED_SEEDS if pushed is None else pushed
    for label, overrides, walk_seeds in (("pushed", PUSHES, pushed), ("unpushed", {}, TUNING_SEEDS)):
        env = make_eval_env(policy, WALKS, overrides=overrides)
        try:
            summary = summarize([run_episode(env, policy, seed) for seed in (walk_seeds if seeds is None else seeds)])
        finally:
            env.close()
        results[f"fall_rate_{label}"] = float(summary["fall_rate"])
        results[f"zmp_rmse_cm_{label}"] = float(summary["zmp_rmse_cm"])
    return results


def _key(result: dict[str, float]) -> tuple[float, float, float]:
    """Fewest falls (pushed and unpushed pooled), then the lowest unpushed RMSE, then the lowest pushed RMSE: the
    stepper is idle on most unpushed walks, so gains that differ only in how they step tie on the first two."""
    return (result["fall_rate_pushed"] + result["fall_rate_unpushed"], result["zmp_rmse_cm_unpushed"],
            result["zmp_rmse_cm_pushed"])


def tune(plan_correction: str, start: SteppingGains, rounds: int, workers: int,
         grid: dict[str, tuple[float, ...]] | None = None, options: dict[str, Any] | None = None,
         pushed: range | None = None) -> dict[str, Any]:  # fmt: skip
    """Coordinate descent for one nominal over ``grid`` (default :data:`GRID`; ``options``: env keywords on every
    walk; ``pushed``: the pushed walks' seeds, default :data:`PUSHED_SEEDS`): the chosen gains, their result, the
    start's (with ``options``), the reference's, the last round's sweeps, every point."""
    walks = partial(score, plan_correction, options=options, pushed=pushed)
    search = coordinate_descent(partial(_score_tuning_walks, plan_correction, options, pushed), asdict(start),
                                grid or GRID, rounds, workers, _key, plan_correction)  # fmt: skip
    chosen = SteppingGains(**search["gains"])
    extra = {"start_result": walks(asdict(start))} if options else {}
    return {**search, "gains": asdict(chosen), "result": walks(asdict(chosen)), **extra, "reference": walks(None)}


def _score_tuning_walks(plan_correction: str, options: dict[str, Any] | None, pushed: range | None,
                        gains: dict[str, float]) -> dict[str, float]:  # fmt: skip
    return score(plan_correction, gains, options=options, pushed=pushed)


def format_sweeps(results: dict[str, Any]) -> str:
    """The last round's sweep of each gain, per nominal: pushed / unpushed fall rate and unpushed RMSE per value."""
    lines = []
    for correction, entry in results["nominals"].items():
        lines.append(f"plan_correction={correction}: chosen {entry['gains']}")
        lines.append(f"  result on the tuning walks: {entry['result']}")
        if "start_result" in entry:
            lines.append(f"  the start's gains there: {entry['start_result']}")
        if "reference" in entry:
            lines.append(f"  without the stepper: {entry['reference']}")
        for name, rows in entry["sweeps"].items():
            cells = ", ".join(f"{r['value']:g}: {r['fall_rate_pushed']:.0%} / {r['fall_rate_unpushed']:.0%} / "
                              f"{r['zmp_rmse_cm_unpushed']:.2f} cm" for r in rows)  # fmt: skip
            lines.append(f"  {name:<16} {cells}")
    return "\n".join(lines)


def main(corrections: list[str] | None, rounds: int, workers: int, json_path: str | None, write: bool,
         gains: list[str] | None = None, servo_feedforward: bool | str = False, newton_correction: bool = False,
         stabilizer_gains: str | None = None, gains_out: str | None = None,
         sole: str | None = None, start_gains: str | None = None, pushed_walks: int | None = None) -> int:  # fmt: skip
    """The CLI: sweep (``gains`` only, if given), print, and optionally write the JSON, the committed gains file
    (``write``) and a gains file of its own (``gains_out``). ``servo_feedforward``, ``newton_correction``, ``sole``:
    those env options on every walk; ``stabilizer_gains``: a gains file for the stabilizer under the stepper (then not
    the committed file either); ``start_gains``: a stepper gains file to start from, for the nominals it names (the
    others start from the committed gains); ``pushed_walks``: that many pushed tuning walks (:func:`pushed_seeds`).

    Raises:
        ValueError: ``write`` with an env option or a gains file, or a bad gains file, or ``pushed_walks`` out of
            range.
    """
    from residual_gait.training.evaluate import gain_file_overrides, option_overrides
    from residual_gait.training.rollout import GAIN_FILES

    grid = grid_for(gains)
    pushed = pushed_seeds(pushed_walks)
    options = option_overrides(servo_feedforward=servo_feedforward, newton_correction=newton_correction, sole=sole)
    files = gain_file_overrides(stabilizer_gains, start_gains).get(GAIN_FILES, {})
    stabilizer_files, start_files = files.get("stabilizer_gains", {}), files.get("stepping_gains", {})
    given = {name: path for name, path in (("stabilizer_gains", stabilizer_gains), ("start_gains", start_gains))
             if path}  # the gains files given, by option
    refuse_options_with_write(write, [*options, *given], GAINS_FILE.name)
    settings = {"seeds": [TUNING_SEEDS.start, TUNING_SEEDS.stop - 1],
                "pushed_seeds": [pushed.start, pushed.stop - 1], "pushes": PUSHES, "grid": grid,
                "options": options, "stabilizer_gains": stabilizer_files, "start_gains": start_files}  # fmt: skip

    def tune_one(correction: str, rounds: int) -> dict[str, Any]:
        walk_options = dict(options)
        if correction in stabilizer_files:
            walk_options["stabilizer_gains"] = stabilizer_files[correction]
        start = SteppingGains.from_mapping(start_files.get(correction), committed_gains(correction))
        return tune(correction, start, rounds, workers, grid, walk_options or None, pushed)

    results = tune_nominals(corrections, rounds, tune_one, settings)
    print(format_sweeps(results))
    if json_path:
        write_json(results, json_path)
    entries = {c: gains_document(SteppingGains(**e["gains"])) for c, e in results["nominals"].items()}
    if write:
        write_gains(GAINS_FILE, _HEADER, entries)
    if gains_out:
        env_options = {**options, **{k: v for k, v in given.items() if k != "start_gains"}}
        tuning = {k: v for k, v in (("pushed_walks", pushed_walks), ("start_gains", start_gains)) if v is not None}
        write_gains(gains_out, options_header(_HEADER, env_options, "tune-stepping", tuning or None), entries)
    return 0


_HEADER = """# Gains of the capture-point stepper (envs/stepping.py, stepping="capture_point") per nominal plan.
# Tuned on random walks with random pushes by `resgait tune-stepping --write` (docs/stepping.md).
"""
