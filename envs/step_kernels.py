"""The per-control-step arithmetic of ``ResidualGaitEnv``, compiled with numba.

``env.step`` runs two compiled calls around ``mujoco.mj_step``:

* :func:`command_servos`: checks and filters the action, turns it into a
  joint residual (directly, or through the planner's IK in task mode) and
  writes the servo targets into MuJoCo's ``act`` and ``ctrl``;
* :func:`measure`: maps the tick's nominal row to joints
  (:func:`residual_gait.envs.nominal.tick_joints`), reads the contact sensors (measured
  ZMP), maps the planned ZMP onto the actual feet, computes the reward terms
  (:func:`residual_gait.envs.rewards.reward_terms`) and the fall checks, and writes the observation.

The formulas are the ones the env's class docstring documents; each block
below names the part it implements. Everything is plain loops over small
float64 arrays, laid out by the named layouts of this module, of :mod:`residual_gait.envs.layout`
and of :mod:`residual_gait.envs.nominal`, and nothing allocates. Compiled, the two calls
take about 2.5 us per step next to 80-90 us of physics (``resgait bench``:
``breakdown_action_servos_us`` and ``breakdown_measure_us``).

The functions compile on first use, about 2 s once per process. They are
deliberately not cached on disk: numba's cache only notices edits to this
file, not to the layouts and the IK it compiles in from other modules.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from residual_gait.envs import nominal as nom
from residual_gait.envs import observation as ob
from residual_gait.envs import stabilizer as stab
from residual_gait.envs.contact import FIELDS, LOADED, MAX_CONTACTS, NORMAL, POS_X
from residual_gait.envs.layout import (
    ACTION,
    ADDRESSES,
    APPLIED,
    COM_X,
    COM_XD,
    JOINT0,
    LEFT_ANKLE_X,
    PREVIOUS,
    RIGHT_ANKLE_X,
    ROBOT_FLOOR,
    ROOT_PITCH,
    ROOT_X,
    ROOT_Z,
    SOLES,
    STATE,
    ZMP_ERROR_RECENT,
    Layout,
    scalars,
)
from residual_gait.envs.nominal import leg_ik, tick_joints
from residual_gait.envs.rewards import REWARD_TERMS, reward_terms

PARAMS = Layout((
    ("action_filter", 1), ("residual_scale", 1), ("task_mode", 1), ("thigh", 1), ("shank", 1), ("height_min", 1),
    ("height_max", 1), ("pitch_limit", 1), ("contact_force_min", 1), ("zmp_error_memory", 1), ("feedforward", 6),
    ("omega", 1),
))  # fmt: skip
"""The float64 ``params`` array of the env's constants, set at construction (the reward's are
:mod:`residual_gait.envs.rewards`'): the action filter, the residual's scale and mode (1: task space), the thigh and
shank lengths [m], the fall limits (hip height [m], pitch [rad]), the contact threshold [N], the recent-ZMP-error
decay, the servos' velocity feed-forward kv / kp [s], and the planner model's omega [1/s] for the DCM (0 when the plan
has no CoM reference: the DCM error is then NaN)."""
(ACTION_FILTER, RESIDUAL_SCALE, TASK_MODE, THIGH, SHANK, HEIGHT_MIN, HEIGHT_MAX, PITCH_LIMIT, CONTACT_FORCE_MIN,
 ZMP_ERROR_MEMORY, FEEDFORWARD, OMEGA) = (PARAMS[n] for n in PARAMS.names)  # fmt: skip
N_PARAMS = PARAMS.size
N_ADDRESSES = ADDRESSES.size
N_STATE = STATE.size

INFO_VALUES = ("zmp_measured", "zmp_desired", "zmp_error", "zmp_sensed", "support_min", "support_max",
               "base_velocity", "phase", "support_progress", "commanded_speed", "dcm_error")  # fmt: skip
"""Entries of ``out`` that the env's ``info`` reports as they are, under the same names (``dcm_error`` only where the
plan has a CoM reference: the env's ``_info_values``)."""
OUT = scalars(("reward", *(f"reward_{t}" for t in REWARD_TERMS), *INFO_VALUES, "step", "double_support", "fall",
               "body_contact", "normal_force"))  # fmt: skip
"""The float64 ``out`` array of this step's results, read into ``info``: the reward, its terms, the values of
:data:`INFO_VALUES`, the step index, 1 in double support, the fall code, 1 if another body touches the floor, and the
soles' total normal force [N]."""
REWARD, REWARD_TERMS_START = OUT["reward"], OUT[f"reward_{REWARD_TERMS[0]}"]
ZMP_MEASURED, ZMP_DESIRED, ZMP_ERROR = OUT["zmp_measured"], OUT["zmp_desired"], OUT["zmp_error"]
ZMP_SENSED, DCM_ERROR = OUT["zmp_sensed"], OUT["dcm_error"]
SUPPORT_MIN, SUPPORT_MAX, BASE_VELOCITY = OUT["support_min"], OUT["support_max"], OUT["base_velocity"]
OUT_STEP, OUT_PHASE, OUT_DOUBLE_SUPPORT = OUT["step"], OUT["phase"], OUT["double_support"]
OUT_SUPPORT_PROGRESS, OUT_COMMANDED_SPEED = OUT["support_progress"], OUT["commanded_speed"]
FALL, BODY_CONTACT, NORMAL_FORCE = OUT["fall"], OUT["body_contact"], OUT["normal_force"]
N_OUT = OUT.size

FALL_REASONS = ("none", "torso_height", "torso_pitch", "body_contact")
"""What ``out[FALL]`` codes, by index: the first entries of the env's ``TERMINATION_REASONS``."""
FALL_NONE, FALL_HEIGHT, FALL_PITCH, FALL_BODY_CONTACT = range(len(FALL_REASONS))

# Return codes.
OK = 0
NON_FINITE_ACTION = 1  # command_servos: nothing was changed
IK_CLAMPED = 2  # command_servos: a leg's task-space target was out of reach; it kept its nominal target
TOO_MANY_CONTACTS = 3  # measure: a sole has more contacts than the sensor reports; measured as with ``failed``
NOMINAL_UNREACHABLE = 4  # measure: the plan puts an ankle out of the leg's reach


@numba.njit
def any_nonzero(values: np.ndarray) -> bool:
    """True if an entry is not 0."""
    for v in values:
        if v != 0.0:
            return True
    return False


@numba.njit
def command_servos(action: np.ndarray, row: np.ndarray, joints: np.ndarray, params: np.ndarray, state: np.ndarray,
                   stabilizer: np.ndarray, act: np.ndarray, ctrl: np.ndarray) -> int:  # fmt: skip
    """Servo targets ``act = servo_nom + stabilizer + residual`` and ``ctrl = qd_nom`` (plus the row's RATE_OFFSET,
    under ``servo_feedforward``) for ``action`` (6,) at
    nominal ``row`` with nominal ``joints`` (:func:`residual_gait.envs.nominal.tick_joints`).

    Clips the action to [-1, 1] into ``state[ACTION:]``, low-passes it into ``state[APPLIED:]`` and maps the
    applied action to the joint residual (joint mode: ``scale * a`` [rad]; task mode: hip and ankle offsets of
    ``scale * a`` [m] through IK, a leg out of reach keeping its nominal target). The stabilizer's corrections
    (``stabilizer``: the state of :mod:`residual_gait.envs.stabilizer`, all 0 when it is off) add hip and ankle
    height offsets, through the same IK, and an ankle-pitch offset; so do the touchdown adaptation's ground heights
    of each foot and of the hip. Returns a return code.

    The actuators are MuJoCo ``intvelocity`` servos: the activation ``act`` is the position target and the control
    its rate, so within a control step the target moves with the plan's velocity instead of jumping at 100 Hz.
    ``servo_nom = q_nom + (kv / kp) qd_nom`` turns the servo damping into damping of the velocity error.
    """
    for i in range(6):
        if not math.isfinite(action[i]):
            return NON_FINITE_ACTION
    f = params[ACTION_FILTER]
    for i in range(6):
        a = min(1.0, max(-1.0, action[i]))
        state[ACTION + i] = a
        state[APPLIED + i] = a if f == 0.0 else f * state[APPLIED + i] + (1.0 - f) * a
    scale = params[RESIDUAL_SCALE]
    task = params[TASK_MODE] != 0.0
    joint_scale = 0.0 if task else scale
    for i in range(6):
        ctrl[i] = joints[nom.QD + i] + row[nom.RATE_OFFSET + i]  # the offset: 0 without servo_feedforward
        act[i] = joints[nom.SERVO + i] + joint_scale * state[APPLIED + i]
    act[2] += stabilizer[stab.ANKLE_PITCH]
    act[5] += stabilizer[stab.ANKLE_PITCH + 1]
    half_height, body = 0.5 * stabilizer[stab.HEIGHT], stabilizer[stab.BODY]
    ground = stabilizer[stab.GROUND : stab.GROUND + 2]  # the touchdown adaptation's (0 without it)
    body_height = stabilizer[stab.GROUND_BODY]
    task_scale = scale if task else 0.0
    offsets = half_height != 0.0 or body != 0.0 or body_height != 0.0 or ground[0] != 0.0 or ground[1] != 0.0
    if not offsets and not (task and any_nonzero(state[APPLIED : APPLIED + 6])):
        return OK  # a zero action gives exactly the nominal (and stabilized) targets
    status = OK
    hip_x = row[nom.BODY_X] + body + task_scale * state[APPLIED]
    hip_z = row[nom.BODY_Z] + body_height + task_scale * state[APPLIED + 1]
    for foot in range(2):
        ankle_x = row[nom.ANKLES + 2 * foot] + task_scale * state[APPLIED + 2 + 2 * foot]
        ankle_z = row[nom.ANKLES + 2 * foot + 1] + ground[foot] + task_scale * state[APPLIED + 3 + 2 * foot]
        ankle_z += half_height if foot == 0 else -half_height
        angles = leg_ik(ankle_x - hip_x, ankle_z - hip_z, params[THIGH], params[SHANK])
        if math.isnan(angles[0]):
            status = IK_CLAMPED  # this leg keeps its nominal target
            continue
        for j in range(3):
            i = 3 * foot + j
            act[i] += angles[j] - joints[nom.Q + i]
    return status


@numba.njit
def measure(qpos: np.ndarray, qvel: np.ndarray, sensordata: np.ndarray, sensed_qpos: np.ndarray,
            sensed_qvel: np.ndarray, sensed_sensordata: np.ndarray, row: np.ndarray, joints: np.ndarray,
            upcoming_length: float, upcoming_single: float, upcoming_double: float,
            params: np.ndarray, reward_params: np.ndarray, addresses: np.ndarray, state: np.ndarray, failed: bool,
            stabilizer_params: np.ndarray, stabilizer: np.ndarray, obs: np.ndarray,
            out: np.ndarray) -> int:  # fmt: skip
    """Nominal joints, contact, ZMP, reward terms, fall check and observation of the state after the physics step.

    The reward, the fall checks and ``out`` read the true state; the observation and the stabilizer read the sensed
    one (:mod:`residual_gait.envs.sensing`; the true arrays themselves when nothing perturbs them).

    Args:
        qpos, qvel, sensordata: MuJoCo's arrays.
        sensed_qpos, sensed_qvel, sensed_sensordata: what the controllers read, laid out as MuJoCo's.
        row: the nominal row of this tick.
        joints: (18,) written: the nominal joints of ``row`` (:func:`residual_gait.envs.nominal.tick_joints`),
            which the next :func:`command_servos` uses.
        upcoming_length, upcoming_single, upcoming_double: the next step's command [m], [s], [s].
        params, addresses, state: the arrays laid out above and in :mod:`residual_gait.envs.layout`.
        reward_params: :func:`residual_gait.envs.rewards.parameter_array`.
        failed: the physics diverged: no contact is read, the reward terms are 0, the state's actions are kept
            and non-finite observation entries become 0. A sole with more contacts than its sensor reports is
            measured the same way, and the return code says so (``TOO_MANY_CONTACTS``).
        stabilizer_params, stabilizer: the stabilizer's arrays (:mod:`residual_gait.envs.stabilizer`); its state
            is updated from this step's contact forces for the next :func:`command_servos` (not when ``failed``).
        obs: (55,) float32 observation, written in :mod:`residual_gait.envs.observation`'s layout.
        out: (N_OUT,) results.

    Returns a return code.
    """
    feedforward = params[FEEDFORWARD : FEEDFORWARD + 6]
    if not tick_joints(row, params[THIGH], params[SHANK], feedforward, joints):
        return NOMINAL_UNREACHABLE
    nan = math.nan
    overflow = False
    if not failed:
        found_ok, zmp_measured, right, left, low, high, other_contact = contact_reading(sensordata, addresses)
        overflow = not found_ok
        failed = overflow  # the contact sensor missed some: measured as a diverged step's
    if failed:
        zmp_measured, right, left, low, high, other_contact = nan, 0.0, 0.0, nan, nan, False
        zmp_desired, zmp_sensed, sensed_right, sensed_left, sensed_desired, stance_x = nan, nan, 0.0, 0.0, nan, 0.0
    else:
        zmp_desired, _ = desired_zmp(sensordata, addresses, row)
        sd = sensed_sensordata
        _, zmp_sensed, sensed_right, sensed_left, _, _, _ = contact_reading(sd, addresses)
        sensed_desired, stance_x = desired_zmp(sd, addresses, row)
        ankles = (sd[addresses[RIGHT_ANKLE_X]], sd[addresses[LEFT_ANKLE_X]])
        legs = (0.0, 0.0, 0.0, 0.0)  # read only by the touchdown adaptation
        if stabilizer_params[stab.TOUCHDOWN] != 0.0:
            j0 = addresses[JOINT0]
            legs = stab.leg_kinematics(sensed_qpos[addresses[ROOT_PITCH]], sensed_qpos[j0 : j0 + 6], params[THIGH],
                                       params[SHANK])  # fmt: skip
        stab.update(sd, addresses[SOLES], ankles, legs, sd[addresses[COM_X]], sd[addresses[COM_XD]], row,
                    sensed_desired, zmp_sensed, stabilizer_params, stabilizer)  # fmt: skip
    zmp_error = zmp_measured - zmp_desired
    omega = params[OMEGA]  # 0 without the plan's CoM reference
    dcm_error = nom.dcm_deviation(sensordata[addresses[COM_X]], sensordata[addresses[COM_XD]], row, omega) \
        if omega != 0.0 else nan
    sensed_error = zmp_sensed - sensed_desired
    terms = out[REWARD_TERMS_START : REWARD_TERMS_START + len(REWARD_TERMS)]
    if failed:
        out[REWARD] = 0.0
        terms[:] = 0.0
    else:
        out[REWARD] = reward_terms(qpos, row, joints, addresses, state, zmp_error, dcm_error, reward_params, terms)
        for i in range(6):
            state[PREVIOUS + i] = state[ACTION + i]
    if math.isfinite(sensed_error):
        memory = params[ZMP_ERROR_MEMORY]
        state[ZMP_ERROR_RECENT] = memory * state[ZMP_ERROR_RECENT] + (1 - memory) * sensed_error
    fill_observation(sensed_qpos, sensed_qvel, row, joints, params, addresses, state, obs)
    obs[ob.ZMP_MEASURED] = zmp_sensed - stance_x if math.isfinite(zmp_sensed) else 0.0
    obs[ob.ZMP_DESIRED] = sensed_desired - stance_x
    obs[ob.FOOT_CONTACT] = 1.0 if sensed_right > params[CONTACT_FORCE_MIN] else 0.0
    obs[ob.FOOT_CONTACT + 1] = 1.0 if sensed_left > params[CONTACT_FORCE_MIN] else 0.0
    obs[ob.NEXT_STEP], obs[ob.NEXT_STEP + 1], obs[ob.NEXT_STEP + 2] = upcoming_length, upcoming_single, upcoming_double
    if failed:
        for i in range(obs.shape[0]):
            if not math.isfinite(obs[i]):
                obs[i] = 0.0

    out[ZMP_MEASURED], out[ZMP_DESIRED], out[ZMP_ERROR] = zmp_measured, zmp_desired, zmp_error
    out[ZMP_SENSED], out[DCM_ERROR] = zmp_sensed, dcm_error
    out[SUPPORT_MIN], out[SUPPORT_MAX], out[BASE_VELOCITY] = low, high, qvel[addresses[ROOT_X]]
    out[OUT_STEP], out[OUT_PHASE], out[OUT_DOUBLE_SUPPORT] = row[nom.STEP], row[nom.PHASE], row[nom.DOUBLE_SUPPORT]
    out[OUT_SUPPORT_PROGRESS], out[OUT_COMMANDED_SPEED] = row[nom.SUPPORT_PROGRESS], row[nom.COMMANDED_SPEED]
    out[FALL] = fall_code(qpos, params, addresses, other_contact)
    out[BODY_CONTACT], out[NORMAL_FORCE] = other_contact, right + left
    return TOO_MANY_CONTACTS if overflow else OK


@numba.njit
def contact_reading(sensordata: np.ndarray, addresses: np.ndarray) -> tuple[bool, float, float, float, float, float,
                                                                             bool]:  # fmt: skip
    """The soles' contact sensors (:mod:`residual_gait.envs.contact`): (all contacts reported, measured ZMP x [m],
    right and left
    normal force [N], x extent of the loaded contact points [m], another body touches the floor).

    The measured ZMP is the centre of pressure sum f_n x / sum f_n of all sole contacts, NaN without contact; the
    extent is NaN without contact.
    """
    nan = math.nan
    base = addresses[SOLES]
    found_right, found_left = sensordata[base], sensordata[base + MAX_CONTACTS * FIELDS]
    other_contact = sensordata[addresses[ROBOT_FLOOR]] > found_right + found_left
    if found_right > MAX_CONTACTS or found_left > MAX_CONTACTS:
        return False, nan, 0.0, 0.0, nan, nan, other_contact
    forces, moment, low, high = np.zeros(2), 0.0, nan, nan
    for foot in range(2):  # the slots past a sole's `found` contacts are empty (0)
        start = base + foot * MAX_CONTACTS * FIELDS
        for slot in range(int(sensordata[start])):
            normal = sensordata[start + slot * FIELDS + NORMAL]
            x = sensordata[start + slot * FIELDS + POS_X]
            forces[foot] += normal
            moment += normal * x
            if normal > LOADED:
                low = x if math.isnan(low) else min(low, x)
                high = x if math.isnan(high) else max(high, x)
    right, left = forces[0], forces[1]
    total = right + left
    if total > 1e-6:
        return True, moment / total, right, left, low, high, other_contact
    return True, nan, right, left, nan, nan, other_contact


@numba.njit
def add_contact_impulse(sensordata: np.ndarray, addresses: np.ndarray, impulse: np.ndarray) -> None:
    """Add one physics step's sole contacts to ``impulse``: [0] += their normal force [N], [1] += its moment
    sum f_n x [N m] (over a control step, :func:`contact_reading`'s centre of pressure of the step's mean forces)."""
    base = addresses[SOLES]
    for foot in range(2):
        start = base + foot * MAX_CONTACTS * FIELDS
        for slot in range(min(int(sensordata[start]), MAX_CONTACTS)):
            normal = sensordata[start + slot * FIELDS + NORMAL]
            impulse[0] += normal
            impulse[1] += normal * sensordata[start + slot * FIELDS + POS_X]


@numba.njit
def desired_zmp(sensordata: np.ndarray, addresses: np.ndarray, row: np.ndarray) -> tuple[float, float]:
    """The plan's ZMP mapped onto the actual feet, and the actual stance ankle's x [m].

    Single support: the plan's offset from the stance ankle, from the actual stance ankle; double support: the
    same fraction of the way between the actual ankles; standing before a rest start: from their midpoint.
    """
    right_x, left_x = sensordata[addresses[RIGHT_ANKLE_X]], sensordata[addresses[LEFT_ANKLE_X]]
    stance_x, swing_x = (right_x, left_x) if row[nom.STANCE] == 0.0 else (left_x, right_x)
    rear, front, zmp_plan = row[nom.REAR], row[nom.FRONT], row[nom.ZMP]
    if row[nom.STEP] < 0:
        return 0.5 * (right_x + left_x) + zmp_plan - rear, stance_x
    if row[nom.DOUBLE_SUPPORT] != 0.0 and abs(front - rear) > 1e-6:  # front < rear: a step back
        return stance_x + (zmp_plan - rear) / (front - rear) * (swing_x - stance_x), stance_x
    return stance_x + zmp_plan - rear, stance_x


@numba.njit
def fall_code(qpos: np.ndarray, params: np.ndarray, addresses: np.ndarray, other_contact: bool) -> int:
    """FALL_NONE, or why the robot fell (hip height, torso pitch, a body other than a sole on the floor)."""
    if not params[HEIGHT_MIN] <= qpos[addresses[ROOT_Z]] <= params[HEIGHT_MAX]:
        return FALL_HEIGHT
    if abs(qpos[addresses[ROOT_PITCH]]) > params[PITCH_LIMIT]:
        return FALL_PITCH
    if other_contact:
        return FALL_BODY_CONTACT
    return FALL_NONE


@numba.njit
def fill_observation(qpos: np.ndarray, qvel: np.ndarray, row: np.ndarray, joints: np.ndarray, params: np.ndarray,
                     addresses: np.ndarray, state: np.ndarray, obs: np.ndarray) -> None:  # fmt: skip
    """The observation's blocks of phase, joints, torso, body errors, recent ZMP error and previous action."""
    x, z, pitch, j0 = addresses[ROOT_X], addresses[ROOT_Z], addresses[ROOT_PITCH], addresses[JOINT0]
    phase = 2 * math.pi * row[nom.PHASE]
    obs[ob.PHASE_COS], obs[ob.PHASE_SIN] = math.cos(phase), math.sin(phase)
    obs[ob.DOUBLE_SUPPORT], obs[ob.STANCE_IS_LEFT] = row[nom.DOUBLE_SUPPORT], row[nom.STANCE]
    for i in range(6):
        obs[ob.JOINT_POS + i] = qpos[j0 + i]
        obs[ob.JOINT_VEL + i] = qvel[j0 + i]
        obs[ob.NOMINAL_POS + i] = joints[nom.Q + i]
        obs[ob.NOMINAL_VEL + i] = joints[nom.QD + i]
        obs[ob.JOINT_ERROR + i] = qpos[j0 + i] - joints[nom.Q + i]
        obs[ob.PREVIOUS_ACTION + i] = state[APPLIED + i]
    obs[ob.TORSO_PITCH], obs[ob.TORSO_PITCH_RATE], obs[ob.TORSO_HEIGHT] = qpos[pitch], qvel[pitch], qpos[z]
    obs[ob.BASE_VEL_X], obs[ob.BASE_VEL_Z] = qvel[x], qvel[z]
    obs[ob.BODY_X_ERROR], obs[ob.BODY_VEL_ERROR] = qpos[x] - row[nom.BODY_X], qvel[x] - row[nom.BODY_XD]
    obs[ob.ZMP_ERROR_RECENT] = state[ZMP_ERROR_RECENT]


@numba.njit
def command_servos_all(actions: np.ndarray, rows: np.ndarray, joints: np.ndarray, params: np.ndarray,
                       state: np.ndarray, stabilizer: np.ndarray, act: np.ndarray, ctrl: np.ndarray,
                       statuses: np.ndarray) -> None:  # fmt: skip
    """:func:`command_servos` for every env of a batch: row i of each array is env i's (``statuses`` (N,) written)."""
    for i in range(actions.shape[0]):
        statuses[i] = command_servos(actions[i], rows[i], joints[i], params[i], state[i], stabilizer[i], act[i],
                                     ctrl[i])  # fmt: skip


@numba.njit
def measure_all(qpos: np.ndarray, qvel: np.ndarray, sensordata: np.ndarray, sensed_qpos: np.ndarray,
                sensed_qvel: np.ndarray, sensed_sensordata: np.ndarray, rows: np.ndarray, joints: np.ndarray,
                upcoming: np.ndarray, params: np.ndarray, reward_params: np.ndarray, addresses: np.ndarray,
                state: np.ndarray, failed: np.ndarray, stabilizer_params: np.ndarray, stabilizer: np.ndarray,
                obs: np.ndarray, out: np.ndarray, statuses: np.ndarray) -> None:  # fmt: skip
    """:func:`measure` for every env of a batch: row i of each array is env i's, ``upcoming`` (N, 3) the next
    steps' commands, ``addresses`` shared (``statuses`` (N,) written)."""
    for i in range(qpos.shape[0]):
        statuses[i] = measure(qpos[i], qvel[i], sensordata[i], sensed_qpos[i], sensed_qvel[i], sensed_sensordata[i],
                              rows[i], joints[i], upcoming[i, 0], upcoming[i, 1],
                              upcoming[i, 2], params[i], reward_params[i], addresses, state[i], failed[i],
                              stabilizer_params[i], stabilizer[i], obs[i], out[i])  # fmt: skip
