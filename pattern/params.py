"""Robot and gait parameters: the single source of truth, in SI units.

The numbers come from the paper's Table 1 (SURENA III) where it gives them.
The paper gives no foot length, link inertias or torso geometry; those are our
documented choices for a 1.8 m, 82 kg humanoid, marked "choice" below. The
MuJoCo model in ``envs/assets`` is generated from :class:`RobotParams`, so the
simulation and the planner can never disagree about a mass or a length.

Joint and angle convention (used throughout ``pattern`` and ``envs``): the
sagittal plane is x (forward) and z (up); every angle is a rotation about +y,
so a positive pitch tilts a link's upper end forward. The knee angle is
positive when flexed (knee ahead of the hip-ankle line, as in a human knee).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .errors import require_range

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2]."""


@dataclass(frozen=True)
class RobotParams:
    """The planar biped: body, two legs of thigh, shank and foot.

    Attributes:
        thigh_length: l1, hip to knee [m] (Table 1).
        shank_length: l2, knee to ankle [m] (Table 1).
        ankle_height: h0, ankle above the sole with the foot flat [m] (Table 1;
            the table's "36 cm" for l3 is read as an extraction error).
        hip_height: z_B, hip and upper-body height above the ground [m] (Table 1).
        leg_com_height: c_z, height of each leg's lumped mass in the reduced
            models [m] (Table 1).
        total_mass: M [kg] (Table 1).
        thigh_mass: [kg] (Table 1).
        shank_mass: [kg] (Table 1).
        foot_mass: [kg] (Table 1).
        foot_length: sole length, heel to toe [m] (choice).
        ankle_to_heel: horizontal distance from heel to ankle [m] (choice).
        foot_com_forward: foot CoM ahead of the ankle [m] (choice).
        thigh_com_fraction: thigh CoM distance from the hip, as a fraction of
            l1 (choice: uniform link, 0.5).
        shank_com_fraction: shank CoM distance from the knee, as a fraction of
            l2 (choice: 0.5).
        torso_com_above_hip: body CoM height above the hip [m]. The paper's
            models put m_B at the hip height z_B, so the default is 0.
        thigh_inertia: pitch inertia about the thigh CoM [kg m^2] (choice:
            slender rod, m l^2 / 12).
        shank_inertia: pitch inertia about the shank CoM [kg m^2] (choice: rod).
        foot_inertia: pitch inertia about the foot CoM [kg m^2] (choice: box of
            foot_length x ankle_height).
        torso_inertia: pitch inertia about the body CoM [kg m^2] (choice: box
            0.25 m deep, 0.55 m tall).
        leg_pendulum_length: L of the proposed model, hip to leg mass [m].
            ``None`` means our reading L = z_B - c_z (docs/method.md, "Three reduced models").
    """

    thigh_length: float = 0.36
    shank_length: float = 0.36
    ankle_height: float = 0.12
    hip_height: float = 0.60
    leg_com_height: float = 0.30
    total_mass: float = 82.04
    thigh_mass: float = 13.2
    shank_mass: float = 4.56
    foot_mass: float = 6.1
    foot_length: float = 0.25
    ankle_to_heel: float = 0.09
    foot_com_forward: float = 0.03
    thigh_com_fraction: float = 0.5
    shank_com_fraction: float = 0.5
    torso_com_above_hip: float = 0.0
    thigh_inertia: float = 13.2 * 0.36**2 / 12
    shank_inertia: float = 4.56 * 0.36**2 / 12
    foot_inertia: float = 6.1 * (0.25**2 + 0.12**2) / 12
    torso_inertia: float = 34.32 * (0.25**2 + 0.55**2) / 12
    leg_pendulum_length: float | None = None

    def __post_init__(self) -> None:
        positive = (
            "thigh_length", "shank_length", "ankle_height", "hip_height", "leg_com_height",
            "total_mass", "foot_length", "thigh_inertia", "shank_inertia", "foot_inertia",
            "torso_inertia",
        )  # fmt: skip
        for name in positive:
            require_range(name, getattr(self, name), 0.0, 1e3, low_open=True)
        for name in ("thigh_mass", "shank_mass", "foot_mass"):
            require_range(name, getattr(self, name), 0.0, 1e3)
        require_range("ankle_to_heel", self.ankle_to_heel, 0.0, self.foot_length)
        require_range("thigh_com_fraction", self.thigh_com_fraction, 0.0, 1.0)
        require_range("shank_com_fraction", self.shank_com_fraction, 0.0, 1.0)
        require_range("foot_com_forward", self.foot_com_forward, -self.ankle_to_heel, self.ankle_to_toe)
        require_range("torso_com_above_hip", self.torso_com_above_hip, -0.5, 1.0)
        require_range("total_mass", self.total_mass, 2 * self.leg_mass, 1e3, low_open=True)
        reach = self.thigh_length + self.shank_length
        require_range("hip_height", self.hip_height, self.ankle_height, self.ankle_height + reach, low_open=True)
        require_range("leg_com_height", self.leg_com_height, 0.0, self.hip_height, low_open=True)
        if self.leg_pendulum_length is not None:
            require_range("leg_pendulum_length", self.leg_pendulum_length, 0.0, 10.0, low_open=True)

    @property
    def leg_mass(self) -> float:
        """m_L, one leg: thigh + shank + foot [kg]."""
        return self.thigh_mass + self.shank_mass + self.foot_mass

    @property
    def body_mass(self) -> float:
        """m_B = M - 2 m_L [kg]."""
        return self.total_mass - 2 * self.leg_mass

    @property
    def ankle_to_toe(self) -> float:
        """Horizontal distance from ankle to toe [m]."""
        return self.foot_length - self.ankle_to_heel

    @property
    def pendulum_length(self) -> float:
        """L of the proposed model [m]; defaults to z_B - c_z."""
        if self.leg_pendulum_length is not None:
            return self.leg_pendulum_length
        return self.hip_height - self.leg_com_height

    @property
    def max_hip_ankle_offset(self) -> float:
        """Largest horizontal hip-to-ankle distance with the foot flat on the ground [m].

        Computed with the knee at least 5 degrees from straight, so the IK
        stays well conditioned.
        """
        l1, l2 = self.thigh_length, self.shank_length
        reach = np.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * np.cos(np.radians(5.0)))
        drop = self.hip_height - self.ankle_height
        return float(np.sqrt(max(reach**2 - drop**2, 0.0)))

    def with_massless_legs(self) -> RobotParams:
        """The same robot with zero leg masses and inertias (a test limit)."""
        return replace_params(
            self, thigh_mass=0.0, shank_mass=0.0, foot_mass=0.0,
            total_mass=self.body_mass, thigh_inertia=1e-9, shank_inertia=1e-9, foot_inertia=1e-9,
        )  # fmt: skip


def replace_params(params: RobotParams, **changes: float | None) -> RobotParams:
    """Return a copy of ``params`` with ``changes`` applied (validated again)."""
    values = {f.name: getattr(params, f.name) for f in fields(params)}
    unknown = set(changes) - set(values)
    if unknown:
        raise ValueError(f"unknown RobotParams fields: {sorted(unknown)}")
    values.update(changes)
    return RobotParams(**values)  # type: ignore[arg-type]


@dataclass(frozen=True)
class GaitParams:
    """Gait shape shared by all steps.

    Attributes:
        swing_height: h_max, peak ankle height of the swing foot [m] (Table 1).
    """

    swing_height: float = 0.17

    def __post_init__(self) -> None:
        require_range("swing_height", self.swing_height, 0.0, 1.0, low_open=True)


MAX_STEP_LENGTH = 1.0
"""The longest step command [m]."""


@dataclass(frozen=True)
class StepCommand:
    """One step: single support followed by double support.

    Attributes:
        length: footprint advance, rear to front ankle in the following double
            support [m]. Valid range [0, 1.0]; whether the legs reach it at this
            timing is checked by the generator and the env (inverse kinematics).
        single_support: T_ss [s]. Valid range [0.2, 3.0].
        double_support: T_ds [s]. Valid range [0.02, 3.0].
    """

    length: float
    single_support: float
    double_support: float = 0.1

    def __post_init__(self) -> None:
        require_range("length", self.length, 0.0, MAX_STEP_LENGTH)
        require_range("single_support", self.single_support, 0.2, 3.0)
        require_range("double_support", self.double_support, 0.02, 3.0)

    @property
    def period(self) -> float:
        """T_ss + T_ds [s]."""
        return self.single_support + self.double_support

    @property
    def speed(self) -> float:
        """Mean forward speed of this step [m/s]."""
        return self.length / self.period
