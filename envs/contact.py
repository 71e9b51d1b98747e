"""Physics queries on foot-floor contact: the measured ZMP (centre of pressure)."""

from __future__ import annotations

from dataclasses import dataclass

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
    """Reads the centre of pressure from ``mujoco.mj_contactForce`` in one pass over the contacts.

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
        self._wrench = np.zeros(6)

    def read(self, data: mujoco.MjData) -> ContactReading:
        """Contact forces of the current state (call after ``mj_step`` or ``mj_forward``)."""
        foot_force = np.zeros(2)
        moment = 0.0
        other = False
        for i in range(data.ncon):
            contact = data.contact[i]
            g1, g2 = contact.geom1, contact.geom2
            if self._floor not in (g1, g2):
                continue
            robot_geom = g2 if g1 == self._floor else g1
            if robot_geom not in self._soles:
                other = True
                continue
            mujoco.mj_contactForce(self._model, data, i, self._wrench)
            normal = self._wrench[0]  # contact frame: normal component first, >= 0
            foot_force[self._soles.index(robot_geom)] += normal
            moment += normal * contact.pos[0]
        total = float(foot_force.sum())
        zmp = moment / total if total > 1e-6 else float("nan")
        return ContactReading(zmp_x=zmp, normal_force=total, foot_force=foot_force, other_contact=other)
