"""What a real robot adds: sensor noise, force-sensor errors, latency and ground the planner does not know.

Every perturbation is a keyword of ``ResidualGaitEnv`` (and of the vector env), defined once in
:data:`REALISM_PARAMETERS` with its unit and valid range, and 0 by default: at 0 the env is bitwise the clean one.
``realism="default"`` turns on :data:`PRESETS`'s middle setting of all of them (keywords given with it override it);
``realism_randomization=True`` draws each magnitude per episode, uniformly between 0 and its setting (the ground's
signed ones between -setting and +setting; delays in whole physics steps; the force filter's cut-off stays).
``realism_probability=p`` then perturbs an episode with odds p and leaves the others clean.

What each perturbation does, and what it leaves alone:

* **Sensor noise** (Gaussian, zero mean, drawn every control step): the joint angles and rates, the torso's pitch
  and pitch rate, and the base state estimate (the whole-body CoM the stabilizer reads, and the hip position and
  velocity in the observation). The feet's x positions, which the stabilizer and the desired-ZMP mapping use, are
  not perturbed.
* **Sole force/torque sensors**: each foot's normal force and pitch moment about its ankle get Gaussian noise
  every control step, a bias drawn per episode (uniform in +-bias), and a first-order low-pass. The stabilizer and
  the observation's ZMP, contact flags and recent ZMP error read these; ``info["zmp_sensed"]`` is the ZMP they give.
* **Latency**: the observation (and everything the stabilizer reads) is the state of ``observation_delay`` ago, and
  every servo command reaches the servos ``action_delay`` after it was computed; both in whole physics steps.
* **Ground**: a step of ``ground_step`` [m] (up if positive) or a slope of ``ground_slope`` [deg] (uphill if
  positive) starting at a random place along the walk, and random bumps up to ``ground_bumps`` [m]
  (:mod:`residual_gait.envs.terrain`). The plan does not know: it walks a flat floor at height 0.

What evaluation scores does not change: ``info["zmp_measured"]`` stays the true centre of pressure of the contact
forces, the reward and the fall checks read the true state.

Sources of the preset's values (``docs/realism.md`` has the table): legged_gym (Rudin et al., CoRL 2022) adds
uniform noise of +-0.01 rad on joint angles, +-1.5 rad/s on joint rates and +-0.2 rad/s on angular velocity;
Booster Gym's T1 Gaussian 0.01 rad and 0.1 rad/s with 0-18 ms of action delay; Tan et al. (RSS 2018) randomise 0-40
ms of latency; MuJoCo Playground's G1 adds +-0.03 rad and +-0.2 rad/s gyro noise.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

import numpy as np

from residual_gait.pattern.errors import InvalidParameterError, require_range

REALISM_PARAMETERS: dict[str, tuple[float, float, str, str]] = {
    "joint_position_noise": (0.0, 0.1, "rad", "std of the joint angles' noise"),
    "joint_velocity_noise": (0.0, 5.0, "rad/s", "std of the joint rates' noise"),
    "torso_pitch_noise": (0.0, 0.2, "rad", "std of the torso pitch's noise"),
    "torso_rate_noise": (0.0, 2.0, "rad/s", "std of the torso pitch rate's noise"),
    "com_position_noise": (0.0, 0.05, "m", "std of the CoM and hip position estimates' noise"),
    "com_velocity_noise": (0.0, 0.5, "m/s", "std of the CoM and hip velocity estimates' noise"),
    "force_noise": (0.0, 100.0, "N", "std of each sole's normal-force noise"),
    "torque_noise": (0.0, 20.0, "N m", "std of each sole's pitch-moment noise"),
    "force_bias": (0.0, 200.0, "N", "half-range of each sole's per-episode normal-force bias"),
    "torque_bias": (0.0, 20.0, "N m", "half-range of each sole's per-episode pitch-moment bias"),
    "force_filter_hz": (0.0, 500.0, "Hz", "cut-off of the force sensors' first-order low-pass (0: none)"),
    "observation_delay": (0.0, 0.1, "s", "age of the observation and of what the stabilizer reads"),
    "action_delay": (0.0, 0.1, "s", "time a servo command takes to reach the servos"),
    "ground_step": (-0.05, 0.05, "m", "height of a step in the ground at a random place (up if > 0)"),
    "ground_slope": (-10.0, 10.0, "deg", "slope of the ground from a random place (uphill if > 0)"),
    "ground_bumps": (0.0, 0.03, "m", "largest height of the random bumps on the ground"),
}
"""The realism keywords: name -> (low, high, unit, meaning). Every default is 0 (off)."""

SENSOR_NOISE = ("joint_position_noise", "joint_velocity_noise", "torso_pitch_noise", "torso_rate_noise",
                "com_position_noise", "com_velocity_noise")  # fmt: skip
FORCE_SENSOR = ("force_noise", "torque_noise", "force_bias", "torque_bias", "force_filter_hz")
DELAYS = ("observation_delay", "action_delay")
GROUND = ("ground_step", "ground_slope", "ground_bumps")
SIGNED = ("ground_step", "ground_slope")
"""Signed keywords: randomisation draws them in [-|value|, |value|]."""


@dataclass(frozen=True)
class Realism:
    """One setting of every perturbation, in the units of :data:`REALISM_PARAMETERS` (all 0: the clean env)."""

    joint_position_noise: float = 0.0
    joint_velocity_noise: float = 0.0
    torso_pitch_noise: float = 0.0
    torso_rate_noise: float = 0.0
    com_position_noise: float = 0.0
    com_velocity_noise: float = 0.0
    force_noise: float = 0.0
    torque_noise: float = 0.0
    force_bias: float = 0.0
    torque_bias: float = 0.0
    force_filter_hz: float = 0.0
    observation_delay: float = 0.0
    action_delay: float = 0.0
    ground_step: float = 0.0
    ground_slope: float = 0.0
    ground_bumps: float = 0.0

    def __post_init__(self) -> None:
        for name, (low, high, _, _) in REALISM_PARAMETERS.items():
            require_range(name, getattr(self, name), low, high)
        if self.ground_step != 0.0 and self.ground_slope != 0.0:
            raise InvalidParameterError(
                f"ground_step={self.ground_step!r} and ground_slope={self.ground_slope!r}: give one of them (the "
                "ground has either a step or a slope), the other 0"
            )
        if 0.0 < self.force_filter_hz < 1.0:
            raise InvalidParameterError(
                f"force_filter_hz={self.force_filter_hz!r} is out of range; valid values are 0 (no filter) or [1, 500]"
            )

    @property
    def sensor_noise(self) -> bool:
        """Any state-sensor noise is on."""
        return any(getattr(self, n) != 0.0 for n in SENSOR_NOISE)

    @property
    def force_sensor(self) -> bool:
        """The force-sensor model is on (noise, bias or filter)."""
        return any(getattr(self, n) != 0.0 for n in FORCE_SENSOR)

    @property
    def sensing(self) -> bool:
        """The controllers see a sensed copy of the state rather than the true one."""
        return self.sensor_noise or self.force_sensor or self.observation_delay != 0.0

    @property
    def delayed(self) -> bool:
        """A latency is on (the physics is split within a control step)."""
        return self.observation_delay != 0.0 or self.action_delay != 0.0

    @property
    def ground(self) -> bool:
        """The ground is not the flat floor."""
        return any(getattr(self, n) != 0.0 for n in GROUND)

    @property
    def active(self) -> bool:
        """Any perturbation is on."""
        return any(getattr(self, f.name) != 0.0 for f in fields(self))

    def as_dict(self) -> dict[str, float]:
        """{keyword: value}."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def drawn(self, rng: np.random.Generator, timestep: float) -> Realism:
        """This setting with every magnitude drawn for one episode: uniform in [0, value] ([-|v|, |v|] for the
        signed ground keywords), delays in whole physics steps of ``timestep`` [s], 0 staying 0; the force filter's
        cut-off, a property of the sensor, stays as set."""
        values = {}
        for name, value in self.as_dict().items():
            if value == 0.0 or name == "force_filter_hz":
                values[name] = value
            elif name in DELAYS:
                values[name] = int(rng.integers(0, delay_steps(value, timestep) + 1)) * timestep
            elif name in SIGNED:
                values[name] = float(rng.uniform(-abs(value), abs(value)))
            else:
                values[name] = float(rng.uniform(0.0, value))
        if values["ground_slope"] != 0.0:
            values["ground_step"] = 0.0
        return replace(self, **values)


assert [f.name for f in fields(Realism)] == list(REALISM_PARAMETERS), "Realism's fields are REALISM_PARAMETERS'"

PRESETS: dict[str, Realism] = {
    "none": Realism(),
    "default": Realism(
        joint_position_noise=0.01,  # Booster Gym T1 (Gaussian); legged_gym's +-0.01 uniform
        joint_velocity_noise=0.2,  # between Booster's 0.1 and legged_gym's +-1.5 uniform (std 0.87)
        torso_pitch_noise=0.01,
        torso_rate_noise=0.1,  # legged_gym and Playground +-0.2 rad/s uniform: std 0.12
        com_position_noise=0.005,
        com_velocity_noise=0.05,  # legged_gym's base velocity +-0.1 m/s uniform: std 0.06
        force_noise=5.0,  # about 0.6 % of the robot's 804 N weight
        torque_noise=0.5,
        force_bias=10.0,
        torque_bias=1.0,
        force_filter_hz=20.0,
        observation_delay=0.01,  # one control step
        action_delay=0.01,  # inside Booster's 0-18 ms and Tan et al.'s 0-40 ms
        ground_step=0.02,
        ground_bumps=0.01,
    ),
}
"""Named settings for ``realism=``: "none", and "default", a middle setting of everything with its sources."""


def resolve_realism(preset: str | None, overrides: Mapping[str, float]) -> Realism:
    """The setting of ``realism=preset`` with the realism keywords ``overrides`` on top.

    Raises:
        ValueError: an unknown preset, a keyword that is not a realism one, or a value out of range.
    """
    name = "none" if preset is None else preset
    if name not in PRESETS:
        raise InvalidParameterError(f"realism={preset!r} is unknown; valid presets are {', '.join(PRESETS)}")
    unknown = sorted(set(overrides) - set(REALISM_PARAMETERS))
    if unknown:
        raise InvalidParameterError(f"unknown realism keyword(s) {', '.join(unknown)}")
    values = {}
    for key, value in overrides.items():
        try:
            values[key] = float(value)
        except (TypeError, ValueError) as err:
            raise InvalidParameterError(f"{key}={value!r}; valid values are numbers") from err
    return replace(PRESETS[name], **values)


def delay_steps(delay: float, timestep: float) -> int:
    """A delay [s] in whole physics steps of ``timestep`` [s] (rounded to the nearest)."""
    return int(math.floor(delay / timestep + 0.5))
