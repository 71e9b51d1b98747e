"""Physics queries on foot-floor contact: the measured ZMP (centre of pressure).

The scene has MuJoCo ``contact`` sensors (``envs/mjcf.py``): one per sole
against the floor, reporting up to :data:`MAX_CONTACTS` contacts with their
force in the contact frame (normal first; the floor's normal is vertical) and
world position, and one counting every robot-floor contact. On a flat floor
the ZMP is the centre of pressure of the normal forces,

    x_zmp = sum_i f_n,i x_i / sum_i f_n,i,

over the contact points i of both soles (the support polygon is their convex
hull; along x, from the rearmost to the foremost loaded point); this is what ``mujoco.mj_contactForce``
gives contact by contact (a test checks that they agree). MuJoCo fills the
sensors in C after every step. This module holds their layout in
``sensordata``; :func:`residual_gait.envs.step_kernels.measure` computes the centre of
pressure from them, compiled, as part of each control step.
"""

from __future__ import annotations

import mujoco

from residual_gait.envs import names

MAX_CONTACTS = 32
"""Contacts per sole a sensor reports: MuJoCo's box-plane collision makes at most 4, a sole across the edge of a
terrain box (``residual_gait.envs.terrain``) more."""
FIELDS = 7
"""Values per contact: found, force (3), pos (3)."""
FOUND, NORMAL, POS_X = 0, 1, 4
"""Offsets in a sole's sensor: the number of contacts found (in its first slot), a slot's normal force and x."""
LOADED = 1e-3
"""A contact point with more normal force than this [N] is part of the support polygon."""


class ContactSensorLayout:
    """Where the scene's contact sensors are in ``sensordata``.

    Attributes:
        soles: address of the right sole's sensor; the left one's follows it, ``MAX_CONTACTS`` slots of
            ``FIELDS`` values each per sole.
        robot_floor: address of the counter of all robot-floor contacts.

    Args:
        model: the compiled scene.
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        def address(name: str) -> int:
            return int(model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)])

        right, left = (address(n) for n in names.SOLE_CONTACT_SENSORS)
        if left != right + MAX_CONTACTS * FIELDS:
            raise ValueError(f"the sole contact sensors must be adjacent, right then left, with num={MAX_CONTACTS}")
        self.soles = right
        self.robot_floor = address(names.ROBOT_FLOOR_SENSOR)
