"""Kinematic evaluation of a scenario, as in the paper's section 4: designed vs actual ZMP.

The plan (body and ankles) goes through IK; the multibody ZMP of the
resulting joint motion is the "actual ZMP". The error is actual minus
planned ZMP, on a uniform 1 ms grid over the scenario's evaluation window.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .generator import WalkingPatternGenerator
from .joints import joint_targets
from .multibody_zmp import multibody_zmp
from .params import GaitParams, RobotParams
from .plan_correction import PlanCorrector
from .scenarios import Scenario

SAMPLE_PERIOD = 1e-3
"""Time step of the evaluation grid [s]."""


@dataclass(frozen=True)
class ZmpComparison:
    """Designed and actual ZMP of one model on one scenario, over the window.

    Attributes:
        time: (n,) time since the window start [s].
        designed: (n,) planned ZMP x [m].
        actual: (n,) multibody ZMP x [m].
        double_support: (n,) True in DS.
        support_min, support_max: (n,) support-polygon bounds [m].
        body_x: (n,) planned hip x [m].
    """

    time: np.ndarray
    designed: np.ndarray
    actual: np.ndarray
    double_support: np.ndarray
    support_min: np.ndarray
    support_max: np.ndarray
    body_x: np.ndarray

    @property
    def error_cm(self) -> np.ndarray:
        """Actual minus designed ZMP [cm]."""
        return 100.0 * (self.actual - self.designed)

    def metrics(self) -> dict[str, float]:
        """Mean-square errors (whole, SS, DS) [cm^2] and the largest |error| [cm]."""
        err = self.error_cm
        ds = self.double_support
        return {
            "mse_cm2": float(np.mean(err**2)),
            "mse_ss_cm2": float(np.mean(err[~ds] ** 2)),
            "mse_ds_cm2": float(np.mean(err[ds] ** 2)),
            "max_abs_err_cm": float(np.max(np.abs(err))),
        }

    def support_margin_cm(self) -> float:
        """Smallest distance of the actual ZMP inside the support polygon [cm]; negative if it left."""
        margin = np.minimum(self.actual - self.support_min, self.support_max - self.actual)
        return float(100.0 * np.min(margin))


def compare_zmp(
    scenario: Scenario,
    model: str,
    robot: RobotParams | None = None,
    gait: GaitParams | None = None,
    plan_correction: str | PlanCorrector = "none",
) -> ZmpComparison:
    """Plan ``scenario`` with ``model`` (and ``plan_correction``, see :class:`WalkingPatternGenerator`) and compare
    the planned with the multibody ZMP."""
    robot = robot or RobotParams()
    generator = WalkingPatternGenerator(
        robot, model, scenario.steps, gait=gait, initial_step_length=scenario.initial_step_length,
        plan_correction=plan_correction,
    )  # fmt: skip
    # Sample one period beyond each end so the finite differences are central inside the window.
    n = int(round((scenario.duration - scenario.window_start) / SAMPLE_PERIOD)) + 1
    times = scenario.window_start + SAMPLE_PERIOD * np.arange(-2, n + 2)
    sample = generator.sample(times)
    joints, _ = joint_targets(sample, robot)
    actual = multibody_zmp(times, np.stack([sample.body_x, sample.body_z], axis=-1), joints, robot)
    inside = slice(2, -2)
    return ZmpComparison(
        time=times[inside] - scenario.window_start,
        designed=sample.zmp[inside],
        actual=actual[inside],
        double_support=sample.double_support[inside],
        support_min=sample.rear[inside] - robot.ankle_to_heel,
        support_max=sample.front[inside] + robot.ankle_to_toe,
        body_x=sample.body_x[inside],
    )
