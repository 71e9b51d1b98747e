"""pattern.models: the three reduced models and their limits."""

import pytest

from residual_gait.pattern.models import MODEL_NAMES, make_model
from residual_gait.pattern.params import GRAVITY, RobotParams

pytestmark = pytest.mark.float_paths  # also run with numpy's newest SIMD paths off (Makefile)


def test_unknown_model_name():
    """An unknown name raises ValueError listing the valid names."""
    with pytest.raises(ValueError, match="model='lipm'.*one_mass"):
        make_model("lipm", RobotParams())


def test_one_mass_is_the_lipm():
    """One-mass: B = 1, A = z_B / g, no feet forcing."""
    model = make_model("one_mass", RobotParams())
    assert (model.b, model.alpha, model.gamma) == (1.0, 0.0, 0.0)
    assert model.a == pytest.approx(0.60 / GRAVITY)


@pytest.mark.parametrize("name", ["three_mass", "proposed"])
def test_massless_legs_reduce_to_one_mass(name):
    """With massless legs the three-mass and proposed models equal the one-mass model."""
    robot = RobotParams().with_massless_legs()
    reduced, lipm = make_model(name, robot), make_model("one_mass", robot)
    for field in ("a", "b", "alpha", "gamma"):
        assert getattr(reduced, field) == pytest.approx(getattr(lipm, field), abs=1e-12)


def test_static_balance_is_mass_weighted():
    """At rest the three-mass ZMP is the mass-weighted mean of body and leg masses: B + 2 alpha = 1."""
    for name in MODEL_NAMES:
        model = make_model(name, RobotParams())
        assert model.b + 2 * model.alpha == pytest.approx(1.0)


def test_proposed_adds_leg_inertia():
    """The proposed model's extra A term is I / (L M g) with I = m_L L^2 / 3 (eqs. 26-27)."""
    robot = RobotParams()
    three, proposed = make_model("three_mass", robot), make_model("proposed", robot)
    length = robot.hip_height - robot.leg_com_height
    inertia = robot.leg_mass * length**2 / 3
    assert proposed.a - three.a == pytest.approx(inertia / (length * robot.total_mass * GRAVITY))
    assert proposed.gamma - three.gamma == pytest.approx(inertia / (2 * length * robot.total_mass * GRAVITY))
