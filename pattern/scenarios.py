"""The paper's four walking scenarios (Eslami et al. 2016, section 4; docs/replication.md), by name.

Each walk starts already walking (``start="walking"``) with 20 cm steps and
the scenario's timing, then runs four steps:

* step 0 is the last 20 cm step. It is planned at t = 0, and its horizon
  already sees the two longer steps that follow; its DS, [T_ss, T_ss + T_ds],
  opens the paper's evaluation window.
* steps 1-3 have the new length (40 or 50 cm): the step length changes at
  t = T_ss + T_ds, when the swing foot of step 1 lifts off.

The evaluation window [T_ss, end] is one DS plus three full steps: 2.8 s for
T_ss = 0.8 s and 2.2 s for T_ss = 0.6 s, with single-support midpoints at
0.5, 1.4 and 2.3 s into the window for T_ss = 0.8 s, as in the paper's figures.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import InvalidParameterError
from .params import StepCommand

INITIAL_STEP_LENGTH = 0.2
"""Step length before the change [m]."""

DOUBLE_SUPPORT = 0.1
"""T_ds of every paper scenario [s]."""


@dataclass(frozen=True)
class Scenario:
    """A named walk.

    Attributes:
        name: e.g. ``"paper-40-0.8"``.
        steps: the step commands.
        initial_step_length: length of the steps already walked [m].
        window_start: start of the evaluated window [s].
        description: one line for tables and plots.
    """

    name: str
    steps: tuple[StepCommand, ...]
    initial_step_length: float
    window_start: float
    description: str

    @property
    def duration(self) -> float:
        """Time from t = 0 to the end of the last step [s]."""
        return sum(step.period for step in self.steps)


def _paper(new_length_cm: int, single_support: float) -> Scenario:
    before = StepCommand(INITIAL_STEP_LENGTH, single_support, DOUBLE_SUPPORT)
    after = StepCommand(new_length_cm / 100, single_support, DOUBLE_SUPPORT)
    return Scenario(
        name=f"paper-{new_length_cm}-{single_support}",
        steps=(before, after, after, after),
        initial_step_length=INITIAL_STEP_LENGTH,
        window_start=single_support,
        description=f"step 20 -> {new_length_cm} cm, T_ss {single_support} s, T_ds {DOUBLE_SUPPORT} s",
    )


PAPER_SCENARIOS: dict[str, Scenario] = {
    s.name: s for s in (_paper(40, 0.8), _paper(40, 0.6), _paper(50, 0.8), _paper(50, 0.6))
}
"""The paper's Tables 2-5, in order."""


def _fast(new_length_cm: int, single_support: float) -> Scenario:
    paper = _paper(new_length_cm, single_support)
    speed = new_length_cm / 100 / (single_support + DOUBLE_SUPPORT)
    return Scenario(f"fast-{new_length_cm}-{single_support}", paper.steps, paper.initial_step_length,
                    paper.window_start, f"{paper.description} ({speed:.2f} m/s)")  # fmt: skip


FAST_SCENARIOS: dict[str, Scenario] = {s.name: s for s in (_fast(50, 0.4), _fast(55, 0.35))}
"""Beyond the paper: the same walk shape at 1.0 and 1.22 m/s, within the legs' reach for the plain and the
multibody-corrected plans."""

HELD_OUT_BANDS: dict[str, tuple[float, float]] = {
    "length": (0.33, 0.37),
    "single_support": (0.52, 0.58),
    "double_support": (0.17, 0.21),
}
"""Step lengths [m], T_ss and T_ds [s] that no training walk of ``random-v2`` uses (``residual_gait.envs.random_walk``
redraws them): the held-out scenarios below use them."""


def _held_out(new_length_cm: int, single_support: float, double_support: float) -> Scenario:
    before = StepCommand(INITIAL_STEP_LENGTH, single_support, double_support)
    after = StepCommand(new_length_cm / 100, single_support, double_support)
    speed = after.speed
    return Scenario(
        name=f"held-out-{new_length_cm}-{single_support}-{double_support}",
        steps=(before, after, after, after, after, after),
        initial_step_length=INITIAL_STEP_LENGTH,
        window_start=single_support,
        description=f"step 20 -> {new_length_cm} cm, T_ss {single_support} s, T_ds {double_support} s "
                    f"({speed:.2f} m/s)",
    )  # fmt: skip


HELD_OUT_SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        _held_out(40, 0.6, 0.19),  # T_ds held out
        _held_out(45, 0.55, 0.1),  # T_ss held out
        _held_out(35, 0.7, 0.1),  # length held out
        _held_out(35, 0.55, 0.19),  # all three
        _held_out(50, 0.8, 0.19),  # a long step with a long double support
        _held_out(35, 0.4, 0.05),  # fast (0.78 m/s), a short double support
    )
}
"""The held-out evaluation walks, fixed before any v2 training (issue 21): each command has a length, T_ss or T_ds
inside :data:`HELD_OUT_BANDS`, so no ``random-v2`` training walk has it. The paper scenarios' shape (20 cm steps, then
the new length), with five steps after the change."""

SCENARIOS: dict[str, Scenario] = {**PAPER_SCENARIOS, **FAST_SCENARIOS, **HELD_OUT_SCENARIOS}
"""Every named scenario."""


def get_scenario(name: str) -> Scenario:
    """Look a named scenario (paper, fast or held-out) up by name.

    Raises:
        InvalidParameterError: unknown name.
    """
    try:
        return SCENARIOS[name]
    except KeyError:
        raise InvalidParameterError(
            f"scenario={name!r} is unknown; valid scenarios are {', '.join(SCENARIOS)}"
        ) from None
