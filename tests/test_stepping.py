"""envs.stepping: the capture-point stepper's law, and its place in the env and the vector env."""

import math
from dataclasses import asdict
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from residual_gait import envs
from residual_gait.envs import layout
from residual_gait.envs.residual_gait import REWARD_TERMS, ResidualGaitEnv
from residual_gait.envs.stepping import (
    GAINS_FILE,
    INFO_KEYS,
    CommandedSchedule,
    Stepper,
    SteppingGains,
    capture_point_step,
    committed_gains,
)
from residual_gait.pattern.generator import WalkingPatternGenerator
from residual_gait.pattern.models import make_model
from residual_gait.pattern.params import RobotParams, StepCommand
from residual_gait.pattern.plan_correction import CORRECTIONS
from residual_gait.training.envelope import PUSH_STEP, PUSH_WALK, PUSH_WALK_STEPS, push_onset

OMEGA, TICK = 4.35, 0.01
GAINS = SteppingGains(ankle_share=0.5, dcm_deadband=0.0, offset_weight=0.5, timing_weight=5.0)
ROOM = (0.09, 0.16)  # heel and toe around a plan's ZMP at the stance ankle
WIDE = ((0.0, 1.0), (0.0, 10.0))  # limits that never bind: landing and touchdown ranges


def _request(deviation, gains=GAINS, limits=WIDE, time=0.2, touchdown=0.6, xi=0.1):
    return capture_point_step(gains, time, 0.0, 0.4, touchdown, xi, deviation, ROOM, OMEGA, *limits, TICK)


def test_no_step_while_the_ankle_captures_the_deviation():
    for deviation in (-0.045, 0.0, 0.03, 0.08):  # within half the heel (0.045) and half the toe (0.08)
        assert _request(deviation) is None


def test_forward_push_steps_longer_and_sooner_backward_shorter_and_later():
    forward, backward = _request(0.15), _request(-0.10)
    assert forward.landing > 0.4 and forward.touchdown_time < 0.6
    assert backward.landing < 0.4 and backward.touchdown_time > 0.6
    assert not forward.clipped and not backward.clipped
    for request in (forward, backward):  # touchdowns on the control ticks from now
        assert (request.touchdown_time - 0.2) / TICK == pytest.approx(round((request.touchdown_time - 0.2) / TICK))


def test_landing_only_law_matches_the_closed_form():
    """With w_tau = 0 the touchdown stays and the landing moves by e / (1 + w_b), e = dp + (dxi - dp) tau."""
    gains = SteppingGains(ankle_share=0.5, dcm_deadband=0.0, offset_weight=0.5, timing_weight=0.0)
    deviation = 0.12
    request = _request(deviation, gains)
    held = 0.5 * ROOM[1]
    error = held + (deviation - held) * math.exp(OMEGA * 0.4)
    assert request.touchdown_time == pytest.approx(0.6, abs=1e-12)
    assert request.landing == pytest.approx(0.4 + error / 1.5, rel=1e-12)


def test_backward_offset_share_weighs_backward_errors_only():
    """Share 0: a backward request is the one with w_b = 0 (lands farther back), a forward one is unchanged."""
    share = SteppingGains(**{**asdict(GAINS), "backward_offset_share": 0.0})
    no_offset = SteppingGains(**{**asdict(GAINS), "offset_weight": 0.0})
    assert _request(-0.10, share) == _request(-0.10, no_offset)
    assert _request(-0.10, share).landing < _request(-0.10).landing
    assert _request(0.15, share) == _request(0.15)


def test_requests_beyond_the_limits_are_clipped_and_say_so():
    request = _request(0.3, limits=((0.0, 0.6), (0.3, 0.7)))
    assert request.clipped
    assert request.landing == 0.6 and request.touchdown_time >= 0.3 - 1e-12


@pytest.mark.parametrize("kwargs, name", [
    ({"stepping": "dcm"}, "stepping"),
    ({"stepping_gains": {"ankle_share": 0.5}}, "stepping_gains"),
    ({"stepping": "capture_point", "stepping_gains": {"gain": 1.0}}, "stepping_gains"),
    ({"stepping": "capture_point", "stepping_gains": {"ankle_share": 2.0}}, "ankle_share"),
    ({"stepping": "capture_point", "stepping_gains": {"backward_offset_share": 1.5}}, "backward_offset_share"),
])  # fmt: skip
def test_bad_stepping_keywords_name_themselves(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ResidualGaitEnv(**kwargs)


def test_committed_gains_load_for_every_nominal():
    text = GAINS_FILE.read_text()
    for correction in CORRECTIONS:
        assert isinstance(committed_gains(correction), SteppingGains)
        assert f"{correction}:" in text


def _push_walk(stepping: str, impulse: float, phase: str, seed: int = 0, env_out: list | None = None,
               **kwargs) -> tuple[str, list[dict]]:  # fmt: skip
    """The envelope's push walk pushed once with zero actions: the termination reason and every step's info (and
    the env appended to ``env_out``, if given)."""
    env = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", stepping=stepping,
                          scenario=[PUSH_WALK] * PUSH_WALK_STEPS, **kwargs)  # fmt: skip
    if env_out is not None:
        env_out.append(env)
    env.reset(seed=seed, options={"pushes": [(push_onset(phase), impulse)]})
    infos = []
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(6))
        infos.append(info)
        if terminated or truncated:
            return info["termination_reason"], infos


def test_unpushed_walk_is_bitwise_the_stabilized_nominal():
    """The stepper never acts on an unpushed walk: every observation and reward is corrected+stabilized's."""
    plain = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", scenario="paper-40-0.6")
    stepping = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", stepping="capture_point",
                               scenario="paper-40-0.6")  # fmt: skip
    a, _ = plain.reset(seed=3)
    b, info = stepping.reset(seed=3)
    assert np.array_equal(a, b) and set(INFO_KEYS) <= set(info)
    while True:
        a, ra, ta, tra, _ = plain.step(np.zeros(6))
        b, rb, tb, trb, info = stepping.step(np.zeros(6))
        assert np.array_equal(a, b) and (ra, ta, tra) == (rb, tb, trb)
        assert not info["step_adjusted"] and info["landing_shift"] == 0.0
        if ta or tra:
            break
    assert stepping._stepper.adjustments == 0


def test_stepper_survives_a_push_that_topples_the_stabilized_nominal():
    """70 N s forward in mid single support: corrected+stabilized falls; with the stepper the pushed step lands
    longer and sooner and the walk completes. (At 80 N s the committed stepper falls on this seed since its
    ``backward_offset_share`` of 0.25, 2026-12-24: the step after the recovery, with the DCM behind it, is too
    short; with domain randomisation the envelope's trials survive 9 of 10, as before.)"""
    reason, _ = _push_walk("none", 70.0, "mid-ss")
    assert reason != "none"
    reason, infos = _push_walk("capture_point", 70.0, "mid-ss")
    assert reason == "none"
    assert any(i["step_adjusted"] for i in infos)
    assert max(i["landing_shift"] for i in infos) > 0.05
    assert min(i["touchdown_shift"] for i in infos) < 0.0


def test_a_backward_share_below_one_catches_a_mid_swing_backward_push():
    """70 N s backward at mid single support: corrected+stabilized falls, and so does the stepper whose backward
    error takes the forward one's landing weight (``backward_offset_share`` 1); the committed stepper (0.25) steps
    farther back and walks on."""
    assert _push_walk("none", -70.0, "mid-ss")[0] != "none"
    reason, full = _push_walk("capture_point", -70.0, "mid-ss", stepping_gains={"backward_offset_share": 1.0})
    assert reason != "none"
    reason, infos = _push_walk("capture_point", -70.0, "mid-ss")
    assert reason == "none"

    def pushed_step_landing(walk: list[dict]) -> float:
        return min(i["landing_shift"] for i in walk if i["step_index"] == PUSH_STEP)

    assert pushed_step_landing(infos) < pushed_step_landing(full) - 0.05  # m: 0.44 against 0.37 behind its plan


def test_a_step_behind_the_stance_ankle_catches_a_backward_push():
    """50 N s backward early in single support puts the DCM behind the heel: a stepper that may land no farther back
    than beside the stance ankle falls; the same law allowed 0.3 m behind it lands there and walks on."""
    gains = {"ankle_share": 0.25, "offset_weight": 0.25, "timing_weight": 5.0,
             "backward_offset_share": 1.0}  # the law this was written on, whatever the committed gains  # fmt: skip
    reason, infos = _push_walk("capture_point", -50.0, "early-ss", stepping_gains={**gains, "max_backward_step": 0.0})
    assert reason != "none" and min(i["landing_shift"] for i in infos) >= -PUSH_WALK.length - 1e-9
    env: list[ResidualGaitEnv] = []
    reason, infos = _push_walk("capture_point", -50.0, "early-ss", stepping_gains={**gains, "max_backward_step": 0.3},
                               env_out=env)  # fmt: skip
    assert reason == "none"
    assert min(i["landing_shift"] for i in infos) < -PUSH_WALK.length - 0.1  # landed > 10 cm behind the stance ankle
    # The double support after it: the stabilizer moves the load onto the landed foot, behind the stance one (it
    # used to split the load evenly when the landed foot was not ahead).
    k = next(i["step_index"] for i in infos if i["landing_shift"] < -PUSH_WALK.length)
    plan = env[0]._generator.plan(k)
    assert plan.footprints[2] < plan.footprints[1]
    landed = 1 - plan.stance
    after = [i for i in infos if i["step_index"] == k and i["support_phase"] == "double"]
    shares = [np.array(i["foot_force_desired"]) / sum(i["foot_force_desired"]) for i in after]
    assert shares[0][landed] < 0.7 and shares[-1][landed] > 0.9


def test_the_stepper_gain_sets_the_planners_backward_limit():
    env = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", stepping="capture_point",
                          stepping_gains={"max_backward_step": 0.2})  # fmt: skip
    env.reset(seed=0)
    assert env._generator.max_backward_step == 0.2
    env = ResidualGaitEnv(action_mode="task+step")  # a step residual without a law: no step back
    env.reset(seed=0)
    assert env._generator.max_backward_step == 0.0


@pytest.mark.parametrize("gains, task_gate", [(None, 0.0), ({"dcm_bias_time": 1.0}, 0.0), (None, 0.03)])
def test_vector_env_with_the_stepper_is_bitwise_the_single_env(gains, task_gate):
    """Also with the bias estimate, which each sub-env's stepper keeps and resets (autoreset included), and with the
    task residual's gate, which scales each sub-env's own actions."""
    kwargs = {"stepping": "capture_point", "domain_randomization": True, "push_impulse": (40.0, 110.0),
              "push_probability": 0.02, "schedule_weight": 0.5, "stepping_gains": gains,
              "task_residual_gate": task_gate}  # fmt: skip
    n, steps = 2, 250
    venv = gym.make_vec(envs.ENV_ID_V1, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)
    singles = [gym.make(envs.ENV_ID_V1, **kwargs) for _ in range(n)]
    obs, _ = venv.reset(seed=5)
    for i, single in enumerate(singles):
        assert np.array_equal(obs[i], single.reset(seed=5 + i)[0])
    adjusted = 0
    rng = np.random.default_rng(0)
    for k in range(steps):
        actions = rng.uniform(-1, 1, (n, 6)).astype(np.float32)
        obs, reward, terminated, truncated, info = venv.step(actions)
        for i, single in enumerate(singles):
            expected, expected_reward, term, trunc, expected_info = single.step(actions[i])
            assert (reward[i], terminated[i], truncated[i]) == (expected_reward, term, trunc), (k, i)
            ended = info["final_info"] if term or trunc else info  # an autoreset moves the episode's last info
            for key in INFO_KEYS:
                assert ended[key][i] == expected_info[key], (k, i, key)
            adjusted += bool(expected_info["step_adjusted"])
            if term or trunc:
                expected, _ = single.reset()
            assert np.array_equal(obs[i], expected), (k, i)
    assert adjusted > 0  # the pushes made the stepper act
    venv.close()


def test_task_gain_is_one_within_the_gate_and_zero_beyond_twice_it():
    stepper = Stepper(GAINS, make_model("proposed", RobotParams()), TICK, *ROOM, task_gate=0.04)
    gains = [stepper.task_gain(d) for d in (0.0, 0.04, -0.04, 0.06, -0.06, 0.08, -0.2)]
    assert gains == pytest.approx([1.0, 1.0, 1.0, 0.5, 0.5, 0.0, 0.0], abs=1e-12)


def _task_gated_walk(gate: float, pushes: list, noise: float = 0.0) -> list[dict]:
    """The push walk in task mode on the stepper with ``gate`` and a constant task action (one entry past the clip)
    plus uniform noise of ``noise`` (the same for every gate): every control step's info, with the clipped action
    the servos took as ``"taken"``."""
    env = _task_env("task", stepping="capture_point", task_residual_gate=gate,
                    stepping_gains={"backward_offset_share": 1.0})  # the law these were written on  # fmt: skip
    env.reset(seed=0, options={"pushes": pushes})
    rng = np.random.default_rng(0)
    infos = []
    for _ in range(400):
        action = np.array([0.1, -1.2, 0.05, 0.05, -0.05, 0.05]) + rng.uniform(-noise, noise, 6)  # the hip 3 cm lower
        _, reward, terminated, truncated, info = env.step(action)
        assert reward == sum(info[f"reward_{name}"] for name in REWARD_TERMS)
        taken = env._state[layout.ACTION : layout.ACTION + 6].copy()
        infos.append({**info, "taken": taken, "expected": info["task_residual_gain"] * np.clip(action, -1, 1)})
        if terminated or truncated:
            break
    return infos


def test_a_task_gate_that_never_shuts_is_bitwise_no_gate():
    """A 0.5 m gate on an unpushed walk: the DCM never strays that far, so the rollout is the ungated one."""
    gated, plain = _task_gated_walk(0.5, [], noise=0.3), _task_gated_walk(0.0, [], noise=0.3)
    assert len(gated) == len(plain) and all(i["task_residual_gain"] == 1.0 for i in gated + plain)
    for a, b in zip(gated, plain, strict=True):
        assert np.array_equal(a["taken"], b["taken"])
        assert np.array_equal(a["zmp_measured"], b["zmp_measured"], equal_nan=True)


def test_the_task_gate_shuts_the_task_residual_under_a_push():
    """80 N s forward at mid single support: the gate (5 cm) stays open before the push and shuts after it, and
    the servos take the clipped action times the gain on every tick."""
    onset = push_onset("mid-ss")
    infos = _task_gated_walk(0.05, [(onset, 80.0)])
    before = [i for i in infos if i["time"] <= onset]
    after = [i for i in infos if onset < i["time"] < onset + 0.3]
    assert before and all(i["task_residual_gain"] == 1.0 for i in before)
    assert any(i["task_residual_gain"] == 0.0 for i in after)
    for i in infos:
        np.testing.assert_allclose(i["taken"], i["expected"], rtol=0, atol=1e-15)


def test_a_task_gate_needs_the_stepper():
    with pytest.raises(ValueError, match="task_gate"):
        Stepper(None, make_model("proposed", RobotParams()), TICK, *ROOM, task_gate=0.05)


@pytest.mark.parametrize("kwargs", [
    {"task_residual_gate": 0.1, "action_mode": "task"},  # no stepper
    {"task_residual_gate": 0.1, "stepping": "capture_point"},  # joint mode
    {"task_residual_gate": -0.1, "action_mode": "task", "stepping": "capture_point"},
    {"task_residual_gate": 0.6, "action_mode": "task", "stepping": "capture_point"},
])  # fmt: skip
def test_bad_task_gate_is_named(kwargs):
    with pytest.raises(ValueError, match="task_residual_gate"):
        ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", **kwargs)


def _task_env(mode: str, **kwargs) -> ResidualGaitEnv:
    return ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", action_mode=mode,
                           scenario=[PUSH_WALK] * PUSH_WALK_STEPS, **kwargs)  # fmt: skip


def test_task_step_mode_spaces_and_zero_residual_is_task_mode():
    """8 actions and 59 observations; the step residual at 0 gives task mode's rollout bitwise."""
    task, step = _task_env("task"), _task_env("task+step")
    assert step.action_space.shape == (8,) and step.observation_space.shape == (59,)
    a, _ = task.reset(seed=2)
    b, info = step.reset(seed=2)
    assert np.array_equal(a, b[:55]) and set(INFO_KEYS) <= set(info)
    rng = np.random.default_rng(1)
    for _ in range(200):
        action = rng.uniform(-1, 1, 6).astype(np.float32)
        a, ra, *_ = task.step(action)
        b, rb, _, _, info = step.step(np.concatenate([action, [0.0, 0.0]]).astype(np.float32))
        assert np.array_equal(a, b[:55]) and ra == rb
        assert not info["step_adjusted"] and b[55] == b[56] == b[58] == 0.0


def test_task_step_residual_moves_the_running_step():
    env = _task_env("task+step")
    env.reset(seed=0)
    action = np.zeros(8, dtype=np.float32)
    while env._row[2] != 0.0 or env._row[0] < 1:  # into the single support of step 1
        env.step(action)
    action[6], action[7] = 0.4, -0.25  # 10 cm longer, 50 ms sooner
    obs, _, _, _, info = env.step(action)
    assert info["step_adjusted"] and not info["step_clipped"]
    assert info["landing_shift"] == pytest.approx(0.1, abs=1e-7)  # 0.25 m times the float32 0.4
    assert info["touchdown_shift"] == pytest.approx(-0.05, abs=0.5 * env.control_dt + 1e-9)
    assert obs[55] == pytest.approx(0.1, abs=1e-6) and obs[56] == pytest.approx(info["touchdown_shift"], abs=1e-6)
    obs, _, _, _, info = env.step(action)  # the same request again: nothing changes
    assert not info["step_adjusted"]


def test_step_residual_is_read_on_decision_ticks_and_held_between():
    """step_decision_period=5: a residual that changes every tick moves the step only on every 5th tick of the single
    support, counted from its first, and the landing holds the last one read; the next step starts from zero."""
    env = _task_env("task+step", step_decision_period=5)
    env.reset(seed=0)
    action = np.zeros(8, dtype=np.float32)
    while env._row[2] != 0.0 or env._row[0] < 1:  # into the single support of step 1
        env.step(action)
    first = env._tick
    plan = env._generator.plan(1)
    assert first == round(plan.start_time / env.control_dt)  # the step's first tick of single support
    shifts = []
    for i in range(12):
        action[6] = 0.06 * (i + 1)  # 1.5 cm more landing each tick
        _, _, _, _, info = env.step(action)
        assert info["step_adjusted"] == (i % 5 == 0) and not info["step_rejected"], i
        shifts.append(info["landing_shift"])
    assert shifts[0] == shifts[4] == pytest.approx(0.015, abs=1e-7)
    assert shifts[5] == shifts[9] == pytest.approx(0.09, abs=1e-7) and shifts[10] == pytest.approx(0.165, abs=1e-7)
    action[6] = 0.0
    while env._row[0] < 2 or env._row[2] != 0.0:  # into the next step's single support
        env.step(action)
    _, _, _, _, info = env.step(action)  # a zero residual: the step keeps its plan
    assert info["landing_shift"] == 0.0 and not info["step_adjusted"]


def test_step_term_prices_the_residual_in_force():
    """step_weight: -w (s_landing^2 + s_timing^2) / 2 of the held step residual in action units while the step can
    change, 0 in double support; the reward stays the sum of its terms. Without the weight the term is 0."""
    env = _task_env("task+step", step_weight=0.4, alive_weight=1.0)
    plain = _task_env("task+step")
    env.reset(seed=0)
    plain.reset(seed=0)
    action = np.zeros(8, dtype=np.float32)
    action[6], action[7] = 0.4, -0.25
    in_force = []
    for _ in range(150):
        _, reward, _, _, info = env.step(action)
        _, _, _, _, plain_info = plain.step(action)
        assert reward == sum(info[f"reward_{name}"] for name in REWARD_TERMS) and plain_info["reward_step"] == 0.0
        if info["support_phase"] == "double":
            assert info["reward_step"] == 0.0
        elif info["reward_step"]:
            in_force.append(info["reward_step"])
    assert in_force and in_force == pytest.approx([-0.4 * (0.4**2 + 0.25**2) / 2] * len(in_force), rel=1e-6)


@pytest.mark.parametrize("start", ["walking", "rest"])
def test_schedule_drift_is_the_landing_shift_less_the_delay_at_the_commanded_speed(start):
    """CommandedSchedule: 0 on the walk as commanded (past its last command too); a step 6 cm longer and 50 ms later
    drifts by 0.06 - v 0.05, and every later step keeps the shift and the delay (they move with the changed one),
    the delay at its own commanded speed v (0.3 m per 0.7 s, or 0.35 m per 0.7 s)."""
    steps = [StepCommand(0.3, 0.6, 0.1), StepCommand(0.35, 0.4, 0.3)] * 3
    generator = WalkingPatternGenerator(RobotParams(), "proposed", steps, start=start, rest_duration=0.4)
    schedule = CommandedSchedule(generator)
    assert [schedule.drift(generator.plan(k)) for k in range(8)] == pytest.approx([0.0] * 8, abs=1e-12)
    time = generator.step_start(2) + 0.2
    plan = generator.plan(2)
    generator.adjust_step(time, plan.footprints[2] + 0.06, plan.touchdown_time + 0.05)
    expected = [0.06 - steps[min(k, 5)].length / steps[min(k, 5)].period * 0.05 for k in range(2, 8)]
    assert [schedule.drift(generator.plan(k)) for k in range(2, 8)] == pytest.approx(expected, abs=1e-9)
    assert schedule.drift(generator.plan(1)) == pytest.approx(0.0, abs=1e-12)


def test_schedule_follows_commands_given_later():
    """A command set (set_step) or appended after the schedule was made is part of the schedule; a step change
    (adjust_step) is not."""
    generator = WalkingPatternGenerator(RobotParams(), "proposed", [StepCommand(0.3, 0.6, 0.1)] * 4)
    schedule = CommandedSchedule(generator)
    assert schedule.drift(generator.plan(0)) == 0.0
    generator.set_step(3, StepCommand(0.4, 0.5, 0.2))
    generator.append_step(StepCommand(0.2, 0.7, 0.1))
    assert [schedule.drift(generator.plan(k)) for k in range(5)] == pytest.approx([0.0] * 5, abs=1e-12)
    assert generator.commanded_step(3) == StepCommand(0.4, 0.5, 0.2) == generator.commanded[3]


def test_schedule_term_scores_the_drift_and_the_observation_shows_it():
    """schedule = w exp(-(d / sigma)^2) of info["schedule_drift"], the last observation entry; the reward stays the
    sum of its terms. A longer landing residual drifts the walk ahead; without the weight the term is 0."""
    env = _task_env("task+step", schedule_weight=0.5, schedule_sigma=0.1)
    plain = _task_env("task+step")
    env.reset(seed=0)
    plain.reset(seed=0)
    action = np.zeros(8, dtype=np.float32)
    action[6] = 0.2  # every step 5 cm longer than its plan
    drifts = []
    for _ in range(250):
        obs, reward, terminated, _, info = env.step(action)
        _, _, _, _, plain_info = plain.step(action)
        assert not terminated
        assert reward == sum(info[f"reward_{name}"] for name in REWARD_TERMS) and plain_info["reward_schedule"] == 0.0
        drift = info["schedule_drift"]
        assert obs[58] == pytest.approx(drift, abs=1e-6)
        assert info["reward_schedule"] == pytest.approx(0.5 * math.exp(-((drift / 0.1) ** 2)), rel=1e-12)
        drifts.append(drift)
    assert drifts[0] == pytest.approx(0.05, abs=1e-6) and max(drifts) > 0.09  # from the first tick; two steps


@pytest.mark.parametrize("start", ["walking", "rest"])
def test_commanded_speed_is_the_walks_command_whatever_the_steps_become(start):
    """info["commanded_speed"] is the running step's speed as commanded (0 before a rest start's first step): steps
    made 10 cm longer and 50 ms sooner do not move it."""
    walk = [StepCommand(0.3, 0.6, 0.1), StepCommand(0.2, 0.7, 0.2)] * 4
    env = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", action_mode="task+step", scenario=walk,
                          start=start)  # fmt: skip
    env.reset(seed=0)
    action = np.zeros(8, dtype=np.float32)
    action[6], action[7] = 0.4, -0.25
    for _ in range(250):
        _, _, terminated, _, info = env.step(action)
        assert not terminated
        k = info["step_index"]
        assert info["commanded_speed"] == (walk[k].speed if k >= 0 else 0.0), k
    assert env._generator.command(1).speed != walk[1].speed  # the steps did change


def test_bad_schedule_sigma_is_named():
    with pytest.raises(ValueError, match="schedule_sigma"):
        _task_env("task+step", schedule_sigma=0.0)


def test_bad_decision_period_is_named():
    with pytest.raises(ValueError, match="step_decision_period"):
        _task_env("task+step", step_decision_period=0)


def test_task_step_rejects_bad_actions_before_touching_the_plan():
    env = _task_env("task+step")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(6,\).*\(8,\)"):
        env.step(np.zeros(6))
    action = np.zeros(8)
    action[6] = np.nan
    with pytest.raises(ValueError):
        env.step(action)
    assert env._stepper.adjustments == 0


def _gated_walk(gate: float, pushes: list, timing: float = 0.0, **kwargs: bool) -> list[dict]:
    """The push walk in task+step mode on the stepper, with a constant step residual of +5 cm (and ``timing`` of
    the touchdown action), the step term priced (weight 0.4) and ``gate``: every control step's info, with the
    landing residual in force [m] as ``"in_force"``."""
    env = _task_env("task+step", stepping="capture_point", step_residual_gate=gate, step_weight=0.4, alive_weight=1.0,
                    **kwargs)  # fmt: skip
    env.reset(seed=0, options={"pushes": pushes})
    action = np.zeros(8, dtype=np.float32)
    action[6] = 0.2  # 5 cm longer
    action[7] = timing
    infos = []
    for _ in range(400):
        _, reward, terminated, truncated, info = env.step(action)
        assert reward == sum(info[f"reward_{name}"] for name in REWARD_TERMS)
        infos.append({**info, "in_force": env._stepper.residual_in_force[0]})
        if terminated or truncated:
            break
    return infos


def test_a_shut_gate_keeps_the_step_residual_off_an_unpushed_walk():
    """step_residual_gate=0.1 m: on an unpushed walk the DCM stays within 10 cm of the plan, so the +5 cm residual
    never moves a step and the step term prices nothing; without the gate it moves every step, and is priced."""
    gated, open_ = _gated_walk(0.1, []), _gated_walk(0.0, [])
    assert not any(i["step_adjusted"] for i in gated) and all(i["landing_shift"] == 0.0 for i in gated)
    assert all(i["in_force"] == 0.0 and i["reward_step"] == 0.0 for i in gated)
    assert sum(i["step_adjusted"] for i in open_) >= 3 and min(i["reward_step"] for i in open_) < 0.0


def test_an_ungated_timing_residual_acts_behind_a_shut_gate():
    """timing_residual_gated=False: on the unpushed walk the shut gate keeps the landing residual off, while a
    constant touchdown residual of +20 ms re-times steps; gated (the default) it re-times none."""
    gated = _gated_walk(0.1, [], timing=0.1)
    ungated = _gated_walk(0.1, [], timing=0.1, timing_residual_gated=False)
    assert all(i["touchdown_shift"] == 0.0 and i["landing_shift"] == 0.0 for i in gated)
    assert all(i["in_force"] == 0.0 and i["landing_shift"] == 0.0 for i in ungated)
    assert max(i["touchdown_shift"] for i in ungated) == pytest.approx(0.02, abs=1e-9)


@pytest.mark.parametrize("value", [False, "no", 0])
def test_an_ungated_timing_residual_needs_the_gate_and_a_bool(value):
    with pytest.raises(ValueError, match="timing_residual_gated"):
        ResidualGaitEnv(action_mode="task+step", stepping="capture_point", timing_residual_gated=value)
    with pytest.raises(ValueError, match="timing_gated"):
        Stepper(SteppingGains(), make_model("proposed", RobotParams()), TICK, *ROOM, timing_gated=False)


def test_the_gate_opens_under_a_push():
    """80 N s forward at mid single support moves the DCM past the gate: the residual acts only after the push, and
    the step term prices it exactly on the ticks it acts."""
    onset = push_onset("mid-ss")
    gated = _gated_walk(0.1, [(onset, 80.0)])
    acting = [i for i in gated if i["in_force"] != 0.0]
    assert acting and min(i["time"] for i in acting) > onset
    assert all(i["reward_step"] == pytest.approx(-0.4 * 0.2**2 / 2, rel=1e-6) for i in acting)
    assert all(i["reward_step"] == 0.0 for i in gated if i["in_force"] == 0.0)


def test_a_gate_needs_the_stepper():
    with pytest.raises(ValueError, match="residual_gate"):
        Stepper(None, make_model("proposed", RobotParams()), TICK, *ROOM, residual_gate=0.05)


@pytest.mark.parametrize("kwargs", [
    {"step_residual_gate": 0.1},  # task mode
    {"step_residual_gate": 0.1, "action_mode": "task+step"},  # no stepper
    {"step_residual_gate": -0.1, "action_mode": "task+step", "stepping": "capture_point"},
    {"step_residual_gate": 0.6, "action_mode": "task+step", "stepping": "capture_point"},
])  # fmt: skip
def test_bad_gate_is_named(kwargs):
    with pytest.raises(ValueError, match="step_residual_gate"):
        ResidualGaitEnv(**kwargs)


def _bare_stepper(**gains: float) -> Stepper:
    """A stepper on 10 ms ticks with these gains, outside any env (for its bias estimate alone)."""
    return Stepper(SteppingGains(**gains), make_model("proposed", RobotParams()), TICK, *ROOM)


def test_bias_estimate_is_the_deviations_moving_average():
    """dcm_bias_time=1 s on 10 ms ticks: a constant deviation d is taken in as d (1 - (1 - 0.01)^n) after n ticks,
    and what the law reads decays by as much; without it the deviation passes unchanged."""
    stepper = _bare_stepper(dcm_bias_time=1.0)
    seen = [stepper._debiased(0.3, 0.05) for _ in range(300)]
    assert seen[0] == (0.3, 0.05)
    assert stepper.dcm_bias == pytest.approx(0.05 * (1.0 - 0.99**300), rel=1e-12)
    assert seen[-1][1] == pytest.approx(0.05 * 0.99**299, rel=1e-12)
    assert seen[-1][0] - seen[-1][1] == pytest.approx(0.25, rel=1e-12)  # the DCM and its deviation move together
    stepper.reset()
    assert stepper.dcm_bias == 0.0
    plain = _bare_stepper()
    assert plain._debiased(0.3, 0.05) == (0.3, 0.05) and plain.dcm_bias == 0.0


def test_bias_window_keeps_a_push_out_of_the_estimate():
    """A deviation that jumps by 15 cm for 30 ticks (a push): a 1 s estimate takes in 1 - 0.99^30 of it, one with a
    4 cm window none; both take in a 3 cm offset."""
    for window, taken in ((0.0, 0.15 * (1.0 - 0.99**30)), (0.04, 0.0)):
        stepper = _bare_stepper(dcm_bias_time=1.0, dcm_bias_window=window)
        for _ in range(30):
            stepper._debiased(0.0, 0.15)
        assert stepper.dcm_bias == pytest.approx(taken, abs=1e-12)
        stepper.reset()
        for _ in range(30):
            stepper._debiased(0.0, 0.03)
        assert stepper.dcm_bias == pytest.approx(0.03 * (1.0 - 0.99**30), rel=1e-12)


def _biased_gains(bias_time: float) -> dict[str, float]:
    return {**asdict(committed_gains("multibody")), "dcm_bias_time": bias_time}


def _slow_walk(bias_time: float, seed: int = 7) -> ResidualGaitEnv:
    """The envelope's 0.3 m, T_ss 0.9 s walk (10 steps) with domain randomisation and zero actions, on the stepper
    with the committed gains and ``bias_time``; the env after the walk."""
    env = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", stepping="capture_point",
                          stepping_gains=_biased_gains(bias_time), domain_randomization=True,
                          scenario=[StepCommand(0.3, 0.9, 0.1)] * 10)  # fmt: skip
    env.reset(seed=seed)
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(6))
        if terminated or truncated:
            assert info["termination_reason"] == "none"
            return env


def test_stepper_stays_off_an_unpushed_randomised_walk():
    """With domain randomisation (seeds 3 and 7) the measured DCM of this unpushed walk stays within about 1.5 cm
    of the plan's, so the law never steps, with or without a 1 s bias estimate, and the estimate stays within 3 cm.
    Before the CoM sensors read the randomised masses (``mj_setConst`` after the draw) they read M'/M times the CoM,
    and the law stepped on both walks. With the estimate the stepper still steps out of the 80 N s push that topples
    corrected+stabilized."""
    for seed in (3, 7):
        assert _slow_walk(0.0, seed)._stepper.adjustments == 0
        debiased = _slow_walk(1.0, seed)._stepper
        assert debiased.adjustments == 0 and abs(debiased.dcm_bias) < 0.03
    reason, infos = _push_walk("capture_point", 80.0, "mid-ss", stepping_gains=_biased_gains(1.0))
    assert reason == "none" and max(i["landing_shift"] for i in infos) > 0.05


@pytest.mark.parametrize("gains, name", [
    ({"dcm_bias_time": -1.0}, "dcm_bias_time"),
    ({"dcm_bias_time": 0.01}, "dcm_bias_time"),
    ({"dcm_bias_time": 31.0}, "dcm_bias_time"),
    ({"dcm_bias_time": 1.0, "dcm_bias_window": -0.01}, "dcm_bias_window"),
    ({"dcm_bias_time": 1.0, "dcm_bias_window": 0.6}, "dcm_bias_window"),
])  # fmt: skip
def test_bad_bias_gains_are_named(gains, name):
    with pytest.raises(ValueError, match=name):
        SteppingGains(**gains)


class _ReachLimitedPlanner:
    """A generator stand-in whose ``adjust_step`` refuses re-plans that start slower than ``needed`` [m/s] (as the
    planner refuses a long step from a body that lags the pushed one); it records every call."""

    def __init__(self, needed: float) -> None:
        self.needed, self.calls = needed, []

    def adjust_step(self, time, landing, touchdown, clip, velocity_change):
        from residual_gait.pattern.errors import UnreachableError

        self.calls.append((landing, velocity_change))
        if velocity_change < self.needed:
            raise UnreachableError("out of reach")
        return "accepted"


def test_a_refused_request_is_tried_again_from_the_measured_dcm_first():
    """``refused_replan_fraction``: a refused try is tried once more from that share of the velocity change that puts
    the plan's DCM on the measured one, omega (xi - xi_plan) / B; refused from both starts, the caller gets None (and
    tries a smaller request). A refusal is reported either way."""
    from residual_gait.envs import nominal as nom

    model = make_model("proposed", RobotParams())
    row = np.zeros(nom.WIDTH)
    row[nom.COM_X], row[nom.COM_XD] = 1.0, 0.4
    xi = 1.0 + 0.4 / model.time_constant + 0.05  # 5 cm ahead of the plan's DCM
    full = model.time_constant * 0.05 / model.b
    stepper = Stepper(SteppingGains(refused_replan_fraction=0.5), model, TICK, *ROOM)
    assert stepper._velocity_change(row, xi, 0.5) == pytest.approx(0.5 * full, rel=1e-12)
    assert stepper._velocity_change(row, xi, 0.0) == 0.0
    planner = _ReachLimitedPlanner(needed=0.4 * full)
    assert stepper._replan(planner, 0.2, 0.7, 0.6, [0.0, stepper._velocity_change(row, xi, 0.5)]) == "accepted"
    assert planner.calls == [(0.7, 0.0), (0.7, pytest.approx(0.5 * full))] and stepper.rejected
    stepper.rejected = False
    planner = _ReachLimitedPlanner(needed=0.6 * full)  # refused from both: None, and the caller halves the step
    assert stepper._replan(planner, 0.2, 0.7, 0.6, [0.0, 0.5 * full]) is None and len(planner.calls) == 2
    assert stepper.rejected


def test_refused_replan_fraction_is_named():
    for value in (-0.1, 1.5):
        with pytest.raises(ValueError, match="refused_replan_fraction"):
            SteppingGains(refused_replan_fraction=value)


def test_replanning_a_refused_step_from_the_measured_dcm_catches_a_forward_push():
    """On the stance-hip base with its re-tuned stepper (``training/results/stance_hip``), 80 N s forward early in
    single support: the long step the law asks for is refused from the plan's body, which lags the pushed one, and
    the walk falls; tried again from half the measured DCM's lead (``refused_replan_fraction`` 0.5) the step is
    taken and the walk completes. (Measured without domain randomisation: 75 N s goes the same way, 85 N s falls with
    either, 70 N s survives with either.)"""
    from residual_gait.envs.gains import read_gain_file

    results = Path(__file__).parents[1] / "training" / "results" / "stance_hip"
    stabilizer = read_gain_file(results / "stabilizer_gains.yaml", "stabilizer_gains")["multibody"]
    gains = read_gain_file(results / "stepping_gains_refused.yaml", "stepping_gains")["multibody"]
    options = {"servo_feedforward": "stance_hip", "correction_solver": "newton", "stabilizer_gains": stabilizer}
    outcome = {}
    for fraction in (0.0, 0.5):
        walk_gains = {**gains, "refused_replan_fraction": fraction}
        reason, infos = _push_walk("capture_point", 80.0, "early-ss", stepping_gains=walk_gains, **options)
        outcome[fraction] = reason
        assert any(i["step_rejected"] for i in infos)
    assert outcome[0.0] != "none" and outcome[0.5] == "none"
