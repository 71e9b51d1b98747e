"""A ZMP stabilizer on the measured contact forces, after Kajita et al. (IROS 2010), compiled with numba.

Position-controlled humanoids track their ZMP with a stabilizer between the
pattern generator and the joint servos (docs/method.md, "Model-based fixes").
This one follows the structure of hrpsys-base's ``Stabilizer`` (Kajita 2010)
with Caron's DCM form of the CoM feedback. Each control step, after the
physics, :func:`update` reads the whole-body CoM and each sole's contact
force and centre of pressure, and updates the corrections that
:func:`residual_gait.envs.step_kernels.command_servos` adds to the plan's servo targets:
an ankle-pitch offset per foot, a hip offset and a relative foot height (the
residual acts on top of the stabilized targets):

1. **DCM feedback.** With the DCM ``xi = c + c_dot / omega`` of the measured
   whole-body CoM ``c`` and ``xi_ref`` of the plan's reference CoM (see
   below, :mod:`residual_gait.envs.nominal`), the ZMP command is
   ``zmp_cmd = zmp_desired + (1 + k_dcm / omega) (xi - xi_ref)``,
   ``omega = sqrt(B / A)`` of the planner's model.
2. **Distribution.** In single support the stance foot carries the whole
   measured normal force and its desired centre of pressure is ``zmp_cmd``. In
   double support the force is split so that the feet's CoPs, at their
   ankles, put the ZMP at ``zmp_cmd``: ``alpha = (zmp_cmd - x_rear) /
   (x_front - x_rear)`` clipped to [0, 1], the front foot carrying
   ``alpha`` (rear: the stance foot, front: the landing one, behind it after a
   step back); a command beyond either ankle moves that foot's CoP instead.
   Desired CoPs stay ``cop_margin`` inside each sole.
3. **Foot damping, per foot.** Each foot's ankle-pitch correction follows
   ``d(dtheta)/dt = F (cop_desired - cop) / D - dtheta / T_foot`` while the
   foot carries more than ``loaded_force`` (a positive ``dtheta`` presses the
   toe down and moves the CoP forward), and leaks back to the plan otherwise.
4. **CoM admittance.** The hip target moves to bring the measured ZMP to the
   command: ``d(dx)/dt = -A_com (zmp_cmd - zmp) - dx / T_com`` (a ZMP behind
   the command moves the body back, whose acceleration then moves the ZMP
   forward; Caron's CoM admittance).
5. **Force-difference control.** The difference of the feet's normal forces
   is brought to its desired value by their relative height:
   ``d(dz)/dt = K_f ((F_R - F_L) - (F_R - F_L)_desired) - dz / T_force``;
   the right ankle's target rises by ``dz / 2`` and the left one's falls by
   ``dz / 2``. In single support the swing foot's desired force is 0, so a
   swing foot that lands early is lifted off its load.

6. **Touchdown adaptation** (``touchdown_adaptation=True`` of the env; it also runs without the
   stabilizer, on the contact forces alone). The plan walks a flat floor; this estimates each foot's
   ground height ``g`` [m] at its touchdowns and adds it to the foot's target, and the hip follows the
   loaded feet: its height offset low-passes the force-weighted mean of their ``g`` (time constant
   :data:`TOUCHDOWN_BODY_TIME`). A foot's ``g`` is read from leg kinematics (the sensed joints and torso
   pitch) where its sole touches, under its centre of pressure, relative to the stance sole's
   (:func:`contact_height`). A swing foot aims at its stance foot's ground (blended in over the first
   half of the swing); one that carries load in the second half of its swing has landed early and takes
   the ``g`` it measures. A landing foot that still carries no load in double support searches down at
   :data:`TOUCHDOWN_SEARCH_RATE`, at most :data:`TOUCHDOWN_SEARCH_DEPTH` below its stance foot's
   ground, until it does (and on into the next single support, if it has to).

The corrections are clipped to ``max_ankle_correction`` [rad],
``max_body_correction`` and ``max_height_correction`` [m]. The reference CoM
is the one the plan is consistent with (:class:`residual_gait.envs.nominal.NominalTrajectory`):
the reduced model's CoM on the plain plan, the nominal pose's whole-body CoM on
a multibody-corrected plan. Gains and their units: :class:`StabilizerGains`.
The tuned values are in ``envs/assets/stabilizer_kajita.yaml``, one set per
nominal plan (``plan_correction`` "none" or "multibody"): on the plain plan the
reference CoM and the designed ZMP disagree by the legs' misplaced CoM, and
the gains that work there differ from those on a corrected plan.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numba
import numpy as np
import yaml

from residual_gait.envs import nominal as nom
from residual_gait.envs.contact import FIELDS, MAX_CONTACTS, NORMAL, POS_X
from residual_gait.envs.gains import override_gains
from residual_gait.pattern.errors import require_range

STABILIZERS = ("none", "kajita")
"""Accepted ``stabilizer`` names."""
GAINS_FILE = Path(__file__).parent / "assets" / "stabilizer_kajita.yaml"
"""The committed, tuned gains per plan correction (``resgait tune-stabilizer`` is the sweep behind them)."""


@dataclass(frozen=True)
class StabilizerGains:
    """The stabilizer's gains, in SI units, with their valid ranges.

    Attributes:
        dcm_gain: k_dcm [1/s], in [0, 20]; 0 turns the DCM feedback off.
        foot_damping: D [N m s/rad], in (0, 1e5]; larger is softer.
        foot_time_constant: T_foot, the leak of the ankle corrections back to the plan [s], in (0, 100].
        com_admittance: A_com [1/s] (hip velocity [m/s] per m of ZMP error), in [0, 50]; 0 turns it off.
        com_time_constant: T_com, the leak of the hip correction [s], in (0, 100].
        force_gain: K_f [m/(N s)], in [0, 0.01]; 0 turns the force-difference control off.
        force_time_constant: T_force, the leak of the height correction [s], in (0, 100].
        max_ankle_correction: clip of each ankle correction [rad], in [0, 0.3].
        max_body_correction: clip of the hip correction dx [m], in [0, 0.2].
        max_height_correction: clip of the height correction dz [m], in [0, 0.05].
        cop_margin: desired CoPs stay this far inside each sole [m], in [0, 0.1].
        loaded_force: a foot with less normal force [N] gets no foot damping, in [0, 1000].
    """

    dcm_gain: float = 2.0
    foot_damping: float = 1000.0
    foot_time_constant: float = 1.0
    com_admittance: float = 0.0
    com_time_constant: float = 1.0
    force_gain: float = 1e-4
    force_time_constant: float = 0.5
    max_ankle_correction: float = 0.1
    max_body_correction: float = 0.1
    max_height_correction: float = 0.02
    cop_margin: float = 0.02
    loaded_force: float = 50.0

    def __post_init__(self) -> None:
        for name, low, high, low_open in _RANGES:
            require_range(name, getattr(self, name), low, high, low_open=low_open)

    @classmethod
    def from_mapping(cls, values: dict[str, float] | None, base: StabilizerGains) -> StabilizerGains:
        """``base`` with ``values`` replacing some of its fields.

        Raises:
            ValueError: an unknown gain name or a value out of range; the message names it.
        """
        return override_gains(cls, values, base, "stabilizer_gains")


_RANGES = (
    ("dcm_gain", 0.0, 20.0, False),
    ("foot_damping", 0.0, 1e5, True),
    ("foot_time_constant", 0.0, 100.0, True),
    ("com_admittance", 0.0, 50.0, False),
    ("com_time_constant", 0.0, 100.0, True),
    ("force_gain", 0.0, 0.01, False),
    ("force_time_constant", 0.0, 100.0, True),
    ("max_ankle_correction", 0.0, 0.3, False),
    ("max_body_correction", 0.0, 0.2, False),
    ("max_height_correction", 0.0, 0.05, False),
    ("cop_margin", 0.0, 0.1, False),
    ("loaded_force", 0.0, 1000.0, False),
)


def committed_gains(plan_correction: str = "none") -> StabilizerGains:
    """The gains in :data:`GAINS_FILE` for this nominal plan (each entry a ``value`` with its ``unit``)."""
    entries = yaml.safe_load(GAINS_FILE.read_text())[plan_correction]
    return StabilizerGains(**{name: float(entry["value"]) for name, entry in entries.items()})


TOUCHDOWN_SEARCH_RATE = 0.2
"""Speed [m/s] at which a landing foot without load searches down for the ground in double support."""
TOUCHDOWN_SEARCH_DEPTH = 0.05
"""Deepest search [m] below the stance foot's ground."""
TOUCHDOWN_BODY_TIME = 0.1
"""Time constant [s] of the hip's height offset following the loaded feet's ground."""
TOUCHDOWN_FILTER_TIME = 0.05
"""Time constant [s] of a landed foot's height following its measurement in double support."""
TOUCHDOWN_FORCE = 50.0
"""A foot with more normal force [N] has touched down (the stabilizer's ``loaded_force`` with it on)."""
LIFTOFF_PROGRESS, LANDING_PROGRESS = 0.1, 0.5
"""Single-support progress: the swing starts from its lift-off ground until the first, aims at the stance foot's
ground by the second, and a load after the second is an early touchdown."""

# params: the stabilizer's constants, set at construction (see stabilizer_params).
(ENABLED, DCM_GAIN, OMEGA, FOOT_DAMPING, FOOT_TIME_CONSTANT, FORCE_GAIN, FORCE_TIME_CONSTANT, MAX_ANKLE, MAX_HEIGHT,
 COP_MARGIN, LOADED_FORCE, DT, HEEL, TOE, COM_ADMITTANCE, COM_TIME_CONSTANT, MAX_BODY, TOUCHDOWN,
 ANKLE_HEIGHT) = range(19)  # fmt: skip
N_PARAMS = 19

# state: carried from step to step; ANKLE_PITCH, HEIGHT and BODY are the corrections command_servos applies.
ANKLE_PITCH = 0  # 2: right, left ankle-pitch corrections [rad]
HEIGHT = 2  # height correction dz [m]: right ankle +dz/2, left -dz/2
ZMP_COMMAND = 3  # the last zmp_cmd [m]
COP = 4  # 2: the feet's measured CoPs [m] (NaN unloaded)
COP_DESIRED = 6  # 2: the feet's desired CoPs [m]
FORCE = 8  # 2: the feet's normal forces [N]
FORCE_DESIRED = 10  # 2: their desired values [N]
BODY = 12  # hip x correction dx [m]
GROUND = 13  # 2: the right, left foot's ground-height estimate [m], added to its ankle target (touchdown adaptation)
GROUND_BODY = 15  # the hip's height offset [m]
LIFTOFF = 16  # 2: each foot's ground estimate when its swing started [m]
LANDED = 18  # 2: 1 once the foot has touched down in this swing (its GROUND is then the ground it found)
N_STATE = 20


def stabilizer_params(
    gains: StabilizerGains | None, omega: float, control_dt: float, ankle_to_heel: float, ankle_to_toe: float,
    touchdown_adaptation: bool = False, ankle_height: float = 0.0,
) -> np.ndarray:
    """The read-only params vector; ``gains=None`` gives a disabled stabilizer (the touchdown adaptation then
    detects touchdowns at :data:`TOUCHDOWN_FORCE`). The sole's size (``ankle_to_heel``, ``ankle_to_toe``,
    ``ankle_height`` [m]) places its lowest point for the adaptation."""
    params = np.zeros(N_PARAMS)
    params[LOADED_FORCE] = TOUCHDOWN_FORCE
    params[TOUCHDOWN] = 1.0 if touchdown_adaptation else 0.0
    params[ANKLE_HEIGHT] = ankle_height
    if gains is not None:
        params[ENABLED] = 1.0
        params[[DCM_GAIN, FOOT_DAMPING, FOOT_TIME_CONSTANT, FORCE_GAIN, FORCE_TIME_CONSTANT]] = (
            gains.dcm_gain, gains.foot_damping, gains.foot_time_constant, gains.force_gain, gains.force_time_constant,
        )  # fmt: skip
        params[[MAX_ANKLE, MAX_HEIGHT, COP_MARGIN, LOADED_FORCE]] = (
            gains.max_ankle_correction, gains.max_height_correction, gains.cop_margin, gains.loaded_force,
        )  # fmt: skip
        params[[COM_ADMITTANCE, COM_TIME_CONSTANT, MAX_BODY]] = (
            gains.com_admittance, gains.com_time_constant, gains.max_body_correction,
        )  # fmt: skip
    params[[OMEGA, DT, HEEL, TOE]] = omega, control_dt, ankle_to_heel, ankle_to_toe
    params.setflags(write=False)
    return params


@numba.njit
def foot_reading(sensordata: np.ndarray, soles: int, foot: int) -> tuple[float, float]:
    """One sole's normal force [N] and centre of pressure x [m] (NaN without force) from its contact sensor."""
    force, moment = 0.0, 0.0
    base = soles + foot * MAX_CONTACTS * FIELDS
    for slot in range(min(int(sensordata[base]), MAX_CONTACTS)):  # the slots past `found` are empty (0)
        normal = sensordata[base + slot * FIELDS + NORMAL]
        force += normal
        moment += normal * sensordata[base + slot * FIELDS + POS_X]
    return force, (moment / force if force > 1e-6 else math.nan)


@numba.njit
def _clip(value: float, bound: float) -> float:
    return min(bound, max(-bound, value))


@numba.njit
def update(sensordata: np.ndarray, soles: int, ankle_x: tuple[float, float], legs: tuple[float, float, float, float],
           com: float, com_velocity: float, row: np.ndarray, zmp_desired: float, zmp_measured: float,
           params: np.ndarray, state: np.ndarray) -> None:  # fmt: skip
    """One control step of the stabilizer (see the module docstring); updates ``state``.

    Args:
        sensordata, soles: MuJoCo's sensordata and the right sole's contact sensor address.
        ankle_x: the actual right and left ankle x [m].
        legs: the right and left ankle's height above the hip [m] and foot pitch [rad] (> 0: toe down), from the
            sensed joints (:func:`leg_kinematics`; the touchdown adaptation's measurement).
        com, com_velocity: the measured whole-body CoM x [m] and its velocity [m/s].
        row: the tick's nominal row (:mod:`residual_gait.envs.nominal`; its COM_X, COM_XD give the reference CoM).
        zmp_desired: the plan's ZMP on the actual feet [m].
        zmp_measured: the measured ZMP [m] (NaN without contact: no CoM admittance then).
        params, state: the arrays laid out above.
    """
    if params[ENABLED] == 0.0 and params[TOUCHDOWN] == 0.0:
        return
    forces = np.empty(2)
    cops = np.empty(2)
    for foot in range(2):
        forces[foot], cops[foot] = foot_reading(sensordata, soles, foot)
    if params[TOUCHDOWN] != 0.0:
        offsets = [cops[f] - ankle_x[f] if forces[f] > params[LOADED_FORCE] else math.nan for f in range(2)]
        heights = (contact_height(legs[0], legs[2], offsets[0], params),
                   contact_height(legs[1], legs[3], offsets[1], params))
        adapt_to_ground(row, forces, heights, params, state)
    if params[ENABLED] == 0.0:
        return
    dt, omega = params[DT], params[OMEGA]
    zmp_cmd = zmp_desired + (1.0 + params[DCM_GAIN] / omega) * nom.dcm_deviation(com, com_velocity, row, omega)
    state[ZMP_COMMAND] = zmp_cmd
    total = forces[0] + forces[1]
    stance = int(row[nom.STANCE])
    desired_force = np.zeros(2)
    desired_cop = np.empty(2)
    desired_cop[0], desired_cop[1] = ankle_x[0], ankle_x[1]
    if row[nom.DOUBLE_SUPPORT] != 0.0 and row[nom.STEP] >= 0.0:
        rear, front = stance, 1 - stance
        ahead = 1.0 if row[nom.FRONT] >= row[nom.REAR] else -1.0  # -1: the landing foot is behind (a step back)
        span = ahead * (ankle_x[front] - ankle_x[rear])
        alpha = ahead * (zmp_cmd - ankle_x[rear]) / span if span > 1e-6 else 0.5
        alpha = min(1.0, max(0.0, alpha))
        desired_force[front], desired_force[rear] = alpha * total, (1.0 - alpha) * total
        if alpha == 0.0:
            desired_cop[rear] = zmp_cmd
        elif alpha == 1.0:
            desired_cop[front] = zmp_cmd
    elif row[nom.STEP] < 0.0:  # standing before a rest start: both feet share the load, each CoP at zmp_cmd
        desired_force[0] = desired_force[1] = 0.5 * total
        desired_cop[0] = desired_cop[1] = zmp_cmd
    else:
        desired_force[stance] = total
        desired_cop[stance] = zmp_cmd
    margin = params[COP_MARGIN]
    for foot in range(2):
        low, high = ankle_x[foot] - params[HEEL] + margin, ankle_x[foot] + params[TOE] - margin
        desired_cop[foot] = min(high, max(low, desired_cop[foot]))
        correction = state[ANKLE_PITCH + foot]
        rate = -correction / params[FOOT_TIME_CONSTANT]
        if forces[foot] > params[LOADED_FORCE] and desired_force[foot] > params[LOADED_FORCE]:
            rate += forces[foot] * (desired_cop[foot] - cops[foot]) / params[FOOT_DAMPING]
        state[ANKLE_PITCH + foot] = _clip(correction + dt * rate, params[MAX_ANKLE])
        state[COP + foot], state[COP_DESIRED + foot] = cops[foot], desired_cop[foot]
        state[FORCE + foot], state[FORCE_DESIRED + foot] = forces[foot], desired_force[foot]
    body = state[BODY]
    rate = -body / params[COM_TIME_CONSTANT]
    if math.isfinite(zmp_measured):
        rate -= params[COM_ADMITTANCE] * (zmp_cmd - zmp_measured)
    state[BODY] = _clip(body + dt * rate, params[MAX_BODY])
    difference = (forces[0] - forces[1]) - (desired_force[0] - desired_force[1])
    height = state[HEIGHT]
    rate = params[FORCE_GAIN] * difference - height / params[FORCE_TIME_CONSTANT]
    state[HEIGHT] = _clip(height + dt * rate, params[MAX_HEIGHT])


@numba.njit
def adapt_to_ground(row: np.ndarray, forces: np.ndarray, contact_z: tuple[float, float], params: np.ndarray,
                    state: np.ndarray) -> None:  # fmt: skip
    """One control step of the touchdown adaptation (item 6 of the module docstring): updates GROUND, GROUND_BODY,
    LIFTOFF and LANDED of ``state`` from the feet's normal forces [N] and the heights [m] (above the hip) of their
    soles where they touch the ground (:func:`contact_height`) at nominal ``row``.

    A foot that lands has found its ground where its sole touches (its heel or toe, if it lands tilted; the edge of
    a step, if it stands on one): that point above the stance sole's plus the stance foot's ground becomes its
    GROUND, on which the rest of the plan's swing lands. While both feet carry load in double
    support it follows that measurement (time constant :data:`TOUCHDOWN_FILTER_TIME`).

    Holding an early-landing foot where it touched (the plan's remaining descent taken off) was tried and dropped:
    on 40 random walks with a 2 cm step down it made the v4 policy fall on 6 (0 without the adaptation), where a
    foot pivoting on the step's edge misread the ground; without the hold, 0 (docs/realism.md)."""
    if row[nom.STEP] < 0.0:  # standing before a rest start: on the ground the robot starts on
        return
    dt = params[DT]
    stance = int(row[nom.STANCE])
    other = 1 - stance  # the swing foot, or in double support the landing one
    progress = row[nom.SUPPORT_PROGRESS]
    loaded = forces[other] > params[LOADED_FORCE]
    measured = contact_z[other] - contact_z[stance] + state[GROUND + stance]
    if row[nom.DOUBLE_SUPPORT] == 0.0:
        if state[LANDED + stance] == 0.0:  # landed after its double support: searching on, or landed now
            if forces[stance] > params[LOADED_FORCE]:
                state[LANDED + stance] = 1.0
            else:  # at most the depth below the ground the swing foot lifted off
                landed = state[GROUND + other] if state[LANDED + other] != 0.0 else state[LIFTOFF + other]
                lowest = landed - TOUCHDOWN_SEARCH_DEPTH
                state[GROUND + stance] = max(lowest, state[GROUND + stance] - TOUCHDOWN_SEARCH_RATE * dt)
        if progress < LIFTOFF_PROGRESS:
            state[LANDED + other] = 0.0
            state[LIFTOFF + other] = state[GROUND + other]
        elif state[LANDED + other] == 0.0 and loaded and progress > LANDING_PROGRESS:
            state[LANDED + other] = 1.0
            state[GROUND + other] = measured
        if state[LANDED + other] == 0.0:
            blend = min(1.0, max(0.0, (progress - LIFTOFF_PROGRESS) / (LANDING_PROGRESS - LIFTOFF_PROGRESS)))
            blend = blend * blend * (3.0 - 2.0 * blend)
            liftoff = state[LIFTOFF + other]
            state[GROUND + other] = liftoff + blend * (state[GROUND + stance] - liftoff)
    elif state[LANDED + other] == 0.0:
        if loaded:
            state[LANDED + other] = 1.0
            state[GROUND + other] = measured
        else:
            lowest = state[GROUND + stance] - TOUCHDOWN_SEARCH_DEPTH
            state[GROUND + other] = max(lowest, state[GROUND + other] - TOUCHDOWN_SEARCH_RATE * dt)
    elif loaded and forces[stance] > params[LOADED_FORCE]:  # landed, both loaded: follow the measurement
        state[GROUND + other] += min(1.0, dt / TOUCHDOWN_FILTER_TIME) * (measured - state[GROUND + other])
    right, left = max(forces[0], 0.0), max(forces[1], 0.0)
    if right + left > params[LOADED_FORCE]:
        target = (right * state[GROUND] + left * state[GROUND + 1]) / (right + left)
        state[GROUND_BODY] += min(1.0, dt / TOUCHDOWN_BODY_TIME) * (target - state[GROUND_BODY])


@numba.njit
def leg_kinematics(torso_pitch: float, joints: np.ndarray, thigh: float,
                   shank: float) -> tuple[float, float, float, float]:  # fmt: skip
    """The right and left ankle's height above the hip [m] and the right and left foot's pitch [rad] (> 0: toe down),
    from the torso pitch [rad] and the six leg joints (right hip, knee, ankle, left ...) [rad]: what leg kinematics
    tells a robot about its feet."""
    out = [0.0, 0.0, 0.0, 0.0]
    for foot in range(2):
        thigh_pitch = torso_pitch + joints[3 * foot]
        shank_pitch = thigh_pitch + joints[3 * foot + 1]
        out[foot] = -thigh * math.cos(thigh_pitch) - shank * math.cos(shank_pitch)
        out[2 + foot] = shank_pitch + joints[3 * foot + 2]
    return out[0], out[1], out[2], out[3]


@numba.njit
def contact_height(ankle_z: float, foot_pitch: float, cop_offset: float, params: np.ndarray) -> float:
    """Height [m] of the sole's point under its centre of pressure, ``cop_offset`` [m] ahead of the ankle (NaN, an
    unloaded foot: its lowest point, heel or toe), from the ankle's height ``ankle_z`` [m] and the foot's pitch
    [rad]: where a tilted foot, or one pivoting on a step's edge, touches its ground."""
    tilt, cosine = math.sin(foot_pitch), math.cos(foot_pitch)
    sole = ankle_z - params[ANKLE_HEIGHT] * cosine
    if math.isnan(cop_offset):
        return sole - max(params[TOE] * tilt, -params[HEEL] * tilt)
    along = min(params[TOE], max(-params[HEEL], (cop_offset + params[ANKLE_HEIGHT] * tilt) / cosine))
    return sole - along * tilt


def gains_document(gains: StabilizerGains) -> dict:
    """``gains`` as the YAML document of :data:`GAINS_FILE` (value and unit per gain)."""
    units = {
        "dcm_gain": "1/s", "foot_damping": "N m s/rad", "foot_time_constant": "s", "com_admittance": "1/s",
        "com_time_constant": "s", "force_gain": "m/(N s)", "force_time_constant": "s", "max_ankle_correction": "rad",
        "max_body_correction": "m", "max_height_correction": "m", "cop_margin": "m", "loaded_force": "N",
    }  # fmt: skip
    return {"gains": {name: {"value": value, "unit": units[name]} for name, value in asdict(gains).items()}}
