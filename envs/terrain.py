"""Ground the planner does not know: a step, a slope and bumps, as boxes on mocap bodies.

The plan always walks a flat floor at height 0. With any ground keyword of :mod:`residual_gait.envs.realism` on,
the scene's ground is made of boxes (:data:`BODIES`, each a mocap body with one box geom), the floor plane waits
:data:`SAFETY_FLOOR` below as a safety net, and the sole contact sensors read contacts with every geom outside the
robot (``subtree2="world"``); with all of them 0 the scene is the flat one. Each episode :func:`draw_ground`
places the features along the walk and :func:`place` moves the bodies there (in ``MjData``). Mocap bodies, because
MuJoCo's collision bounding volumes follow bodies, not geoms moved inside one; their poses are part of the
simulation state, so a batch of simulations (``residual_gait.envs.vector``) gives each its own ground. A sole on
boxes meets slightly different contact physics than on the plane: with features of 0.1 mm, the v1 nominal's RMSE on
``paper-40-0.8`` is 4.08-4.27 cm against 4.20 cm on the plane (measured by hand).

* ground at 0 (where the robot starts) is a box whose top is at 0 up to ``x_s``;
* a step of height ``h`` (up or down) at ``x_s``: a box whose top is at ``h`` from ``x_s`` on;
* a slope of ``theta`` from ``x_s``: a tilted box whose top face starts at (``x_s``, 0);
* bumps: :data:`N_BUMPS` boxes :data:`BUMP_LENGTH` long, their tops 25-100 % of ``ground_bumps`` above the
  ground around them, at random places along the walk (before the slope, if there is one).

The place of the step or slope and of the bumps is uniform over the walk's footholds' span, from
:data:`MARGIN` past the first stance ankle to the last foothold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from residual_gait.envs.realism import Realism

HALF_LENGTH, HALF_WIDTH, HALF_HEIGHT = 20.0, 0.5, 0.5
"""Half-sizes of the step, plateau and ramp boxes [m]."""
N_BUMPS = 8
BUMP_LENGTH = 0.08
"""Length of a bump along x [m]."""
MARGIN = 0.15
"""Features start at least this far [m] in front of the first stance ankle."""
PARKED = np.array([-100.0, 0.0, -10.0])
"""Where an unused box waits [m]: far behind and below the robot."""
SAFETY_FLOOR = -2.0
"""Height of the floor plane under a terrain [m]: out of reach of a walking robot."""
FLAT_END = 30.0
"""Where the ground at 0 ends when there is no step or slope [m]."""
BODIES = ("terrain_plateau", "terrain_step", "terrain_ramp", *(f"terrain_bump{i}" for i in range(N_BUMPS)))


def bodies_xml() -> str:
    """The terrain's mocap bodies for the scene's worldbody (parked; :func:`place` moves them)."""
    lines = []
    for name in BODIES:
        length = BUMP_LENGTH / 2 if name.startswith("terrain_bump") else HALF_LENGTH
        pos = " ".join(f"{v:g}" for v in PARKED)
        lines.append(f'    <body name="{name}" mocap="true" pos="{pos}"><geom type="box" '
                     f'size="{length:g} {HALF_WIDTH:g} {HALF_HEIGHT:g}" material="groundplane" contype="0" '
                     'conaffinity="1" friction="1.0 0.02 0.001"/></body>')  # fmt: skip
    return "\n".join(lines)


@dataclass(frozen=True)
class Ground:
    """One episode's ground.

    Attributes:
        start: x where the step or slope begins [m].
        step: the step's height [m] (0: none).
        slope: the slope [rad] (0: none).
        bumps: (x centre [m], height above the ground around it [m]) of each bump.
    """

    start: float = 0.0
    step: float = 0.0
    slope: float = 0.0
    bumps: tuple[tuple[float, float], ...] = ()

    def height(self, x: float) -> float:
        """The ground's height at ``x`` [m], bumps excluded."""
        if x < self.start:
            return 0.0
        return self.step if self.step else (x - self.start) * math.tan(self.slope)


def draw_ground(realism: Realism, rng: np.random.Generator, footholds: np.ndarray) -> Ground:
    """The ground of one episode, its features placed uniformly over the walk's ``footholds`` (ankle x [m])."""
    low, high = MARGIN, max(float(np.max(footholds)), MARGIN + BUMP_LENGTH)
    start = float(rng.uniform(low, high)) if realism.ground_step or realism.ground_slope else 0.0
    bumps: list[tuple[float, float]] = []
    if realism.ground_bumps:
        end = start if realism.ground_slope else high
        for x in rng.uniform(low, max(end, low + BUMP_LENGTH), N_BUMPS):
            bumps.append((float(x), float(rng.uniform(0.25, 1.0)) * realism.ground_bumps))
    return Ground(start, realism.ground_step, math.radians(realism.ground_slope), tuple(bumps))


def place(model: mujoco.MjModel, data: mujoco.MjData, ground: Ground) -> None:
    """Move the terrain's mocap bodies in ``data`` to ``ground``."""
    pos, quat = data.mocap_pos, data.mocap_quat
    mocap = {name: int(model.body_mocapid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)]) for name in BODIES}
    for name in BODIES:
        pos[mocap[name]] = PARKED
        quat[mocap[name]] = (1.0, 0.0, 0.0, 0.0)
    featured = bool(ground.step or ground.slope)
    x = ground.start if featured else FLAT_END
    pos[mocap["terrain_plateau"]] = (x - HALF_LENGTH, 0.0, -HALF_HEIGHT)
    if ground.step:
        pos[mocap["terrain_step"]] = (x + HALF_LENGTH, 0.0, ground.step - HALF_HEIGHT)
    if ground.slope:
        c, s = math.cos(ground.slope), math.sin(ground.slope)
        # The top face's left edge at (x, 0), running along (c, s); its normal is (-s, c).
        pos[mocap["terrain_ramp"]] = (x + HALF_LENGTH * c + HALF_HEIGHT * s, 0.0, HALF_LENGTH * s - HALF_HEIGHT * c)
        quat[mocap["terrain_ramp"]] = (math.cos(-ground.slope / 2), 0.0, math.sin(-ground.slope / 2), 0.0)
    for i, (centre, height) in enumerate(ground.bumps):
        pos[mocap[f"terrain_bump{i}"]] = (centre, 0.0, ground.height(centre) + height - HALF_HEIGHT)
