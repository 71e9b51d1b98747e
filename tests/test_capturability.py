"""pattern.capturability: the recursion, its limit, and capture in a simulated pendulum at the bound."""

import math

import numpy as np
import pytest

from residual_gait.pattern.capturability import capture_limit, capture_offsets, push_limit

pytestmark = pytest.mark.float_paths

OMEGA, STEP_TIME, COP, REACH = 4.7, 0.3, 0.16, 0.65


def captured(offset: float, steps: int, first_step_time: float | None = None) -> bool:
    """Simulate the LIPM's DCM from ``offset`` past the stance ankle: the centre of pressure at the edge, a step of
    the full reach at each step time; captured if the DCM ends within the centre of pressure's range."""
    ankle, xi = 0.0, offset
    for n in range(steps):
        dt = first_step_time if (n == 0 and first_step_time is not None) else STEP_TIME
        cop = ankle + COP
        xi = cop + (xi - cop) * math.exp(OMEGA * dt)
        ankle = min(ankle + REACH, xi)  # no further than the DCM: stepping past it would push it back
    return xi - ankle <= COP + 1e-12


def test_the_first_offsets_and_the_worked_numbers():
    d = capture_offsets(COP, REACH, STEP_TIME, OMEGA, 3)
    assert d[0] == COP
    assert d[1] == pytest.approx(COP + REACH * math.exp(-OMEGA * STEP_TIME), rel=1e-12)
    assert d[1] == pytest.approx(0.32, abs=0.005)  # ../shared's orientation numbers: d_1 ~ 0.32 m, d_inf ~ 0.37 m
    assert capture_limit(COP, REACH, STEP_TIME, OMEGA) == pytest.approx(0.37, abs=0.005)
    assert np.all(np.diff(d) > 0)


def test_the_recursion_converges_to_its_limit():
    d = capture_offsets(COP, REACH, STEP_TIME, OMEGA, 60)
    assert d[-1] == pytest.approx(capture_limit(COP, REACH, STEP_TIME, OMEGA), rel=1e-12)


def test_without_a_step_only_the_foot_captures():
    np.testing.assert_array_equal(capture_offsets(COP, 0.0, STEP_TIME, OMEGA, 5), np.full(6, COP))


@pytest.mark.parametrize("steps", [1, 2, 4])
@pytest.mark.parametrize("first_step_time", [None, 0.1])
def test_the_bound_is_where_the_pendulum_stops_being_captured(steps, first_step_time):
    d = capture_offsets(COP, REACH, STEP_TIME, OMEGA, steps, first_step_time)[-1]
    assert captured(d - 1e-6, steps, first_step_time)
    assert not captured(d + 1e-6, steps, first_step_time)


def test_push_limit_and_bad_input():
    assert push_limit(82.0, OMEGA, 0.32, 0.05) == pytest.approx(82.0 * OMEGA * 0.27, rel=1e-12)
    assert push_limit(82.0, OMEGA, 0.1, 0.2) == 0.0
    with pytest.raises(ValueError, match="step_time"):
        capture_offsets(COP, REACH, 0.0, OMEGA, 2)
    with pytest.raises(ValueError, match="omega"):
        capture_offsets(COP, REACH, STEP_TIME, -1.0, 2)


def test_push_bound_against_a_hand_computed_case():
    """82 kg, omega 4.35 1/s, toe 0.16 m, reach 1.0 m, first touchdown after 0.3 s, 0.1 m of the walk's own offset.

    d_1 = 0.16 + 1.0 e^-1.305 = 0.16 + 0.27117 = 0.43117 m, so J_1 = 82 * 4.35 * (0.43117 - 0.1) = 118.13 N s.
    """
    from residual_gait.pattern.capturability import push_bound

    one = push_bound(82.0, 4.35, 0.16, 1.0, 0.3, 0.3, 0.1, steps=1)
    assert one.capturable_offset == pytest.approx(0.16 + math.exp(-1.305), rel=1e-12)
    assert one.impulse == pytest.approx(82.0 * 4.35 * (0.16 + 0.271173 - 0.1), rel=1e-5)
    assert one.impulse == pytest.approx(118.13, abs=0.01)
    # Any number of steps: the first after 0.3 s, then d_inf; the same as a long finite recursion.
    many = push_bound(82.0, 4.35, 0.16, 1.0, 0.3, 0.3, 0.1)
    assert many.impulse == pytest.approx(push_bound(82.0, 4.35, 0.16, 1.0, 0.3, 0.3, 0.1, steps=60).impulse)
    assert many.impulse > one.impulse
    # No step: only the foot; a walk already past the edge absorbs nothing.
    assert push_bound(82.0, 4.35, 0.16, 1.0, 0.3, 0.3, 0.1, steps=0).impulse == pytest.approx(82 * 4.35 * 0.06)
    assert push_bound(82.0, 4.35, 0.16, 1.0, 0.3, 0.3, 0.2, steps=0).impulse == 0.0
