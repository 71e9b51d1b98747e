"""MJCF names used by the env, in one place (dm_control style)."""

from __future__ import annotations

SIDES = ("right", "left")
"""Leg order everywhere: matches pattern.RIGHT = 0, pattern.LEFT = 1."""

ROOT_JOINTS = ("root_x", "root_z", "root_pitch")
LEG_JOINTS = ("hip", "knee", "ankle")
JOINTS = tuple(f"{side}_{joint}" for side in SIDES for joint in LEG_JOINTS)
"""The six actuated joints, in the order of pattern's joint arrays and of the action."""

ACTUATORS = JOINTS
"""Actuators are named after their joints."""

TORSO = "torso"
FOOT_GEOMS = tuple(f"{side}_sole" for side in SIDES)
ANKLE_SITES = tuple(f"{side}_ankle" for side in SIDES)
ANKLE_SENSORS = tuple(f"{side}_ankle_position" for side in SIDES)
"""framepos sensors of the ankle sites, world (x, y, z) [m]."""
FLOOR = "floor"
TRACKING_CAMERA = "track"
HOME_KEYFRAME = "home"
SOLE_CONTACT_SENSORS = tuple(f"{side}_sole_floor" for side in SIDES)
"""Contact sensors of each sole against the floor (net force at the centre of pressure)."""
ROBOT_FLOOR_SENSOR = "robot_floor"
"""Contact sensor counting every robot-floor contact."""
COM_POSITION_SENSOR = "com_position"
COM_VELOCITY_SENSOR = "com_velocity"
"""subtreecom and subtreelinvel sensors of the whole robot: CoM position [m] and velocity [m/s] (x, y, z)."""
