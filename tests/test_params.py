"""pattern.params: validation and derived quantities."""

import pytest

from residual_gait.pattern.params import GaitParams, RobotParams, StepCommand, replace_params

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)


def test_table1_masses():
    """Leg and body masses follow Table 1: m_L = 23.86 kg, m_B = 34.32 kg."""
    robot = RobotParams()
    assert robot.leg_mass == pytest.approx(23.86)
    assert robot.body_mass == pytest.approx(34.32)


@pytest.mark.parametrize(
    ("field", "value"),
    [("thigh_length", -0.1), ("hip_height", 2.0), ("ankle_to_heel", 0.5), ("total_mass", 10.0), ("foot_mass", -1.0)],
)
def test_invalid_robot_field_names_itself(field, value):
    """An out-of-range field raises ValueError naming the field and its range."""
    with pytest.raises(ValueError, match=rf"{field}=.*valid range"):
        replace_params(RobotParams(), **{field: value})


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"length": -0.1, "single_support": 0.8}, "length"),
        ({"length": 1.2, "single_support": 0.8}, "length"),
        ({"length": 0.2, "single_support": -0.8}, "single_support"),
        ({"length": 0.2, "single_support": 0.8, "double_support": -0.1}, "double_support"),
        ({"length": float("nan"), "single_support": 0.8}, "length"),
    ],
)
def test_invalid_step_command(kwargs, name):
    """Negative durations, NaN and unreachable lengths are rejected by name."""
    with pytest.raises(ValueError, match=name):
        StepCommand(**kwargs)


def test_gait_params_validation():
    """A non-positive swing height is rejected."""
    with pytest.raises(ValueError, match="swing_height"):
        GaitParams(swing_height=0.0)


def test_unknown_field():
    """replace_params rejects fields that do not exist."""
    with pytest.raises(ValueError, match="unknown"):
        replace_params(RobotParams(), wingspan=2.0)


def test_reach_exceeds_paper_steps():
    """The leg reaches the paper's 50 cm steps with margin (hip-ankle offset 25 cm)."""
    assert RobotParams().max_hip_ankle_offset > 0.3
