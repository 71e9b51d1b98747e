"""The observation's layout: named blocks of ``ResidualGaitEnv``'s 55-float observation, in order.

The env's class docstring documents each block; :func:`residual_gait.envs.step_kernels.measure` writes them
at the start indices below.
"""

from __future__ import annotations

from residual_gait.envs.layout import Layout

OBS_LAYOUT: tuple[tuple[str, int], ...] = (
    ("phase_cos", 1),
    ("phase_sin", 1),
    ("double_support", 1),
    ("stance_is_left", 1),
    ("joint_pos", 6),
    ("joint_vel", 6),
    ("nominal_pos", 6),
    ("nominal_vel", 6),
    ("torso_pitch", 1),
    ("torso_pitch_rate", 1),
    ("torso_height", 1),
    ("base_vel_x", 1),
    ("base_vel_z", 1),
    ("body_x_error", 1),
    ("body_vel_error", 1),
    ("joint_error", 6),
    ("zmp_measured", 1),
    ("zmp_desired", 1),
    ("zmp_error_recent", 1),
    ("foot_contact", 2),
    ("next_step", 3),
    ("previous_action", 6),
)
"""Observation blocks in order: (name, size). The class docstring's table documents them."""

OBS = Layout(OBS_LAYOUT)
OBS_SLICES: dict[str, slice] = OBS.slices
OBS_SIZE = OBS.size

_START = OBS.start
PHASE_COS, PHASE_SIN, DOUBLE_SUPPORT, STANCE_IS_LEFT = (_START[n] for n in ("phase_cos", "phase_sin", "double_support",
                                                                          "stance_is_left"))  # fmt: skip
JOINT_POS, JOINT_VEL, NOMINAL_POS, NOMINAL_VEL = (_START[n] for n in ("joint_pos", "joint_vel", "nominal_pos",
                                                                    "nominal_vel"))  # fmt: skip
TORSO_PITCH, TORSO_PITCH_RATE, TORSO_HEIGHT = _START["torso_pitch"], _START["torso_pitch_rate"], _START["torso_height"]
BASE_VEL_X, BASE_VEL_Z = _START["base_vel_x"], _START["base_vel_z"]
BODY_X_ERROR, BODY_VEL_ERROR, JOINT_ERROR = _START["body_x_error"], _START["body_vel_error"], _START["joint_error"]
ZMP_MEASURED, ZMP_DESIRED, ZMP_ERROR_RECENT = _START["zmp_measured"], _START["zmp_desired"], _START["zmp_error_recent"]
FOOT_CONTACT, NEXT_STEP, PREVIOUS_ACTION = _START["foot_contact"], _START["next_step"], _START["previous_action"]
