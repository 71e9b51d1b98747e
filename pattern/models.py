"""The three reduced CoM models, all in the form ``zmp = B x - A xddot + q(feet)``.

``x`` is the body (hip) x position: the coordinate the planner solves for and
IK consumes. The feet forcing is

    q = alpha (x_R + x_L) + gamma (xddot_R + xddot_L),

with x_R, x_L the ankle x positions. All coefficients are constants, so each
model's ODE ``A xddot - B x = q - zmp`` has the closed-form solution
``V e^{T tau} + W e^{-T tau} + polynomial`` with ``T = sqrt(B / A)``.

* ``one_mass`` (eqs. 16-17): B = 1, A = z_G / g, q = 0, with z_G = z_B.
* ``three_mass`` (eqs. 20-23, Sato et al. 2011): body mass m_B at (x_B, z_B),
  each leg mass m_L at ((x_B + x_ankle) / 2, c_z). The printed
  "x_B + x_R / 2" is read as (x_B + x_R) / 2, which makes eqs. 20 and 22 agree.
* ``proposed`` (eqs. 24-29): three-mass plus each leg's rotational inertia
  I = m_L L^2 / 3 about the hip, with the small-angle leg angle
  beta = ((x_B + x_ankle) / 2 - x_B) / L, positive when the leg's lower end is
  ahead of the hip. Eq. 26 as printed adds I beta'' to a length; we use the
  dimensionally correct ``+ (I_R beta''_R + I_L beta''_L) / (M g)`` that the
  multibody ZMP gives. Since beta'' = (xddot_ankle - xddot_B) / (2 L), the
  inertia adds ``m_L L / (3 M g)`` to A and ``m_L L / (6 M g)`` to gamma.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InvalidParameterError
from .params import GRAVITY, RobotParams

MODEL_NAMES = ("one_mass", "three_mass", "proposed")
"""The accepted model names, in the paper's order."""


@dataclass(frozen=True)
class CoMModel:
    """Constant coefficients of ``zmp = B x - A xddot + alpha (x_R + x_L) + gamma (xddot_R + xddot_L)``.

    Attributes:
        name: one of :data:`MODEL_NAMES`.
        a: A, coefficient of -xddot [s^2].
        b: B, coefficient of x [-].
        alpha: coefficient of the ankle x sum [-].
        gamma: coefficient of the ankle acceleration sum [s^2].
    """

    name: str
    a: float
    b: float
    alpha: float
    gamma: float

    @property
    def time_constant(self) -> float:
        """T = sqrt(B / A) [1/s]."""
        return float(np.sqrt(self.b / self.a))

    def zmp(self, x: np.ndarray, xddot: np.ndarray, feet_x: np.ndarray, feet_xddot: np.ndarray) -> np.ndarray:
        """The model's ZMP [m] from body x, xddot and the ankle sums ``x_R + x_L``, ``xddot_R + xddot_L``."""
        return self.b * x - self.a * xddot + self.alpha * feet_x + self.gamma * feet_xddot


def make_model(name: str, robot: RobotParams) -> CoMModel:
    """Build a model by name.

    Raises:
        InvalidParameterError: ``name`` is not one of :data:`MODEL_NAMES`.
    """
    m_total = robot.total_mass
    m_leg = robot.leg_mass
    m_body = robot.body_mass
    z_body = robot.hip_height + robot.torso_com_above_hip
    c_z = robot.leg_com_height
    g = GRAVITY
    if name == "one_mass":
        return CoMModel(name, a=z_body / g, b=1.0, alpha=0.0, gamma=0.0)
    three_a = (m_body * z_body + m_leg * c_z) / (m_total * g)
    three_b = (m_body + m_leg) / m_total
    alpha = m_leg / (2 * m_total)
    three_gamma = -m_leg * c_z / (2 * m_total * g)
    if name == "three_mass":
        return CoMModel(name, a=three_a, b=three_b, alpha=alpha, gamma=three_gamma)
    if name == "proposed":
        length = robot.pendulum_length
        inertia_term = m_leg * length / (3 * m_total * g)  # I / (L M g) with I = m_L L^2 / 3
        return CoMModel(name, a=three_a + inertia_term, b=three_b, alpha=alpha, gamma=three_gamma + inertia_term / 2)
    raise InvalidParameterError(f"model={name!r} is unknown; valid models are {', '.join(MODEL_NAMES)}")
