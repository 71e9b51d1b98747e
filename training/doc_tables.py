"""Rewrite the result tables of the README and of the docs pages from the JSON files their commands write.

``python -m residual_gait.training.doc_tables`` replaces the text between ``<!-- name -->`` and ``<!-- /name -->``
in each file of :func:`tables`: the README's headline table, and the models, shipped-policy, comparators,
stabilizer-sweep, stepping-sweep, v1, seeds, envelope, capturability-bound and bench tables of ``docs/``. The prose
around them is written by hand from the same files. A repository tool: it reads ``training/results/``, which the
installed package does not ship.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

from residual_gait.training.bench import TARGETS
from residual_gait.training.comparators import BASELINE, BEST_NOMINAL, COMPARATORS
from residual_gait.training.envelope import TRACKING_RMSE_CM, push_ratio
from residual_gait.training.seeds import RANDOM_DR

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
DOCS = ROOT / "docs"
MODELS_JSON = ROOT / "training/results/models_physics/models_physics.json"
SHIPPED_JSON = ROOT / "training/pretrained/ppo_task_residual/eval.json"
SHIPPED_DR_JSON = ROOT / "training/pretrained/ppo_task_residual/eval_random_dr.json"
BENCH_JSON = ROOT / "training/results/bench.json"
COMPARATORS_JSON = ROOT / "training/results/comparators/paper.json"
COMPARATORS_DR_JSON = ROOT / "training/results/comparators/random_dr.json"
TUNE_JSON = ROOT / "training/results/stabilizer/tune.json"
V1_JSON = ROOT / "training/pretrained/ppo_residual_v1/eval.json"
V1_DR_JSON = ROOT / "training/pretrained/ppo_residual_v1/eval_random_dr.json"
V1_DR_BEFORE_FIX_JSON = ROOT / "training/pretrained/ppo_residual_v1/eval_random_dr_before_com_fix.json"
"""The same command's result before the CoM sensors' fix under domain randomisation (2026-12-17): the seeds
reports' random walks were measured then, and their seed runs are not kept, so the seeds tables compare them with it."""
SEEDS_JSON = ROOT / "training/results/v1_seeds/seeds.json"
V2_SEEDS_JSON = ROOT / "training/results/v2_seeds/seeds.json"
V3_SEEDS_JSON = ROOT / "training/results/v3_seeds/seeds.json"
V3_UNANCHORED_SEEDS_JSON = ROOT / "training/results/v3_unanchored/seeds.json"
V4_SEEDS_JSON = ROOT / "training/results/v4_seeds/seeds.json"
V5_SEEDS_JSON = ROOT / "training/results/v5_seeds/seeds.json"
ENVELOPE_JSON = ROOT / "training/results/envelope/envelope.json"
"""Every controller's envelope, with the stepping comparator's committed gains of 2026-12-24
(``refused_replan_fraction`` 0.25; the run before is :data:`ENVELOPE_BEFORE_REFUSED_JSON`)."""
ENVELOPE_V2_V5_JSON = ROOT / "training/results/envelope/envelope_v2_v5.json"
"""The v2-v5 policies' envelope rows of 2026-12-24, run after their pinned stepper gains were made whole: in
:data:`ENVELOPE_JSON`'s own run they walked on the comparator's refused-step retry, which their pins then left out
(kept there as a record; :func:`committed_envelope` takes these rows instead)."""
ENVELOPE_COMPARATORS_JSON = ROOT / "training/results/envelope/envelope_comparators.json"
"""The comparators' envelope on the stepping comparator's committed gains since 2026-12-24 (``backward_offset_share``
0.25): :func:`committed_envelope` takes its ``stepping`` row; its other rows must equal :data:`ENVELOPE_JSON`'s."""
ENVELOPE_V6_JSON = ROOT / "training/results/envelope/envelope_v6.json"
"""The v6 policy's envelope row (``resgait envelope --policy v6_residual=...``), run after the others'."""
PINNED_POLICY_ROWS = ("v2_residual", "v3_residual", "v4_residual", "v5_residual")
"""The envelope rows of the policies whose ids pin their stepper gains."""
ENVELOPE_BEFORE_REFUSED_JSON = ROOT / "training/results/envelope/envelope_before_refused.json"
"""Every controller's envelope on the fixed CoM sensors (2026-12-17; the run before is
``envelope_before_com_fix.json``), with the stepping comparator's gains before ``refused_replan_fraction``: the
experiments of 2026-12-17 to 2026-12-23 compare against it."""
V4_PUSHES_DIR = ROOT / "training/results/v4_pushes"
"""The experiment of v4's training on 4x the pushes (``training/configs/experiments/v4_pushes.yaml``, not shipped): its
seeds report, the median seed's envelope, held-out and realism runs."""
ENVELOPE_SEEDS_JSON = ROOT / "training/results/envelope_seeds/seeds.json"
STEPPING_DIR = ROOT / "training/results/stepping"
STEPPING_TUNE_JSON = STEPPING_DIR / "tune.json"
STEPPING_TUNE_FIXED_JSON = STEPPING_DIR / "tune_fixed_com.json"
PILOT_DIR = STEPPING_DIR / "pilot"
HELD_OUT_JSON = ROOT / "training/results/held_out/held_out.json"
HELD_OUT_V5_JSON = ROOT / "training/results/held_out/held_out_v5.json"
"""The held-out walks of the v5 policy (and the comparators), run after the others'."""
HELD_OUT_V6_JSON = ROOT / "training/results/held_out/held_out_v6.json"
"""The held-out walks of the v6 policy (and the comparators and v4), run after v5's."""
RANDOM_DR_FIXED_JSON = ROOT / "training/results/stepping/random_dr_fixed_com.json"
"""Every controller on 20 random walks with domain randomisation, on the fixed CoM sensors."""
FEEDFORWARD_DIR = ROOT / "training/results/servo_feedforward"
"""The comparators' (and v4's) paper, held-out and random + DR runs with ``--servo-feedforward``, and the envelope."""
REALISM_JSON = ROOT / "training/results/realism/realism.json"
TOUCHDOWN_DIR = ROOT / "training/results/touchdown"
"""``resgait realism`` and ``resgait evaluate`` (paper scenarios; 20 random walks, clean and under the preset) of the
comparators and v4, without and with ``--touchdown-adaptation``."""
TOUCHDOWN_ROWS = ("corrected+stabilized", "stepping", "v1_residual", "v4_residual")
TOUCHDOWN_EVALUATE_ROWS = ("corrected", "stabilized", "corrected+stabilized", "stepping", "residual")
NEWTON_DIR = ROOT / "training/results/newton_correction"
"""The envelope of the comparators and v4's weights with ``--servo-feedforward --newton-correction`` (the
feed-forward envelope of :data:`FEEDFORWARD_DIR` is the same run without the Newton passes), and the other runs of
``docs/comparators.md``'s "Solving the correction by Newton passes"."""
REPLICATE_JSON = ROOT / "training/results/replicate/replicate.json"
NEWTON_ROWS = ("corrected+stabilized", "stepping", "v4_residual")
NEWTON_EVALUATE_ROWS = ("corrected", "corrected+stabilized", "stepping", "residual")
RETUNED_EVALUATE_ROWS = ("corrected+stabilized", "stepping", "residual")
"""The rows that the re-tuned gains files change (the corrected plan alone has no stabilizer)."""
STANCE_HIP_DIR = ROOT / "training/results/stance_hip"
"""``docs/comparators.md``'s "The stance hip's hold of the torso": the stabilizer tuned under
``--servo-feedforward stance_hip --newton-correction``, the comparators and v4's weights with it and its gains file."""
TICK_MEAN_DIR = ROOT / "training/results/zmp_tick_mean"
"""``docs/physics.md``'s "The measured ZMP within a control step": the ``--zmp-tick-mean`` runs."""
CONTROL_RATE_DIR = ROOT / "training/results/control_rate"
"""``docs/physics.md``'s "The control rate": the ``--frame-skip 2`` (500 Hz) runs."""
COMPLIANT_SOLE_DIR = ROOT / "training/results/compliant_sole"
"""``docs/physics.md``'s "A compliant sole": the ``--sole compliant`` runs on the stance-hip base."""
V2_REALISM_DIR = ROOT / "training/results/v2_realism"
COMPARISON_JSON = ROOT / "training/results/algorithms/comparison.json"
MODELS = ("one_mass", "three_mass", "proposed")


def _load(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text())


def merged_rows(first: dict[str, Any], later: dict[str, Any], key: str, depth: int) -> dict[str, Any]:
    """``first`` with the rows of ``later[key]`` added: ``depth`` 1 for rows directly under ``key`` (an envelope's
    ``controllers``), 2 for rows under each of its entries (an evaluation's ``scenarios``). A row both have must be
    the same (:func:`same_result`): both runs walked it alike.

    Raises:
        ValueError: the runs' settings (every other top-level key) differ, a shared row differs, or ``later`` has an
            entry ``first`` has not.
    """
    for name in (set(first) | set(later)) - {key}:
        if not same_result(first.get(name), later.get(name)):
            raise ValueError(f"{name}: the two runs' settings differ")
    merged = json.loads(json.dumps(first))
    entries, later_entries = ({"": merged[key]}, {"": later[key]}) if depth == 1 else (merged[key], later[key])
    for entry, rows in later_entries.items():
        if entry not in entries:
            raise ValueError(f"{key}: {entry!r} is in the later run only")
        for name, row in rows.items():
            if name not in entries[entry]:
                entries[entry][name] = row
            elif not same_result(entries[entry][name], row):  # a shared row: the first run's stays
                raise ValueError(f"{key}: {entry!r}/{name!r} differs between the two runs")
    return merged


SAME_RTOL = 1e-6
""":func:`same_result`'s relative tolerance on numbers: runs on two machines differ in the last bits (measured: 1e-12
to 1e-10 of the held-out walks' RMSEs), a change of code or settings by far more."""


def same_result(a: Any, b: Any) -> bool:
    """Two JSON results are the same: equal structure and text, numbers within :data:`SAME_RTOL`."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_result(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same_result(x, y) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(a, b, rel_tol=SAME_RTOL, abs_tol=1e-12)
    return bool(a == b)


LATER_EVALUATION_OPTIONS: dict[str, Any] = {"servo_feedforward": False, "touchdown_adaptation": False,
                                           "newton_correction": False, "zmp_tick_mean": False, "frame_skip": None,
                                           "sole": None, "gain_files": {}}  # fmt: skip
"""The ``resgait evaluate`` options a result records since they were added, each at its off value."""


def with_later_options(result: dict[str, Any]) -> dict[str, Any]:
    """``result`` (an evaluation) with the options it predates recorded as off, as they were when it ran, so that
    it merges with a later run's (:func:`merged_rows`)."""
    return {**LATER_EVALUATION_OPTIONS, **result}


def _held_out() -> dict[str, Any]:
    merged = merged_rows(_load(HELD_OUT_JSON), _load(HELD_OUT_V5_JSON), "scenarios", 2)
    return merged_rows(with_later_options(merged), _load(HELD_OUT_V6_JSON), "scenarios", 2)


def committed_envelope(stepper_before_backward: bool = False) -> dict[str, Any]:
    """Every controller's committed envelope: :data:`ENVELOPE_JSON`'s comparators but the stepper, and v1, with the
    stepper's row of :data:`ENVELOPE_COMPARATORS_JSON`, the pinned policies' rows of :data:`ENVELOPE_V2_V5_JSON` and
    v6's of :data:`ENVELOPE_V6_JSON` (the runs' settings and shared rows must agree, :func:`merged_rows`).
    ``stepper_before_backward``: the stepper's row of :data:`ENVELOPE_JSON` instead, the gains before
    ``backward_offset_share`` 0.25, which the experiments of 2026-12-24 before it compared against."""
    first = _load(ENVELOPE_JSON)
    dropped = (*PINNED_POLICY_ROWS, *(() if stepper_before_backward else ("stepping",)))
    kept = {name: row for name, row in first["controllers"].items() if name not in dropped}
    comparators = {**first, "controllers": kept}
    if not stepper_before_backward:
        later = _load(ENVELOPE_COMPARATORS_JSON)
        if "stepping" not in later["controllers"]:
            raise ValueError(f"{ENVELOPE_COMPARATORS_JSON.name} has no stepping row")
        comparators = merged_rows(comparators, later, "controllers", 1)
    rows = comparators["controllers"]
    order = [*(name for name in first["controllers"] if name in rows), *(name for name in rows
                                                                         if name not in first["controllers"])]
    comparators["controllers"] = {name: rows[name] for name in order}  # the first run's row order
    pinned = merged_rows(comparators, _load(ENVELOPE_V2_V5_JSON), "controllers", 1)
    return merged_rows(pinned, _load(ENVELOPE_V6_JSON), "controllers", 1)


def v4_pushes_envelope() -> dict[str, Any]:
    """The stepping comparator's and v4's rows of the envelope it was measured against (before the refused-step
    retry) with the experiment's policy added (the two runs' settings and shared baseline row must agree,
    :func:`merged_rows`)."""
    committed = _load(ENVELOPE_BEFORE_REFUSED_JSON)
    kept = {name: committed["controllers"][name] for name in (BASELINE, "stepping", "v4_residual")}
    return merged_rows({**committed, "controllers": kept}, _load(V4_PUSHES_DIR / "envelope.json"), "controllers", 1)


def feedforward_held_out() -> dict[str, Any]:
    """The held-out walks on servo feed-forward: every comparator and v4's weights (trained without it) from one run,
    with v4 trained on it (the experiment's median seed) from another."""
    shared = _load(FEEDFORWARD_DIR / "held_out.json")
    trained = _load(FEEDFORWARD_DIR / "held_out_v4_servo_feedforward.json")
    scenarios = {}
    for scenario, rows in shared["scenarios"].items():
        kept = {name: row for name, row in rows.items() if name != "residual"}
        scenarios[scenario] = {**kept, "v4 (trained without)": rows["residual"],
                               "v4 trained on it": trained["scenarios"][scenario]["residual"]}  # fmt: skip
    return {**shared, "scenarios": scenarios}


RETUNED_BASE_DIR = ROOT / "training/results/retuned_base"
"""v4 trained on the fully re-tuned base (``training/configs/experiments/v4_retuned_both.yaml``, three seeds)."""
RETUNED_BASE_SEEDS = tuple(f"residual_rtb_seed{seed}" for seed in range(3))
"""The experiment's rows in ``resgait evaluate``'s results (run directories ``rtb_seed0..2``)."""
STANCE_HIP_SEEDS = tuple(f"residual_sh_seed{seed}" for seed in range(3))
"""The stance-hip experiment's rows in ``resgait evaluate``'s results (run directories ``sh_seed0..2``)."""


def base_envelope(shared: dict[str, Any], seeds: dict[str, Any]) -> dict[str, Any]:
    """The comparators' and v4's weights' rows of an envelope on a base (``shared``) with the rows of the seeds
    trained on it (``seeds``) added (the two runs' settings and shared baseline row must agree, :func:`merged_rows`)."""
    kept = {name: shared["controllers"][name] for name in (BASELINE, *NEWTON_ROWS)}
    return merged_rows({**shared, "controllers": kept}, seeds, "controllers", 1)


def held_out_with_seeds(shared: dict[str, Any], names: tuple[str, ...], seeds: dict[str, Any],
                        renamed: dict[str, str] | None = None) -> dict[str, Any]:  # fmt: skip
    """The held-out walks on a base: the rows ``names`` of one run (``shared``; ``renamed`` gives some a new name)
    and every row of the seeds' run (``seeds``) added (their settings and shared rows must agree,
    :func:`merged_rows`)."""
    renamed = renamed or {}
    kept = {scenario: {renamed.get(name, name): rows[name] for name in names}
            for scenario, rows in shared["scenarios"].items()}  # fmt: skip
    return merged_rows({**shared, "scenarios": kept}, seeds, "scenarios", 2)


def trained_base_tables(prefix: str, label: str, v1_seeds: dict[str, Any], report: dict[str, Any],
                        envelope: dict[str, Any], held_out: dict[str, Any], realism_study: tuple[dict, dict],
                        realism: tuple[dict, dict], seed_rows: tuple[str, ...]) -> dict[str, str]:  # fmt: skip
    """``docs/stepping.md``'s tables of v4 trained on a base (``label``), named ``{prefix}-...``: the seeds' report
    against v1's, the held-out walks and the envelope with the seeds' rows (:func:`held_out_with_seeds`,
    :func:`base_envelope`), the realism study before -> on the base, and 20 random walks clean -> under the preset
    (``seed_rows``: the seeds' rows there)."""
    return {
        f"{prefix}-seeds": seeds_comparison_table(v1_seeds, report, label, (RANDOM_DR,)),
        f"{prefix}-held-out": held_out_table(held_out),
        f"{prefix}-envelope": envelope_table(envelope),
        f"{prefix}-pushes": stepping_headline(envelope),
        f"{prefix}-realism-study": realism_change_table(*realism_study, TOUCHDOWN_ROWS),
        f"{prefix}-realism": before_after_table(
            *realism, ("corrected+stabilized", "stepping", "residual_ppo_residual_v4", *seed_rows)),
    }


def retuned_base_tables(v1_seeds: dict[str, Any], retuned_envelope: dict[str, Any]) -> dict[str, str]:
    """:func:`trained_base_tables` of v4 trained on the fully re-tuned base."""
    return trained_base_tables(
        "retuned-base", "v4 trained on the re-tuned base", v1_seeds, _load(RETUNED_BASE_DIR / "seeds.json"),
        base_envelope(retuned_envelope, _load(RETUNED_BASE_DIR / "envelope.json")),
        held_out_with_seeds(_load(NEWTON_DIR / "held_out_retuned_servo_feedforward.json"),
                            (BASELINE, "corrected+stabilized", "stepping"), _load(RETUNED_BASE_DIR / "held_out.json")),
        (_load(TOUCHDOWN_DIR / "realism.json"), _load(RETUNED_BASE_DIR / "realism_study.json")),
        (_load(RETUNED_BASE_DIR / "realism_clean.json"), _load(RETUNED_BASE_DIR / "realism_preset.json")),
        RETUNED_BASE_SEEDS)


def stance_hip_base_tables(v1_seeds: dict[str, Any]) -> dict[str, str]:
    """:func:`trained_base_tables` of v4 trained on the stance-hip base (v4's weights' row of its held-out run
    renamed as in the seeds' runs, ``residual_ppo_residual_v4``)."""
    return trained_base_tables(
        "stance-hip-base", "v4 trained on the stance-hip base", v1_seeds, _load(STANCE_HIP_DIR / "seeds.json"),
        base_envelope(_load(STANCE_HIP_DIR / "envelope.json"), _load(STANCE_HIP_DIR / "envelope_seeds.json")),
        held_out_with_seeds(_load(STANCE_HIP_DIR / "held_out.json"),
                            (BASELINE, "corrected+stabilized", "stepping", "residual"),
                            _load(STANCE_HIP_DIR / "held_out_seeds.json"), {"residual": "residual_ppo_residual_v4"}),
        (_load(RETUNED_BASE_DIR / "realism_study.json"), _load(STANCE_HIP_DIR / "realism_study.json")),
        (_load(STANCE_HIP_DIR / "realism_clean.json"), _load(STANCE_HIP_DIR / "realism_preset.json")),
        STANCE_HIP_SEEDS)


REFUSED_BASE_DIR = ROOT / "training/results/v4_refused"
"""v4 trained on the stepper with the refused-step retry (``training/configs/experiments/v4_refused.yaml``, three
seeds): the seeds' report, their envelope, and the held-out and random walks with the comparators and v4's weights."""


def selected_rows(result: dict[str, Any], names: tuple[str, ...]) -> dict[str, Any]:
    """A ``resgait evaluate`` result with only the rows ``names``, in that order."""
    return {**result, "scenarios": {scenario: {name: rows[name] for name in names}
                                    for scenario, rows in result["scenarios"].items()}}  # fmt: skip


def refused_base_tables(v1_seeds: dict[str, Any], envelope: dict[str, Any]) -> dict[str, str]:
    """``docs/stepping.md``'s tables of v4 trained on the stepper with the refused-step retry
    (:func:`stepper_experiment_tables`)."""
    return stepper_experiment_tables("refused-base", "v4 trained on the stepper with the retry", REFUSED_BASE_DIR,
                                     "rf_seed", v1_seeds, envelope)  # fmt: skip


TASK_GATE_DIR = ROOT / "training/results/v4_task_gate"
"""v4 on the refused-step stepper with the task residual's gate (``training/configs/experiments/v4_task_gate.yaml``,
three seeds, run directories ``tg_seed0..2``): the files of :data:`REFUSED_BASE_DIR`'s form."""


def task_gate_tables(v1_seeds: dict[str, Any], envelope: dict[str, Any]) -> dict[str, str]:
    """``docs/stepping.md``'s tables of v4 with the task residual's gate (:func:`stepper_experiment_tables`)."""
    return stepper_experiment_tables("task-gate", "v4 with the task gate", TASK_GATE_DIR, "tg_seed", v1_seeds,
                                     envelope)  # fmt: skip


BACKWARD_SHARE_DIR = ROOT / "training/results/v4_backward_share"
"""v4 with the task gate on the stepper with ``backward_offset_share`` 0.25, the committed gains since 2026-12-24
(``training/configs/experiments/v4_backward_share.yaml``, three seeds, run directories ``bs_seed0..2``): the files of
:data:`REFUSED_BASE_DIR`'s form."""


def backward_share_tables(v1_seeds: dict[str, Any], envelope: dict[str, Any]) -> dict[str, str]:
    """``docs/stepping.md``'s tables of v4 with the task gate on the backward share's stepper
    (:func:`stepper_experiment_tables`)."""
    return stepper_experiment_tables("backward-share", "v4 on the backward share", BACKWARD_SHARE_DIR, "bs_seed",
                                     v1_seeds, envelope)  # fmt: skip


def stepper_experiment_tables(prefix: str, label: str, directory: Path, run: str, v1_seeds: dict[str, Any],
                              envelope: dict[str, Any]) -> dict[str, str]:  # fmt: skip
    """The tables of a three-seed experiment on the stepper (run directories ``{run}0..2``, results in
    ``directory``): the seeds' report against v1's, the committed envelope's comparators and v4 with the seeds' rows
    (:func:`base_envelope`), the pushes per phase, the held-out walks, and 20 random walks clean -> under the
    preset. Markers ``{prefix}-seeds``, ``-envelope``, ``-pushes``, ``-push-phases``, ``-held-out``, ``-realism``."""
    seeds_envelope = base_envelope(envelope, _load(directory / "envelope_seeds.json"))
    runs = tuple(f"{run}{seed}" for seed in range(3))
    rows = ("corrected+stabilized", "stepping", "residual_ppo_residual_v4", *(f"residual_{r}" for r in runs))
    return {
        f"{prefix}-seeds": seeds_comparison_table(v1_seeds, _load(directory / "seeds.json"), label, (RANDOM_DR,)),
        f"{prefix}-envelope": envelope_table(seeds_envelope),
        f"{prefix}-pushes": stepping_headline(seeds_envelope),
        f"{prefix}-push-phases": push_phase_table(seeds_envelope, ("stepping", "v4_residual", *runs),
                                                  (50.0, 60.0, 70.0, 80.0, 90.0)),  # fmt: skip
        f"{prefix}-held-out": held_out_table(selected_rows(_load(directory / "held_out.json"), (BASELINE, *rows))),
        f"{prefix}-realism": before_after_table(_load(directory / "realism_clean.json"),
                                                _load(directory / "realism_preset.json"), rows),  # fmt: skip
    }


def task_gate_ablation_tables() -> dict[str, str]:
    """``docs/stepping.md``'s ablation of v4 and the task-gate median seed (``resgait envelope --ablate``): the
    pushes per phase, with the 90 % figures."""
    ablation = _load(TASK_GATE_DIR / "ablation.json")
    names = tuple(name for name in ablation["controllers"] if name != BASELINE)
    return {"task-gate-ablation": push_phase_table(ablation, names, (50.0, 60.0, 70.0, 80.0, 90.0))}


DCM_REWARD_DIR = ROOT / "training/results/v4_dcm_reward"
"""The one-seed pilot of v4 with the ``dcm`` reward term (``training/configs/experiments/v4_dcm_reward.yaml``, run
``dr_seed0``): ``resgait seeds`` beside the task-gate median seed, and its envelope on one speed cell."""


def dcm_reward_pilot_tables(v1_seeds: dict[str, Any]) -> dict[str, str]:
    """``docs/stepping.md``'s tables of the ``dcm`` reward pilot: the paper scenarios against v1's seeds, and the
    pushes per phase."""
    return {"dcm-reward-pilot-paper": runs_table(v1_seeds, _load(DCM_REWARD_DIR / "pilot_seeds.json")),
            "dcm-reward-pilot-pushes": push_phase_table(_load(DCM_REWARD_DIR / "pilot_envelope.json"), ("dr_seed0",),
                                                        (50.0, 60.0, 70.0, 80.0, 90.0))}  # fmt: skip


TIMING_PILOT_DIR = ROOT / "training/results/v6_timing_ungated"
"""The one-seed pilot of v6 with the touchdown residual acting behind the shut gate
(``training/configs/experiments/v6_timing_ungated.yaml``, run ``tu_seed0``): the held-out and paper walks beside v6,
and its envelope."""
FAST_WALKS_DIR = ROOT / "training/results/v6_fast_walks"
"""v6 trained on ``random-v2-fast`` walks (``training/configs/experiments/v6_fast_walks.yaml``, runs ``fw_seed0`` to
``fw_seed2``): the held-out and paper walks beside v6, and each seed's envelope."""


def rmse_speed_table(result: dict[str, Any], names: tuple[str, ...]) -> str:
    """Per scenario of a ``resgait evaluate`` result: each of ``names``' ZMP RMSE [cm], its double-support part, and
    its achieved over its commanded speed (falls, when any)."""
    lines = [f"| scenario | {' | '.join(names)} |", "|---" * (len(names) + 1) + "|"]
    for scenario, by_row in result["scenarios"].items():
        cells = [f"{r['zmp_rmse_cm']:.2f} (DS {r['zmp_rmse_ds_cm']:.2f}), {r['mean_speed'] / r['commanded_speed']:.2f}"
                 + (f", {r['fall_rate']:.0%} falls" if r["fall_rate"] else "")
                 for r in (by_row[name] for name in names)]  # fmt: skip
        lines.append(f"| {scenario} | {' | '.join(cells)} |")
    return "\n".join(lines)


def one_seed_pilot_tables(prefix: str, directory: Path, run: str) -> dict[str, str]:
    """``docs/stepping.md``'s tables of a one-seed pilot of v6 (``run``, evaluated as in ``directory``): the
    held-out and paper walks (RMSE, double support, speed) beside v6 (and the stepper on the held-out walks), and the
    pilot's pushes per phase, as ``{prefix}-held-out``, ``-paper`` and ``-pushes``."""
    pilot = ("residual_ppo_residual_v6", f"residual_{run}")
    return {f"{prefix}-held-out": rmse_speed_table(_load(directory / "held_out.json"), ("stepping", *pilot)),
            f"{prefix}-paper": rmse_speed_table(_load(directory / "paper.json"), pilot),
            f"{prefix}-pushes": push_phase_table(_load(directory / "envelope.json"), (run,),
                                                 (50.0, 60.0, 70.0, 80.0, 90.0))}  # fmt: skip


FAST_WALKS_SEEDS = ("fw_seed0", "fw_seed1", "fw_seed2")


def fast_walks_tables() -> dict[str, str]:
    """``docs/stepping.md``'s tables of v6 trained on ``random-v2-fast`` walks, three seeds
    (:data:`FAST_WALKS_DIR`: seed 0's runs beside v6, then seeds 1 and 2's, merged): the held-out walks and the
    envelope's summary beside v6's three seeds (:data:`BACKWARD_SHARE_DIR`'s ``bs_seed0``-``2``; ``bs_seed0`` is v6),
    and the paper walks beside the shipped v6."""
    d = FAST_WALKS_DIR
    runs = tuple(f"residual_{seed}" for seed in FAST_WALKS_SEEDS)
    v6_seeds = tuple(f"residual_bs_seed{k}" for k in range(3))  # v6's seeds: the backward-share experiment's
    held_out = merged_rows(_load(d / "held_out.json"), _load(d / "held_out_seeds12.json"), "scenarios", 2)
    held_out = merged_rows(held_out, _load(BACKWARD_SHARE_DIR / "held_out.json"), "scenarios", 2)
    paper = merged_rows(_load(d / "paper.json"), _load(d / "paper_seeds12.json"), "scenarios", 2)
    envelope = _load(BACKWARD_SHARE_DIR / "envelope_seeds.json")
    for seed in FAST_WALKS_SEEDS:
        envelope = merged_rows(envelope, _load(d / f"envelope_{seed}.json"), "controllers", 1)
    return {"fast-walks-held-out": rmse_speed_table(held_out, ("stepping", *v6_seeds, *runs)),
            "fast-walks-paper": rmse_speed_table(paper, ("residual_ppo_residual_v6", *runs)),
            "fast-walks-envelope": envelope_table(envelope)}


def runs_table(reference: dict[str, Any], report: dict[str, Any]) -> str:
    """Per scenario but :data:`RANDOM_DR`: the mean RMSE of the ``reference`` seeds (v1's ``resgait seeds`` report),
    each run of ``report`` and the first run's ratio to that mean."""
    runs = list(report["runs"])
    lines = [f"| scenario | v1 residual, {len(reference['runs'])} seeds, mean [cm] | "
             + " | ".join(f"{Path(r).name} [cm]" for r in runs) + f" | {Path(runs[0]).name} / v1 |",
             "|---|---|" + "---|" * (len(runs) + 1)]  # fmt: skip
    for scenario, ours in report["runs"][runs[0]]["scenarios"].items():
        if scenario == RANDOM_DR:  # v1's report has it from before the CoM sensors' fix: not comparable
            continue
        v1 = reference["aggregate"][scenario]["zmp_rmse_cm"]["mean"]
        cells = " | ".join(f"{report['runs'][r]['scenarios'][scenario]['zmp_rmse_cm']:.2f}" for r in runs)
        lines.append(f"| {scenario} | {v1:.2f} | {cells} | {ours['zmp_rmse_cm'] / v1:.3f} |")
    return "\n".join(lines)


def _rmse_cell(r: dict[str, float]) -> str:
    return f"{r['zmp_rmse_cm']:.1f} ({r['zmp_rmse_ss_cm']:.1f} / {r['zmp_rmse_ds_cm']:.1f})"


def _with_random_dr(paper: dict[str, Any], random_dr: dict[str, Any]) -> dict[str, Any]:
    """The paper scenarios' rows, then the random-walk, domain-randomised ones under :data:`RANDOM_DR`."""
    return {**paper["scenarios"], RANDOM_DR: random_dr["scenarios"]["random"]}


def models_table(results: dict[str, Any]) -> str:
    """One row per scenario: each model's RMSE (SS / DS), foot tipping and falls."""
    head = " | ".join(f"{m} RMSE (SS / DS)" for m in MODELS)
    lines = [
        f"| scenario | {head} | foot tipping (one / three / proposed) | falls (any model) |",
        "|---|---|---|---|---|---|",
    ]
    for scenario, by_model in results["scenarios"].items():
        rows = [by_model[f"baseline_{m}"] for m in MODELS]
        rmse = " | ".join(_rmse_cell(r) for r in rows)
        tipping = " / ".join(f"{r['edge_fraction']:.0%}" for r in rows)
        falls = max(r["fall_rate"] for r in rows)
        lines.append(f"| {scenario} | {rmse} | {tipping} | {'none' if falls == 0 else f'{falls:.0%}'} |")
    return "\n".join(lines)


def shipped_table(paper: dict[str, Any], random_dr: dict[str, Any]) -> str:
    """Baseline and residual rows per scenario, and the RMSE reductions."""
    lines = [
        "| scenario | policy | RMSE [cm] | SS | DS | max abs [cm] | foot tipping | falls | speed / commanded [m/s] "
        "| mean abs action |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    scenarios = _with_random_dr(paper, random_dr)
    reductions = []
    for scenario, by_policy in scenarios.items():
        for name, r in by_policy.items():
            rmse = f"{r['zmp_rmse_cm']:.2f} | {r['zmp_rmse_ss_cm']:.2f} | {r['zmp_rmse_ds_cm']:.2f}"
            lines.append(
                f"| {scenario} | {name} | {rmse} | {r['max_abs_zmp_err_cm']:.1f} | {r['edge_fraction']:.0%} "
                f"| {r['fall_rate']:.0%} | {r['mean_speed']:.2f} / {r['commanded_speed']:.2f} "
                f"| {r['mean_abs_action']:.3f} |"
            )
        base, residual = by_policy["baseline"]["zmp_rmse_cm"], by_policy["residual"]["zmp_rmse_cm"]
        reductions.append(f"{scenario} {1 - residual / base:.0%}")
    lines += ["", f"RMSE reduction against the zero residual: {', '.join(reductions)}."]
    return "\n".join(lines)


COMPARATOR_ROWS = (BASELINE, *COMPARATORS, "residual")
NOMINAL_ROWS = COMPARATOR_ROWS[:-1]
"""The zero-residual rows: the open loop and the comparators."""


def comparators_table(paper: dict[str, Any], random_dr: dict[str, Any]) -> str:
    """Every row of ``resgait evaluate --comparators`` per scenario, and each row's RMSE change against baseline."""
    lines = [
        "| scenario | row | RMSE [cm] | SS | DS | vs baseline | max abs [cm] | foot tipping | falls | speed [m/s] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    scenarios = _with_random_dr(paper, random_dr)
    for scenario, by_row in scenarios.items():
        base = by_row["baseline"]["zmp_rmse_cm"]
        for name in COMPARATOR_ROWS:
            r = by_row[name]
            change = f"{r['zmp_rmse_cm'] / base - 1:+.0%}" if name != "baseline" else ""
            lines.append(
                f"| {scenario} | {name} | {r['zmp_rmse_cm']:.2f} | {r['zmp_rmse_ss_cm']:.2f} | "
                f"{r['zmp_rmse_ds_cm']:.2f} | {change} | {r['max_abs_zmp_err_cm']:.1f} | {r['edge_fraction']:.0%} | "
                f"{r['fall_rate']:.0%} | {r['mean_speed']:.2f} |"
            )
    return "\n".join(lines)


def seeds_table(report: dict[str, Any], comparators: dict[str, dict[str, Any]]) -> str:
    """Per scenario: each seed's RMSE, mean, min-max, and the mean's cut against the best model-based comparator."""
    runs = list(report["runs"].values())
    seeds = " | ".join(f"seed {r['seed']}" for r in runs)
    lines = [f"| scenario | {seeds} | mean | min-max | best comparator | cut |", "|---" * (len(runs) + 5) + "|"]
    for scenario, entry in report["aggregate"].items():
        rmse = entry["zmp_rmse_cm"]
        rows = comparators[scenario]
        best = min(COMPARATORS, key=lambda n: rows[n]["zmp_rmse_cm"])
        best_rmse = rows[best]["zmp_rmse_cm"]
        cells = " | ".join(f"{v:.2f}" for v in rmse["per_seed"])
        lines.append(f"| {scenario} | {cells} | {rmse['mean']:.2f} | {rmse['min']:.2f}-{rmse['max']:.2f} | "
                     f"{best} {best_rmse:.2f} | {1 - rmse['mean'] / best_rmse:.0%} |")  # fmt: skip
    return "\n".join(lines)


def sweep_table(tune: dict[str, Any]) -> str:
    """The last round of the stabilizer's coordinate descent: RMSE [cm] (fall rate) per gain value, per nominal."""
    lines = []
    for correction, entry in tune["nominals"].items():
        chosen, result = entry["gains"], entry["result"]
        lines += [
            f"Nominal `plan_correction={correction}`: {result['zmp_rmse_cm']:.2f} cm, falls "
            f"{result['fall_rate']:.0%} on the tuning walks with the chosen gains (**bold**).",
            "",
            "| gain | values tried: RMSE [cm] (falls) |",
            "|---|---|",
        ]
        for name, rows in entry["sweeps"].items():
            cells = []
            for row in rows:
                cell = f"{row['value']:g}: {row['zmp_rmse_cm']:.2f}" + (
                    f" ({row['fall_rate']:.0%})" if row["fall_rate"] else ""
                )
                cells.append(f"**{cell}**" if row["value"] == chosen[name] else cell)
            lines.append(f"| {name} | {', '.join(cells)} |")
        lines.append("")
    return "\n".join(lines).rstrip()


BATCH_KEYS = ("batch_speedup", "batch_efficiency", "train_fps_batch_ratio")
"""The batched env's bench keys that the README shows."""


def bench_table(results: dict[str, Any], keys: tuple[str, ...] | None = None) -> str:
    """Every bench key (or those of ``keys``) with its target, if it has one."""
    lines = ["| key | value | target |", "|---|---|---|"]
    for key, value in results.items():
        if keys is not None and key not in keys:
            continue
        if isinstance(value, dict):
            lines += [f"| {key}.{sub} | {v:.0f} | |" for sub, v in value.items()]
            continue
        target = ""
        if key in TARGETS:
            op, bound = TARGETS[key]
            met = value >= bound if op == ">=" else value <= bound
            target = f"{op} {bound:g}: {'met' if met else '**missed**'}"
        shown = str(value) if isinstance(value, int) else f"{value:.0f}" if abs(value) >= 100 else f"{value:#.3g}"
        lines.append(f"| {key} | {shown} | {target} |")
    return "\n".join(lines)


def envelope_table(result: dict[str, Any]) -> str:
    """One row per controller: the speed figures, the falls at 1.0 m/s, the pushes survived and their ratio to the
    open-loop gait's and to the best comparator's."""
    controllers = result["controllers"]
    best = BEST_NOMINAL if BEST_NOMINAL in controllers else BASELINE
    bound = result["capture_bound_ns"]["bound"]
    lines = ["| controller | no falls below [m/s] | tracked below [m/s] | fastest cell without falls [m/s] | falls at "
             "1.0 m/s (0.5 m / 0.4 s, 0.6 m / 0.5 s) | push survived fwd / bwd [N s], 90 % (50 %) | vs open loop, 90 % "
             "(50 %) | vs " + best + f", 90 % (50 %) | fraction of the capturability bound ({bound['forward']:.0f} / "
             f"{bound['backward']:.0f} N s), fwd / bwd |", "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for name, c in controllers.items():
        cells = {(g["step_length"], g["single_support"]): g for g in c["speed_grid"]}
        at_one = " / ".join(
            "n/r" if not cells[key]["reachable"] else f"{cells[key]['fall_rate']:.0%}"
            for key in ((0.5, 0.4), (0.6, 0.5)) if key in cells
        )  # fmt: skip
        tracked = c["speed_tracked_below"]
        speeds = [f"{v:.2f}" if v is not None else "-"
                  for v in (c["speed_no_falls_below"], tracked, c["max_speed_no_falls"])]  # fmt: skip
        pushes, half = c["push_survived_ns"], c["push_half_survived_ns"]
        ratios = [_ratios(result, name, ref) if ref != name else "-" for ref in ("baseline", best)]
        fraction = " / ".join(f"{pushes[d] / bound[d]:.2f}" for d in ("forward", "backward"))
        lines.append(f"| {name} | {speeds[0]} | {speeds[1]} | {speeds[2]} | {at_one} | {pushes['forward']:g} / "
                     f"{pushes['backward']:g} ({half['forward']:g} / {half['backward']:g}) | {ratios[0]} | "
                     f"{ratios[1]} | {fraction} |")  # fmt: skip
    return "\n".join(lines)


STEPPING_IMPULSES = (60.0, 80.0, 100.0, 120.0)
"""The push sizes the stepping tables show [N s]."""


def solver_table(replicate: dict[str, Any]) -> str:
    """``resgait replicate``'s ``solvers``: per walk, the corrected plan's kinematic ZMP error by solver."""
    solvers = list(next(iter(replicate["solvers"].values())))
    lines = ["| walk | " + " | ".join(f"{s}: RMS / max [cm]" for s in solvers) + " |",
             "|---|" + "---|" * len(solvers)]  # fmt: skip
    for name, entry in replicate["solvers"].items():
        cells = [f"{math.sqrt(entry[s]['mse_cm2']):.2f} / {entry[s]['max_abs_err_cm']:.1f}" for s in solvers]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def speed_cells_table(without: dict[str, Any], with_: dict[str, Any], names: tuple[str, ...],
                      top_speed: float = 0.85) -> str:  # fmt: skip
    """Two envelopes on the same grid, the second with a change (an env option, gains files): per reachable speed
    cell up to ``top_speed`` [m/s], each controller's ZMP RMSE [cm] without -> with (falls in 10, when any), then
    ``speed_tracked_below``."""
    def grid(result: dict[str, Any], name: str) -> dict[tuple[float, float], dict]:
        return {(g["step_length"], g["single_support"]): g for g in result["controllers"][name]["speed_grid"]}

    def cell(g: dict) -> str:
        falls = round(g["fall_rate"] * without["settings"]["episodes"])
        return f"{g['zmp_rmse_cm']:.2f}" + (f" ({falls})" if falls else "")

    def below(result: dict[str, Any], name: str) -> str:
        value = result["controllers"][name]["speed_tracked_below"]
        return "none" if value is None else f"{value:.2f}"

    grids = {name: (grid(without, name), grid(with_, name)) for name in names}
    lines = ["| step [m] / T_ss [s] | speed [m/s] | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    cells = sorted((g for g in without["controllers"][names[0]]["speed_grid"]
                    if g["reachable"] and g["commanded_speed"] <= top_speed),
                   key=lambda g: (g["commanded_speed"], g["step_length"]))  # fmt: skip
    for g in cells:
        key = (g["step_length"], g["single_support"])
        parts = []
        for name in names:
            a, b = grids[name][0][key], grids[name][1][key]
            tracked = a["zmp_rmse_cm"] <= TRACKING_RMSE_CM, b["zmp_rmse_cm"] <= TRACKING_RMSE_CM
            parts.append(f"{cell(a)} -> " + (f"**{cell(b)}**" if tracked == (False, True) else cell(b)))
        lines.append(f"| {key[0]} / {key[1]} | {g['commanded_speed']:.2f} | " + " | ".join(parts) + " |")
    tracked = [f"{below(without, n)} -> {below(with_, n)}" for n in names]
    lines.append("| tracked below [m/s] | | " + " | ".join(tracked) + " |")
    return "\n".join(lines)


def tick_mean_table(result: dict[str, Any], names: tuple[str, ...], labels: tuple[str, ...] | None = None) -> str:
    """``resgait evaluate --zmp-tick-mean``: per scenario, each row of ``names`` (headed ``labels``) as its sampled
    ZMP RMSE / its tick-mean RMSE [cm], and the ratio."""
    labels = labels or names
    lines = ["| scenario | " + " | ".join(f"{label}: sampled / tick mean [cm]" for label in labels) + " |",
             "|---|" + "---|" * len(names)]  # fmt: skip
    for scenario, rows in result["scenarios"].items():
        cells = [f"{rows[n]['zmp_rmse_cm']:.2f} / {rows[n]['zmp_rmse_tick_mean_cm']:.2f} "
                 f"({rows[n]['zmp_rmse_tick_mean_cm'] / rows[n]['zmp_rmse_cm']:.2f})" for n in names]  # fmt: skip
        lines.append(f"| {scenario} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def tick_mean_speed_table(result: dict[str, Any], name: str, top_speed: float = 0.85) -> str:
    """``resgait envelope --zmp-tick-mean``: per reachable speed cell up to ``top_speed`` [m/s], controller
    ``name``'s sampled / tick-mean ZMP RMSE [cm] (bold where only the tick mean is within the tracking limit), then
    both ``speed_tracked_below`` figures."""
    controller = result["controllers"][name]
    lines = ["| step [m] / T_ss [s] | speed [m/s] | sampled [cm] | tick mean [cm] |", "|---|---|---|---|"]
    cells = sorted((g for g in controller["speed_grid"] if g["reachable"] and g["commanded_speed"] <= top_speed),
                   key=lambda g: (g["commanded_speed"], g["step_length"]))  # fmt: skip
    for g in cells:
        sampled, mean = g["zmp_rmse_cm"], g["zmp_rmse_tick_mean_cm"]
        only_mean = sampled > TRACKING_RMSE_CM >= mean
        lines.append(f"| {g['step_length']} / {g['single_support']} | {g['commanded_speed']:.2f} | {sampled:.2f} | "
                     + (f"**{mean:.2f}**" if only_mean else f"{mean:.2f}") + " |")  # fmt: skip
    below = [controller[k] for k in ("speed_tracked_below", "speed_tracked_below_tick_mean")]
    lines.append("| tracked below [m/s] | | " + " | ".join("none" if v is None else f"{v:.2f}" for v in below) + " |")
    return "\n".join(lines)


def _survival(cells: list[dict], impulse: float, direction: str, phase: str | None = None) -> float:
    """The survival rate of one impulse and direction, phases pooled (or one phase)."""
    chosen = [c for c in cells if c["impulse"] == impulse and c["direction"] == direction
              and (phase is None or c["phase"] == phase)]  # fmt: skip
    return sum(c["survival_rate"] * c["trials"] for c in chosen) / sum(c["trials"] for c in chosen)


def push_phase_table(result: dict[str, Any], names: tuple[str, ...], impulses: tuple[float, ...]) -> str:
    """Per controller of ``names`` and push direction: the 90 % figure [N s], then the pushes survived of those tried
    per impulse of ``impulses`` [N s] and push phase."""
    phases = list(result["settings"]["push_phases"])
    lines = ["| controller | direction | at 90 % [N s] | " + " | ".join(f"{i:g} N s: {', '.join(phases)}"
                                                                   for i in impulses) + " |",
             "|---|---|---|" + "---|" * len(impulses)]  # fmt: skip
    for name in names:
        c = result["controllers"][name]
        for direction in ("forward", "backward"):
            cells = {(x["impulse"], x["phase"]): x for x in c["push_grid"] if x["direction"] == direction}
            counts = [" / ".join(f"{cells[i, p]['survival_rate'] * cells[i, p]['trials']:.0f}" for p in phases)
                      for i in impulses]  # fmt: skip
            trials = cells[impulses[0], phases[0]]["trials"]
            lines.append(f"| {name} | {direction} | {c['push_survived_ns'][direction]:g} | "
                         + " | ".join(f"{n} of {trials}" for n in counts) + " |")  # fmt: skip
    return "\n".join(lines)


def stepping_headline(result: dict[str, Any]) -> str:
    """The stabilized nominal, the stepping comparator and the policies: pushes survived at 90 %, their fraction of
    the capturability bound, the survival rate of larger pushes (phases pooled, and mid single support alone), and
    the fastest speed below which nothing falls."""
    controllers = result["controllers"]
    bound = result["capture_bound_ns"]["bound"]
    names = [n for n in controllers if n not in (BASELINE, *COMPARATORS) or n in (BEST_NOMINAL, "stepping")]
    pushes = " / ".join(f"{i:g}" for i in STEPPING_IMPULSES) + " N s"
    lines = [f"| controller | push fwd / bwd at 90 % [N s] | fraction of the bound ({bound['forward']:.0f} / "
             f"{bound['backward']:.0f} N s) | forward survival at {pushes}, all phases | the same, mid single support "
             "| backward survival, all phases | no falls below [m/s] |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for name in names:
        c = controllers[name]
        grid, survived = c["push_grid"], c["push_survived_ns"]
        fraction = " / ".join(f"{survived[d] / bound[d]:.2f}" for d in ("forward", "backward"))
        rates = [" / ".join(f"{_survival(grid, i, d, phase):.0%}" for i in STEPPING_IMPULSES)
                 for d, phase in (("forward", None), ("forward", "mid-ss"), ("backward", None))]  # fmt: skip
        safe = "-" if c["speed_no_falls_below"] is None else f"{c['speed_no_falls_below']:.2f}"
        lines.append(f"| {name} | {survived['forward']:g} / {survived['backward']:g} | {fraction} | {rates[0]} | "
                     f"{rates[1]} | {rates[2]} | {safe} |")  # fmt: skip
    return "\n".join(lines)


def held_out_table(result: dict[str, Any]) -> str:
    """Per held-out scenario: every row's ZMP RMSE [cm] (falls, when any)."""
    scenarios = result["scenarios"]
    rows = [r for r in next(iter(scenarios.values())) if isinstance(next(iter(scenarios.values()))[r], dict)]
    lines = [f"| scenario | {' | '.join(rows)} |", "|---" * (len(rows) + 1) + "|"]
    for scenario, by_row in scenarios.items():
        cells = [f"{by_row[r]['zmp_rmse_cm']:.2f}" + (f" ({by_row[r]['fall_rate']:.0%} falls)"
                                                       if by_row[r]["fall_rate"] else "") for r in rows]  # fmt: skip
        lines.append(f"| {scenario} | {' | '.join(cells)} |")
    return "\n".join(lines)


def capture_bound_table(result: dict[str, Any]) -> str:
    """The capturability bound per direction and push phase: one step, any number of steps, and its inputs."""
    bounds = result["capture_bound_ns"]
    lines = ["| direction | phase | one step [N s] | any steps [N s] | DCM offset at the push [m] | CoP range [m] | "
             "first touchdown after [s] |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for direction, phases in bounds["per_phase"].items():
        for phase, b in phases.items():
            lines.append(f"| {direction} | {phase} | {b['one_step']:.0f} | {b['any_steps']:.0f} | "
                         f"{b['dcm_offset']:+.3f} | {b['cop_range']:.2f} | {b['first_step_time']:.2f} |")  # fmt: skip
    return "\n".join(lines)


def stepping_sweep_table(tune: dict[str, Any], bold_label: str = "the chosen gains",
                         start_label: str = "the committed gains") -> str:  # fmt: skip
    """The last round of the stepper's coordinate descent: falls pushed / unpushed and the unpushed RMSE [cm] per
    gain value, per nominal; ``bold_label`` names the bold point (the sweep's best), ``start_label`` the gains the
    sweep started from (``start_result``, recorded with env options)."""
    lines = []
    for correction, entry in tune["nominals"].items():
        chosen, result = entry["gains"], entry["result"]
        lines += [
            f"Nominal `plan_correction={correction}`: falls {result['fall_rate_pushed']:.0%} pushed and "
            f"{result['fall_rate_unpushed']:.0%} unpushed, {result['zmp_rmse_cm_unpushed']:.2f} cm unpushed, on the "
            f"tuning walks with {bold_label} (**bold**)" + (
                f"; {start_label} {entry['start_result']['fall_rate_pushed']:.0%} and "
                f"{entry['start_result']['fall_rate_unpushed']:.0%} there" if "start_result" in entry else "") + (
                f"; without the stepper {entry['reference']['fall_rate_pushed']:.0%} and "
                f"{entry['reference']['fall_rate_unpushed']:.0%}, {entry['reference']['zmp_rmse_cm_unpushed']:.2f} cm."
                if "reference" in entry else "."
            ),
            "",
            "| gain | values tried: falls pushed / unpushed, RMSE unpushed [cm] |",
            "|---|---|",
        ]
        for name, rows in entry["sweeps"].items():
            cells = [f"{r['value']:g}: {r['fall_rate_pushed']:.0%} / {r['fall_rate_unpushed']:.0%}, "
                     f"{r['zmp_rmse_cm_unpushed']:.2f}" for r in rows]  # fmt: skip
            cells = [f"**{c}**" if r["value"] == chosen[name] else c for c, r in zip(cells, rows)]
            lines.append(f"| {name} | {', '.join(cells)} |")
        lines.append("")
    return "\n".join(lines).rstrip()


def seeds_comparison_table(reference: dict[str, Any], candidate: dict[str, Any],
                           label: str = "envelope residual", skip: tuple[str, ...] = ()) -> str:  # fmt: skip
    """Per scenario but those in ``skip``: the mean and min-max RMSE over seeds of two ``resgait seeds`` reports, and
    their ratio."""
    lines = [f"| scenario | v1 residual, {len(reference['runs'])} seeds [cm] | {label}, {len(candidate['runs'])} seeds "
             "[cm] | ratio of means |", "|---|---|---|---|"]  # fmt: skip
    for scenario, ours in candidate["aggregate"].items():
        if scenario in skip:
            continue
        a, b = reference["aggregate"][scenario]["zmp_rmse_cm"], ours["zmp_rmse_cm"]
        lines.append(f"| {scenario} | {a['mean']:.2f} ({a['min']:.2f}-{a['max']:.2f}) | {b['mean']:.2f} "
                     f"({b['min']:.2f}-{b['max']:.2f}) | {b['mean'] / a['mean']:.3f} |")  # fmt: skip
    return "\n".join(lines)


TARGET_COLUMNS = (("v6 residual", "v6_residual", "residual_ppo_residual_v6"),
                  ("v5 residual", "v5_residual", "residual_ppo_residual_v5"),
                  ("v4 residual", "v4_residual", "residual_ppo_residual_v4"),
                  ("v3 residual", "v3_residual", "residual_ppo_residual_v3"),
                  ("v2 residual", "v2_residual", "residual_ppo_residual_v2"),
                  ("v1 residual", "v1_residual", "residual_ppo_residual_v1"), ("stepping", "stepping", "stepping"))
"""The stepping targets table's columns: (header, the envelope's name, ``resgait evaluate``'s name)."""


def before_after_table(without: dict[str, Any], with_: dict[str, Any], rows: tuple[str, ...]) -> str:
    """Per scenario of ``with_``: each row's ZMP RMSE [cm] without and with an env option (two ``resgait evaluate``
    results on the same walks, the second with, say, ``--servo-feedforward``), the change, and the falls if any."""
    lines = [f"| scenario | {' | '.join(rows)} |", "|---" * (len(rows) + 1) + "|"]
    for scenario, by_row in with_["scenarios"].items():
        cells = []
        for row in rows:
            old, new = without["scenarios"][scenario][row], by_row[row]
            fell = old["fall_rate"] or new["fall_rate"]
            falls = f", falls {old['fall_rate']:.0%} -> {new['fall_rate']:.0%}" if fell else ""
            cells.append(f"{old['zmp_rmse_cm']:.2f} -> {new['zmp_rmse_cm']:.2f} "
                         f"({new['zmp_rmse_cm'] / old['zmp_rmse_cm'] - 1:+.0%}{falls})")  # fmt: skip
        lines.append(f"| {scenario} | {' | '.join(cells)} |")
    return "\n".join(lines)


def realism_change_table(without: dict[str, Any], with_: dict[str, Any], names: tuple[str, ...]) -> str:
    """Two ``resgait realism`` results on the same walks, the second with an env option (``--touchdown-adaptation``):
    per setting, each of ``names``' RMSE [cm] (fall rate) without -> with it."""
    from residual_gait.training.realism_study import level_text

    lines = [f"| perturbation | level | {' | '.join(names)} |", "|---|---|" + "---|" * len(names)]
    for index, row in enumerate(with_["controllers"][names[0]]):
        cells = []
        for name in names:
            old, new = without["controllers"][name][index], with_["controllers"][name][index]
            assert (old["axis"], old["level"]) == (row["axis"], row["level"]), "the two studies' settings differ"
            falls = f" ({old['fall_rate']:.0%} -> {new['fall_rate']:.0%} falls)" if old["fall_rate"] or new[
                "fall_rate"] else ""
            cells.append(f"{old['zmp_rmse_cm']:.1f} -> {new['zmp_rmse_cm']:.1f}{falls}")
        lines.append(f"| {row['axis']} | {level_text(row, with_['settings'])} | {' | '.join(cells)} |")
    return "\n".join(lines)


def _held_out_cut(held_out: dict[str, Any], name: str, nominal: str) -> str:
    """The smallest RMSE cut of ``name`` against its zero-residual ``nominal`` over the held-out walks, and falls."""
    scenarios = held_out["scenarios"].values()
    cut = min(1.0 - rows[name]["zmp_rmse_cm"] / rows[nominal]["zmp_rmse_cm"] for rows in scenarios)
    falls = max(rows[name]["fall_rate"] for rows in scenarios)
    return f"{cut:.0%}" + (f", falls up to {falls:.0%}" if falls else ", no falls")


def _realism_cell(clean: dict[str, Any], preset: dict[str, Any], name: str, scenario: str) -> str:
    """Falls under the preset, and the preset's RMSE over the clean one."""
    a, b = clean["scenarios"][scenario][name], preset["scenarios"][scenario][name]
    return f"{b['fall_rate']:.0%} falls, {b['zmp_rmse_cm'] / a['zmp_rmse_cm']:.2f}x clean"


def _paper_cell(seeds: dict[str, Any], v1_seeds: dict[str, Any]) -> str:
    """Per paper scenario, the seeds' mean RMSE over v1's: the range, and the falls."""
    paper = [seeds["aggregate"][s]["zmp_rmse_cm"]["mean"] / v1_seeds["aggregate"][s]["zmp_rmse_cm"]["mean"]
             for s in seeds["aggregate"] if s != RANDOM_DR]  # fmt: skip
    falls = max(seeds["aggregate"][s]["fall_rate"]["max"] for s in seeds["aggregate"])
    return f"{min(paper):.2f}-{max(paper):.2f}, " + ("no falls" if not falls else f"falls up to {falls:.0%}")


PRESET_V6_JSON = V2_REALISM_DIR / "preset_v6.json"
"""The comparators and the v6 policy on :data:`V2_REALISM_DIR`'s 20 preset walks, on the stepper's committed gains
since 2026-12-24 (``backward_offset_share`` 0.25; ``preset.json``'s stepper row is from before)."""


def targets_realism() -> tuple[dict[str, Any], dict[str, Any]]:
    """The targets table's realism runs: :data:`V2_REALISM_DIR`'s clean walks, and its preset walks with the
    stepper's and v6's rows from :data:`PRESET_V6_JSON` (the runs' settings and other shared rows must agree)."""
    preset = _load(V2_REALISM_DIR / "preset.json")
    without_stepper = {scenario: {name: row for name, row in rows.items() if name != "stepping"}
                       for scenario, rows in preset["scenarios"].items()}  # fmt: skip
    merged = merged_rows({**preset, "scenarios": without_stepper}, _load(PRESET_V6_JSON), "scenarios", 2)
    return _load(V2_REALISM_DIR / "clean.json"), merged


def stepping_targets_table(envelope: dict[str, Any], held_out: dict[str, Any], v1_seeds: dict[str, Any],
                           seeds: dict[str, dict[str, Any]], realism_clean: dict[str, Any],
                           realism_preset: dict[str, Any]) -> str:  # fmt: skip
    """Issue 21's targets for the stepping policies (``seeds``: their ``resgait seeds`` reports by header), with
    the v1 residual and the stepping comparator beside them."""
    controllers, bound = envelope["controllers"], envelope["capture_bound_ns"]["bound"]
    scenario = next(iter(realism_preset["scenarios"]))
    walks = realism_preset["scenarios"][scenario]["stepping"]["episodes"]
    columns = []
    for header, name, evaluated in TARGET_COLUMNS:
        c = controllers[name]
        survived, tracked = c["push_survived_ns"], c["speed_tracked_below"]
        nominal = BEST_NOMINAL if header == "v1 residual" else "stepping"
        columns.append([
            f"{survived['forward']:g} / {survived['backward']:g}",
            " / ".join(f"{survived[d] / bound[d]:.2f}" for d in ("forward", "backward")),
            _held_out_cut(held_out, evaluated, nominal) if header != "stepping" else "-",
            "-" if tracked is None else f"{tracked:.2f}",
            _realism_cell(realism_clean, realism_preset, evaluated, scenario),
            "1" if header == "v1 residual" else _paper_cell(seeds[header], v1_seeds) if header in seeds else "-",
        ])  # fmt: skip
    targets = ["push survived at 90 %, phases pooled, fwd / bwd [N s]", "the same as a fraction of the bound "
               f"({bound['forward']:.0f} / {bound['backward']:.0f} N s)", "held-out walks: the smallest cut against "
               "the zero-residual nominal", "speed_tracked_below [m/s]",
               f"realism preset, {walks} `{scenario}` walks",
               "paper scenarios: RMSE over v1's, per scenario (3 seeds' means)"]  # fmt: skip
    goals = [">= 80 / 70", "0.7", ">= 25 % on every walk, no falls", ">= 0.8", "no falls, <= 1.3x clean",
             "<= 1.10, no falls"]  # fmt: skip
    lines = ["| target | goal | " + " | ".join(h for h, _, _ in TARGET_COLUMNS) + " |",
             "|---|---|" + "---|" * len(TARGET_COLUMNS)]  # fmt: skip
    for i, (target, goal) in enumerate(zip(targets, goals)):
        lines.append(f"| {target} | {goal} | " + " | ".join(col[i] for col in columns) + " |")
    return "\n".join(lines)


def pilot_table(pushed: dict[str, Any], unpushed: dict[str, Any]) -> str:
    """The v2 pilot: ZMP RMSE [cm] and falls of each row on pushed and unpushed ``random-v2`` walks."""
    (scenario, rows), = pushed["scenarios"].items()
    clean = unpushed["scenarios"][scenario]
    lines = ["| row | pushed: RMSE [cm] | pushed: falls | unpushed: RMSE [cm] | unpushed: falls |",
             "|---|---|---|---|---|"]  # fmt: skip
    for name, r in rows.items():
        c = clean.get(name)
        after = f"{c['zmp_rmse_cm']:.2f} | {c['fall_rate']:.0%}" if c else "- | -"
        lines.append(f"| {name} | {r['zmp_rmse_cm']:.2f} | {r['fall_rate']:.0%} | {after} |")
    return "\n".join(lines)


def _ratios(result: dict[str, Any], name: str, reference: str) -> str:
    """``name``'s pushes survived over ``reference``'s: at 90 %, then (at 50 %)."""
    at_90, at_50 = (push_ratio(result, name, reference, key) for key in ("push_survived_ns", "push_half_survived_ns"))
    return f"{_ratio_text(at_90)} ({_ratio_text(at_50)})"


def _ratio_text(ratio: float) -> str:
    return "inf" if ratio == float("inf") else f"{ratio:.2f}"


def headline_table(report: dict[str, Any], comparators: dict[str, dict[str, Any]]) -> str:
    """Per scenario: the RMSE of the open-loop baseline, of each model-based comparator and of the v1 residual over
    its seeds (mean, min-max). On the domain-randomised random walks, whose seeds were walked before the CoM sensors'
    fix, the v1 cell is the shipped seed's, walked with the comparators."""
    names = [name for name in COMPARATOR_ROWS if name != "residual"]
    lines = [f"| scenario | {' | '.join(names)} | v1 residual, {len(report['runs'])} seeds |",
             "|---" * (len(names) + 2) + "|"]  # fmt: skip
    for scenario, entry in report["aggregate"].items():
        rmse, rows = entry["zmp_rmse_cm"], comparators[scenario]
        cells = " | ".join(f"{rows[name]['zmp_rmse_cm']:.2f}" for name in names)
        if scenario == RANDOM_DR:
            v1 = f"**{rows['residual']['zmp_rmse_cm']:.2f}** (the shipped seed)"
        else:
            v1 = f"**{rmse['mean']:.2f}** ({rmse['min']:.2f}-{rmse['max']:.2f})"
        lines.append(f"| {scenario} | {cells} | {v1} |")
    return "\n".join(lines)


def realism_keywords_table() -> str:
    """Every realism keyword with its unit, valid range, meaning and the default preset's value."""
    from residual_gait.envs.realism import PRESETS, REALISM_PARAMETERS

    preset = PRESETS["default"].as_dict()
    lines = ["| keyword | unit | valid range | meaning | `default` preset |", "|---|---|---|---|---|"]
    for name, (low, high, unit, meaning) in REALISM_PARAMETERS.items():
        lines.append(f"| `{name}` | {unit} | [{low:g}, {high:g}] | {meaning} | {preset[name]:g} |")
    return "\n".join(lines)


def realism_table(result: dict[str, Any]) -> str:
    """``resgait realism``'s table: RMSE [cm] (fall rate) per setting and controller."""
    from residual_gait.training.realism_study import format_table

    return format_table(result)


def realism_headline(result: dict[str, Any]) -> str:
    """The clean and preset rows of ``resgait realism``'s table (the README's)."""
    table = realism_table(result).splitlines()
    return "\n".join(table[:2] + [line for line in table[2:] if line.startswith(("| clean", "| preset"))])


def comparison_table(result: dict[str, Any]) -> str:
    """``resgait compare-sweeps``'s table."""
    from residual_gait.training.compare_sweeps import format_table

    return format_table(result)


def replace_section(text: str, name: str, body: str) -> str:
    """``text`` with the part between ``<!-- name -->`` and ``<!-- /name -->`` replaced by ``body``."""
    pattern = re.compile(rf"(<!-- {re.escape(name)} -->\n).*?(<!-- /{re.escape(name)} -->)", re.DOTALL)
    if not pattern.search(text):
        raise ValueError(f"no <!-- {name} --> section")
    return pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)


def tables() -> dict[Path, dict[str, str]]:
    """Each file's tables: {file: {section name: rendered table}}."""
    v1, v1_dr = _load(V1_JSON), _load(V1_DR_JSON)
    v1_rows, seeds = _with_random_dr(v1, v1_dr), _load(SEEDS_JSON)
    envelope, held_out = committed_envelope(), _held_out()
    envelope_before_backward = committed_envelope(stepper_before_backward=True)
    feedforward_envelope = _load(FEEDFORWARD_DIR / "envelope.json")
    retuned_envelope = _load(NEWTON_DIR / "envelope_retuned_servo_feedforward.json")
    targets = stepping_targets_table(envelope, held_out, seeds,
                                     {"v6 residual": _load(BACKWARD_SHARE_DIR / "seeds.json"),
                                      "v5 residual": _load(V5_SEEDS_JSON), "v4 residual": _load(V4_SEEDS_JSON),
                                      "v3 residual": _load(V3_SEEDS_JSON), "v2 residual": _load(V2_SEEDS_JSON)},
                                     *targets_realism())
    return {
        README: {"headline-table": headline_table(seeds, v1_rows),
                 "algorithms-table": comparison_table(_load(COMPARISON_JSON)),
                 "bench-batch-table": bench_table(_load(BENCH_JSON), BATCH_KEYS),
                 "realism-headline": realism_headline(_load(REALISM_JSON)),
                 "stepping-headline": stepping_headline(envelope),
                 "stepping-targets-table": targets},  # fmt: skip
        DOCS / "physics.md": {
            "models-table": models_table(_load(MODELS_JSON)),
            "feedforward-paper": before_after_table(_load(COMPARATORS_JSON), _load(FEEDFORWARD_DIR / "paper.json"),
                                                   NOMINAL_ROWS),
            "feedforward-held-out": before_after_table(held_out, _load(FEEDFORWARD_DIR / "held_out.json"),
                                                      NOMINAL_ROWS),
            "feedforward-random-dr": before_after_table(_load(RANDOM_DR_FIXED_JSON),
                                                       _load(FEEDFORWARD_DIR / "random_dr.json"), NOMINAL_ROWS),
            "tick-mean-committed": tick_mean_table(_load(TICK_MEAN_DIR / "paper_committed.json"),
                                                   ("stabilized", "corrected+stabilized", "residual_ppo_residual_v1",
                                                    "residual_ppo_residual_v4"),
                                                   ("stabilized", "corrected+stabilized", "v1 residual",
                                                    "v4 residual")),
            "tick-mean-stance-hip": tick_mean_table(_load(TICK_MEAN_DIR / "stance_hip.json"),
                                                    ("corrected+stabilized", "residual_ppo_residual_v4",
                                                     "residual_v4scratch_seed0"),
                                                    ("corrected+stabilized", "v4's weights", "v4 from scratch")),
            "tick-mean-speed": tick_mean_speed_table(_load(TICK_MEAN_DIR / "envelope_stance_hip.json"),
                                                     "corrected+stabilized"),
            "rate-speed-cells": speed_cells_table(_load(STANCE_HIP_DIR / "envelope.json"),
                                                  _load(CONTROL_RATE_DIR / "envelope_500hz.json"),
                                                  ("corrected+stabilized", "stepping")),
            **{f"rate-pushes-{rate}": push_phase_table(_load(path), ("corrected+stabilized", "stepping"),
                                                       (50.0, 60.0, 70.0, 80.0))
               for rate, path in (("100hz", STANCE_HIP_DIR / "envelope.json"),
                                  ("500hz", CONTROL_RATE_DIR / "envelope_pushes_500hz.json"))},
            "rate-walks": before_after_table(_load(TICK_MEAN_DIR / "stance_hip.json"),
                                             _load(CONTROL_RATE_DIR / "paper_held_out_500hz.json"),
                                             ("corrected", "stabilized", "corrected+stabilized")),
            "compliant-stabilizer-sweep": sweep_table(_load(COMPLIANT_SOLE_DIR / "tune_stabilizer.json")),
            "compliant-walks": before_after_table(_load(TICK_MEAN_DIR / "stance_hip.json"),
                                                  _load(COMPLIANT_SOLE_DIR / "paper_held_out.json"),
                                                  ("corrected", "corrected+stabilized", "stepping")),
            "compliant-tick-mean": tick_mean_table(_load(COMPLIANT_SOLE_DIR / "paper_held_out.json"),
                                                   ("corrected+stabilized", "stepping")),
            "compliant-pushes": push_phase_table(_load(COMPLIANT_SOLE_DIR / "envelope_pushes.json"),
                                                 ("corrected+stabilized", "stepping"), (50.0, 60.0, 70.0, 80.0)),
            "compliant-speed-cells": speed_cells_table(_load(STANCE_HIP_DIR / "envelope.json"),
                                                       _load(COMPLIANT_SOLE_DIR / "envelope_speed.json"),
                                                       ("corrected+stabilized", "stepping")),
        },
        DOCS / "policies.md": {
            "v1-table": comparators_table(v1, v1_dr),
            "seeds-table": seeds_table(seeds, _with_random_dr(v1, _load(V1_DR_BEFORE_FIX_JSON))),
            "shipped-table": shipped_table(_load(SHIPPED_JSON), _load(SHIPPED_DR_JSON)),
            "v2-seeds-table": seeds_comparison_table(seeds, _load(V2_SEEDS_JSON), "v2 residual"),
            "v3-seeds-table": seeds_comparison_table(seeds, _load(V3_SEEDS_JSON), "v3 residual"),
            "v3-unanchored-seeds-table": seeds_comparison_table(seeds, _load(V3_UNANCHORED_SEEDS_JSON),
                                                                "first v3 (unanchored)"),  # fmt: skip
            "v4-seeds-table": seeds_comparison_table(seeds, _load(V4_SEEDS_JSON), "v4 residual"),
            "v5-seeds-table": seeds_comparison_table(seeds, _load(V5_SEEDS_JSON), "v5 residual"),
            "v6-seeds-table": seeds_comparison_table(seeds, _load(BACKWARD_SHARE_DIR / "seeds.json"), "v6 residual",
                                                     (RANDOM_DR,)),  # walked after the CoM sensors' fix, v1's before
        },
        DOCS / "comparators.md": {
            "comparators-table": comparators_table(_load(COMPARATORS_JSON), _load(COMPARATORS_DR_JSON)),
            "stabilizer-sweep": sweep_table(_load(TUNE_JSON)),
            "solver-table": solver_table(_load(REPLICATE_JSON)),
            "newton-speed-cells": speed_cells_table(feedforward_envelope,
                                                    _load(NEWTON_DIR / "envelope_servo_feedforward.json"),
                                                    ("corrected", *NEWTON_ROWS)),
            "newton-pushes": stepping_headline(_load(NEWTON_DIR / "envelope_servo_feedforward.json")),
            "newton-speed-cells-plain": speed_cells_table(_load(ENVELOPE_BEFORE_REFUSED_JSON),
                                                          _load(NEWTON_DIR / "envelope.json"),
                                                          ("corrected", *NEWTON_ROWS)),
            "newton-pushes-plain": stepping_headline(_load(NEWTON_DIR / "envelope.json")),
            "retuned-stepping-sweep": stepping_sweep_table(_load(NEWTON_DIR / "tune_stepping_options.json")),
            "retuned-speed-cells": speed_cells_table(_load(NEWTON_DIR / "envelope_servo_feedforward.json"),
                                                     retuned_envelope, NEWTON_ROWS),  # fmt: skip
            "retuned-pushes": stepping_headline(retuned_envelope),
            "retuned-pushes-30": push_phase_table(_load(RETUNED_BASE_DIR / "pushes_30_trials.json"), NEWTON_ROWS,
                                                  (60.0, 70.0, 80.0)),
            **{f"retuned-{run.replace('_', '-')}": before_after_table(
                _load(NEWTON_DIR / f"{run}_servo_feedforward.json"),
                _load(NEWTON_DIR / f"{run}_retuned_servo_feedforward.json"), RETUNED_EVALUATE_ROWS)
               for run in ("paper", "held_out", "random_dr")},
            "stance-hip-stabilizer-sweep": sweep_table(_load(STANCE_HIP_DIR / "tune_stabilizer.json")),
            "stance-hip-speed-cells": speed_cells_table(retuned_envelope, _load(STANCE_HIP_DIR / "envelope.json"),
                                                        NEWTON_ROWS),  # fmt: skip
            "stance-hip-pushes": stepping_headline(_load(STANCE_HIP_DIR / "envelope.json")),
            **{f"stance-hip-{run.replace('_', '-')}": before_after_table(
                _load(NEWTON_DIR / f"{run}_retuned_servo_feedforward.json"), _load(STANCE_HIP_DIR / f"{run}.json"),
                NEWTON_EVALUATE_ROWS) for run in ("paper", "held_out", "random_dr")},
            **{f"newton-{run.replace('_', '-')}": before_after_table(
                _load(FEEDFORWARD_DIR / f"{run}.json"), _load(NEWTON_DIR / f"{run}_servo_feedforward.json"),
                NEWTON_EVALUATE_ROWS) for run in ("paper", "held_out", "random_dr")},
        },
        DOCS / "envelope.md": {
            "envelope-table": envelope_table(envelope),
            "capture-bound-table": capture_bound_table(envelope),
            "envelope-seeds-table": seeds_comparison_table(seeds, _load(ENVELOPE_SEEDS_JSON)),
        },
        DOCS / "performance.md": {"bench-table": bench_table(_load(BENCH_JSON))},
        DOCS / "stepping.md": {"stepping-sweep": stepping_sweep_table(_load(STEPPING_TUNE_JSON)),
                               "stepping-sweep-fixed-com": stepping_sweep_table(
                                   _load(STEPPING_TUNE_FIXED_JSON), "the sweep's best point, not committed"),
                               "stepping-results": stepping_headline(envelope),
                               "held-out-table": held_out_table(held_out),
                               "v4-pushes-envelope": stepping_headline(v4_pushes_envelope()),
                               "v4-pushes-seeds": seeds_comparison_table(seeds, _load(V4_PUSHES_DIR / "seeds.json"),
                                                                         "v4 on 4x the pushes", (RANDOM_DR,)),
                               "stepping-targets-table": targets,
                               "v4-ff-seeds": seeds_comparison_table(seeds, _load(FEEDFORWARD_DIR / "seeds.json"),
                                                                     "v4 trained on servo feed-forward", (RANDOM_DR,)),
                               "v4-ff-held-out": held_out_table(feedforward_held_out()),
                               "v4-ff-envelope": envelope_table(feedforward_envelope),
                               "v4-ff-pushes": stepping_headline(feedforward_envelope),
                               **retuned_base_tables(seeds, retuned_envelope),
                               **stance_hip_base_tables(seeds),
                               **refused_base_tables(seeds, envelope_before_backward),
                               **task_gate_tables(seeds, envelope_before_backward),
                               **task_gate_ablation_tables(),
                               **dcm_reward_pilot_tables(seeds),
                               **backward_share_tables(seeds, envelope),
                               **one_seed_pilot_tables("timing-pilot", TIMING_PILOT_DIR, "tu_seed0"),
                               **fast_walks_tables(),
                               "stance-hip-stepping-sweep": stepping_sweep_table(
                                   _load(STANCE_HIP_DIR / "tune_stepping.json"), "the gains chosen, not committed"),
                               **{f"stance-hip-stepper-pushes-{label}": push_phase_table(
                                   _load(STANCE_HIP_DIR / name), ("stepping",), (60.0, 70.0, 80.0))
                                  for label, name in (("before", "envelope.json"),
                                                      ("retuned", "envelope_pushes_retuned_stepper.json"),
                                                      ("refused", "envelope_pushes_refused_stepper.json"))},
                               **{f"stance-hip-{label}-stepper-speed": speed_cells_table(
                                   _load(STANCE_HIP_DIR / "envelope.json"),
                                   _load(STANCE_HIP_DIR / f"envelope_speed_{label}_stepper.json"), ("stepping",))
                                  for label in ("retuned", "refused")},
                               **{f"stance-hip-{label}-stepper-walks": before_after_table(
                                   _load(TICK_MEAN_DIR / "stance_hip.json"),
                                   _load(STANCE_HIP_DIR / f"{label}_stepper_walks.json"), ("stepping",))
                                  for label in ("retuned", "refused")},
                               "committed-refused-sweep": stepping_sweep_table(
                                   _load(STEPPING_DIR / "tune_refused.json"),
                                   "the gains chosen, committed on 2026-12-24"),
                               "committed-refused-offset-sweep": stepping_sweep_table(
                                   _load(STEPPING_DIR / "tune_offset_refused.json"),
                                   "the sweep's best, not adopted"),
                               "committed-backward-sweep": stepping_sweep_table(
                                   _load(STEPPING_DIR / "tune_backward.json"), "the sweep's best, not adopted"),
                               **{f"committed-stepper-pushes-{label}": push_phase_table(
                                   _load(path), ("stepping",), (60.0, 70.0, 80.0, 90.0))
                                  for label, path in (("before", ENVELOPE_BEFORE_REFUSED_JSON),
                                                      ("refused", STEPPING_DIR / "envelope_pushes_refused.json"))},
                               "committed-stepper-pushes-backward": push_phase_table(
                                   _load(STEPPING_DIR / "envelope_backward.json"), ("stepping",),
                                   (50.0, 60.0, 70.0, 80.0, 90.0)),
                               "committed-backward-540-sweep": stepping_sweep_table(
                                   _load(STEPPING_DIR / "tune_backward_540.json"),
                                   "the gain chosen, committed on 2026-12-24"),
                               "committed-stepper-pushes-backward-540": push_phase_table(
                                   _load(STEPPING_DIR / "envelope_backward_540.json"), ("stepping",),
                                   (40.0, 50.0, 60.0, 70.0, 80.0, 90.0)),  # not a prefix of another table
                               "bias-window-sweep": stepping_sweep_table(
                                   _load(STEPPING_DIR / "tune_bias_window.json"), "the gains chosen, not committed",
                                   "the start's (dcm_bias_time 1 s)"),
                               "bias-window-540-sweep": stepping_sweep_table(
                                   _load(STEPPING_DIR / "tune_bias_540.json"), "the gain chosen, not committed",
                                   "the start's (dcm_bias_window 2 cm)"),
                               "bias-window-pushes": push_phase_table(
                                   _load(STEPPING_DIR / "envelope_bias_window.json"), ("stepping",),
                                   (60.0, 70.0, 80.0, 90.0, 100.0)),
                               "stance-hip-refused-sweep": stepping_sweep_table(
                                   _load(STANCE_HIP_DIR / "tune_stepping_refused.json"),
                                   "the gains chosen, not committed", "the start's (the re-tuned stepper's)"),
                               "v2-pilot-table": pilot_table(_load(PILOT_DIR / "pilot_pushed60.json"),
                                                             _load(PILOT_DIR / "pilot_unpushed.json"))},
        DOCS / "realism.md": {"realism-keywords": realism_keywords_table(),
                              "realism-table": realism_table(_load(REALISM_JSON)),
                              "touchdown-realism": realism_change_table(_load(TOUCHDOWN_DIR / "realism.json"),
                                                                        _load(TOUCHDOWN_DIR / "realism_touchdown.json"),
                                                                        TOUCHDOWN_ROWS),
                              "robust-stabilizer-sweep": sweep_table(
                                  _load(RETUNED_BASE_DIR / "tune_stabilizer_realism.json")),
                              "robust-realism-study": realism_change_table(
                                  _load(RETUNED_BASE_DIR / "realism_study.json"),
                                  _load(RETUNED_BASE_DIR / "robust_realism_study.json"), TOUCHDOWN_ROWS),
                              "robust-preset": before_after_table(
                                  _load(RETUNED_BASE_DIR / "robust_clean.json"),
                                  _load(RETUNED_BASE_DIR / "robust_preset.json"),
                                  ("corrected+stabilized", "stepping", "residual")),
                              **{f"touchdown-{run}": before_after_table(_load(TOUCHDOWN_DIR / f"{run}.json"),
                                                                        _load(TOUCHDOWN_DIR / f"{run}_touchdown.json"),
                                                                        TOUCHDOWN_EVALUATE_ROWS)
                                 for run in ("paper", "clean", "preset")}},
        DOCS / "training.md": {"algorithms-table": comparison_table(_load(COMPARISON_JSON))},
    }  # fmt: skip


def main() -> None:
    for path, sections in tables().items():
        text = path.read_text()
        for name, body in sections.items():
            try:
                text = replace_section(text, name, body)
            except ValueError as error:
                raise ValueError(f"{path.relative_to(ROOT)}: {error}") from None
        path.write_text(text)
        print(f"rewrote {', '.join(sections)} in {path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
