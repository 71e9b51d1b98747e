"""``resgait tune-stabilizer``: the gain sweep behind ``envs/assets/stabilizer_kajita.yaml``.

The stabilizer is tuned as carefully as the policies, and on the same data:
random walks (``scenario="random"``), never the paper scenarios, on episode
seeds of their own (:data:`TUNING_SEEDS`, disjoint from the evaluation's seeds
0-19). Each nominal (the plain proposed plan, and the multibody-corrected one)
gets its own gains, since the stabilizer plays a different part on each.

Search: coordinate descent from the current gains. Each round sweeps one gain
at a time over its grid (:data:`GRID`), the others held, and keeps the best
value: fewest falls first, then the lowest ZMP RMSE. Two rounds by default. The
JSON holds every evaluated point; the last round's sweeps are the README table.

With env options (``--servo-feedforward``, ``--newton-correction``) the same sweep runs on walks with them on, to
measure how far the committed gains are from the best ones there; the gains file holds the gains without options,
so ``--write`` is refused then (``--gains-out FILE`` writes a file of its own). ``--realism PRESET`` runs the walks
under a realism preset, drawn per walk as the v2-v5 policies meet it in training (half the walks clean).
"""

from __future__ import annotations

from dataclasses import asdict
from functools import partial
from typing import Any

import numpy as np

from residual_gait.envs.stabilizer import GAINS_FILE, StabilizerGains, committed_gains, gains_document
from residual_gait.training.comparators import stabilized_comparator
from residual_gait.training.output import write_json
from residual_gait.training.tuning import (
    coordinate_descent,
    options_header,
    realism_tuning_options,
    refuse_options_with_write,
    tune_nominals,
    write_gains,
)

TUNING_SEEDS = range(1000, 1020)
"""Episode seeds of the tuning walks (the evaluation uses 0-19)."""
STANDING = 2.0
"""Quiet standing before the walks from rest [s]."""
GRID: dict[str, tuple[float, ...]] = {
    "dcm_gain": (0.0, 1.0, 2.0, 4.0, 8.0, 12.0, 16.0),
    "foot_damping": (300.0, 1000.0, 3000.0, 10000.0, 30000.0, 100000.0),
    "foot_time_constant": (0.05, 0.1, 0.2, 0.5, 1.0, 3.0),
    "com_admittance": (0.0, 0.5, 1.0, 2.0, 4.0, 8.0),
    "com_time_constant": (0.3, 1.0, 3.0, 10.0),
    "force_gain": (0.0, 1e-4, 3e-4, 1e-3, 2e-3, 4e-3),
    "force_time_constant": (0.1, 0.3, 1.0, 3.0, 10.0),
    "max_height_correction": (0.01, 0.02, 0.04),
    "cop_margin": (0.0, 0.02),
}
"""Values tried per gain (units as in :class:`residual_gait.envs.stabilizer.StabilizerGains`)."""


def score(plan_correction: str, gains: dict[str, float], seeds: range | None = None,
          options: dict[str, Any] | None = None) -> dict[str, float]:  # fmt: skip
    """Zero-residual walks of the stabilized nominal: pooled ZMP RMSE [cm], fall rate and foot tipping.

    The walks are random walks under way (``start="walking"``, one per seed) and, for every fifth seed, a random
    walk from rest after :data:`STANDING` seconds of quiet standing: gains that only work while walking, and
    oscillate standing still, count as falls there. ``seeds`` defaults to :data:`TUNING_SEEDS`; ``options``: env
    keywords on every walk (``residual_gait.training.evaluate.option_overrides``).
    """
    seeds = TUNING_SEEDS if seeds is None else seeds
    from residual_gait.training.metrics import summarize
    from residual_gait.training.policy import Policy
    from residual_gait.training.rollout import make_eval_env, run_episode

    kwargs = {"model": "proposed", "plan_correction": plan_correction, "stabilizer": "kajita",
              "stabilizer_gains": gains, **(options or {})}  # fmt: skip
    policy = Policy(stabilized_comparator(plan_correction), kwargs)
    walking = make_eval_env(policy, "random")
    standing = make_eval_env(policy, "random", overrides={"start": "rest", "rest_duration": STANDING})
    try:
        episodes = [run_episode(walking, policy, seed) for seed in seeds]
        episodes += [run_episode(standing, policy, seed) for seed in seeds[::5]]
    finally:
        walking.close()
        standing.close()
    summary = summarize(episodes)
    return {k: float(summary[k]) for k in ("zmp_rmse_cm", "fall_rate", "edge_fraction")}  # type: ignore[arg-type]


def standing_cop_errors(stabilizer: str, seconds: float = 3.0, settle: float = 2.0) -> np.ndarray:
    """Each loaded foot's CoP minus the plan's ZMP [m] over the last ``seconds - settle`` of quiet standing in the
    ``home`` pose, on the plain plan with its committed gains (with the feet side by side, the plan's ZMP is where
    each foot's CoP should sit).

    Raises:
        RuntimeError: the robot fell while standing.
    """
    from residual_gait.envs import step_kernels
    from residual_gait.envs.residual_gait import ResidualGaitEnv
    from residual_gait.envs.stabilizer import foot_reading

    env = ResidualGaitEnv(scenario=[(0.2, 0.7, 0.1)], start="rest", rest_duration=seconds + 0.5,
                          stabilizer=stabilizer, reset_noise_scale=0.0)  # fmt: skip
    env.reset(seed=0)
    soles = int(env._addresses[step_kernels.SOLES])
    errors = []
    for tick in range(int(seconds / env.control_dt)):
        _, _, terminated, _, info = env.step(np.zeros(6))
        if terminated:
            raise RuntimeError(f"the robot fell standing still ({info['termination_reason']})")
        if tick * env.control_dt < settle:
            continue
        for foot in range(2):
            force, cop = foot_reading(env.data.sensordata, soles, foot)
            if force > 50.0:
                errors.append(cop - info["zmp_desired"])
    return np.asarray(errors)


def standing_cop_rms_cm(stabilizer: str) -> float:
    """RMS of :func:`standing_cop_errors` [cm]."""
    return float(100.0 * np.sqrt(np.mean(standing_cop_errors(stabilizer) ** 2)))


def _key(result: dict[str, float]) -> tuple[float, float]:
    return result["fall_rate"], result["zmp_rmse_cm"]


def tune(plan_correction: str, start: StabilizerGains, rounds: int, workers: int,
         options: dict[str, Any] | None = None) -> dict[str, Any]:  # fmt: skip
    """Coordinate descent for one nominal (``options``: env keywords on every walk). Returns the chosen gains, the
    points tried, the last round's sweeps, and the start's and the chosen gains' scores."""
    search = coordinate_descent(partial(_score_tuning_walks, plan_correction, options), asdict(start), GRID, rounds,
                                workers, _key, plan_correction)  # fmt: skip
    chosen = StabilizerGains(**search["gains"])
    return {**search, "gains": asdict(chosen), "result": score(plan_correction, asdict(chosen), options=options),
            "start_result": score(plan_correction, asdict(start), options=options)}  # fmt: skip


def _score_tuning_walks(plan_correction: str, options: dict[str, Any] | None,
                        gains: dict[str, float]) -> dict[str, float]:  # fmt: skip
    return score(plan_correction, gains, TUNING_SEEDS, options)


def format_sweeps(results: dict[str, Any]) -> str:
    """The last round's sweep of each gain, per nominal: RMSE [cm] / fall rate at each value."""
    lines = []
    for correction, entry in results["nominals"].items():
        lines.append(f"plan_correction={correction}: chosen {entry['gains']}")
        lines.append(f"  result on the tuning walks: {entry['result']}")
        if "start_result" in entry:
            lines.append(f"  the committed gains there: {entry['start_result']}")
        for name, rows in entry["sweeps"].items():
            cells = ", ".join(f"{r['value']:g}: {r['zmp_rmse_cm']:.2f} cm / {r['fall_rate']:.0%}" for r in rows)
            lines.append(f"  {name:<20} {cells}")
    return "\n".join(lines)


def main(corrections: list[str] | None, rounds: int, workers: int, json_path: str | None, write: bool,
         servo_feedforward: bool | str = False, newton_correction: bool = False,
         gains_out: str | None = None, realism: str | None = None, sole: str | None = None) -> int:  # fmt: skip
    """The CLI: sweep, print, and optionally write the JSON, the committed gains file (``write``) and a gains file of
    its own (``gains_out``) (``servo_feedforward``, ``newton_correction``, ``sole``: those env options on every walk;
    ``realism``: the walks under that preset, drawn as in the policies' training,
    ``residual_gait.training.tuning.realism_tuning_options``; with any of them, not the committed file).

    Raises:
        ValueError: ``write`` with an env option or a realism preset, or an unknown preset.
    """
    from residual_gait.training.evaluate import option_overrides

    options = {**option_overrides(servo_feedforward=servo_feedforward, newton_correction=newton_correction,
                                  sole=sole),
               **realism_tuning_options(realism)}  # fmt: skip
    refuse_options_with_write(write, options, GAINS_FILE.name)
    settings = {"seeds": [TUNING_SEEDS.start, TUNING_SEEDS.stop - 1], "grid": GRID, "options": options}
    results = tune_nominals(corrections, rounds, lambda c, r: tune(c, committed_gains(c), r, workers, options),
                            settings)  # fmt: skip
    print(format_sweeps(results))
    if json_path:
        write_json(results, json_path)
    entries = {c: gains_document(StabilizerGains(**e["gains"]))["gains"] for c, e in results["nominals"].items()}
    if write:
        write_gains(GAINS_FILE, _HEADER, entries)
    if gains_out:
        write_gains(gains_out, options_header(_HEADER, options, "tune-stabilizer"), entries)
    return 0


_HEADER = """# Gains of the ZMP stabilizer (envs/stabilizer.py, stabilizer="kajita") per nominal plan, SI units.
# Tuned on random walks by `resgait tune-stabilizer --write` (README, "Model-based comparators").
"""
