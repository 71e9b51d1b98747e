"""N-step capturability of the linear inverted pendulum, and the push it can absorb (Koolen et al., IJRR 2012).

One axis (sagittal). With the CoM at height ``z_c`` and ``omega = sqrt(g / z_c)``, the divergent component of motion
(the instantaneous capture point) ``xi = x + x_dot / omega`` moves away from a fixed centre of pressure ``p`` as
``xi(t) = p + (xi(0) - p) exp(omega t)``. A push of impulse ``J`` on mass ``m`` moves it at once by
``J / (m omega)``.

The robot can hold its centre of pressure up to ``cop_range`` in front of the stance ankle (the toe; behind it,
the heel, for a backward push), and place its next ankle up to ``step_reach`` from the stance ankle after at least
``step_time``. The largest DCM offset from the stance ankle that ``n`` steps can still bring to rest is then

    d_0 = cop_range,
    d_n = cop_range + (d_(n-1) + step_reach - cop_range) exp(-omega step_time),

(hold the centre of pressure at the edge to slow the divergence, step as far as the leg reaches as soon as it can,
and what is left must be (n-1)-step capturable), which converges to

    d_inf = cop_range + step_reach exp(-omega step_time) / (1 - exp(-omega step_time)).

The push bound is ``m omega (d_n - xi_offset)``, with ``xi_offset`` the DCM offset the walk already has when the push
lands. Pure numpy, like the rest of ``pattern``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import require_range


def capture_offsets(cop_range: float, step_reach: float, step_time: float, omega: float, steps: int,
                    first_step_time: float | None = None) -> np.ndarray:  # fmt: skip
    """``d_0, ..., d_steps``: the largest DCM offsets [m] from the stance ankle that 0 ... ``steps`` steps capture.

    Args:
        cop_range: how far the centre of pressure can go from the ankle in the push's direction [m], >= 0.
        step_reach: how far from the stance ankle the next ankle can land [m], >= 0.
        step_time: the shortest time between touchdowns [s], > 0.
        omega: the pendulum's natural frequency sqrt(g / z_c) [1/s], > 0.
        steps: the number of steps, >= 0.
        first_step_time: the time to the first touchdown [s] if not ``step_time`` (a push in the middle of a
            swing), >= 0.

    Raises:
        ValueError: a parameter out of its range (the message names it).
    """
    require_range("cop_range", cop_range, 0.0, 1.0)
    require_range("step_reach", step_reach, 0.0, 2.0)
    require_range("step_time", step_time, 0.0, 10.0, low_open=True)
    require_range("omega", omega, 0.0, 100.0, low_open=True)
    require_range("steps", steps, 0, 100)
    if first_step_time is not None:
        require_range("first_step_time", first_step_time, 0.0, 10.0)
    offsets = [cop_range]
    for _ in range(steps):
        offsets.append(cop_range + (offsets[-1] + step_reach - cop_range) * math.exp(-omega * step_time))
    if first_step_time is not None and steps >= 1:
        offsets = [cop_range] + [cop_range + (d + step_reach - cop_range) * math.exp(-omega * first_step_time)
                                 for d in offsets[:-1]]  # fmt: skip
    return np.array(offsets)


def capture_limit(cop_range: float, step_reach: float, step_time: float, omega: float) -> float:
    """``d_inf``: the largest DCM offset [m] from the stance ankle that any number of steps captures."""
    decay = math.exp(-omega * step_time)
    return cop_range + step_reach * decay / (1.0 - decay)


def push_limit(mass: float, omega: float, capturable_offset: float, dcm_offset: float) -> float:
    """The largest push [N s] after which the DCM is still within ``capturable_offset`` [m] of the stance ankle,
    when it already sat ``dcm_offset`` [m] from it in the push's direction: ``m omega (d - xi_offset)``, >= 0."""
    return float(max(0.0, mass * omega * (capturable_offset - dcm_offset)))


@dataclass(frozen=True)
class PushBound:
    """The largest push [N s] that ``steps`` steps can absorb in the LIPM, for one robot, walk state and direction.

    Attributes:
        impulse: the bound [N s] (``push_limit``).
        steps: the number of steps allowed (None: any number, ``capture_limit``).
        cop_range: the centre of pressure's reach past the ankle in the push's direction [m].
        step_reach: how far the next ankle can land from the stance ankle in the push's direction [m].
        first_step_time, step_time: the time to the first touchdown and between later ones [s].
        dcm_offset: the walk's own DCM offset from the stance ankle in the push's direction at the push [m].
        capturable_offset: the largest DCM offset the steps capture [m].
    """

    impulse: float
    steps: int | None
    cop_range: float
    step_reach: float
    first_step_time: float
    step_time: float
    dcm_offset: float
    capturable_offset: float


def push_bound(mass: float, omega: float, cop_range: float, step_reach: float, first_step_time: float,
               step_time: float, dcm_offset: float, steps: int | None = None) -> PushBound:  # fmt: skip
    """The N-step bound of a push (see the module docstring) with a first step after ``first_step_time``.

    With ``steps=None`` the bound of any number of steps: the first step after ``first_step_time``, then
    ``d_inf`` of the later ones, ``d = cop_range + (d_inf + step_reach - cop_range) exp(-omega first_step_time)``.

    Args:
        mass: the robot's mass [kg].
        omega, cop_range, step_reach, step_time, first_step_time: as :func:`capture_offsets`.
        dcm_offset: the DCM's offset from the stance ankle in the push's direction when the push lands [m].
        steps: the number of steps, >= 0, or None.
    """
    if steps is None:
        later = capture_limit(cop_range, step_reach, step_time, omega)
        require_range("first_step_time", first_step_time, 0.0, 10.0)
        offset = cop_range + (later + step_reach - cop_range) * math.exp(-omega * first_step_time)
    else:
        offset = float(capture_offsets(cop_range, step_reach, step_time, omega, steps, first_step_time)[-1])
    return PushBound(push_limit(mass, omega, offset, dcm_offset), steps, cop_range, step_reach, first_step_time,
                     step_time, dcm_offset, offset)  # fmt: skip
