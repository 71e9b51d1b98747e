"""resgait envelope (training.envelope): the summary figures, the JSON schema, a tiny sweep end to end."""

import json

import pytest

from residual_gait.training import envelope as en
from residual_gait.training.cli import main as cli
from residual_gait.training.comparators import COMPARATORS


def _cell(speed, fall_rate, reachable=True):
    return {"commanded_speed": speed, "fall_rate": fall_rate, "reachable": reachable}


def test_speed_figures():
    """The fastest cell without falls, and the speed below which nothing falls, ignoring unreachable cells."""
    grid = [_cell(0.5, 0.0), _cell(0.8, 0.2), _cell(1.0, 0.0), _cell(1.2, None, reachable=False), _cell(0.3, 0.0)]
    assert en.max_speed_no_falls(grid) == 1.0
    assert en.speed_no_falls_below(grid) == 0.5
    assert en.speed_no_falls_below([_cell(0.3, 0.5)]) is None and en.max_speed_no_falls([_cell(0.3, 0.5)]) is None


def test_cells_of_one_speed_count_together():
    """A cell that falls is not hidden by a fall-free one of the same commanded speed, in any order, even when the
    two speeds differ in the last bit (as 0.6 m at T_ss 0.5 s and 0.5 m at T_ss 0.4 s do)."""
    one, other = 1.0, 1.0 + 1e-15
    for tie in ([_cell(one, 0.0), _cell(other, 0.2)], [_cell(other, 0.2), _cell(one, 0.0)]):
        grid = [_cell(0.5, 0.0), *tie]
        assert en.speed_no_falls_below(grid) == 0.5
    assert en.speed_no_falls_below([_cell(0.5, 0.0), _cell(one, 0.0), _cell(other, 0.0)]) == pytest.approx(1.0)


def test_speed_tracked_below_needs_rmse_speed_and_no_falls_in_every_slower_cell():
    """Tracked: no falls, RMSE <= 6 cm, achieved speed within 5 %; the first slower cell that fails any stops it."""

    def cell(speed, rmse=3.0, achieved=None, fall=0.0):
        return {**_cell(speed, fall), "zmp_rmse_cm": rmse, "achieved_speed": speed if achieved is None else achieved}

    grid = [cell(0.3), cell(0.5, achieved=0.52), cell(0.7, rmse=6.5), cell(0.9), _cell(1.2, None, reachable=False)]
    assert en.speed_tracked_below(grid) == 0.5
    assert en.speed_tracked_below([cell(0.3), cell(0.5, achieved=0.53)]) == 0.3  # 6 % fast
    assert en.speed_tracked_below([cell(0.3), cell(0.5, fall=0.1)]) == 0.3
    assert en.speed_tracked_below([cell(0.3, rmse=7.0), cell(0.5)]) is None


def test_speed_tracked_below_on_the_tick_mean_when_every_cell_measured_it():
    """With the cells' tick-mean RMSE the envelope also reports ``speed_tracked_below_tick_mean``, on that RMSE."""

    def cell(speed, rmse, tick_mean=None):
        out = {**_cell(speed, 0.0), "zmp_rmse_cm": rmse, "achieved_speed": speed}
        return out if tick_mean is None else {**out, en.TICK_MEAN_RMSE: tick_mean}

    grid = [cell(0.3, 3.0, 2.0), cell(0.5, 6.5, 4.5), cell(0.7, 7.0, 6.2), _cell(1.2, None, reachable=False)]
    assert en.tracked_below_entries(grid) == {"speed_tracked_below": 0.3, "speed_tracked_below_tick_mean": 0.5}
    assert en.tracked_below_entries([cell(0.3, 3.0, 2.0), cell(0.5, 6.5)]) == {"speed_tracked_below": 0.3}


def test_push_survived_needs_every_smaller_impulse():
    """A push size counts if it and every smaller one are survived in >= 90 % of the trials, phases pooled."""

    def cell(impulse, rate, direction="forward", phase="mid-ss"):
        return {"impulse": impulse, "survival_rate": rate, "trials": 10, "direction": direction, "phase": phase}

    grid = [cell(0, 1.0), cell(10, 1.0), cell(10, 0.8, phase="ds"), cell(20, 0.5), cell(30, 1.0),
            cell(0, 1.0, "backward"), cell(10, 0.5, "backward")]  # fmt: skip
    assert en.push_survived_ns(grid, "forward") == 10  # 10 N s: 18 of 20 survive; 20 N s fails, so 30 does not count
    assert en.push_survived_ns(grid, "backward") == 0
    assert en.push_survived_ns(grid, "forward", threshold=0.5) == 30
    assert en.push_survived_ns(grid, "backward", threshold=0.5) == 10


@pytest.mark.parametrize(
    "kwargs, name",
    [({"step_lengths": (1.5,)}, "step_lengths"), ({"single_supports": (0.1,)}, "single_supports"),
     ({"impulses": (20.0, 10.0)}, "impulses"), ({"impulses": (-5.0,)}, "impulses"), ({"episodes": 0}, "episodes")],
)  # fmt: skip
def test_bad_grid_is_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        en.Grid(**kwargs)


@pytest.mark.parametrize("impulse", [600.0, float("nan")])
def test_bad_video_impulse_is_named_before_the_sweep(impulse):
    with pytest.raises(ValueError, match="video_impulse"):
        en.main([], False, None, None, None, quick=True, video=True, video_impulse=impulse)
    with pytest.raises(ValueError, match="video_phase"):
        en.main([], False, None, None, None, quick=True, video=True, video_phase="late")


def test_bad_gains_file_is_named_before_the_sweep(tmp_path):
    path = tmp_path / "gains.yaml"
    path.write_text("multibody:\n  ankle_share: 2.0\n")
    with pytest.raises(ValueError, match="ankle_share"):
        en.main([], True, None, None, None, quick=True, stepping_gains=str(path))


def test_tiny_envelope_end_to_end(tmp_path):
    """--quick with a one-cell grid: the summary, the JSON schema and both heat maps."""
    out, path = tmp_path / "plots", tmp_path / "envelope.json"
    code = cli(
        [
            "envelope",
            "--quick",
            "--comparators",
            "--step-lengths",
            "0.4,0.6",
            "--single-supports",
            "0.3",
            "--impulses",
            "0,60",
            "--episodes",
            "1",
            "--workers",
            "1",
            "--json",
            str(path),
            "--out",
            str(out),
        ]
    )
    assert code == 0
    result = json.loads(path.read_text())
    assert set(result) == {"settings", "controllers", "capture_bound_ns"}
    assert result["settings"]["step_lengths"] == [0.4, 0.6] and result["settings"]["impulses"] == [0.0, 60.0]
    assert list(result["controllers"]) == ["baseline", *COMPARATORS]
    for controller in result["controllers"].values():
        assert set(controller) == {"max_speed_no_falls", "speed_no_falls_below", "speed_tracked_below",
                                   "push_survived_ns", "push_half_survived_ns", "push_fraction_of_bound", "speed_grid",
                                   "push_grid"}  # fmt: skip
        assert set(controller["push_survived_ns"]) == {"forward", "backward"}
        assert len(controller["speed_grid"]) == 2 and len(controller["push_grid"]) == 2 * 3 * 2
        for cell in controller["speed_grid"]:
            assert {"step_length", "single_support", "commanded_speed", "reachable", "fall_rate", "zmp_rmse_cm",
                    "achieved_speed"} <= set(cell)  # fmt: skip
        for cell in controller["push_grid"]:
            assert set(cell) == {"direction", "phase", "impulse", "trials", "survival_rate"}
            assert 0.0 <= cell["survival_rate"] <= 1.0
    # 0.6 m at T_ss 0.3 s is out of the corrected plan's reach, within the plain plan's
    reach = {name: [c["reachable"] for c in r["speed_grid"]] for name, r in result["controllers"].items()}
    assert reach["baseline"] == [True, True] and reach["corrected"] == [True, False]
    # a 60 N s push (0.73 m/s on 82 kg) topples the open-loop gait; no push never does
    grid = result["controllers"]["baseline"]["push_grid"]
    pushes = {(c["impulse"], c["direction"]): c["survival_rate"] for c in grid}
    assert pushes[(0.0, "forward")] == 1.0 and pushes[(60.0, "forward")] == 0.0
    assert (out / "envelope_speed.png").stat().st_size > 0 and (out / "envelope_push.png").stat().st_size > 0


def test_capture_bounds_per_phase():
    """The bound of the push walk: per direction and phase, any number of steps absorbs more than one; the pooled
    figure is the weakest phase's; a forward push in mid single support meets the walk's DCM already ahead of the
    stance ankle, so its bound is below early single support's."""
    from residual_gait.training.envelope import PUSH_PHASES, capture_bounds

    bounds = capture_bounds()
    for direction in ("forward", "backward"):
        phases = bounds["per_phase"][direction]
        assert set(phases) == set(PUSH_PHASES)
        for b in phases.values():
            assert 0.0 < b["one_step"] < b["any_steps"]
        assert bounds["bound"][direction] == min(b["any_steps"] for b in phases.values())
    forward = bounds["per_phase"]["forward"]
    assert forward["mid-ss"]["dcm_offset"] > forward["early-ss"]["dcm_offset"]
    assert forward["mid-ss"]["one_step"] < forward["early-ss"]["one_step"]


def test_bad_policy_fails_before_the_sweep(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        cli(["envelope", "--quick", "--policy", str(tmp_path), "--workers", "1"])
    assert exit_info.value.code == 2 and "policy" in capsys.readouterr().err


def test_push_video(tmp_path):
    """--video: a GIF per controller of the push walk with the 40 N s push, or the push asked for."""
    controller = en.controllers_for([], comparators=False)[0]
    try:
        (path,) = en.write_push_videos([controller], tmp_path)
        (pulled,) = en.write_push_videos([controller], tmp_path, impulse=-30.0, phase="ds")
    except Exception as err:  # no GL on this machine
        if "GL" not in str(err) and "EGL" not in str(err):
            raise
        pytest.skip(f"no OpenGL context: {err}")
    assert path.name == "video_baseline_push_40Ns_mid-ss.gif" and path.stat().st_size > 0
    assert pulled.name == "video_baseline_push_-30Ns_ds.gif" and pulled.stat().st_size > 0
