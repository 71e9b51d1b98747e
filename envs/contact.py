"""Physics queries on foot-floor contact: the measured ZMP (centre of pressure)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np


@dataclass
class ContactReading:
    """Foot-floor contact at one instant.

    Attributes:
        zmp_x: centre of pressure of all foot-floor normal forces, world x [m];
            NaN when no foot touches the floor.
        normal_force: total normal force [N].
        foot_force: (2,) normal force on the right and left sole [N].
        other_contact: True if any geom other than a sole touches the floor.
    """

    zmp_x: float
    normal_force: float
    foot_force: np.ndarray
    other_contact: bool


class FootContactSensor:
    """Reads the centre of pressure of the foot-floor contact forces.

    On a flat floor the ZMP is the centre of pressure of the contact normal
    forces: ``x_zmp = sum f_n,i x_i / sum f_n,i`` over contact points i.

    Args:
        model: the compiled scene.
        floor_geom: id of the floor geom.
        sole_geoms: ids of the right and left sole geoms.
    """

    def __init__(self, model: mujoco.MjModel, floor_geom: int, sole_geoms: tuple[int, int]) -> None:
        self._model = model
        self._floor = floor_geom
        self._soles = sole_geoms
        self._edges = np.arange(10)  # pyramid edges of one contact: at most 2 (condim - 1) = 10

    def read(self, data: mujoco.MjData) -> ContactReading:
        """Contact forces of the current state (call after ``mj_step`` or ``mj_forward``).

        The normal force of contact i is read from the constraint forces in
        one vectorised pass: with pyramidal friction cones it is the sum of
        the contact's 2 (condim - 1) pyramid-edge forces (what
        ``mujoco.mj_contactForce`` computes); with elliptic cones, or
        condim 1, it is the first row.
        """
        n = data.ncon
        if n == 0:
            return ContactReading(float("nan"), 0.0, np.zeros(2), False)
        contact = data.contact
        geom = contact.geom
        # Robot geoms never collide with each other, so every contact involves the floor
        # unless a future model adds obstacles: check, and take the other geom of each pair.
        on_floor = (geom[:, 0] == self._floor) | (geom[:, 1] == self._floor)
        robot_geom = geom[:, 0] + geom[:, 1] - self._floor
        right = on_floor & (robot_geom == self._soles[0])
        left = on_floor & (robot_geom == self._soles[1])
        other = bool((on_floor & ~(right | left)).any())
        normal = self._normal_forces(data, contact)
        foot_force = np.array([normal[right].sum(), normal[left].sum()])
        total = float(foot_force[0] + foot_force[1])
        if total <= 1e-6:
            return ContactReading(float("nan"), total, foot_force, other)
        on_soles = right | left
        zmp = float(normal[on_soles] @ contact.pos[on_soles, 0]) / total
        return ContactReading(zmp_x=zmp, normal_force=total, foot_force=foot_force, other_contact=other)

    def _normal_forces(self, data: mujoco.MjData, contact: Any) -> np.ndarray:
        address, dim = contact.efc_address, contact.dim
        if self._model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC:
            return data.efc_force[address]
        rows = np.where(dim > 1, 2 * (dim - 1), 1)
        if (rows == rows[0]).all():
            return data.efc_force[address[:, None] + self._edges[: rows[0]]].sum(axis=1)
        return np.array([data.efc_force[a : a + r].sum() for a, r in zip(address, rows)])
