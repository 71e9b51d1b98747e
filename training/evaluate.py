"""``resgait evaluate``: baseline against residual policies in physics, with metrics, plots and videos."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tqdm import tqdm

from residual_gait.envs.random_walk import WALKS
from residual_gait.pattern.models import MODEL_NAMES
from residual_gait.pattern.scenarios import PAPER_SCENARIOS, SCENARIOS
from residual_gait.training.comparators import COMPARATORS, ComparatorSelection, comparator_names
from residual_gait.training.metrics import TICK_MEAN_RMSE, Episode, summarize
from residual_gait.training.output import write_json
from residual_gait.training.policy import Policy, baseline, load_policy
from residual_gait.training.rollout import make_eval_env, run_episode

DEFAULT_PUSH_PROBABILITY = 0.00125
"""``--push-impulse``'s chance per control step that a push starts (while none acts): about one per 8 s."""

TABLE_KEYS = (
    ("zmp_rmse_cm", "RMSE", "{:6.2f}"),
    ("zmp_rmse_ss_cm", "SS", "{:6.2f}"),
    ("zmp_rmse_ds_cm", "DS", "{:6.2f}"),
    ("max_abs_zmp_err_cm", "max|e|", "{:6.2f}"),
    ("min_support_margin_cm", "margin", "{:6.2f}"),
    ("edge_fraction", "edge", "{:5.2f}"),
    ("fall_rate", "falls", "{:5.2f}"),
    ("mean_speed", "v", "{:5.2f}"),
    ("commanded_speed", "v_cmd", "{:5.2f}"),
    ("mean_abs_action", "|a|", "{:5.3f}"),
)


def build_policies(policy_args: list[str], models: list[str] | None,
                   comparators: ComparatorSelection = False) -> list[Policy]:  # fmt: skip
    """Policies to evaluate: the zero-residual ``baseline`` always, the comparators ``comparators`` selects
    (:func:`residual_gait.training.comparators.comparator_names`), then each run.

    ``none`` in ``policy_args`` is the baseline (accepted for compatibility; it is always there). With ``models``,
    the zero residual is evaluated on each model's nominal gait instead.

    Raises:
        ValueError: an unknown model or comparator name, or a missing run directory.
    """
    names = comparator_names(comparators)
    for model in models or []:
        if model not in MODEL_NAMES:
            raise ValueError(f"models: {model!r} is unknown; valid models are {', '.join(MODEL_NAMES)}")
    runs = [p for p in policy_args if p != "none"]
    policies: list[Policy] = []
    if models and models != ["proposed"]:
        for model in models:
            policy = baseline(model)
            policy.name = f"baseline_{model}"
            policies.append(policy)
    else:
        policies.append(baseline("proposed"))
    policies += [Policy(name, {"model": "proposed", **COMPARATORS[name]}) for name in names]
    for run in runs:
        policies.append(load_policy(run, name=policy_name(run, len(runs))))
    return policies


def policy_name(run: str, runs: int) -> str:
    """A run's row name: ``residual`` when it is the only one of ``runs``, else ``residual_<folder>``."""
    return "residual" if runs == 1 else f"residual_{Path(run).name}"


EVAL_SCENARIOS = (*SCENARIOS, *WALKS)
"""Accepted scenario names: the paper's four, the fast ones, and the env's random walks (``random``,
``random-envelope``: a different walk per episode seed)."""


def evaluate(
    policies: list[Policy], scenarios: list[str], episodes: int, env_overrides: dict[str, Any] | None = None
) -> tuple[dict[str, Any], dict]:
    """Run every policy on every scenario. Returns (JSON-ready results, recorded episodes).

    ``env_overrides`` (for example ``{"domain_randomization": True}``) apply to every policy's env.
    """
    for name in scenarios:
        if name not in EVAL_SCENARIOS:
            raise ValueError(f"scenarios: {name!r} is unknown; valid scenarios are {', '.join(EVAL_SCENARIOS)}")
    if episodes < 1:
        raise ValueError(f"episodes={episodes}; valid range is integers >= 1")
    results: dict[str, Any] = {"scenarios": {}}
    recorded: dict[str, dict[str, list[Episode]]] = {}
    total = len(policies) * len(scenarios) * episodes
    with tqdm(total=total, desc="evaluate", unit="episode") as bar:
        for scenario in scenarios:
            results["scenarios"][scenario] = {}
            recorded[scenario] = {}
            for policy in policies:
                env = make_eval_env(policy, scenario, overrides=env_overrides)
                eps = []
                for seed in range(episodes):
                    eps.append(run_episode(env, policy, seed))
                    bar.update()
                env.close()
                recorded[scenario][policy.name] = eps
                results["scenarios"][scenario][policy.name] = summarize(eps)
    return results, recorded


def realism_overrides(domain_randomization: bool, realism: str | None) -> dict[str, Any]:
    """The env keywords of ``--domain-randomization`` and ``--realism PRESET``.

    Raises:
        ValueError: an unknown preset (before any simulation).
    """
    from residual_gait.envs.realism import resolve_realism

    overrides: dict[str, Any] = {"domain_randomization": True} if domain_randomization else {}
    if realism is not None:
        resolve_realism(realism, {})
        overrides["realism"] = realism
    return overrides


def option_overrides(servo_feedforward: bool | str = False, touchdown_adaptation: bool = False,
                     newton_correction: bool = False, zmp_tick_mean: bool = False,
                     frame_skip: int | None = None, sole: str | None = None) -> dict[str, Any]:  # fmt: skip
    """The env keywords of ``--servo-feedforward [MODE]`` (True or a mode of the env's keyword),
    ``--touchdown-adaptation``, ``--newton-correction`` (``correction_solver="newton"``), ``--zmp-tick-mean``,
    ``--frame-skip N`` and ``--sole NAME``: only those given, so every env keeps its own default of the others.

    Raises:
        ValueError: a frame skip out of the env's range, or an unknown sole (before any simulation).
    """
    from residual_gait.envs.mjcf import require_sole
    from residual_gait.envs.residual_gait import require_frame_skip

    options = {"servo_feedforward": servo_feedforward, "touchdown_adaptation": touchdown_adaptation,
               "zmp_tick_mean": zmp_tick_mean}  # fmt: skip
    overrides: dict[str, Any] = {name: value for name, value in options.items() if value}
    if newton_correction:
        overrides["correction_solver"] = "newton"
    if frame_skip is not None:
        require_frame_skip(frame_skip)
        overrides["frame_skip"] = frame_skip
    if sole is not None:
        require_sole(sole)
        overrides["sole"] = sole
    return overrides


def gain_file_overrides(stabilizer_gains: str | None = None, stepping_gains: str | None = None) -> dict[str, Any]:
    """The env overrides of ``--stabilizer-gains FILE`` and ``--stepping-gains FILE``: gains files of the committed
    form (for example what ``resgait tune-stabilizer --gains-out`` wrote), applied to every env whose stabilizer
    (stepper) runs on a nominal plan the file names (``residual_gait.training.rollout.eval_env_kwargs``).

    Raises:
        FileNotFoundError: no such file.
        ValueError: an unknown nominal or gain, or a value out of its range (before any simulation).
    """
    from residual_gait.envs import stabilizer, stepping
    from residual_gait.envs.gains import read_gain_file
    from residual_gait.training.rollout import GAIN_FILES

    files: dict[str, dict[str, dict[str, float]]] = {}
    for keyword, path, module, gain_class in (
        ("stabilizer_gains", stabilizer_gains, stabilizer, stabilizer.StabilizerGains),
        ("stepping_gains", stepping_gains, stepping, stepping.SteppingGains),
    ):
        if path is None:
            continue
        files[keyword] = read_gain_file(path, keyword)
        for nominal, gains in files[keyword].items():
            gain_class.from_mapping(gains, module.committed_gains(nominal))  # names and ranges, named
    return {GAIN_FILES: files} if files else {}


def gain_files_record(overrides: dict[str, Any], stabilizer_gains: str | None,
                      stepping_gains: str | None) -> dict[str, Any]:  # fmt: skip
    """What a result JSON records of the gains files: per keyword the file's path and its gains (empty: none)."""
    from residual_gait.training.rollout import GAIN_FILES

    paths = {"stabilizer_gains": stabilizer_gains, "stepping_gains": stepping_gains}
    return {k: {"path": str(paths[k]), "gains": v} for k, v in overrides.get(GAIN_FILES, {}).items()}


def push_overrides(push_impulse: Sequence[float] | None, push_probability: float) -> dict[str, Any]:
    """The env keywords of ``--push-impulse LOW,HIGH`` and ``--push-probability P`` (none without an impulse range).

    Raises:
        ValueError: a range or probability the env's push schedule refuses, or a probability of 0 (before any
            simulation).
    """
    if push_impulse is None:
        return {}
    from residual_gait.envs.push import DEFAULT_DURATION, PushSchedule
    from residual_gait.pattern.errors import require_range

    require_range("push_probability", push_probability, 0.0, 1.0, low_open=True)
    PushSchedule(0.01, DEFAULT_DURATION, push_impulse, push_probability)  # the env's own checks, named
    return {"push_impulse": tuple(push_impulse), "push_probability": push_probability}


def format_table(results: dict[str, Any]) -> str:
    """One row per scenario and policy; lengths in cm, speeds in m/s."""
    header = f"{'scenario':<14} {'policy':<22} " + " ".join(f"{label:>6}" for _, label, _ in TABLE_KEYS)
    lines = [
        "ZMP error in cm (RMSE whole / SS / DS, max), support margin in cm, edge = fraction of contact time with "
        "the centre of pressure within 5 mm of the support edge (tipping), speeds in m/s",
        header,
    ]
    for scenario, by_policy in results["scenarios"].items():
        for name, metrics in by_policy.items():
            cells = " ".join(f"{fmt.format(metrics[key]):>6}" for key, _, fmt in TABLE_KEYS)
            lines.append(f"{scenario:<14} {name:<22} {cells}")
    tick_mean = [(scenario, name, metrics) for scenario, by_policy in results["scenarios"].items()
                 for name, metrics in by_policy.items() if TICK_MEAN_RMSE in metrics]  # fmt: skip
    if tick_mean:
        lines.append("ZMP error of each control step's mean centre of pressure in cm (RMSE whole / SS / DS), "
                     "against the sampled one's")  # fmt: skip
        for scenario, name, m in tick_mean:
            lines.append(f"{scenario:<14} {name:<22} {m[TICK_MEAN_RMSE]:6.2f} "
                         f"{m['zmp_rmse_tick_mean_ss_cm']:6.2f} {m['zmp_rmse_tick_mean_ds_cm']:6.2f}   sampled "
                         f"{m['zmp_rmse_cm']:6.2f}")  # fmt: skip
    return "\n".join(lines)


def write_videos(
    policies: list[Policy], scenario: Any, out_dir: Path, options: dict[str, Any] | None = None, tag: str | None = None,
    overrides: dict[str, Any] | None = None,
) -> list[Path]:
    """An animated GIF of each policy walking ``scenario`` (seed 0, reset ``options``, env ``overrides`` as the
    evaluation's), named after ``tag`` (default: the scenario's name)."""
    from residual_gait.training.plots import save_gif

    paths = []
    for policy in policies:
        env = make_eval_env(policy, scenario, render=True, overrides=overrides)
        frames: list = []
        run_episode(env, policy, seed=0, frames=frames, options=options)
        env.close()
        path = out_dir / f"video_{policy.name}_{tag or scenario}.gif"
        save_gif(frames, path, fps=25)
        paths.append(path)
    return paths


def main(
    policy_args: list[str],
    models: list[str] | None,
    scenarios: list[str] | None,
    episodes: int,
    json_path: str | None,
    out: str | None,
    video: bool,
    domain_randomization: bool = False,
    comparators: ComparatorSelection = False,
    realism: str | None = None,
    push_impulse: Sequence[float] | None = None,
    push_probability: float | None = None,
    servo_feedforward: bool | str = False,
    touchdown_adaptation: bool = False,
    newton_correction: bool = False,
    stabilizer_gains: str | None = None,
    stepping_gains: str | None = None,
    zmp_tick_mean: bool = False,
    frame_skip: int | None = None,
    sole: str | None = None,
) -> int:
    """The CLI: evaluate, print the table, write JSON, plots and videos (``realism``: a preset of
    ``residual_gait.envs.realism`` on every env; ``push_impulse``: random pushes in that range [N s], starting with
    ``push_probability`` per control step; ``servo_feedforward``, ``touchdown_adaptation``, ``newton_correction``,
    ``zmp_tick_mean``, ``frame_skip``, ``sole``: those env options on every env, :func:`option_overrides`;
    ``stabilizer_gains``, ``stepping_gains``: gains files, :func:`gain_file_overrides`)."""
    scenarios = scenarios or list(PAPER_SCENARIOS)
    push_probability = DEFAULT_PUSH_PROBABILITY if push_probability is None else push_probability
    gain_files = gain_file_overrides(stabilizer_gains, stepping_gains)
    overrides = {**realism_overrides(domain_randomization, realism), **push_overrides(push_impulse, push_probability),
                 **option_overrides(servo_feedforward, touchdown_adaptation, newton_correction, zmp_tick_mean,
                                    frame_skip, sole),
                 **gain_files}  # fmt: skip
    policies = build_policies(policy_args, models, comparators)
    results, recorded = evaluate(policies, scenarios, episodes, overrides or None)
    results["domain_randomization"] = domain_randomization
    results["realism"] = realism
    results["servo_feedforward"] = servo_feedforward
    results["touchdown_adaptation"] = touchdown_adaptation
    results["newton_correction"] = newton_correction
    results["zmp_tick_mean"] = zmp_tick_mean
    results["frame_skip"] = frame_skip
    results["sole"] = sole
    results["gain_files"] = gain_files_record(gain_files, stabilizer_gains, stepping_gains)
    results["random_pushes"] = None if push_impulse is None else {"impulse": list(push_impulse),
                                                                  "probability": push_probability}  # fmt: skip
    print(format_table(results))
    if json_path:
        write_json(results, json_path)
    if out:
        from residual_gait.training.plots import plot_phase_profiles, plot_summary, plot_zmp_traces

        out_dir = Path(out)
        out_dir.mkdir(parents=True, exist_ok=True)
        for scenario, by_policy in recorded.items():
            plot_zmp_traces(by_policy, scenario, out_dir / f"zmp_{scenario}.png")
        plot_phase_profiles(results, out_dir / "phase_profile.png")
        plot_summary(results, out_dir / "summary.png")
        if video:
            write_videos(policies, scenarios[0], out_dir, overrides=overrides or None)
        print(f"plots written to {out_dir}/")
    elif video:
        print("--video needs --out DIR; no video written")
    return 0
