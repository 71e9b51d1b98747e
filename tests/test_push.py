"""Pushes (envs.push and the env's push keywords): zero pushes change nothing, a push delivers its impulse."""

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from residual_gait import envs  # noqa: F401  (registers the envs)
from residual_gait.envs import names
from residual_gait.envs.push import PushSchedule


def _rollout(env_id="ResidualGait-v1", n=120, options=None, **kwargs):
    env = gym.make(env_id, scenario="paper-40-0.8", **kwargs)
    obs, _ = env.reset(seed=3, options=options)
    frames, infos = [obs], []
    for _ in range(n):
        obs, reward, *_, info = env.step(np.zeros(6))
        frames.append(np.append(obs, reward))
        infos.append(info)
    return np.array(frames[1:]), infos, env.unwrapped


def _com_velocity(env) -> float:
    """Whole-body CoM x velocity now [m/s] (mj_step's sensors are of the state before its last substep)."""
    m = env.model
    mujoco.mj_forward(m, env.data)
    return float(env.data.sensordata[m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR,
                                                                     names.COM_VELOCITY_SENSOR)]])  # fmt: skip


def test_a_zero_push_changes_nothing():
    """A scheduled push of 0 N s, or random pushes of size 0, give the bitwise same rollout as no push."""
    plain, infos, _ = _rollout()
    zero, _, _ = _rollout(options={"pushes": [(0.5, 0.0)]})
    random_zero, _, _ = _rollout(push_impulse=(0.0, 0.0), push_probability=0.5)
    assert np.array_equal(plain, zero) and np.array_equal(plain, random_zero)
    assert all(i["push_impulse"] == 0.0 and i["push_time"] == -1.0 for i in infos)


def test_a_push_is_reported_while_it_acts():
    """info names the push (impulse, onset) for exactly push_duration, then clears."""
    _, infos, env = _rollout(options={"pushes": [(0.5, -20.0)]}, push_duration=0.05)
    acting = [i for i in infos if i["push_impulse"] != 0.0]
    assert len(acting) == 5
    assert all(i["push_impulse"] == -20.0 and i["push_time"] == pytest.approx(0.5) for i in acting)
    assert env.data.xfrc_applied[env._torso, 0] == 0.0


@pytest.mark.parametrize("impulse", [10.0, -25.0])
def test_a_push_changes_momentum_by_its_impulse(impulse):
    """Floating (no contact, no gravity), the whole-body CoM velocity changes by impulse / total mass; on the
    ground, a short push moves the body the same way, less what the stance foot's friction takes back."""
    for floating in (True, False):
        velocities = []
        for size in (0.0, impulse):
            env = gym.make("ResidualGait-v0", scenario="paper-40-0.8", push_duration=0.02).unwrapped
            env.reset(seed=1, options={"pushes": [(0.0, size)]})
            if floating:
                env.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_GRAVITY
            for _ in range(2):  # the push's two control steps
                env.step(np.zeros(6))
            velocities.append(_com_velocity(env))
        delta = (velocities[1] - velocities[0]) * env.model.body_mass.sum()
        if floating:
            assert delta == pytest.approx(impulse, rel=0.02)
        else:
            assert 0.7 < delta / impulse <= 1.0


def test_random_pushes_follow_their_keywords():
    """Random pushes start with push_probability per step, sized within push_impulse, both ways."""
    schedule = PushSchedule(0.01, 0.1, (10.0, 20.0), 0.05)
    schedule.reset()
    rng = np.random.default_rng(0)
    pushes = {}
    for tick in range(20000):
        push = schedule.at(tick, rng)
        if push is not None:
            pushes[push.tick] = push
    sizes = np.array([abs(p.impulse) for p in pushes.values()])
    assert sizes.min() >= 10.0 and sizes.max() <= 20.0
    assert 0.4 < np.mean([p.impulse > 0 for p in pushes.values()]) < 0.6
    # a push lasts 10 steps, then one starts with probability 0.05 per step: 20000 / (10 + 1 / 0.05) of them
    assert len(pushes) == pytest.approx(20000 / 30, rel=0.1)


@pytest.mark.parametrize(
    "pushes, match",
    [([(0.5,)], "pushes"), ([(-1.0, 5.0)], "time"), ([(0.5, 1e4)], "impulse"), ([(0.5, 5.0), (0.55, 5.0)], "overlap")],
)
def test_bad_scheduled_pushes_raise(pushes, match):
    env = gym.make("ResidualGait-v0")
    with pytest.raises(ValueError, match=match):
        env.reset(seed=0, options={"pushes": pushes})
    with pytest.raises(ValueError, match="unknown"):
        env.reset(seed=0, options={"push": []})


def test_render_draws_the_push_and_zmp_without_touching_the_physics():
    """rgb_array frames show the push arrow (yellow) and the ZMP balls; rendering leaves the rollout bitwise equal."""
    plain, _, _ = _rollout(n=40, options={"pushes": [(0.2, 30.0)]})
    env = gym.make("ResidualGait-v1", scenario="paper-40-0.8", render_mode="rgb_array", width=160, height=120)
    obs, _ = env.reset(seed=3, options={"pushes": [(0.2, 30.0)]})
    rendered, yellow = [], []
    for _ in range(40):
        obs, reward, *_, info = env.step(np.zeros(6))
        rendered.append(np.append(obs, reward))
        try:
            image = env.render().astype(int)
        except Exception as err:  # no GL on this machine
            pytest.skip(f"no OpenGL context: {err}")
        yellow.append(bool(np.any((image[..., 0] > 200) & (image[..., 1] > 170) & (image[..., 2] < 60))))
        assert np.any((image[..., 1] > image[..., 0] + 60) & (image[..., 1] > image[..., 2] + 40))  # desired-ZMP ball
    env.close()
    assert np.array_equal(plain, np.array(rendered))
    assert yellow[21:29] == [True] * 8 and not any(yellow[:19])
