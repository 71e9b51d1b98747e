"""The ``resgait`` command line: one tool, one subcommand per job.

Heavy libraries (MuJoCo, torch) are imported inside each subcommand, so
``resgait replicate`` stays quick. A user's mistake (a ``ValueError`` naming the bad parameter, or a missing file)
prints one line, ``resgait: error: <message>``, and exits with status 2, as argparse does for bad arguments;
``--debug`` (or ``RESGAIT_DEBUG=1``) shows the traceback instead. Real crashes always show it.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

from residual_gait.training.comparators import COMPARATOR_LIST

if "DISPLAY" not in os.environ and "WAYLAND_DISPLAY" not in os.environ:
    # Headless machine: MuJoCo's renderer (evaluate --video) needs an offscreen GL backend, chosen before import.
    os.environ.setdefault("MUJOCO_GL", "egl")


DEBUG_VARIABLE = "RESGAIT_DEBUG"
SERVO_FEEDFORWARD_HELP = ("every env feeds its servos each leg's inverse dynamics and the targets' rate (env keyword "
                          "servo_feedforward=True; a policy trained without it meets servos it did not learn on); "
                          "'--servo-feedforward stance_hip' also gives the stance hip the torque that holds the torso "
                          "in single support")
TOUCHDOWN_ADAPTATION_HELP = ("every env adapts each foot's target to the ground its touchdowns find (env keyword "
                             "touchdown_adaptation=True)")
NEWTON_CORRECTION_HELP = ("every env with the multibody-corrected plan solves the correction by Newton passes (env "
                          "keyword correction_solver=\"newton\"; the fixed-point passes stall on short single "
                          "supports)")
GAINS_FILE_HELP = ("every env whose {what} runs on a nominal plan this YAML file names gets its gains (the form of "
                   "envs/assets/{asset}, as `resgait {tuner} --gains-out` writes it; the others keep theirs)")
USER_ERRORS = (ValueError, FileNotFoundError)
"""What a user's mistake raises: bad parameters (the project's ``InvalidParameterError`` is a ``ValueError``) and
missing files or run folders."""


def _comparators_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--comparators", nargs="*", metavar="NAME",
                        help=f"add the model-based rows: all, or those named ({COMPARATOR_LIST})")  # fmt: skip


def _floats(text: str) -> list[float]:
    """``0.3,0.4`` -> [0.3, 0.4] (argparse names the option on a ValueError)."""
    return [float(v) for v in text.split(",") if v.strip()]


def _tuning_arguments(parser: argparse.ArgumentParser, gains_file: str) -> None:
    """The arguments of a gain sweep (``tune-stabilizer``, ``tune-stepping``) writing ``envs/assets/<gains_file>``."""
    parser.add_argument("--plan-corrections", nargs="+", metavar="NAME",
                        help="nominals to tune (default: none multibody)")
    parser.add_argument("--rounds", type=int, default=2, help="coordinate-descent rounds (default: 2)")
    parser.add_argument("--workers", type=int, default=2, help="parallel processes (default: 2)")
    parser.add_argument("--json", dest="json_path", help="write every evaluated point as JSON to this file")
    parser.add_argument("--write", action="store_true", help=f"write the chosen gains to envs/assets/{gains_file}")
    parser.add_argument("--gains-out", metavar="FILE",
                        help=f"write the chosen gains to FILE, in the form of envs/assets/{gains_file} (also with "
                             "env options)")  # fmt: skip


def _gains_file_arguments(parser: argparse.ArgumentParser, stepping: bool = True) -> None:
    """``--stabilizer-gains FILE`` (and ``--stepping-gains FILE``): gains files applied to every env."""
    parser.add_argument("--stabilizer-gains", metavar="FILE", help=GAINS_FILE_HELP.format(
        what="ZMP stabilizer", asset="stabilizer_kajita.yaml", tuner="tune-stabilizer"))  # fmt: skip
    if stepping:
        parser.add_argument("--stepping-gains", metavar="FILE", help=GAINS_FILE_HELP.format(
            what="capture-point stepper", asset="stepping.yaml", tuner="tune-stepping"))  # fmt: skip


def _servo_feedforward_argument(parser: argparse.ArgumentParser, help_suffix: str = "") -> None:
    """``--servo-feedforward [MODE]``: False without it, True (the env's "legs") alone, or the mode given."""
    parser.add_argument("--servo-feedforward", nargs="?", const=True, default=False, choices=("legs", "stance_hip"),
                        metavar="MODE", help=SERVO_FEEDFORWARD_HELP + help_suffix)  # fmt: skip


def _measurement_arguments(parser: argparse.ArgumentParser) -> None:
    """``--zmp-tick-mean`` (the env's ``zmp_tick_mean=True`` on every env, and its RMSE beside the sampled one) and
    ``--frame-skip N`` (the control rate of every env)."""
    parser.add_argument("--zmp-tick-mean", action="store_true",
                        help="also measure the ZMP as each control step's mean centre of pressure (zmp_tick_mean=True "
                             "on every env; slower): its RMSE is reported beside the sampled one's")  # fmt: skip
    parser.add_argument("--frame-skip", type=int, metavar="N",
                        help="physics steps (1 ms) per control step on every env, integers [1, 100] (default: each "
                             "env's, 10: 100 Hz; a policy trained at 100 Hz meets another control rate)")  # fmt: skip


def _sole_argument(parser: argparse.ArgumentParser, help_suffix: str = "") -> None:
    """``--sole NAME``: the env's ``sole`` keyword on every env (None without it: each env's own, "rigid")."""
    parser.add_argument("--sole", choices=("rigid", "compliant"),
                        help="the soles' contact on every env: rigid (every id's) or compliant (about 2 mm under the "
                             "standing robot; docs/physics.md)" + help_suffix)  # fmt: skip


def _env_option_arguments(parser: argparse.ArgumentParser) -> None:
    """The env options and gains files of the evaluation commands (evaluate, envelope, realism): on every env."""
    _servo_feedforward_argument(parser)
    _sole_argument(parser)
    parser.add_argument("--touchdown-adaptation", action="store_true", help=TOUCHDOWN_ADAPTATION_HELP)
    parser.add_argument("--newton-correction", action="store_true", help=NEWTON_CORRECTION_HELP)
    _gains_file_arguments(parser)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(prog="resgait", description=__doc__.splitlines()[0])
    parser.add_argument("--debug", action="store_true",
                        help=f"show the traceback of a user error too (or set {DEBUG_VARIABLE}=1)")  # fmt: skip
    sub = parser.add_subparsers(dest="command", required=True)

    rep = sub.add_parser("replicate", help="recompute the paper's Tables 2-5 and Figs. 5-9 (kinematic, no physics)")
    rep.add_argument("--out", help="folder for the PNG figures")
    rep.add_argument("--json", dest="json_path", help="write the results as JSON to this file")

    tr = sub.add_parser("train", help="train a residual policy with PPO (the default config), SAC, TQC or CrossQ")
    tr.add_argument("--config", help="YAML config (default: training/configs/ppo_residual_v1.yaml)")
    tr.add_argument("--timesteps", type=int, help="timesteps to train (overrides the config)")
    tr.add_argument("--n-envs", type=int, help="parallel envs (overrides the config)")
    tr.add_argument("--seed", type=int, help="seed (overrides the config)")
    tr.add_argument("--out", help="run directory (default: runs/ppo_residual_<time>)")
    tr.add_argument("--resume", metavar="RUN", help="continue the run in this directory")
    tr.add_argument("--no-progress", action="store_true", help="no progress bar")

    ev = sub.add_parser("evaluate", help="baseline vs residual policies in physics: metrics, plots, videos")
    ev.add_argument("--policy", nargs="+", default=["none"], metavar="RUN|none",
                    help="run directories; the zero-residual baseline is always evaluated too")  # fmt: skip
    _comparators_argument(ev)
    ev.add_argument("--models", nargs="+", help="evaluate the zero residual on these models' nominal gaits")
    ev.add_argument("--scenarios", nargs="+",
                    help="paper-*, fast-*, held-out-*, random, random-envelope, random-v2 or random-v2-fast "
                         "(default: the paper's four)")  # fmt: skip
    ev.add_argument("--domain-randomization", action="store_true", help="randomise masses, friction, gains per episode")
    ev.add_argument("--realism", metavar="PRESET", help="sensor noise, latency and unknown ground (preset: default)")
    ev.add_argument("--push-impulse", type=_floats, metavar="LOW,HIGH",
                    help="random pushes, uniform in [LOW, HIGH] N s, forward or backward (default: none)")  # fmt: skip
    ev.add_argument("--push-probability", type=float, metavar="P",
                    help="with --push-impulse: chance per control step that a push starts (default: 0.00125, "
                         "about one per 8 s)")  # fmt: skip
    _env_option_arguments(ev)
    _measurement_arguments(ev)
    ev.add_argument("--episodes", type=int, default=10, help="episodes per scenario and policy (default: 10)")
    ev.add_argument("--json", dest="json_path", help="write the results as JSON to this file")
    ev.add_argument("--out", help="folder for the PNG plots (and videos)")
    ev.add_argument("--video", action="store_true", help="write a GIF of each policy walking (needs --out)")

    se = sub.add_parser("seeds", help="several seeds of one config: mean and spread per scenario, the median seed")
    se.add_argument("runs", nargs="+", metavar="RUN", help="run directories of the same config, different seeds")
    se.add_argument("--episodes", type=int, default=10, help="episodes per paper scenario (default: 10)")
    se.add_argument("--random-episodes", type=int, default=20, help="random walks with DR per seed (default: 20)")
    se.add_argument("--json", dest="json_path", help="write the report as JSON to this file")
    se.add_argument("--out", help="folder for the learning-curve plot")

    tz = sub.add_parser("tune-stabilizer", help="sweep the ZMP stabilizer's gains on random walks (zero residual)")
    _tuning_arguments(tz, "stabilizer_kajita.yaml")
    _servo_feedforward_argument(tz, "; not with --write")
    tz.add_argument("--newton-correction", action="store_true", help=NEWTON_CORRECTION_HELP + "; not with --write")
    _sole_argument(tz, "; not with --write")
    tz.add_argument("--realism", metavar="PRESET",
                    help="tuning walks under this realism preset, drawn as the policies train on it (each magnitude "
                         "in [0, the preset's], half the walks clean); not with --write")  # fmt: skip
    ts = sub.add_parser("tune-stepping", help="sweep the capture-point stepper's gains on pushed random walks")
    _tuning_arguments(ts, "stepping.yaml")
    _servo_feedforward_argument(ts, "; not with --write")
    ts.add_argument("--newton-correction", action="store_true", help=NEWTON_CORRECTION_HELP + "; not with --write")
    _sole_argument(ts, "; not with --write")
    _gains_file_arguments(ts, stepping=False)
    ts.add_argument("--gains", nargs="+", metavar="GAIN",
                    help="sweep only these gains, in this order, the others held at their committed values "
                         "(default: all)")  # fmt: skip
    ts.add_argument("--start-gains", metavar="FILE",
                    help="start the sweep from this YAML file's gains (the form of envs/assets/stepping.yaml, as "
                         "--gains-out writes it) for the nominals it names, not from the committed ones; not with "
                         "--write")  # fmt: skip
    ts.add_argument("--pushed-walks", type=int, metavar="N",
                    help="score each point on N pushed tuning walks, seeds 1000 on (default: 180, seeds 1000-1179; "
                         "at most 1000)")  # fmt: skip

    en = sub.add_parser("envelope", help="speed grid and push recovery of the baseline, comparators and policies")
    en.add_argument("--policy", nargs="+", default=["none"], metavar="[NAME=]RUN",
                    help="run directories, optionally named; the zero-residual baseline is always swept")  # fmt: skip
    _comparators_argument(en)
    en.add_argument("--episodes", type=int, help="episodes per grid cell and push trials per cell (default: 10)")
    en.add_argument("--quick", action="store_true", help="a coarse grid with 2 episodes per cell (under 2 minutes)")
    en.add_argument("--step-lengths", type=_floats, metavar="L1,L2,...", help="grid step lengths [m]")
    en.add_argument("--single-supports", type=_floats, metavar="T1,T2,...", help="grid T_ss values [s]")
    en.add_argument("--impulses", type=_floats, metavar="J1,J2,...", help="push sizes [N s], increasing")
    en.add_argument("--workers", type=int, help="parallel processes (default: the machine's cores)")
    en.add_argument("--no-domain-randomization", action="store_true", help="nominal physics in every episode")
    en.add_argument("--realism", metavar="PRESET", help="sensor noise, latency and unknown ground (preset: default)")
    _env_option_arguments(en)
    _measurement_arguments(en)
    en.add_argument("--json", dest="json_path", help="write the envelope as JSON to this file")
    en.add_argument("--out", help="folder for the heat maps")
    en.add_argument("--ablate", nargs="+", default=[], choices=["task", "step"], metavar="PART",
                    help="also sweep each run with this part of its action at zero: task (the six task-space "
                         "residuals) or step (the step residual, task+step runs); rows NAME-no-PART")  # fmt: skip
    en.add_argument("--video", action="store_true",
                    help="a GIF of each controller under a push at mid single support (needs --out)")  # fmt: skip
    en.add_argument("--video-impulse", type=float, metavar="J",
                    help="the video's push [N s], signed (forward > 0), |J| <= 500 (default: 40)")  # fmt: skip
    en.add_argument("--video-phase", metavar="PHASE",
                    help="when the video's push starts in the pushed step: early-ss, mid-ss or ds (default: mid-ss)")

    sw = sub.add_parser("sweep", help="many trainings as one Ray Tune sweep (seeds, grid or Optuna): one table back")
    sw.add_argument("--config", help="YAML config of every trial (default: training/configs/ppo_residual_v1.yaml)")
    sw.add_argument("--seeds", type=int, default=1, help="seeds per config: the config's seed, +1, ... (default: 1)")
    sw.add_argument(
        "--grid",
        nargs="+",
        default=[],
        metavar="KEY=V1,V2",
        help="config keys to sweep, dotted (ppo.learning_rate=1e-4,3e-4 env_kwargs.zmp_sigma=0.04,0.06)",
    )
    sw.add_argument(
        "--search",
        default="grid",
        choices=["grid", "optuna"],
        help="grid: every combination; optuna: --trials samples of the grid's ranges, ASHA early stopping",
    )
    sw.add_argument("--trials", type=int, help="trials for --search optuna")
    sw.add_argument("--address", help="join this Ray cluster (ray start --head prints it); default: embedded Ray")
    sw.add_argument("--cpus-per-trial", type=float, default=1.0, help="CPUs Ray reserves per trial (default: 1)")
    sw.add_argument("--max-concurrent", type=int, help="at most this many trials at once (default: as CPUs allow)")
    sw.add_argument("--out", help="sweep folder: runs/, Tune's state, the tables and plot (default: runs/sweep)")
    sw.add_argument("--resume", metavar="DIR", help="continue the interrupted sweep in DIR (finished trials stay)")

    cs = sub.add_parser("compare-sweeps", help="several sweeps side by side: steps and minutes to an RMSE, curves")
    cs.add_argument("sweeps", nargs="+", metavar="DIR", help="`resgait sweep` folders (each with sweep.json)")
    cs.add_argument("--labels", nargs="+", help="one name per sweep (default: the folders' names)")
    cs.add_argument("--wall-time", type=float, metavar="S",
                    help="read every RMSE at this wall time [s] (default: the shortest run's end)")  # fmt: skip
    cs.add_argument("--out", help="folder for comparison.json, comparison.md and curves.png (default: runs/comparison)")

    re_ = sub.add_parser("realism", help="every controller under sensor noise, latency and unknown ground")
    re_.add_argument("--policy", nargs="+", default=["none"], metavar="RUN|NAME=RUN",
                     help="policies besides the baseline (run folders or shipped names)")  # fmt: skip
    _comparators_argument(re_)
    re_.add_argument("--preset", default="default", help="the realism preset of the last row (default: default)")
    re_.add_argument("--episodes", type=int, default=10, help="random walks per cell (default: 10)")
    re_.add_argument("--workers", type=int, help="worker processes (default: the machine's cores)")
    _env_option_arguments(re_)
    re_.add_argument("--json", dest="json_path", help="write the results as JSON to this file")
    re_.add_argument("--out", help="folder for realism.png")

    be = sub.add_parser("bench", help="measure env, planner and PPO costs as ratios to raw MuJoCo")
    be.add_argument("--json", dest="json_path", help="write the results as JSON to this file")
    be.add_argument("--quick", action="store_true", help="shorter runs (noisier)")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``resgait`` console script."""
    # The baseline and comparator rows, and the older policies, run on ResidualGait-v0 to -v5 on purpose: Gymnasium's
    # note that a newer version exists is not news here. (gymnasium.logger installs its own filter on import: ours goes
    # after.)
    import gymnasium.logger  # noqa: F401

    warnings.filterwarnings("ignore", message=".*ResidualGait-v[0-5] is out of date")
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return _run(args)
    except USER_ERRORS as error:
        if args.debug or os.environ.get(DEBUG_VARIABLE, "") not in ("", "0"):
            raise
        parser.exit(2, f"{parser.prog}: error: {error}\n")


def _run(args: argparse.Namespace) -> int:
    """Run the subcommand ``args.command``; returns its exit status."""
    if args.command == "replicate":
        from residual_gait.training.replicate import main as replicate

        return replicate(args.out, args.json_path)
    if args.command == "train":
        from residual_gait.training.train import train

        train(args.config, args.timesteps, args.n_envs, args.seed, args.out, args.resume, not args.no_progress)
        return 0
    if args.command == "evaluate":
        from residual_gait.training.evaluate import main as evaluate

        return evaluate(args.policy, args.models, args.scenarios, args.episodes, args.json_path, args.out, args.video,
                        args.domain_randomization, args.comparators, args.realism, args.push_impulse,
                        args.push_probability, args.servo_feedforward, args.touchdown_adaptation,
                        args.newton_correction, args.stabilizer_gains, args.stepping_gains,
                        args.zmp_tick_mean, args.frame_skip, args.sole)  # fmt: skip
    if args.command == "seeds":
        from residual_gait.training.seeds import main as seeds

        return seeds(args.runs, args.episodes, args.random_episodes, args.json_path, args.out)
    if args.command == "tune-stabilizer":
        from residual_gait.training.tune_stabilizer import main as tune_stabilizer

        return tune_stabilizer(args.plan_corrections, args.rounds, args.workers, args.json_path, args.write,
                               args.servo_feedforward, args.newton_correction, args.gains_out,
                               args.realism, args.sole)  # fmt: skip
    if args.command == "tune-stepping":
        from residual_gait.training.tune_stepping import main as tune_stepping

        return tune_stepping(args.plan_corrections, args.rounds, args.workers, args.json_path, args.write, args.gains,
                             args.servo_feedforward, args.newton_correction, args.stabilizer_gains,
                             args.gains_out, args.sole, args.start_gains, args.pushed_walks)  # fmt: skip
    if args.command == "envelope":
        from residual_gait.training.envelope import main as envelope

        return envelope(args.policy, args.comparators, args.episodes, args.json_path, args.out, args.quick,
                        args.step_lengths, args.single_supports, args.impulses, args.workers,
                        not args.no_domain_randomization, args.video, args.realism,
                        args.video_impulse, args.video_phase, args.servo_feedforward,
                        args.touchdown_adaptation, args.newton_correction, args.stabilizer_gains,
                        args.stepping_gains, args.zmp_tick_mean, args.frame_skip, args.sole,
                        tuple(args.ablate))  # fmt: skip
    if args.command == "sweep":
        from residual_gait.training.sweep import main as sweep

        return sweep(args.config, args.seeds, args.grid, args.search, args.trials, args.address, args.cpus_per_trial,
                     args.max_concurrent, args.out, args.resume)  # fmt: skip
    if args.command == "realism":
        from residual_gait.training.realism_study import main as realism

        return realism(args.policy, args.comparators, args.preset, args.episodes, args.json_path, args.out,
                       args.workers, args.touchdown_adaptation, args.servo_feedforward, args.newton_correction,
                       args.stabilizer_gains, args.stepping_gains, args.sole)  # fmt: skip
    if args.command == "compare-sweeps":
        from residual_gait.training.compare_sweeps import main as compare_sweeps

        return compare_sweeps(args.sweeps, args.labels, args.out, args.wall_time)
    if args.command == "bench":
        from residual_gait.training.bench import main as bench

        return bench(args.json_path, args.quick)
    raise AssertionError(args.command)  # argparse rejects unknown commands first


if __name__ == "__main__":
    sys.exit(main())
