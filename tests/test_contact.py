"""envs.contact and the contact part of envs.step_kernels.measure: the measured ZMP is the centre of pressure of
the contact forces that mujoco.mj_contactForce gives."""

import mujoco
import numpy as np
import pytest

from residual_gait.envs import step_kernels
from residual_gait.envs.contact import LOADED
from residual_gait.envs.residual_gait import ResidualGaitEnv


def test_sensor_cop_matches_mj_contact_force():
    """Along a walk, the measured ZMP and support extent equal those computed contact by contact."""
    env = ResidualGaitEnv(scenario="paper-50-0.6")
    env.reset(seed=0)
    wrench = np.zeros(6)
    checked = 0
    for _ in range(200):
        _, _, _, _, info = env.step(np.zeros(6))
        data = env.data
        forces = []
        for i in range(data.ncon):
            mujoco.mj_contactForce(env.model, data, i, wrench)
            forces.append((wrench[0], data.contact[i].pos[0]))
        if forces:
            f, x = np.array(forces).T
            assert env._values[step_kernels.NORMAL_FORCE] == pytest.approx(f.sum())
            assert info["zmp_measured"] == pytest.approx(f @ x / f.sum(), abs=1e-12)
            assert info["support_min"] == pytest.approx(x[f > LOADED].min(), abs=1e-12)
            assert info["support_max"] == pytest.approx(x[f > LOADED].max(), abs=1e-12)
            checked += 1
        else:
            assert np.isnan(info["zmp_measured"])
    assert checked > 150


def _tick_mean_walk(frame_skip: int = 10, **kwargs) -> tuple[ResidualGaitEnv, list[dict]]:
    """The infos of a reset and 120 zero-residual control steps on paper-50-0.6 with ``zmp_tick_mean=True``."""
    env = ResidualGaitEnv(scenario="paper-50-0.6", zmp_tick_mean=True, frame_skip=frame_skip, **kwargs)
    infos = [env.reset(seed=0)[1]]
    infos += [env.step(np.zeros(6))[4] for _ in range(120)]
    return env, infos


def test_tick_mean_is_the_centre_of_pressure_of_the_physics_steps_contact_forces(monkeypatch):
    """``zmp_tick_mean`` is sum f_n x / sum f_n over every contact of the control step's physics steps, as
    mujoco.mj_contactForce gives them after each physics step; the desired ZMP it is compared with is interpolated
    to the steps' mean time, 0.45 of the way from the previous tick's desired ZMP to this one's."""
    step, wrench, sums = mujoco.mj_step, np.zeros(6), np.zeros(2)

    def counting_step(model, data, nstep=1):
        for _ in range(nstep):
            step(model, data, 1)
            for i in range(data.ncon):
                mujoco.mj_contactForce(model, data, i, wrench)
                sums[:] += wrench[0], wrench[0] * data.contact[i].pos[0]

    env = ResidualGaitEnv(scenario="paper-50-0.6", zmp_tick_mean=True)
    before = env.reset(seed=0)[1]
    assert np.isnan(before["zmp_tick_mean"]) and np.isnan(before["zmp_tick_mean_error"])
    monkeypatch.setattr(mujoco, "mj_step", counting_step)
    for _ in range(120):
        sums[:] = 0.0
        info = env.step(np.zeros(6))[4]
        assert info["zmp_tick_mean"] == pytest.approx(sums[1] / sums[0], abs=1e-12)
        desired = 0.55 * before["zmp_desired"] + 0.45 * info["zmp_desired"]
        assert info["zmp_tick_mean_error"] == pytest.approx(info["zmp_tick_mean"] - desired, abs=1e-12)
        before = info


def test_tick_mean_of_one_physics_step_is_the_sample():
    """With one physics step per control step the tick mean is the sampled ZMP, compared with the previous tick's
    desired ZMP (the sensors read the step's start)."""
    _, infos = _tick_mean_walk(frame_skip=1)
    for before, info in zip(infos, infos[1:]):
        assert info["zmp_tick_mean"] == pytest.approx(info["zmp_measured"], abs=1e-12, nan_ok=True)
        assert info["zmp_tick_mean_error"] == pytest.approx(info["zmp_measured"] - before["zmp_desired"], abs=1e-12,
                                                            nan_ok=True)
    assert np.isfinite([i["zmp_tick_mean"] for i in infos]).sum() > 100


def test_tick_mean_leaves_the_walk_as_it_is():
    """Measuring the tick mean steps the physics one step at a time and changes nothing else, bitwise; without it
    ``info`` has no tick-mean keys."""
    env, infos = _tick_mean_walk(stabilizer="kajita", domain_randomization=True)
    plain = ResidualGaitEnv(scenario="paper-50-0.6", stabilizer="kajita", domain_randomization=True)
    plain_infos = [plain.reset(seed=0)[1]]
    plain_infos += [plain.step(np.zeros(6))[4] for _ in range(120)]
    assert "zmp_tick_mean" not in plain_infos[-1]
    for key in ("zmp_measured", "zmp_desired", "foot_force"):
        assert np.array_equal([i[key] for i in infos], [i[key] for i in plain_infos])
    assert np.array_equal(env.data.qpos, plain.data.qpos)


def test_body_contact_detected():
    """A torso lying on the floor is reported as a non-foot contact; standing on the feet is not."""
    env = ResidualGaitEnv()
    env.reset(seed=0)
    assert env._values[step_kernels.BODY_CONTACT] == 0.0
    env.data.qpos[1] = 0.1  # hip 10 cm above the floor: torso and thighs hit it
    mujoco.mj_forward(env.model, env.data)
    env._measure(failed=False)
    assert env._values[step_kernels.BODY_CONTACT] == 1.0


def test_support_extent_spans_loaded_contacts():
    """Standing flat on both feet, the support extent runs from heel to toe of the soles."""
    env = ResidualGaitEnv(start="rest")
    env.reset(seed=0)
    for _ in range(20):
        _, _, _, _, info = env.step(np.zeros(6))
    robot = env.robot
    assert info["support_min"] == pytest.approx(-robot.ankle_to_heel, abs=5e-3)
    assert info["support_max"] == pytest.approx(robot.ankle_to_toe, abs=5e-3)
