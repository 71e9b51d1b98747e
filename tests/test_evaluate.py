"""resgait evaluate (training.evaluate): random pushes and the servo feed-forward in an evaluation."""

import json

import pytest

from residual_gait.training.evaluate import main as evaluate_main


def test_random_pushes_are_recorded_and_topple_the_open_loop_gait(tmp_path):
    """80-100 N s pushes, one every second on average, topple the open-loop baseline; the same walk unpushed does
    not fall. The JSON records the pushes."""
    clean, pushed = tmp_path / "clean.json", tmp_path / "pushed.json"
    evaluate_main(["none"], None, ["paper-40-0.6"], 1, str(clean), None, False)
    evaluate_main(["none"], None, ["paper-40-0.6"], 1, str(pushed), None, False, push_impulse=(80.0, 100.0),
                  push_probability=0.01)  # fmt: skip
    a, b = json.loads(clean.read_text()), json.loads(pushed.read_text())
    assert a["random_pushes"] is None and b["random_pushes"] == {"impulse": [80.0, 100.0], "probability": 0.01}
    falls = [r["scenarios"]["paper-40-0.6"]["baseline"]["fall_rate"] for r in (a, b)]
    assert falls == [0.0, 1.0]


BAD_PUSHES = [({"push_impulse": (50.0, 10.0)}, "push_impulse"), ({"push_impulse": (10.0, 600.0)}, "push_impulse"),
              ({"push_impulse": (10.0, 50.0), "push_probability": 0.0}, "push_probability")]  # fmt: skip


@pytest.mark.parametrize("kwargs, name", BAD_PUSHES)
def test_bad_pushes_are_named_before_simulating(kwargs, name):
    with pytest.raises(ValueError, match=name):
        evaluate_main(["none"], None, ["paper-40-0.6"], 1, None, None, False, **kwargs)


def test_servo_feedforward_is_recorded_and_lowers_the_corrected_plans_error(tmp_path):
    """``--servo-feedforward`` reaches every row's env and the JSON says so: the corrected plan, whose correction
    assumes the planned motion, tracks its ZMP better when the servos follow that motion (docs/physics.md)."""
    plain, fed = tmp_path / "plain.json", tmp_path / "fed.json"
    evaluate_main(["none"], None, ["paper-40-0.8"], 1, str(plain), None, False, comparators=True)
    evaluate_main(["none"], None, ["paper-40-0.8"], 1, str(fed), None, False, comparators=True, servo_feedforward=True)
    a, b = json.loads(plain.read_text()), json.loads(fed.read_text())
    assert a["servo_feedforward"] is False and b["servo_feedforward"] is True
    rmse = [r["scenarios"]["paper-40-0.8"]["corrected"]["zmp_rmse_cm"] for r in (a, b)]
    assert rmse[1] < 0.8 * rmse[0]


def test_option_overrides_give_only_the_options_asked_for():
    """``--servo-feedforward``, ``--touchdown-adaptation`` and ``--newton-correction`` become env keywords only when
    given, so every env keeps its own default of the others."""
    from residual_gait.training.evaluate import option_overrides

    assert option_overrides() == {}
    assert option_overrides(touchdown_adaptation=True) == {"touchdown_adaptation": True}
    assert option_overrides(True, True) == {"servo_feedforward": True, "touchdown_adaptation": True}
    assert option_overrides(newton_correction=True) == {"correction_solver": "newton"}
    assert option_overrides("stance_hip") == {"servo_feedforward": "stance_hip"}
    assert option_overrides(zmp_tick_mean=True) == {"zmp_tick_mean": True}
    assert option_overrides(frame_skip=2) == {"frame_skip": 2}
    with pytest.raises(ValueError, match="frame_skip"):
        option_overrides(frame_skip=0)
    assert option_overrides(sole="compliant") == {"sole": "compliant"}
    with pytest.raises(ValueError, match="sole='soft' is unknown"):
        option_overrides(sole="soft")


@pytest.mark.parametrize("command", ["evaluate", "envelope", "realism", "tune-stabilizer", "tune-stepping"])
def test_sole_flag(command):
    """``--sole NAME`` on the evaluation and tuning commands: absent by default (each env's own, rigid)."""
    from residual_gait.training.cli import build_parser

    parser = build_parser()
    assert parser.parse_args([command]).sole is None
    assert parser.parse_args([command, "--sole", "compliant"]).sole == "compliant"
    from residual_gait.envs.mjcf import SOLES

    for sole in SOLES:  # the flag's choices are the env's soles
        assert parser.parse_args([command, "--sole", sole]).sole == sole
    with pytest.raises(SystemExit):
        parser.parse_args([command, "--sole", "soft"])


@pytest.mark.parametrize("command", ["evaluate", "envelope"])
def test_measurement_flags(command):
    """``--zmp-tick-mean`` and ``--frame-skip N`` on evaluate and envelope."""
    from residual_gait.training.cli import build_parser

    parser = build_parser()
    assert parser.parse_args([command]).zmp_tick_mean is False
    assert parser.parse_args([command, "--zmp-tick-mean"]).zmp_tick_mean is True
    assert parser.parse_args([command]).frame_skip is None
    assert parser.parse_args([command, "--frame-skip", "2"]).frame_skip == 2


def test_evaluate_reports_the_tick_mean_beside_the_sample(tmp_path, capsys):
    """With ``zmp_tick_mean`` every row has its tick-mean RMSE, printed beside the sampled one's and recorded."""
    out = tmp_path / "tick.json"
    evaluate_main(["none"], None, ["paper-40-0.8"], 1, str(out), None, False, zmp_tick_mean=True)
    result = json.loads(out.read_text())
    assert result["zmp_tick_mean"] is True
    row = result["scenarios"]["paper-40-0.8"]["baseline"]
    assert 0.0 < row["zmp_rmse_tick_mean_cm"] < 100.0 and row["zmp_rmse_cm"] > 0.0
    assert "mean centre of pressure" in capsys.readouterr().out


@pytest.mark.parametrize("command", ["evaluate", "envelope", "realism", "tune-stabilizer", "tune-stepping"])
def test_servo_feedforward_flag_takes_an_optional_mode(command):
    """``--servo-feedforward`` alone is True (the env's "legs"), ``--servo-feedforward stance_hip`` that mode, and an
    unknown mode is refused by name before anything runs."""
    from residual_gait.training.cli import build_parser

    parser = build_parser()
    assert parser.parse_args([command]).servo_feedforward is False
    assert parser.parse_args([command, "--servo-feedforward"]).servo_feedforward is True
    assert parser.parse_args([command, "--servo-feedforward", "stance_hip"]).servo_feedforward == "stance_hip"
    with pytest.raises(SystemExit):
        parser.parse_args([command, "--servo-feedforward", "torso"])


def test_gains_files_reach_only_the_envs_whose_controller_runs_on_their_nominal(tmp_path):
    """``--stabilizer-gains FILE``: an env with the stabilizer on the file's nominal gets its gains over its own (the
    id's pinned ones included); the open-loop baseline and the plain plan's stabilizer keep theirs."""
    from residual_gait.training.comparators import COMPARATORS
    from residual_gait.training.evaluate import gain_file_overrides
    from residual_gait.training.policy import Policy, baseline
    from residual_gait.training.rollout import eval_env_kwargs

    path = tmp_path / "gains.yaml"
    path.write_text("multibody:\n  dcm_gain: {value: 4.0, unit: 1/s}\n")
    overrides = gain_file_overrides(str(path))
    assert eval_env_kwargs(baseline(), "random", overrides).get("stabilizer_gains") is None
    plain = Policy("stabilized", {"model": "proposed", **COMPARATORS["stabilized"]})
    assert eval_env_kwargs(plain, "random", overrides).get("stabilizer_gains") is None
    corrected = Policy("corrected+stabilized", {"model": "proposed", **COMPARATORS["corrected+stabilized"],
                                                "stabilizer_gains": {"cop_margin": 0.0}})  # fmt: skip
    assert eval_env_kwargs(corrected, "random", overrides)["stabilizer_gains"] == {"cop_margin": 0.0, "dcm_gain": 4.0}
    v1 = Policy("v1", {}, env_id="ResidualGait-v1")  # the id's defaults: corrected+stabilized
    assert eval_env_kwargs(v1, "random", overrides)["stabilizer_gains"] == {"dcm_gain": 4.0}


BAD_GAIN_FILES = [("multibody:\n  dcm_gain: -1\n", "dcm_gain"), ("multibody:\n  gain: 1\n", "stabilizer_gains"),
                  ("flat:\n  dcm_gain: 1\n", "stabilizer_gains")]  # fmt: skip


@pytest.mark.parametrize("text, name", BAD_GAIN_FILES)
def test_bad_gains_files_are_named_before_simulating(tmp_path, text, name):
    path = tmp_path / "gains.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=name):
        evaluate_main(["none"], None, ["paper-40-0.6"], 1, None, None, False, stabilizer_gains=str(path))


def test_a_gains_file_is_recorded_and_changes_the_stabilized_row(tmp_path):
    """The re-tuned gains of a file change corrected+stabilized's walk and the JSON records the file."""
    path, plain, tuned = tmp_path / "gains.yaml", tmp_path / "plain.json", tmp_path / "tuned.json"
    path.write_text("multibody:\n  dcm_gain: 4.0\n")
    evaluate_main(["none"], None, ["paper-40-0.8"], 1, str(plain), None, False, comparators=True)
    evaluate_main(["none"], None, ["paper-40-0.8"], 1, str(tuned), None, False, comparators=True,
                  stabilizer_gains=str(path))  # fmt: skip
    a, b = json.loads(plain.read_text()), json.loads(tuned.read_text())
    assert a["gain_files"] == {}
    assert b["gain_files"] == {"stabilizer_gains": {"path": str(path), "gains": {"multibody": {"dcm_gain": 4.0}}}}
    rows = [r["scenarios"]["paper-40-0.8"] for r in (a, b)]
    assert rows[0]["corrected+stabilized"]["zmp_rmse_cm"] != rows[1]["corrected+stabilized"]["zmp_rmse_cm"]
    assert rows[0]["stabilized"]["zmp_rmse_cm"] == rows[1]["stabilized"]["zmp_rmse_cm"]


def test_another_frame_skip_keeps_the_time_limit_in_seconds():
    """An evaluation env at ``frame_skip`` 2 gets 5 times the id's control steps: 15 s of walking, as at 100 Hz."""
    from residual_gait.training.policy import baseline
    from residual_gait.training.rollout import make_eval_env

    policy = baseline()
    for overrides, steps in ((None, 1500), ({"frame_skip": 2}, 7500), ({"frame_skip": 10}, 1500)):
        env = make_eval_env(policy, "paper-40-0.8", overrides=overrides)
        assert env.spec.max_episode_steps == steps
        env.close()


@pytest.mark.parametrize(("argv", "names"), [
    ([], []),
    (["--comparators"], ["corrected", "stabilized", "corrected+stabilized", "stepping"]),
    (["--comparators", "stepping", "corrected"], ["corrected", "stepping"]),
])  # fmt: skip
def test_comparators_takes_all_or_named_rows(argv, names):
    """``--comparators`` alone adds every comparator, with names those (in the table's order); the baseline always
    comes first, and each row carries its comparator's env keywords."""
    from residual_gait.training.cli import build_parser
    from residual_gait.training.comparators import COMPARATORS
    from residual_gait.training.evaluate import build_policies

    for command in ("evaluate", "envelope", "realism"):
        args = build_parser().parse_args([command, *argv, "--policy", "none"])
        policies = build_policies(args.policy, None, args.comparators)
        assert [p.name for p in policies] == ["baseline", *names]
        for policy in policies[1:]:
            assert policy.env_kwargs == {"model": "proposed", **COMPARATORS[policy.name]}


def test_an_unknown_comparator_is_named_before_simulating():
    with pytest.raises(ValueError, match=r"comparators: 'steping' unknown; valid comparators are corrected, "):
        evaluate_main(["none"], None, ["paper-40-0.6"], 1, None, None, False, comparators=["steping"])
