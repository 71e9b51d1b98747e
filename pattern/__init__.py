"""Analytic walking-pattern generation for a planar biped (pure numpy).

Eslami, Yousefi-Koma and Khadiv (2016): one-mass, three-mass and proposed
(three-mass plus leg inertia) inverted-pendulum models, planned over a
receding horizon of three steps, optionally corrected by the plan's own
multibody ZMP (:mod:`residual_gait.pattern.plan_correction`). The docs page
``docs/method.md`` gives the readings chosen where the paper is ambiguous; each
is repeated in the module that implements it.
"""

from .errors import InvalidParameterError, UnreachableError
from .generator import LEFT, RIGHT, GaitSample, WalkingPatternGenerator
from .joints import joint_targets
from .models import MODEL_NAMES, CoMModel, make_model
from .params import GRAVITY, GaitParams, RobotParams, StepCommand
from .plan_correction import CORRECTIONS, PlanCorrector
from .scenarios import FAST_SCENARIOS, PAPER_SCENARIOS, SCENARIOS, Scenario, get_scenario

__all__ = [
    "CORRECTIONS",
    "GRAVITY",
    "LEFT",
    "MODEL_NAMES",
    "FAST_SCENARIOS",
    "PAPER_SCENARIOS",
    "SCENARIOS",
    "RIGHT",
    "CoMModel",
    "GaitParams",
    "GaitSample",
    "InvalidParameterError",
    "PlanCorrector",
    "RobotParams",
    "Scenario",
    "StepCommand",
    "UnreachableError",
    "WalkingPatternGenerator",
    "get_scenario",
    "joint_targets",
    "make_model",
]
