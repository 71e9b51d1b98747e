"""Random walks (envs.random_walk): ranges, the mid-walk change, and the envelope walks' reach."""

import dataclasses

import numpy as np
import pytest

from residual_gait.envs.random_walk import (
    CLOSING_SINGLE_SUPPORT,
    N_STEPS,
    STOP_STEP,
    WALKS,
    sample_walk,
    stopping_steps,
)
from residual_gait.envs.residual_gait import ResidualGaitEnv
from residual_gait.pattern.generator import WalkingPatternGenerator
from residual_gait.pattern.params import RobotParams, StepCommand
from residual_gait.pattern.scenarios import FAST_SCENARIOS


@pytest.mark.parametrize("name", list(WALKS))
def test_walks_stay_in_their_ranges_and_change_once(name):
    walk = dataclasses.replace(WALKS[name], stop_probability=0.0)  # stops: tested below
    rng = np.random.default_rng(0)
    for _ in range(200):
        steps = sample_walk(rng, walk)
        assert len(steps) == N_STEPS and len(set(steps)) <= 2 and steps[0] == steps[1] and steps[-1] == steps[-2]
        for step in steps:
            assert walk.step_length[0] <= step.length <= walk.step_length[1]
            assert walk.single_support[0] <= step.single_support <= walk.single_support[1]


def test_envelope_walks_reach_past_1_2_m_s_and_are_always_within_reach():
    """random-envelope commands up to 1.22 m/s; every walk the env draws is one the legs follow (plain and corrected
    plans), so no episode can fail mid-walk on reach."""
    assert WALKS["random-envelope"].max_speed == pytest.approx(0.55 / 0.45)
    fastest = 0.0
    for correction in ("none", "multibody"):
        env = ResidualGaitEnv(scenario="random-envelope", plan_correction=correction)
        for seed in range(40):
            env.reset(seed=seed)
            generator = env._generator
            fastest = max(fastest, max(c.speed for c in generator.commands))
            env._check_reachable(list(generator.commands))  # raises if the walk is out of reach
    assert fastest > 1.0


@pytest.mark.parametrize("name", list(FAST_SCENARIOS))
def test_fast_scenarios_are_reachable_on_every_nominal(name):
    for correction in ("none", "multibody"):
        ResidualGaitEnv(scenario=name, plan_correction=correction)
    assert FAST_SCENARIOS[name].steps[-1].speed >= 1.0


def test_out_of_reach_walks_are_redrawn(monkeypatch):
    """A distribution that reaches past the legs: the env redraws until the walk is reachable, and says so when it
    never is."""
    from residual_gait.envs import random_walk
    from residual_gait.envs.random_walk import WalkDistribution

    monkeypatch.setitem(random_walk.WALKS, "half-reachable", WalkDistribution((0.5, 0.8), (0.5, 0.5), check_reach=True))
    monkeypatch.setitem(random_walk.WALKS, "unreachable", WalkDistribution((0.8, 0.9), (0.5, 0.5), check_reach=True))
    env = ResidualGaitEnv(scenario="half-reachable")
    for seed in range(5):
        env.reset(seed=seed)
        env._check_reachable(list(env._generator.commands))
    with pytest.raises(RuntimeError, match="out of reach"):
        ResidualGaitEnv(scenario="unreachable").reset(seed=0)


def test_a_walk_whose_corrected_first_step_is_out_of_reach_is_redrawn(monkeypatch):
    """The multibody correction can find a walk out of reach already in the generator's first step (a long step with a
    long double support, drawn by ``random-v2``): the env draws again instead of failing."""
    from residual_gait.envs import residual_gait as rg
    from residual_gait.pattern.errors import UnreachableError

    far = [StepCommand(0.5487, 0.8895, 0.2214)] * N_STEPS
    with pytest.raises(UnreachableError):
        WalkingPatternGenerator(RobotParams(), "proposed", far, plan_correction="multibody")
    near = [StepCommand(0.3, 0.6, 0.1)] * N_STEPS
    draws = iter([far, near])
    monkeypatch.setattr(rg, "sample_walk", lambda rng, walk: next(draws))
    env = ResidualGaitEnv(scenario="random-v2", plan_correction="multibody")
    env.reset(seed=0)
    assert list(env._generator.commands) == near


def test_v2_walks_vary_double_support_and_never_use_the_held_out_bands():
    from residual_gait.pattern.scenarios import HELD_OUT_BANDS

    rng = np.random.default_rng(0)
    doubles = []
    for _ in range(400):
        for step in sample_walk(rng, WALKS["random-v2"]):
            doubles.append(step.double_support)
            for name, value in (("length", step.length), ("single_support", step.single_support),
                                ("double_support", step.double_support)):  # fmt: skip
                low, high = HELD_OUT_BANDS[name]
                assert not low <= value <= high, (name, value)
    assert min(doubles) < 0.07 and max(doubles) > 0.28


def test_random_walks_draw_as_before():
    """The older distributions keep their draws (T_ds fixed, no bands): the first command of seed 0."""
    step = sample_walk(np.random.default_rng(0), WALKS["random"])[0]
    rng = np.random.default_rng(0)
    assert (step.length, step.single_support) == (rng.uniform(0.1, 0.5), rng.uniform(0.6, 0.9))
    assert step.double_support == 0.1


def test_every_held_out_command_uses_a_held_out_value():
    from residual_gait.pattern.scenarios import HELD_OUT_BANDS, HELD_OUT_SCENARIOS

    assert len(HELD_OUT_SCENARIOS) >= 6
    for scenario in HELD_OUT_SCENARIOS.values():
        for step in scenario.steps[1:]:
            values = {"length": step.length, "single_support": step.single_support,
                      "double_support": step.double_support}  # fmt: skip
            assert any(low <= values[k] <= high for k, (low, high) in HELD_OUT_BANDS.items()), scenario.name


@pytest.mark.parametrize("command", [StepCommand(0.3, 0.7, 0.1), StepCommand(0.5, 0.4, 0.1),
                                     StepCommand(0.55, 0.35, 0.05), StepCommand(0.4, 0.5, 0.25)])  # fmt: skip
def test_a_stop_halves_the_steps_closes_the_feet_and_brings_the_plan_to_rest(command):
    """stopping_steps: lengths halve down to at most STOP_STEP, then a closing step of 0 with T_ss >= 0.6 s; the
    corrected plan's body velocity at the walk's end is below 2.5 cm/s (from up to 1.2 m/s, 0.6 m/s of sway)."""
    steps = stopping_steps([command] * N_STEPS)
    assert len(steps) == N_STEPS and steps[-1].length == 0.0 and steps[-1].single_support >= CLOSING_SINGLE_SUPPORT
    lengths = [step.length for step in steps if step.length != command.length]
    assert lengths[:-1] == pytest.approx([command.length / 2 ** (i + 1) for i in range(len(lengths) - 1)])
    assert 0.0 < lengths[-2] <= STOP_STEP
    generator = WalkingPatternGenerator(RobotParams(), "proposed", steps, plan_correction="multibody")
    end = generator.sample(np.array([generator.end_time - 1e-6]))
    assert abs(end.body_xd[0]) < 0.025
    assert end.ankle_x[0, 0] == pytest.approx(end.ankle_x[0, 1], abs=1e-9)  # feet together


def test_half_the_v2_walks_stop_and_the_older_ones_never():
    rng = np.random.default_rng(1)
    stops = sum(sample_walk(rng, WALKS["random-v2"])[-1].length == 0.0 for _ in range(400))
    assert 160 <= stops <= 240
    assert all(sample_walk(rng, WALKS[name])[-1].length > 0.0 for name in ("random", "random-envelope")
               for _ in range(100))  # fmt: skip


def test_a_stopping_walk_ends_standing_in_the_env():
    """The v1 nominal (corrected+stabilized) walks a stop to its end, the walk complete and the hip at rest."""
    env = ResidualGaitEnv(plan_correction="multibody", stabilizer="kajita", action_mode="task",
                          scenario=stopping_steps([StepCommand(0.3, 0.7, 0.1)] * N_STEPS))  # fmt: skip
    env.reset(seed=0)
    terminated = truncated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
    assert info["walk_complete"] and not terminated
    assert abs(info["base_velocity"]) < 0.02


def test_bad_stop_probability_is_named():
    with pytest.raises(ValueError, match="stop_probability"):
        dataclasses.replace(WALKS["random-v2"], stop_probability=1.5)


def test_fast_walks_put_a_third_of_the_commands_in_the_fast_corner():
    """random-v2-fast: about 1/3 + 2/3 x 7 % of the commands in the fast corner (random-v2: about 7 %), the held-out
    bands still never drawn; without its share it draws as random-v2."""
    from residual_gait.envs.random_walk import FAST_CORNER
    from residual_gait.pattern.scenarios import HELD_OUT_BANDS

    (ss_low, ss_high), (ds_low, ds_high) = FAST_CORNER
    shares = {}
    for name in ("random-v2", "random-v2-fast"):
        rng = np.random.default_rng(0)
        commands = [sample_walk(rng, dataclasses.replace(WALKS[name], stop_probability=0.0))[k]
                    for _ in range(1000) for k in (0, -1)]  # fmt: skip
        fast = [ss_low <= c.single_support <= ss_high and ds_low <= c.double_support <= ds_high for c in commands]
        shares[name] = np.mean(fast)
        for c in commands:
            for band, value in ((HELD_OUT_BANDS["single_support"], c.single_support),
                                (HELD_OUT_BANDS["double_support"], c.double_support)):  # fmt: skip
                assert not band[0] <= value <= band[1]
    assert 0.05 < shares["random-v2"] < 0.10
    assert 0.33 < shares["random-v2-fast"] < 0.43
    plain = dataclasses.replace(WALKS["random-v2-fast"], fast_share=0.0)
    rng_a, rng_b = np.random.default_rng(3), np.random.default_rng(3)
    assert [sample_walk(rng_a, plain) for _ in range(20)] == [sample_walk(rng_b, WALKS["random-v2"]) for _ in range(20)]


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"fast_share": 1.5}, "fast_share"),
    ({"fast_share": 0.3}, "needs a \\(low, high\\) double_support"),
    ({"fast_share": 0.3, "double_support": (0.05, 0.3), "fast_corner": ((0.2, 0.5), (0.05, 0.1))}, "single_support"),
])  # fmt: skip
def test_fast_share_is_checked(kwargs, message):
    from residual_gait.envs.random_walk import WalkDistribution

    with pytest.raises(ValueError, match=message):
        WalkDistribution((0.1, 0.5), (0.35, 0.9), **kwargs)
