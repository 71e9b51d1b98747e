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
sensors in C after every step; the env copies ``sensordata`` to a list once per
step and this module reads it with plain-float arithmetic.
"""

from __future__ import annotations

from operator import mul
from typing import NamedTuple

import mujoco

from envs import names

MAX_CONTACTS = 4
"""Contacts per sole a sensor reports: MuJoCo's box-plane collision makes at most 4."""
FIELDS = 7
"""Values per contact: found, force (3), pos (3)."""
NORMAL, POS_X = 1, 4
LOADED = 1e-3
"""A contact point with more normal force than this [N] is part of the support polygon."""


class ContactReading(NamedTuple):
    """Foot-floor contact at one instant.

    Attributes:
        zmp_x: centre of pressure of all foot-floor normal forces, world x [m]; NaN when no foot touches the floor.
        normal_force: total normal force [N].
        foot_force: normal force on the right and left sole [N].
        other_contact: True if any geom other than a sole touches the floor.
        support_min, support_max: x extent of the sole contact points carrying load (the support polygon's
            extent along x) [m]; NaN without contact.
    """

    zmp_x: float
    normal_force: float
    foot_force: tuple[float, float]
    other_contact: bool
    support_min: float
    support_max: float


NO_CONTACT = ContactReading(float("nan"), 0.0, (0.0, 0.0), False, float("nan"), float("nan"))


class FootContactSensor:
    """Reads the centre of pressure from the scene's contact sensors.

    Args:
        model: the compiled scene.
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        def address(name: str) -> int:
            return int(model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)])

        right, left = (address(n) for n in names.SOLE_CONTACT_SENSORS)
        if left != right + MAX_CONTACTS * FIELDS:
            raise ValueError(f"the sole contact sensors must be adjacent, right then left, with num={MAX_CONTACTS}")
        self._soles = slice(right, right + 2 * MAX_CONTACTS * FIELDS)
        self._found = (right, left)
        self._all = address(names.ROBOT_FLOOR_SENSOR)

    def read(self, sensordata: list[float]) -> ContactReading:
        """Contact forces of the current state, from ``data.sensordata.tolist()`` after ``mj_step`` or ``mj_forward``.

        Plain-float arithmetic over the 2 x 4 contact slots (unused slots are all zeros): cheaper than numpy
        calls on arrays this small.

        Raises:
            RuntimeError: a sole has more contacts than the sensor reports.
        """
        s = sensordata
        found_right, found_left = s[self._found[0]], s[self._found[1]]
        if found_right > MAX_CONTACTS or found_left > MAX_CONTACTS:
            raise RuntimeError(f"a sole has more than {MAX_CONTACTS} floor contacts; the sensor misses some")
        values = s[self._soles]  # right's slots, then left's, FIELDS values each
        normal, x = values[NORMAL::FIELDS], values[POS_X::FIELDS]
        right, left = sum(normal[:MAX_CONTACTS]), sum(normal[MAX_CONTACTS:])
        total = right + left
        other = s[self._all] > found_right + found_left
        if total <= 1e-6:
            return ContactReading(float("nan"), total, (right, left), other, float("nan"), float("nan"))
        loaded = [xi for fi, xi in zip(normal, x) if fi > LOADED]
        low, high = (min(loaded), max(loaded)) if loaded else (float("nan"), float("nan"))
        zmp = sum(map(mul, normal, x)) / total
        return ContactReading(zmp, total, (right, left), other, low, high)
