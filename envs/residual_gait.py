"""``ResidualGait-v0`` and ``-v1``: a MuJoCo biped driven by the paper's analytic planner plus a learned residual."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from residual_gait.envs import layout, names, sensing, step_kernels, terrain
from residual_gait.envs import stabilizer as stab
from residual_gait.envs.contact import ContactSensorLayout
from residual_gait.envs.latency import APPLY, Latency, schedule, step_split
from residual_gait.envs.mjcf import ActuatorGains, load_model, require_sole, set_sole
from residual_gait.envs.nominal import N_JOINT_VALUES, STEP, NominalTick, NominalTrajectory
from residual_gait.envs.observation import OBS_LAYOUT, OBS_SIZE, OBS_SLICES
from residual_gait.envs.plan_kernels import compiled_corrector
from residual_gait.envs.push import DEFAULT_DURATION as DEFAULT_PUSH_DURATION
from residual_gait.envs.push import NO_PUSH_TIME, Push, PushSchedule
from residual_gait.envs.random_walk import MAX_REDRAWS, WALKS, sample_walk
from residual_gait.envs.realism import REALISM_PARAMETERS, Realism, delay_steps, resolve_realism
from residual_gait.envs.rewards import REWARD_PARAMETERS, REWARD_TERMS, parameter_array, reward_parameters
from residual_gait.envs.stabilizer import N_STATE as N_STABILIZER_STATE
from residual_gait.envs.stabilizer import STABILIZERS, StabilizerGains, committed_gains, stabilizer_params
from residual_gait.envs.step_kernels import FALL_REASONS, INFO_VALUES, OUT, OUT_DOUBLE_SUPPORT, OUT_STEP
from residual_gait.envs.stepping import STEPPERS, Stepper, SteppingGains
from residual_gait.envs.stepping import committed_gains as committed_stepping_gains
from residual_gait.pattern.errors import InvalidParameterError, require_bool, require_range
from residual_gait.pattern.generator import STARTS, WalkingPatternGenerator
from residual_gait.pattern.joints import joint_targets
from residual_gait.pattern.models import MODEL_NAMES, make_model
from residual_gait.pattern.params import GaitParams, RobotParams, StepCommand
from residual_gait.pattern.plan_correction import CORRECTIONS, SOLVERS
from residual_gait.pattern.scenarios import SCENARIOS

__all__ = [
    "OBS_LAYOUT", "OBS_SIZE", "OBS_SLICES", "REWARD_PARAMETERS", "REWARD_TERMS", "TERMINATION_REASONS",
    "ResidualGaitEnv",
]  # fmt: skip

ACTION_MODES = ("joint", "task", "task+step")
DEFAULT_FRAME_SKIP = 10
"""Physics steps (1 ms) per control step by default: 100 Hz control; the ids' ``max_episode_steps`` count these."""


def require_frame_skip(frame_skip: int) -> None:
    """Raise ``ValueError`` naming ``frame_skip`` and its range unless it is an integer in [1, 100]."""
    if not isinstance(frame_skip, (int, np.integer)) or not 1 <= frame_skip <= 100:
        raise InvalidParameterError(f"frame_skip={frame_skip!r} is out of range; valid range is integers [1, 100]")


SERVO_FEEDFORWARD = {False: "none", "none": "none", True: "legs", "legs": "legs", "stance_hip": "stance_hip"}
"""``servo_feedforward`` keyword -> its mode."""
ENV_STARTS = (*STARTS, "random")
"""``start``: the planner's starts, or either drawn per episode."""
STEP_OBSERVATIONS = 4
"""Entries appended to the observation in ``action_mode="task+step"``: the running step's landing shift [m] and
touchdown shift [s] against its plan at the step's start, the time left to its touchdown [s] (0 in double
support), and the walk's drift from its commanded schedule [m] (``residual_gait.envs.stepping.CommandedSchedule``).
They are read at the next control step's row, like the rest of the observation (on a new step's first tick, its
drift; the reward's is the tick's own)."""
TERMINATION_REASONS = (*FALL_REASONS, "non_finite_state", "mujoco_warning", "contact_overflow")
STABILIZER_SCALARS = (("stabilizer_zmp_command", stab.ZMP_COMMAND), ("height_correction", stab.HEIGHT))
STABILIZER_PAIRS = (("foot_cop", stab.COP), ("foot_cop_desired", stab.COP_DESIRED), ("foot_force", stab.FORCE),
                    ("foot_force_desired", stab.FORCE_DESIRED), ("ankle_correction", stab.ANKLE_PITCH))  # fmt: skip
"""``info`` keys of the stabilizer's state (with the stabilizer on): one value, or (right, left)."""
TOUCHDOWN_SCALARS, TOUCHDOWN_PAIRS = (("ground_body", stab.GROUND_BODY),), (("ground_estimate", stab.GROUND),)
"""``info`` keys of the touchdown adaptation's state (with it on), laid out as :data:`STABILIZER_SCALARS`."""
"""``info["termination_reason"]``: the compiled fall checks' reasons, then the physics' failures."""

TORSO_HEIGHT_RANGE = (0.40, 0.85)
"""Hip height outside this range [m] ends the episode as a fall."""
TORSO_PITCH_LIMIT = 0.6
"""|torso pitch| above this [rad] ends the episode as a fall."""
CONTACT_FORCE_MIN = 1.0
"""A sole with less normal force [N] counts as not in contact."""
ZMP_ERROR_MEMORY = 0.9
"""Per-step decay of the recent-ZMP-error average in the observation."""
REACH_CHECK_DT = 0.01
"""Time grid of the reach check before a walk is simulated [s] (the default control period)."""
ZMP_DESIRED_RGBA = np.array([0.1, 0.8, 0.2, 1.0], dtype=np.float32)
ZMP_MEASURED_RGBA = np.array([0.9, 0.1, 0.1, 1.0], dtype=np.float32)
ZMP_MARKER_Y = -0.2
"""The ZMP balls sit on the floor 20 cm in front of the robot's plane, on the camera's side [m]."""
ZMP_MARKER_RADIUS = 0.03
"""Radius of the ZMP balls [m]."""
PUSH_RGBA = np.array([1.0, 0.85, 0.0, 1.0], dtype=np.float32)
PUSH_ARROW_M_PER_N = 0.002
"""Push arrow length per newton of push force [m/N] (at most 0.6 m)."""


def termination_reason(fall_code: float, failure: str) -> str:
    """``info["termination_reason"]``: the physics' failure if it diverged, else the compiled fall check's reason."""
    return failure if failure != "none" else TERMINATION_REASONS[int(fall_code)]


def gated_task_action(action: np.ndarray, gain: float) -> np.ndarray:
    """The six task (or joint) actions of ``action`` that the servo command takes: ``action[:6]`` itself at ``gain``
    1, else a copy clipped to [-1, 1] and scaled by ``gain`` (``task_residual_gate``)."""
    if gain == 1.0:
        return action[:6]
    return gain * np.clip(action[:6], -1.0, 1.0)


def check_action_status(status: int) -> None:
    """Raise for an action the servo command refused (``residual_gait.envs.step_kernels.command_servos``)."""
    if status == step_kernels.NON_FINITE_ACTION:
        raise InvalidParameterError("action contains NaN or inf; valid values are finite, in [-1, 1]")


def env_keywords() -> set[str]:
    """Every keyword argument :class:`ResidualGaitEnv` takes: its signature's, the reward's and the realism
    ones."""
    import inspect

    named = set(inspect.signature(ResidualGaitEnv.__init__).parameters) - {"self", "kwargs"}
    return named | set(REWARD_PARAMETERS) | set(REALISM_PARAMETERS)


class ResidualGaitEnv(gym.Env):
    """A planar 82 kg biped walking on the paper's analytic gait, with a residual on its joint targets.

    The walking-pattern generator of ``pattern`` runs inside the env. It replans
    at the start of every step (receding horizon over three steps) and gives the
    nominal joint targets ``q_nom(t)``. Each control step sets the joint
    servos' targets to ``q_nom + residual`` (the targets then move with the
    plan's velocity until the next control step, with a velocity
    feed-forward). ``action = 0`` gives a zero residual: exactly the nominal
    baseline, through the same code path.

    ## Action Space
    ``Box(-1, 1, (6,), float32)`` (``(8,)`` in ``"task+step"`` mode). An action of another shape, or a
    non-finite one, raises ``ValueError``. Three modes (``action_mode``):

    * ``"joint"``: residuals for right hip, knee, ankle, left hip, knee,
      ankle: ``residual = residual_scale * action`` [rad].
    * ``"task"``: offsets of the planned hip (x, z), right ankle (x, z) and
      left ankle (x, z), each ``task_residual_scale * action`` [m], mapped to
      joints by the planner's IK with the feet kept flat:
      ``residual = IK(offset plan) - q_nom``. A leg whose offset target is
      out of reach keeps its nominal target (``info["ik_clamped"]``).
    * ``"task+step"``: the six task-space offsets, then a residual on the running step's landing point,
      ``step_residual_scale * action[6]`` [m], and on its touchdown time, ``timing_residual_scale * action[7]`` [s],
      on top of the capture-point stepper's request (``stepping="capture_point"``) or of the step's plan at its
      start. In single support, while the step can still change, a request 1 cm or half a control tick away from the
      current plan re-plans the step (``WalkingPatternGenerator.adjust_step``, clipped to its limits; the stepper's
      ``info`` keys report it); a zero residual without the stepper is exactly ``"task"`` mode. The step residual is
      read on every ``step_decision_period``-th control step of a single support, from its first, and held between
      (each re-plan costs about as much as 100 physics steps); a new step starts from zero. With
      ``step_residual_gate = g > 0`` the step residual acts only on ticks where the stepper's measured DCM is more
      than ``g`` from the step's plan as it was at the step's start (less the stepper's bias estimate, with its gain
      ``dcm_bias_time``); on the others it is 0 (in force and in the
      ``step`` reward term): the step then follows the stepper's request alone, and while the stepper is quiet too
      it keeps its plan, with any shift that an open tick gave it (with ``timing_residual_gated=False`` the gate
      shuts the landing residual only: the touchdown residual acts on every tick, and a shut tick with a quiet
      stepper re-plans the step to its plan at its start with that residual alone, undoing earlier shifts). A held
      request that the
      legs could not reach (only part of it was taken, ``info["step_rejected"]``) is tried again on the next ticks.
      With ``task_residual_gate = g > 0`` (``"task"`` or ``"task+step"``, with the stepper) the six task-space
      offsets are gated the other way round: the clipped action is scaled by 1 while the measured DCM is within ``g``
      of the plan, 0 beyond ``2 g`` and linearly between, before the low-pass (``info["task_residual_gain"]``). The
      DCM is the stepper's, against the step's plan at its start in single support and the plan in force otherwise,
      so that a push leaves the recovery to the stepper and the stabilizer.
      The observation then has :data:`STEP_OBSERVATIONS` more entries (55-58: landing shift [m], touchdown shift
      [s], time to touchdown [s], the walk's drift from its command [m], see the ``schedule`` reward).

    With ``action_filter = f > 0`` the residual follows a first-order
    low-pass of the actions, ``applied = f * applied_prev + (1 - f) * action``,
    which keeps a policy's step-to-step jitter off the servos.

    ## Observation Space
    ``Box(-inf, inf, (55,), float32)``. Positions are world x relative to the
    stance ankle where noted; "stance" is the rear foot in double support (the front one after a step back).

    | index | name | unit | meaning |
    |---|---|---|---|
    | 0 | phase_cos | - | cos(2 pi phase), phase = fraction of the current step |
    | 1 | phase_sin | - | sin(2 pi phase) |
    | 2 | double_support | - | 1 in double support, 0 in single support |
    | 3 | stance_is_left | - | 1 if the stance foot is the left one |
    | 4-9 | joint_pos | rad | joint angles, right hip, knee, ankle, left hip, knee, ankle |
    | 10-15 | joint_vel | rad/s | joint velocities |
    | 16-21 | nominal_pos | rad | planner's joint targets q_nom |
    | 22-27 | nominal_vel | rad/s | planner's joint velocities |
    | 28 | torso_pitch | rad | torso pitch, positive leaning forward |
    | 29 | torso_pitch_rate | rad/s | torso pitch rate |
    | 30 | torso_height | m | hip height above the floor |
    | 31 | base_vel_x | m/s | hip forward velocity |
    | 32 | base_vel_z | m/s | hip vertical velocity |
    | 33 | body_x_error | m | hip x minus planned hip x |
    | 34 | body_vel_error | m/s | hip x velocity minus planned |
    | 35-40 | joint_error | rad | joint angles minus q_nom |
    | 41 | zmp_measured | m | measured ZMP relative to the stance ankle (0 without contact) |
    | 42 | zmp_desired | m | desired ZMP relative to the stance ankle |
    | 43 | zmp_error_recent | m | exponential average (decay 0.9 per step) of the ZMP error |
    | 44-45 | foot_contact | - | 1 if the right / left sole carries more than 1 N |
    | 46-48 | next_step | m, s, s | upcoming step command: length, T_ss, T_ds |
    | 49-54 | previous_action | - | the previous applied action (the previous action when action_filter = 0) |

    ## Rewards
    ``reward = zmp + tracking + pitch + action + smoothness + alive + step + schedule + dcm`` with

    * ``zmp = zmp_weight * exp(-(e_zmp / zmp_sigma)^2)``, e_zmp the measured
      minus desired ZMP [m] (0 when no foot touches the floor);
    * ``tracking = tracking_weight * exp(-(|q - q_nom|^2 / tracking_joint_sigma^2
      + (x - x_nom)^2 / tracking_body_sigma^2))``;
    * ``pitch = pitch_weight * exp(-(pitch / pitch_sigma)^2)``;
    * ``action = -action_weight * mean(a^2)``, in [-action_weight, 0];
    * ``smoothness = -smoothness_weight * mean((a - a_prev)^2) / 4``, in
      [-smoothness_weight, 0];
    * ``alive = alive_weight``;
    * ``step = -step_weight * (s_landing^2 + s_timing^2) / 2``, in [-step_weight, 0]: the step residual in force
      (``task+step`` mode, in action units: held from its last reading while the running step can still change,
      else 0). ``step_weight`` is 0 by default, and in v0, v1 and v2.
    * ``schedule = schedule_weight * exp(-(d / schedule_sigma)^2)``, d the walk's drift from its commanded
      schedule [m] (a stepping env's: the running step's landing shift from the command, less its touchdown's delay
      at the commanded speed, accumulated over the walk's changed steps; ``info["schedule_drift"]``; without
      stepping the drift is 0 and the term a constant ``schedule_weight``). A changed step moves every later step
      with it, so this term is what asks a stepping policy to walk at the commanded speed: the ``zmp`` and
      ``tracking`` terms score against the changed plan. ``schedule_weight`` is 0 by default and in v0 and v1, 0.5
      in v2.
    * ``dcm = dcm_weight * exp(-(e_dcm / dcm_sigma)^2)``, e_dcm the whole-body CoM's DCM ``c + c_dot / omega``
      minus the plan's in force [m] (``info["dcm_error"]``, from the true state; the plan's CoM is the reference the
      stabilizer and the stepper track: the multibody CoM with the corrected plan, the planner model's without;
      the term is 0 where the plan has no CoM reference, that is without a stabilizer or a stepper). It asks a
      residual to keep the DCM on the plan's. The stepper's DCM bias estimate (``dcm_bias_time``) does not enter it.
      ``dcm_weight`` is 0 by default and in every id; a weight above 0 without a stabilizer or stepper is a
      ``ValueError``.

    Every term is bounded and ``alive_weight > action_weight +
    smoothness_weight + step_weight`` is enforced, so a surviving step always earns more than
    ending the episode: falling never pays. Each term is in ``info`` as
    ``reward_<name>``; they add up to the reward exactly. The terms and their
    keywords are defined in ``residual_gait.envs.rewards`` (``REWARD_TERMS``,
    ``REWARD_PARAMETERS``); an unknown keyword raises ``ValueError`` naming the
    valid ones.

    ## Starting State
    ``start="walking"`` (default, as in the paper): the robot is mid-walk at
    the start of a single support, in the planner's pose and velocity for the
    walk already under way. ``start="rest"``: standing still, feet together, in
    the planner's standing pose (the corrected plan's hip stands behind the
    ankles, with the whole-body CoM above them) for ``rest_duration`` seconds,
    then walking from rest.
    ``start="random"``: either, with equal odds, drawn per episode (first of
    the episode's draws). Uniform noise of half-width ``reset_noise_scale`` is added to joint angles
    [rad] and joint velocities [rad/s].

    ## Episode End
    Termination (``info["termination_reason"]``): ``torso_height`` (hip height
    outside [0.40, 0.85] m), ``torso_pitch`` (|pitch| > 0.6 rad),
    ``body_contact`` (a body other than a foot touches the floor),
    ``non_finite_state`` or ``mujoco_warning`` (the physics diverged; MuJoCo
    would otherwise reset silently; ``info["mujoco_warning"]`` names it), ``contact_overflow`` (a sole has more floor
    contacts than its sensor reports, so the ZMP cannot be measured; seen once in 4M training steps on unknown ground;
    that step's reward terms are 0).
    Truncation: the scenario's walk is complete (``info["walk_complete"]``), or
    the ``TimeLimit`` of ``max_episode_steps=1500`` (15 s) ends it. The limit counts control steps: with another
    ``frame_skip``, pass ``max_episode_steps`` to ``gym.make`` (``resgait evaluate`` and ``envelope --frame-skip``
    scale it to keep 15 s).

    ## Info
    * ``zmp_measured``: centre of pressure of the foot-floor contact normal
      forces (as ``mujoco.mj_contactForce`` gives them), world x [m]; NaN in flight.
    * ``zmp_desired``: the planned ZMP mapped onto the actual feet (offset from
      the support ankle in single support, the same fraction between the
      actual ankles in double support) [m]; ``zmp_error``: their difference.
    * ``support_phase`` (``"single"`` / ``"double"``), ``support_progress``
      (fraction of the current support phase elapsed), ``support_min`` /
      ``support_max`` (x extent of the loaded contact points: the support
      polygon [m]), ``phase``, ``step_index``, ``time`` [s].
    * ``base_velocity`` and ``commanded_speed`` [m/s] (the step's speed as commanded: a step change does not move
      it).
    * ``reward_<name>`` for every reward term.
    * ``termination_reason``; ``mujoco_warning`` (the warning's name) when the
      physics diverged; ``walk_complete``; ``ik_clamped`` (task mode: a leg's
      offset target was out of reach).
    * ``push_impulse``: signed impulse [N s] of the push acting during this step, 0 if none; ``push_time``: its
      onset [s], -1 if none.
    * ``zmp_sensed``: the ZMP that the controllers see [m]: ``zmp_measured`` without realism, else the sensed sole
      forces' centre of pressure, delayed (see Realism).
    * ``dcm_error``: the whole-body CoM's DCM minus the plan's in force [m], from the true state (the ``dcm``
      reward's e_dcm); only with a stabilizer or stepper (without them the plan has no CoM reference).
    * With ``zmp_tick_mean=True``: ``zmp_tick_mean``, the centre of pressure of the control step's contact
      impulse (the sole forces of its ``frame_skip`` physics steps, summed) [m], NaN at a reset or without contact,
      and ``zmp_tick_mean_error``, it less the desired ZMP at the step's mean physics time. ``zmp_measured`` is
      the last physics step's sample; the feet's contacts change within a control step (they rock between heel
      and toe), so the two differ (``docs/physics.md``). Only the single env has it: the physics then steps one
      physics step at a time.

    ## Arguments
    | argument | default | meaning |
    |---|---|---|
    | model | "proposed" | CoM model of the planner: "one_mass", "three_mass", "proposed" |
    | scenario | "random" | a random walk ("random", "random-v2", ...: ``envs/random_walk.py``), a scenario, or steps |
    | plan_correction | "none" | "none", or "multibody": each replan corrected by its multibody ZMP (see below) |
    | correction_solver | "fixed_point" | the multibody correction's solver: "fixed_point" or "newton" (see below) |
    | stabilizer | "none" | "none", or "kajita": the ZMP stabilizer of ``residual_gait.envs.stabilizer`` (see below) |
    | stabilizer_gains | None | overrides of the committed gains by name (``envs/stabilizer.py``, ``StabilizerGains``) |
    | stepping | "none" | "none", or "capture_point": the stepper of ``residual_gait.envs.stepping`` (see below) |
    | stepping_gains | None | overrides of the stepper's committed gains by name (``SteppingGains``) |
    | servo_feedforward | False | True ("legs"): the servos get the legs' inverse dynamics; "stance_hip" (see below) |
    | touchdown_adaptation | False | True: each foot's target follows the ground its touchdowns find (see below) |
    | start | "walking" | "walking", "rest" or "random" (either, per episode) |
    | rest_duration | 0.5 | standing time before a rest start [s] |
    | action_mode | "joint" | "joint", "task" or "task+step" (see Action Space) |
    | residual_scale | 0.1 | joint residual per unit action [rad], in (0, 0.5] |
    | task_residual_scale | 0.03 | task-space offset per unit action [m], in (0, 0.1] |
    | step_residual_scale | 0.25 | ``task+step``: landing residual per unit action [m], in (0, 0.5] |
    | timing_residual_scale | 0.2 | ``task+step``: touchdown residual per unit action [s], in (0, 0.3] |
    | step_decision_period | 1 | ``task+step``: control steps between readings of the step residual, integers [1, 100] |
    | step_residual_gate | 0.0 | ``task+step``, stepper: DCM deviation [m] that opens the step residual, in [0, 0.5] |
    | task_residual_gate | 0.0 | task modes, stepper: DCM deviation [m] where the task residual fades, in [0, 0.5] |
    | timing_residual_gated | True | False: the step gate shuts the landing residual only, the timing one always acts |
    | action_filter | 0.0 | low-pass factor in [0, 0.95]: applied = f * applied_prev + (1 - f) * action |
    | frame_skip | 10 | physics steps (1 ms) per control step: 100 Hz control |
    | zmp_tick_mean | False | True: also measure each control step's mean centre of pressure (see Info) |
    | sole | "rigid" | "rigid", or "compliant": soles that give about 2 mm under the standing robot (see below) |
    | zmp_weight, zmp_sigma | 1.0, 0.05 | ZMP term weight and kernel width [m] |
    | tracking_weight, tracking_joint_sigma, tracking_body_sigma | 0.5, 0.15, 0.05 | tracking term [rad], [m] |
    | pitch_weight, pitch_sigma | 0.3, 0.1 | torso pitch term [rad] |
    | action_weight, smoothness_weight | 0.05, 0.05 | action penalties |
    | step_weight | 0.0 | ``task+step``: weight of the step residual's cost (see Rewards) |
    | schedule_weight, schedule_sigma | 0.0, 0.1 | stepping: the walk's drift from its command [m] (see Rewards) |
    | dcm_weight, dcm_sigma | 0.0, 0.02 | stabilizer or stepper: the DCM's deviation from the plan [m] (see Rewards) |
    | alive_weight | 0.5 | per-step survival reward |
    | reset_noise_scale | 0.005 | initial joint noise [rad], [rad/s] |
    | domain_randomization | False | per reset: masses x U(0.9, 1.1), friction x U(0.7, 1.3), gains x U(0.8, 1.2) |
    | push_impulse | (0, 0) | size range of random pushes [N s], 0 <= low <= high <= 500 (see Pushes) |
    | push_probability | 0.0 | chance per control step that a random push starts, in [0, 1] |
    | push_duration | 0.1 | push duration [s], in (0, 1], rounded to whole control steps |
    | realism | None | a preset of sensor noise, latency and unknown ground: "none" or "default" (see Realism) |
    | realism_randomization | False | draw every realism magnitude per episode in [0, its setting] |
    | realism_probability | 1.0 | under ``realism_randomization``: the chance, in [0, 1], that an episode is perturbed |
    | joint_position_noise, ... | 0 | the realism keywords of ``residual_gait.envs.realism`` (see Realism) |
    | render_mode | None | "human" or "rgb_array" |
    | width, height | 640, 480 | rgb_array image size [px] |

    Steps are ``StepCommand`` objects or (length [m], T_ss [s], T_ds [s]) tuples. A walk whose plan the legs
    cannot follow (too long a step for its timing) raises ``ValueError`` naming the step, before any simulation.

    ## Pushes
    A push is a horizontal force on the torso's centre of mass (``xfrc_applied``), constant for
    ``push_duration`` and sized so that it delivers the impulse; positive is forward. Random pushes start with
    ``push_probability`` per control step while none acts, forward or backward with equal odds, sized uniformly in
    ``push_impulse``; ``reset(options={"pushes": [(time [s], impulse [N s]), ...]})`` schedules pushes for one
    episode (``residual_gait.envs.push``). The push is not in the observation (a robot does not see it coming); it is in
    ``info``. With no push the rollout is bitwise that of an env without the push keywords.

    ## Realism
    The keywords of ``residual_gait.envs.realism.REALISM_PARAMETERS``, each 0 (off) by default, with units:
    Gaussian noise on joint angles [rad] and rates [rad/s], torso pitch [rad] and rate [rad/s], the CoM and hip
    position [m] and velocity [m/s]; the soles' force/torque sensors' noise [N], [N m], per-episode bias [N], [N m]
    and low-pass [Hz]; ``observation_delay`` and ``action_delay`` [s], in whole physics steps; ``ground_step`` [m],
    ``ground_slope`` [deg] and ``ground_bumps`` [m], the ground the planner does not know. The observation and the
    stabilizer read the sensed state; the reward, the fall checks and ``info["zmp_measured"]`` the true one.
    ``realism="default"`` sets a documented middle setting of all of them (keywords given with it override it).
    ``realism_randomization=True`` draws every magnitude per episode, uniformly in [0, its setting]; with
    ``realism_probability`` p < 1, an episode is perturbed so with odds p and clean (every magnitude 0, flat ground,
    no force filter: the clean env) otherwise, so that a policy trained under realism meets clean walks as they are.
    With everything 0 the env is bitwise the clean one. ``episode_realism`` and ``ground`` are this episode's.

    ## Model-based comparators
    ``plan_correction="multibody"`` plans every step with the reduced model's
    error removed by the plan's own multibody ZMP (``residual_gait.pattern.plan_correction``).
    ``correction_solver="newton"`` solves that correction by Newton passes instead of the fixed-point ones: the
    fixed point stalls on short single supports (a kinematic error of 6.4 cm RMS on steady 0.3 m steps at T_ss
    0.3 s, 0.17 cm with Newton; ``docs/comparators.md``). It costs more per replan (``resgait bench``) and has no
    effect without the correction.
    ``stabilizer="kajita"`` runs a ZMP stabilizer on the measured contact
    forces between the plan and the servos (``residual_gait.envs.stabilizer``): the residual
    acts on top of the stabilized targets. Its gains default to the committed
    ones tuned for the chosen ``plan_correction``
    (``envs/assets/stabilizer_kajita.yaml``). With the stabilizer on, ``info``
    also has ``stabilizer_zmp_command`` [m], and per foot (right, left)
    ``foot_cop`` / ``foot_cop_desired`` [m], ``foot_force`` /
    ``foot_force_desired`` [N], ``ankle_correction`` [rad], and
    ``height_correction`` [m].

    ``stepping="capture_point"`` changes the running step's landing point and touchdown time in mid-swing from
    the measured whole-body DCM (``residual_gait.envs.stepping``), through the planner's
    ``adjust_step`` (``residual_gait.pattern.generator``): the pushed step lands longer and sooner, or shorter and
    later. Its gains default to the committed ones for the chosen ``plan_correction`` (``envs/assets/stepping.yaml``).
    ``info`` then also has ``step_adjusted`` (the plan changed at this control step), ``step_clipped`` (the request
    was clipped to the planner's limits), ``step_rejected`` (the planner refused it as out of the legs' reach),
    ``landing_shift`` [m] and ``touchdown_shift`` [s] of the running step against its plan at the step's
    start, ``schedule_drift`` [m] and ``task_residual_gain`` (the share of the task residual in force,
    ``task_residual_gate``; 1 without it). The observation, built before the stepper acts, shows a change from
    the next control step on.

    ``servo_feedforward=True`` feeds the servos what the plan needs, in two parts (``residual_gait.envs.nominal``):

    * each leg's targets get ``tau / kp``: the hip, knee and ankle torques that move its thigh, shank and foot along
      the plan against gravity and their inertia, as if the leg hung free from the moving hip
      (``residual_gait.pattern.leg_dynamics``; nominal links and gains, not the randomised ones). The servos otherwise
      make those torques from a tracking error, so the swing foot lags its plan and lands late. Ground contact is not
      in it: the body's weight on a stance leg is left to the servos, as without it;
    * the targets' rate over a control step (``ctrl``) is the step's difference of the nominal targets over 10 ms, so
      that a target reaches the next tick's instead of moving along this tick's ``qd`` (on a plan that curves within
      the step, ``qd`` held for 10 ms falls behind by about ``qdd dt^2 / 2``).

    Each part alone removes part of a free leg's lag; both remove most of it (``tests/test_leg_dynamics.py``). It acts
    on any plan, controller and action mode; the residual and the stabilizer's corrections act as without it.

    ``servo_feedforward="stance_hip"`` is True and one more torque: in single support the stance hip gets the one that
    holds the torso on its plan against the swing leg (the swing hip's torque reversed, plus the torso's own need:
    ``residual_gait.pattern.leg_dynamics.torso_hip_torque``) instead of its own leg's. Double support keeps each leg's
    own torques: how the hips share the torso's hold there depends on the contact forces. Measured on 0.6 m steps at
    T_ss 0.7 s (docs/comparators.md): without it the torso is pitched back by 10-14 mrad at touchdown, which lifts
    the landing foot by about 5 mm; with it about half as much, and the foot lands on time, though the torso leans
    back more in single support.

    ``sole="compliant"`` softens the soles' contact with the floor and the terrain (MuJoCo's ``solimp`` of
    ``residual_gait.envs.mjcf.SOLES``): standing, they give about 2 mm instead of under 0.5 mm. On the rigid sole the
    centre of pressure rocks between heel and toe within a control step, which is about half or more of every good
    controller's sampled ZMP error (``zmp_tick_mean``); the compliant sole damps much of it (``docs/physics.md``).
    The plan, the spaces, rewards and termination do not change.

    ``touchdown_adaptation=True`` lets the flat plan meet ground it does not know (``residual_gait.envs.stabilizer``,
    item 6): at each touchdown it reads the foot's ground height from the sensed joints and torso pitch (where the
    sole touches, under its centre of pressure, relative to the stance sole), early (a load in the second half of
    the swing) or late (a landing foot without load in double support searches down at 0.2 m/s, at most 5 cm);
    each foot's target gets its ground height, the swing foot aims at its stance foot's, and the hip follows the
    loaded feet. ``info`` then has ``ground_estimate`` (right, left) [m] and ``ground_body`` [m]. It acts with or
    without the stabilizer, on any plan and action mode; the observation keeps the flat plan's nominal joints.

    ## Version History
    * v0: initial release. Later additions keep v0's behaviour at their defaults: the ``plan_correction``,
      ``stabilizer`` and ``stabilizer_gains`` keywords, the model's whole-body CoM sensors (no change to the
      dynamics), the ``push_*`` keywords, steps up to 1 m where the legs reach them, the legs' colours, the
      realism keywords (``info["zmp_sensed"]``), contact sensors of 32 contacts per sole, the ``stepping``
      keywords, ``action_mode="task+step"`` and its ``step_*`` keywords, the ``schedule`` reward term (weight 0
      by default), ``servo_feedforward`` and ``touchdown_adaptation`` (False in every id), ``correction_solver``
      ("fixed_point" in every id), ``sole`` ("rigid" in every id).
      ``info["commanded_speed"]`` is the step's commanded speed (it used to follow a changed step's).
      A rest start begins in the plan's standing pose, not the ``home`` keyframe: the same pose on the plain plan up
      to the keyframe's 6-decimal rounding, and on the corrected plan the hip behind the ankles. No id moved for
      it: the ids' defaults start walking, and every shipped result starts walking. Fixed on 2026-12-17: under
      ``domain_randomization`` the whole-body CoM sensors read the randomised bodies' mass moment over the nominal
      total mass (MuJoCo's compiled subtree masses were not recomputed after the draw), that is the true CoM x and
      velocity times M'/M, in [0.9, 1.1]: an error that grows with the distance walked (5 cm after 1 m at 5 %),
      which the stabilizer, the stepper and the policies read. No id moved: no id randomises by default, and no
      shipped policy trained with it; results measured with it before the fix say so where they are quoted.
    * v1: the same class registered with the defaults of the shipped v1 residual (``residual_gait.envs.V1_DEFAULTS``):
      the multibody-corrected plan (``plan_correction="multibody"``) with the ZMP stabilizer (``stabilizer="kajita"``),
      task-space residuals of 3 cm with a 0.7 low-pass, and a 6 cm ZMP kernel with weight 2 (alive 1, smoothness
      0.2, tracking 0.3 with a 0.1 m body kernel). The table above lists the class's (v0) defaults.
    * v2: v1's defaults plus the step residual on the capture-point stepper (``action_mode="task+step"``,
      ``stepping="capture_point"``, ``step_decision_period=10``) and the ``schedule`` term with weight 0.5
      (``residual_gait.envs.V2_DEFAULTS``). The stepper's gains are pinned to those the shipped v2 was trained on
      (``stepping_gains=residual_gait.envs.V2_STEPPING_GAINS``; before 2026-12-17 they were the committed gains,
      the same values), so re-tuning the ``stepping`` comparator leaves v2 as it is. Steps behind the stance ankle
      (the stepper's ``max_backward_step``) are off in v2, as in its training.
    * v3: v2's defaults on the re-tuned stepper (``residual_gait.envs.V3_DEFAULTS``): its gains are pinned to
      ``residual_gait.envs.V3_STEPPING_GAINS``, the committed gains of 2026-12-17, with steps up to 0.3 m behind the
      stance ankle. Spaces, rewards and termination are v2's.
    * v4: v3's defaults with the step residual gated by the DCM (``residual_gait.envs.V4_DEFAULTS``,
      ``step_residual_gate=0.04``). Spaces, rewards and termination are v3's; only when the step residual acts
      differs. The ``step_residual_gate`` keyword is new (0, no gate, by default and in v0-v3).
    * v5: v4's defaults on the stepper with its DCM bias estimate (``residual_gait.envs.V5_DEFAULTS``,
      ``V5_STEPPING_GAINS``: ``dcm_bias_time=1`` s, ``residual_gait.envs.stepping``). Spaces, rewards and
      termination are v4's; the stepper's law and the gate read the DCM deviation less its moving average. The gain
      ``dcm_bias_time`` is new (0, no estimate, by default and in v0-v4).
    * 2026-12-24, every id unchanged: the keyword ``task_residual_gate`` and the stepper gain
      ``backward_offset_share`` are new (0 and 1, off, by default and in v0-v5); the stepping ``info`` has
      ``task_residual_gain``. The reward term ``dcm`` (weight 0 by default and in every id, so every reward is as
      it was) and ``info["dcm_error"]`` are new. The keyword ``timing_residual_gated`` is new (True, as before, by
      default and in every id).
    * v6: v4's defaults with the task residual gated by the DCM too (``residual_gait.envs.V6_DEFAULTS``,
      ``task_residual_gate=0.03``), on the stepper with the backward landing weight and the refused-step retry
      (``V6_STEPPING_GAINS``: ``backward_offset_share`` 0.25, ``refused_replan_fraction`` 0.25). Spaces, rewards
      and termination are v4's.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 100}

    def __init__(
        self,
        model: str = "proposed",
        scenario: str | Sequence[StepCommand | Sequence[float]] = "random",
        plan_correction: str = "none",
        correction_solver: str = "fixed_point",
        stabilizer: str = "none",
        stabilizer_gains: dict[str, float] | None = None,
        stepping: str = "none",
        stepping_gains: dict[str, float] | None = None,
        servo_feedforward: bool | str = False,
        touchdown_adaptation: bool = False,
        start: str = "walking",
        rest_duration: float = 0.5,
        action_mode: str = "joint",
        residual_scale: float = 0.1,
        task_residual_scale: float = 0.03,
        step_residual_scale: float = 0.25,
        timing_residual_scale: float = 0.2,
        step_decision_period: int = 1,
        step_residual_gate: float = 0.0,
        task_residual_gate: float = 0.0,
        timing_residual_gated: bool = True,
        action_filter: float = 0.0,
        frame_skip: int = DEFAULT_FRAME_SKIP,
        zmp_tick_mean: bool = False,
        sole: str = "rigid",
        reset_noise_scale: float = 5e-3,
        domain_randomization: bool = False,
        push_impulse: Sequence[float] = (0.0, 0.0),
        push_probability: float = 0.0,
        push_duration: float = DEFAULT_PUSH_DURATION,
        realism: str | None = None,
        realism_randomization: bool = False,
        realism_probability: float = 1.0,
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
        **kwargs: float,
    ) -> None:
        if model not in MODEL_NAMES:
            raise InvalidParameterError(f"model={model!r} is unknown; valid models are {', '.join(MODEL_NAMES)}")
        require_sole(sole)
        if start not in ENV_STARTS:
            raise InvalidParameterError(f"start={start!r} is unknown; valid starts are {', '.join(ENV_STARTS)}")
        if plan_correction not in CORRECTIONS:
            raise InvalidParameterError(
                f"plan_correction={plan_correction!r} is unknown; valid values are {', '.join(CORRECTIONS)}"
            )
        if correction_solver not in SOLVERS:
            raise InvalidParameterError(
                f"correction_solver={correction_solver!r} is unknown; valid values are {', '.join(SOLVERS)}"
            )
        if stabilizer not in STABILIZERS:
            valid = ", ".join(STABILIZERS)
            raise InvalidParameterError(f"stabilizer={stabilizer!r} is unknown; valid values are {valid}")
        gains_used = None
        if stabilizer == "none" and stabilizer_gains:
            raise InvalidParameterError("stabilizer_gains is given but stabilizer='none'; set stabilizer='kajita'")
        if stabilizer == "kajita":
            gains_used = StabilizerGains.from_mapping(stabilizer_gains, committed_gains(plan_correction))
        if stepping not in STEPPERS:
            valid = ", ".join(STEPPERS)
            raise InvalidParameterError(f"stepping={stepping!r} is unknown; valid values are {valid}")
        if stepping == "none" and stepping_gains:
            raise InvalidParameterError("stepping_gains is given but stepping='none'; set stepping='capture_point', or "
                                        "stepping_gains=None as well (ResidualGait-v2 and -v3 pin their gains)")
        stepping_used = None
        if stepping == "capture_point":
            stepping_used = SteppingGains.from_mapping(stepping_gains, committed_stepping_gains(plan_correction))
        feedforward_mode = SERVO_FEEDFORWARD.get(servo_feedforward) if isinstance(
            servo_feedforward, (bool, np.bool_, str)) else None  # fmt: skip
        if feedforward_mode is None:
            raise InvalidParameterError(f"servo_feedforward={servo_feedforward!r} is invalid; valid values are False "
                                        "(or 'none'), True (or 'legs') and 'stance_hip'")  # fmt: skip
        require_bool("touchdown_adaptation", touchdown_adaptation)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InvalidParameterError(f"render_mode={render_mode!r} is unknown; valid modes are human, rgb_array")
        require_frame_skip(frame_skip)
        require_bool("zmp_tick_mean", zmp_tick_mean)
        if action_mode not in ACTION_MODES:
            raise InvalidParameterError(
                f"action_mode={action_mode!r} is unknown; valid modes are {', '.join(ACTION_MODES)}"
            )
        require_range("residual_scale", residual_scale, 0.0, 0.5, low_open=True)
        require_range("task_residual_scale", task_residual_scale, 0.0, 0.1, low_open=True)
        require_range("step_residual_scale", step_residual_scale, 0.0, 0.5, low_open=True)
        require_range("timing_residual_scale", timing_residual_scale, 0.0, 0.3, low_open=True)
        if not isinstance(step_decision_period, (int, np.integer)) or not 1 <= step_decision_period <= 100:
            raise InvalidParameterError(
                f"step_decision_period={step_decision_period!r} is out of range; valid range is integers [1, 100]"
            )
        require_range("step_residual_gate", step_residual_gate, 0.0, 0.5)
        if step_residual_gate and (action_mode != "task+step" or stepping != "capture_point"):
            raise InvalidParameterError(
                f"step_residual_gate={step_residual_gate!r} needs action_mode='task+step' and "
                f"stepping='capture_point' (got {action_mode!r}, {stepping!r}): it gates on the stepper's DCM"
            )
        require_bool("timing_residual_gated", timing_residual_gated)
        if not timing_residual_gated and not step_residual_gate:
            raise InvalidParameterError(
                "timing_residual_gated=False needs step_residual_gate > 0 (got 0): without the gate the timing "
                "residual acts on every tick anyway"
            )
        require_range("task_residual_gate", task_residual_gate, 0.0, 0.5)
        if task_residual_gate and (action_mode == "joint" or stepping != "capture_point"):
            raise InvalidParameterError(
                f"task_residual_gate={task_residual_gate!r} needs action_mode 'task' or 'task+step' and "
                f"stepping='capture_point' (got {action_mode!r}, {stepping!r}): it gates on the stepper's DCM"
            )
        require_range("action_filter", action_filter, 0.0, 0.95)
        require_range("rest_duration", rest_duration, 0.0, 10.0)
        require_range("reset_noise_scale", reset_noise_scale, 0.0, 0.1)
        unknown = sorted(set(kwargs) - set(REWARD_PARAMETERS) - set(REALISM_PARAMETERS))
        if unknown:
            raise InvalidParameterError(
                f"unknown keyword argument(s) {', '.join(unknown)}; the reward's are {', '.join(REWARD_PARAMETERS)}, "
                f"the realism ones {', '.join(REALISM_PARAMETERS)}"
            )
        self.reward_parameters = reward_parameters({k: v for k, v in kwargs.items() if k not in REALISM_PARAMETERS})
        self.realism = resolve_realism(realism, {k: v for k, v in kwargs.items() if k in REALISM_PARAMETERS})
        """The perturbations' setting (``residual_gait.envs.realism``); :attr:`episode_realism` is this episode's."""
        self.realism_randomization = bool(realism_randomization)
        require_range("realism_probability", realism_probability, 0.0, 1.0)
        if realism_probability != 1.0 and not (self.realism_randomization and self.realism.active):
            raise InvalidParameterError(
                f"realism_probability={realism_probability!r} needs realism_randomization=True and some realism to "
                "draw (realism='default' or a realism keyword)"
            )
        self.realism_probability = float(realism_probability)
        """Under :attr:`realism_randomization`, the chance that an episode is perturbed at all; else it is clean."""
        self.episode_realism = self.realism
        require_range("width", width, 16, 4096)
        require_range("height", height, 16, 4096)

        self.robot = RobotParams()
        self.gait = GaitParams()
        self.planner_model = model
        self.plan_correction = plan_correction
        self.correction_solver = correction_solver
        self._corrector = None
        if plan_correction == "multibody":
            self._corrector = compiled_corrector(self.robot, self.gait, solver=correction_solver)
        self.stabilizer = stabilizer
        self.stabilizer_gains = gains_used
        self.stepping = stepping
        self.stepping_gains = stepping_used
        # The stabilizer's and the stepper's reference CoM is the one the plan is consistent with
        # (residual_gait.envs.nominal.NominalTrajectory).
        uses_reference = stabilizer != "none" or stepping != "none"
        self._com_reference = "none" if not uses_reference else "multibody" if self._corrector else "model"
        if self.reward_parameters["dcm_weight"] and not uses_reference:
            raise InvalidParameterError(f"dcm_weight={self.reward_parameters['dcm_weight']!r} needs the plan's CoM "
                                        "reference: a stabilizer or a stepper (stabilizer='kajita' or "
                                        "stepping='capture_point'); valid without them is 0")  # fmt: skip
        self.start = start
        self.episode_start = "rest" if start == "rest" else "walking"
        """This episode's start: ``start``, or (``start="random"``) the one drawn."""
        self._rest_duration = float(rest_duration)
        self.action_mode = action_mode
        self.residual_scale = float(residual_scale)
        self.task_residual_scale = float(task_residual_scale)
        self.step_residual_scale = float(step_residual_scale)
        self.timing_residual_scale = float(timing_residual_scale)
        self.step_decision_period = int(step_decision_period)
        self.step_residual_gate = float(step_residual_gate)
        self.task_residual_gate = float(task_residual_gate)
        self.timing_residual_gated = bool(timing_residual_gated)
        self._steps_by_action = action_mode == "task+step"
        self.action_filter = float(action_filter)
        self.frame_skip = int(frame_skip)
        self.zmp_tick_mean = bool(zmp_tick_mean)
        """Also measure the centre of pressure of each control step's contact impulse (``info["zmp_tick_mean"]``)."""
        self._contact_impulse = np.zeros(2)  # this control step's sum of sole normal forces [N] and their moment
        self._zmp_desired_before = math.nan  # the previous tick's desired ZMP [m]
        self.reset_noise_scale = float(reset_noise_scale)
        self.domain_randomization = bool(domain_randomization)
        self.render_mode = render_mode
        self.width, self.height = int(width), int(height)

        self.scenario_name, self._fixed_steps = self._parse_scenario(scenario)
        if self._fixed_steps is not None:
            self._check_reachable(self._fixed_steps)

        self.model = load_model(self.robot, terrain=self.realism.ground)
        self.sole = sole
        """The soles' contact: "rigid" (MuJoCo's default impedance, every id's) or "compliant" (``envs.mjcf.SOLES``)."""
        set_sole(self.model, sole)
        self.data = mujoco.MjData(self.model)
        self.control_dt = self.model.opt.timestep * self.frame_skip
        self.ground = terrain.Ground()
        """This episode's ground (``residual_gait.envs.terrain``; flat without the ground keywords)."""
        self._pushes = PushSchedule(self.control_dt, push_duration, push_impulse, push_probability)
        self._push: Push | None = None  # the push acting in the current control step (its force is on the torso)
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.control_dt))}
        self._ids()
        self._nominal_physics = {
            "body_mass": self.model.body_mass.copy(),
            "body_inertia": self.model.body_inertia.copy(),
            "geom_friction": self.model.geom_friction.copy(),
            "actuator_gainprm": self.model.actuator_gainprm.copy(),
            "actuator_biasprm": self.model.actuator_biasprm.copy(),
        }
        gains = ActuatorGains()
        self._feedforward = np.array([gains.kv[i] / gains.kp[i] for i in range(3)] * 2)
        self._feedforward.setflags(write=False)  # typed as the kernels' slice of params: one compiled variant
        self.servo_feedforward = feedforward_mode
        """The servo feed-forward: "none", "legs" or "stance_hip" (the keyword's True is "legs")."""
        self._leg_compliance = gains.compliance() if feedforward_mode != "none" else None
        self.touchdown_adaptation = bool(touchdown_adaptation)
        planner_model = make_model(model, self.robot)
        self._params = self._kernel_params(planner_model.time_constant if uses_reference else 0.0)
        self._info_values = INFO_VALUES if uses_reference else tuple(n for n in INFO_VALUES if n != "dcm_error")
        """The ``out`` entries that ``info`` reports: without the plan's CoM reference no ``dcm_error``."""
        self._reward_params = parameter_array(self.reward_parameters)
        self._stabilizer_params = stabilizer_params(
            gains_used, planner_model.time_constant, self.control_dt, self.robot.ankle_to_heel,
            self.robot.ankle_to_toe, self.touchdown_adaptation, self.robot.ankle_height,
        )  # fmt: skip
        self._stepper = None if stepping_used is None and not self._steps_by_action else Stepper(
            stepping_used, planner_model, self.control_dt, self.robot.ankle_to_heel, self.robot.ankle_to_toe,
            self.step_decision_period, self.step_residual_gate, self.task_residual_gate, self.timing_residual_gated)
        self._bind_data_views()
        # What the controllers read (residual_gait.envs.sensing) and the delay lines (residual_gait.envs.latency), per
        # episode; with every perturbation off the controllers read the true arrays.
        m = self.model
        self._sensed_qpos, self._sensed_qvel = np.zeros(m.nq), np.zeros(m.nv)
        self._sensed_sensordata = np.zeros(m.nsensordata)
        self._sensing_params = sensing.sensing_params(self.realism, self.control_dt)
        self._sensing_state = np.zeros(sensing.N_STATE)
        self._draws = np.zeros(sensing.N_DRAWS)
        self._latency: Latency | None = None
        self._split_points: list = []  # the latency's split points of a control step (latency.schedule)
        self._step_tick = 0  # the control tick of the last physics step
        # This episode's sensing, decided once per episode (_start_realism): a sensed copy at all, from the delay
        # line, through the sensor model, with fresh normal draws.
        self._sense_copy = self._sense_delayed = self._sense_model = self._sense_draws = False

        self._action_size = 8 if self._steps_by_action else 6
        obs_size = OBS_SIZE + (STEP_OBSERVATIONS if self._steps_by_action else 0)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self._action_size,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(obs_size,), dtype=np.float32)

        # Buffers of the compiled step (envs.step_kernels): carried state, this step's results and observation.
        self._state = np.zeros(step_kernels.N_STATE)
        self._stabilizer_state = np.zeros(N_STABILIZER_STATE)
        self._joints = np.zeros(N_JOINT_VALUES)  # nominal q, qd and servo targets of the current tick
        self._out = np.zeros(step_kernels.N_OUT)
        self._obs = np.zeros(obs_size, dtype=np.float32)
        self._values: list[float] = []  # self._out as floats, for info
        self._contact_overflow = False  # the last measurement found more floor contacts than a sole sensor reports
        self._row = np.zeros(0)  # the nominal row of the current tick
        self._generator: WalkingPatternGenerator | None = None
        self._nominal: NominalTrajectory | None = None
        self._tick = 0
        self._renderer: Any = None
        self._scene_option: Any = None
        self._viewer: Any = None

    # ---------------------------------------------------------------- set-up
    def _parse_scenario(self, scenario: Any) -> tuple[str, list[StepCommand] | None]:
        if isinstance(scenario, str):
            if scenario in WALKS:
                return scenario, None
            if scenario in SCENARIOS:
                return scenario, list(SCENARIOS[scenario].steps)
            valid = ", ".join([*WALKS, *SCENARIOS])
            raise InvalidParameterError(
                f"scenario={scenario!r} is unknown; valid scenarios are {valid} or a list of steps"
            )
        try:
            steps = [s if isinstance(s, StepCommand) else StepCommand(*map(float, s)) for s in scenario]
        except (TypeError, ValueError) as err:
            raise InvalidParameterError(f"scenario: invalid step list ({err})") from err
        if not steps:
            raise InvalidParameterError("scenario: the step list is empty; give at least one step")
        return "custom", steps

    def _check_reachable(self, steps: list[StepCommand]) -> None:
        """Run the planner over the whole walk and IK every control tick, before any simulation.

        Raises:
            InvalidParameterError: the first step whose plan the legs cannot follow, by index and command.
        """
        try:
            self._follow(self._make_generator(steps))
        except ValueError as err:
            k = self._first_unreachable_step(steps)
            c = steps[k]
            raise InvalidParameterError(
                f"scenario: step {k} (length {c.length:g} m, T_ss {c.single_support:g} s, T_ds {c.double_support:g} "
                f"s, {c.speed:.2f} m/s) is not reachable by the legs ({err})"
            ) from err

    def _follow(self, generator: WalkingPatternGenerator) -> None:
        """Plan the whole walk and IK it every REACH_CHECK_DT; raises ValueError where the legs cannot follow."""
        joint_targets(generator.sample(np.arange(0.0, generator.end_time, REACH_CHECK_DT)), self.robot)

    def _first_unreachable_step(self, steps: list[StepCommand]) -> int:
        """The step to blame: the first whose command is unreachable on its own (as a steady walk), else the first
        whose planning or IK fails in this walk (a transition; 0 if the walk's start already fails)."""
        alone: dict[StepCommand, int | None] = {}
        for k, command in enumerate(steps):
            if command not in alone:
                alone[command] = self._failing_step([command] * 4)
            if alone[command] is not None:
                return k
        return self._failing_step(steps) or 0

    def _failing_step(self, steps: list[StepCommand]) -> int | None:
        """Index of the first step of ``steps`` whose planning or IK fails, or None."""
        try:
            generator = self._make_generator(steps)
        except ValueError:
            return 0
        for k in range(len(steps)):
            times = np.arange(generator.step_start(k), generator.step_start(k + 1), REACH_CHECK_DT)
            try:
                joint_targets(generator.sample(times), self.robot)
            except ValueError:
                return k
        return None

    def _make_generator(self, steps: list[StepCommand]) -> WalkingPatternGenerator:
        initial = SCENARIOS[self.scenario_name].initial_step_length if self.scenario_name in SCENARIOS else None
        return WalkingPatternGenerator(
            self.robot, self.planner_model, steps, gait=self.gait, start=self.episode_start,
            initial_step_length=initial, rest_duration=self._rest_duration if self.episode_start == "rest" else 0.0,
            plan_correction=self._corrector or "none",
            max_backward_step=0.0 if self.stepping_gains is None else self.stepping_gains.max_backward_step,
        )  # fmt: skip

    def _walk_generator(self) -> WalkingPatternGenerator:
        """The planner of this episode's walk: the fixed one, or a random walk (redrawn while out of reach)."""
        if self._fixed_steps is not None:
            return self._make_generator(list(self._fixed_steps))
        walk = WALKS[self.scenario_name]
        for _ in range(MAX_REDRAWS if walk.check_reach else 1):
            steps = sample_walk(self.np_random, walk)
            if not walk.check_reach:
                return self._make_generator(steps)
            try:  # the legs cannot follow the plan (a correction can find that already for the first step)
                generator = self._make_generator(steps)
                self._follow(generator)
            except ValueError:
                continue
            return generator
        raise RuntimeError(f"scenario={self.scenario_name!r}: {MAX_REDRAWS} random walks in a row were out of reach")

    def _ids(self) -> None:
        m = self.model
        # Hinges and slides only: qpos and qvel share addresses, and the six leg joints are contiguous.
        assert m.nq == m.nv
        joints = [int(m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)]) for j in names.JOINTS]
        assert joints == list(range(joints[0], joints[0] + 6))
        self._qpos_joints = self._qvel_joints = slice(joints[0], joints[0] + 6)
        root = [int(m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)]) for j in names.ROOT_JOINTS]
        self._root_x, self._root_z, self._root_pitch = root
        self._torso = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, names.TORSO)
        # Actual ankle x from the framepos sensors (sensordata is filled by every mj_step and mj_forward).
        sensor = [int(m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, n)]) for n in
                  (*names.ANKLE_SENSORS, names.COM_POSITION_SENSOR, names.COM_VELOCITY_SENSOR)]  # fmt: skip
        contact = ContactSensorLayout(m)
        values = dict(zip(("root_x", "root_z", "root_pitch"), root), joint0=joints[0], soles=contact.soles,
                      robot_floor=contact.robot_floor, **dict(zip(("right_ankle_x", "left_ankle_x", "com_x", "com_xd"),
                                                                  sensor)))  # fmt: skip
        addresses = np.array([values[name] for name in layout.ADDRESSES.names], dtype=np.int64)
        addresses.setflags(write=False)
        self._addresses = addresses

    def _kernel_params(self, omega: float) -> np.ndarray:
        """The env's constants in the layout of ``residual_gait.envs.step_kernels``; ``omega`` [1/s] the planner
        model's, for the DCM error (0: the plan has no CoM reference)."""
        task = self.action_mode != "joint"
        values = {
            "action_filter": self.action_filter, "task_mode": float(task),
            "residual_scale": self.task_residual_scale if task else self.residual_scale,
            "thigh": self.robot.thigh_length, "shank": self.robot.shank_length,
            "height_min": TORSO_HEIGHT_RANGE[0], "height_max": TORSO_HEIGHT_RANGE[1], "pitch_limit": TORSO_PITCH_LIMIT,
            "contact_force_min": CONTACT_FORCE_MIN, "zmp_error_memory": ZMP_ERROR_MEMORY,
            "feedforward": self._feedforward, "omega": omega,
        }  # fmt: skip
        params = np.zeros(step_kernels.PARAMS.size)
        for name, block in step_kernels.PARAMS.slices.items():
            params[block] = values[name]
        params.setflags(write=False)
        return params

    def _bind_data_views(self) -> None:
        """Keep numpy views of the MjData arrays read or written every step (they share MuJoCo's memory)."""
        d = self.data
        self._bind_views(d.qpos, d.qvel, d.act, d.ctrl, d.xfrc_applied, d.sensordata)
        self._warning_counts = d.warning.number

    def _bind_views(self, qpos: np.ndarray, qvel: np.ndarray, act: np.ndarray, ctrl: np.ndarray,
                    xfrc_applied: np.ndarray, sensordata: np.ndarray) -> None:  # fmt: skip
        """Step on these arrays: this env's MjData's, or a row of a batch of simulations
        (``residual_gait.envs.vector``)."""
        self._qpos, self._qvel, self._act, self._ctrl = qpos, qvel, act, ctrl
        self._xfrc_applied, self._sensordata = xfrc_applied, sensordata

    # ----------------------------------------------------------------- reset
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        """Start a new walk. ``options={"pushes": [(time [s], impulse [N s]), ...]}`` schedules pushes
        (``residual_gait.envs.push``).

        Raises:
            ValueError: an unknown option, or a scheduled push out of range.
        """
        options = options or {}
        unknown = set(options) - {"pushes"}
        if unknown:
            raise InvalidParameterError(f"options: {sorted(unknown)} unknown; the valid option is 'pushes'")
        self._pushes.reset(options.get("pushes", ()))
        self._push = None  # mj_resetData clears xfrc_applied
        super().reset(seed=seed)
        if self.start == "random":
            self.episode_start = STARTS[int(self.np_random.integers(2))]
        self._generator = self._walk_generator()
        self._nominal = NominalTrajectory(
            self._generator, self.robot, self.control_dt, self._feedforward, com_reference=self._com_reference,
            leg_compliance=self._leg_compliance, stance_hip=self.servo_feedforward == "stance_hip",
        )
        self._tick = self._step_tick = 0
        self._randomize_physics()
        mujoco.mj_resetData(self.model, self.data)
        row = self._row = self._nominal.row(0)
        self._nominal.joints(row, self._joints)
        nominal = NominalTick.from_row(row, self._joints)
        # The nominal's first tick: for a rest start, standing where the plan stands (a corrected plan's hip is
        # behind the ankles, residual_gait.pattern.multibody_zmp.standing_hip_offset).
        self.data.qpos[self._root_x] = nominal.body_x
        self.data.qpos[self._root_z] = self.robot.hip_height
        self.data.qvel[self._root_x] = nominal.body_xd
        self.data.qpos[self._qpos_joints] = nominal.q
        self.data.qvel[self._qvel_joints] = nominal.qd
        noise = self.reset_noise_scale
        self.data.qpos[self._qpos_joints] += self.np_random.uniform(-noise, noise, 6)
        self.data.qvel[self._qvel_joints] += self.np_random.uniform(-noise, noise, 6)
        self._start_realism()  # after every draw of the clean env: the same walk and start as the clean env's
        self._state[:] = 0.0
        self._stabilizer_state[:] = 0.0
        if self._stepper is not None:
            self._stepper.reset(self._generator)
        step_kernels.command_servos(
            np.zeros(6), row, self._joints, self._params, self._state, self._stabilizer_state, self._act, self._ctrl
        )
        mujoco.mj_forward(self.model, self.data)
        if self._latency is not None:
            self._latency.reset(self._act, self._ctrl, self._qpos, self._qvel, self._sensordata)
        self._warnings = self._warning_counts.tolist()
        self._measure(failed=False)
        self._contact_impulse[:] = 0.0  # no physics step yet: the reset's tick mean is NaN
        self._zmp_desired_before = math.nan
        info = self._info("none", self.data.time)
        for term in REWARD_TERMS:
            info[f"reward_{term}"] = 0.0
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), info

    def _randomize_physics(self) -> None:
        for key, value in self._nominal_physics.items():
            getattr(self.model, key)[:] = value
        if not self.domain_randomization:
            return
        rng = self.np_random
        # The terrain's mocap bodies come last and keep their mass: the draws are the flat scene's.
        bodies = self.model.nbody - (len(terrain.BODIES) if self.realism.ground else 0)
        scale = rng.uniform(0.9, 1.1, bodies)
        self.model.body_mass[:bodies] *= scale
        self.model.body_inertia[:bodies] *= scale[:, None]
        self.model.geom_friction[:, 0] *= rng.uniform(0.7, 1.3)
        gain = rng.uniform(0.8, 1.2, self.model.nu)
        self.model.actuator_gainprm[:, 0] *= gain
        self.model.actuator_biasprm[:, 1:3] *= gain[:, None]
        # The constants MuJoCo derives from the masses at compile time, the subtree masses that the CoM sensors
        # divide by among them: without this they read the mass moment over the nominal mass, M' / M times the CoM.
        mujoco.mj_setConst(self.model, self.data)

    def _start_realism(self) -> None:
        """This episode's perturbations (``residual_gait.envs.realism``): drawn under ``realism_randomization``, the
        ground placed, the force sensors' biases drawn, the delay lines made. Draws nothing when all are off."""
        realism = self.realism
        if realism.active and self.realism_randomization:
            # The odds are drawn only below 1: a probability of 1 draws exactly as before it existed.
            clean = self.realism_probability < 1.0 and self.np_random.random() >= self.realism_probability
            realism = Realism() if clean else realism.drawn(self.np_random, self.model.opt.timestep)
            self._sensing_params = sensing.sensing_params(realism, self.control_dt)
        self.episode_realism = realism
        if self.realism.ground:
            assert self._generator is not None
            footholds = np.cumsum([0.0, *(c.length for c in self._generator.commands)])
            flat = not realism.ground
            self.ground = terrain.Ground() if flat else terrain.draw_ground(realism, self.np_random, footholds)
            terrain.place(self.model, self.data, self.ground)
        sensing.reset_state(self._sensing_state, realism, self.np_random)
        self._latency = None
        if realism.delayed:
            m, timestep = self.model, self.model.opt.timestep
            self._latency = Latency(delay_steps(realism.action_delay, timestep),
                                    delay_steps(realism.observation_delay, timestep), self.frame_skip,
                                    (m.nu, m.nq, m.nv, m.nsensordata))  # fmt: skip
        self._split_points = schedule([self._latency])
        self._sense_copy = realism.sensing
        self._sense_delayed = realism.observation_delay != 0.0
        self._sense_model = realism.sensor_noise or realism.force_sensor
        self._sense_draws = realism.sensor_noise or realism.force_noise != 0.0 or realism.torque_noise != 0.0

    # ------------------------------------------------------------------ step
    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Advance one control step (``frame_skip`` physics steps)."""
        status = self._command(action)
        self._physics()
        time = self.data.time
        reward, reason, warning, walk_complete = self._advance(time, self._physics_failure())
        info = self._step_info(status, reason, warning, walk_complete, time)
        if self.render_mode == "human":
            self.render()
        terminated = reason != "none"
        return self._obs.copy(), reward, terminated, walk_complete and not terminated, info

    def _command(self, action: np.ndarray) -> int:
        """Check ``action`` and write the servo targets and the push of this control step; the kernel's status."""
        if self._generator is None:
            raise RuntimeError("call reset() before step()")
        values = np.asarray(action, dtype=np.float64)
        if values.shape != (self._action_size,):
            raise InvalidParameterError(f"action has shape {values.shape}; valid shape is ({self._action_size},) with "
                                        "values in [-1, 1]")  # fmt: skip
        if not np.isfinite(values).all():
            check_action_status(step_kernels.NON_FINITE_ACTION)  # before the step residual touches the plan
        task = gated_task_action(values, self._step_plan(values))
        act, ctrl = self._command_targets()
        status = step_kernels.command_servos(
            task, self._row, self._joints, self._params, self._state, self._stabilizer_state, act, ctrl
        )
        check_action_status(status)
        self._apply_push()
        return status

    def _step_plan(self, action: np.ndarray) -> float:
        """The stepper's turn before this tick's servo command (``residual_gait.envs.stepping``): from the
        controllers' last reading of the whole-body CoM (and, in ``task+step`` mode, the action's step residual) it
        may change the running step, and the tick's nominal row and joints are then the new plan's. Returns the
        share of the task residual in force (``task_residual_gate``; 1 without it)."""
        if self._stepper is None:
            return 1.0
        assert self._generator is not None and self._nominal is not None
        sd, a = self._controller_sensordata, self._addresses
        residual = (0.0, 0.0)
        if self._steps_by_action:
            landing, timing = (min(1.0, max(-1.0, float(v))) for v in action[6:8])
            residual = (self.step_residual_scale * landing, self.timing_residual_scale * timing)
        changed = self._stepper.update(self._generator, self._tick, self._row, sd[a[layout.COM_X]],
                                       sd[a[layout.COM_XD]], residual)  # fmt: skip
        if self._steps_by_action:  # the step term of the reward prices the residual in force
            landing, timing = self._stepper.residual_in_force
            self._state[layout.STEP_RESIDUAL] = landing / self.step_residual_scale
            self._state[layout.STEP_RESIDUAL + 1] = timing / self.timing_residual_scale
        self._state[layout.SCHEDULE_DRIFT] = self._stepper.schedule_drift  # the schedule term's
        if changed:
            self._nominal.invalidate(self._tick)
            self._row = self._nominal.row(self._tick)
            self._nominal.joints(self._row, self._joints)
        return self._stepper.task_residual_gain

    def _command_targets(self) -> tuple[np.ndarray, np.ndarray]:
        """Where this tick's servo command goes: MuJoCo's ``act`` and ``ctrl``, or the delay line's rows when the
        command reaches the servos late (``action_delay``)."""
        if self._latency is not None and self._latency.action_steps:
            return self._latency.command(self._tick)
        return self._act, self._ctrl

    def _physics(self) -> None:
        """``frame_skip`` physics steps, split where a delayed command arrives or the state is recorded for a
        delayed observation (``residual_gait.envs.latency``)."""
        self._step_tick = self._tick
        self._contact_impulse[:] = 0.0
        if not self._split_points:
            self._physics_steps(self.frame_skip)
            return
        step_split(self.frame_skip, self._split_points, self._physics_steps,
                   lambda _, event: self._latency_event(event))  # fmt: skip

    def _physics_steps(self, n: int) -> None:
        """``n`` physics steps; with :attr:`zmp_tick_mean` one at a time, adding each one's sole contact forces to
        the control step's impulse."""
        if not self.zmp_tick_mean:
            mujoco.mj_step(self.model, self.data, n)
            return
        for _ in range(n):
            mujoco.mj_step(self.model, self.data, 1)
            step_kernels.add_contact_impulse(self._sensordata, self._addresses, self._contact_impulse)

    def _latency_event(self, event: int) -> None:
        """A delayed command reaches the servos (``APPLY``), or the state is recorded (``SNAPSHOT``)."""
        assert self._latency is not None
        if event == APPLY:
            self._latency.apply(self._step_tick, self._act, self._ctrl)
        else:
            self._latency.snapshot(self._step_tick, self._qpos, self._qvel, self._sensordata)

    def _sensed(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What the controllers read after this step: (qpos, qvel, sensordata), delayed and perturbed by this
        episode's sensor model (``residual_gait.envs.sensing``); the true arrays when nothing perturbs them."""
        if not self._sense_copy:
            return self._qpos, self._qvel, self._sensordata
        if self._sense_delayed:
            assert self._latency is not None
            source = self._latency.observed(self._step_tick)
        else:
            source = (self._qpos, self._qvel, self._sensordata)
        if not self._sense_model:
            return source
        if self._sense_draws:
            self._draws[:] = self.np_random.standard_normal(sensing.N_DRAWS)
        sensing.sense(*source, self._addresses, self._sensing_params, self._draws, self._sensing_state,
                      self._sensed_qpos, self._sensed_qvel, self._sensed_sensordata)  # fmt: skip
        return self._sensed_qpos, self._sensed_qvel, self._sensed_sensordata

    def _advance(self, time: float, failure: tuple[str, str]) -> tuple[float, str, str, bool]:
        """The step's results after the physics: the next tick, measurements (into the observation and ``_out``),
        reward and termination.

        Args:
            time: the simulation time after the step [s].
            failure: (termination reason, MuJoCo warning) if the physics diverged, else ("none", "").

        Returns:
            (reward, termination reason or "none", MuJoCo warning or "", the walk is complete).
        """
        assert self._generator is not None
        self._next_row()
        failed, warning = failure
        out = self._measure(failed=failed != "none")
        if self._contact_overflow and failed == "none":
            failed = "contact_overflow"
        return out[step_kernels.REWARD], termination_reason(out[step_kernels.FALL], failed), warning, \
            self._walk_complete(time)

    def _walk_complete(self, time: float) -> bool:
        """The walk's last step has ended at simulation time ``time`` [s]."""
        assert self._generator is not None
        return time >= self._generator.end_time - 1e-9

    def _step_info(self, status: int, reason: str, warning: str, walk_complete: bool, time: float) -> dict[str, Any]:
        """The ``info`` of a step: :meth:`_info` and what only a step has (``walk_complete``, ``ik_clamped``, the
        warning of diverged physics)."""
        info = self._info(reason, time)
        info["walk_complete"] = walk_complete
        info["ik_clamped"] = status == step_kernels.IK_CLAMPED
        if warning:
            info["mujoco_warning"] = warning
        return info

    def _apply_push(self) -> None:
        """Set the torso's external force for this control step (``residual_gait.envs.push``); untouched when
        none acts."""
        previous, push = self._push, self._pushes.at(self._tick, self.np_random)
        if push is not previous:
            self._xfrc_applied[self._torso, 0] = push.force if push is not None else 0.0
            self._push = push

    def _measure(self, failed: bool) -> list[float]:
        """Nominal joints, contact, ZMP, reward terms and observation of the current MuJoCo state at the current row.

        Fills ``self._joints``, ``self._obs`` and ``self._out`` (``residual_gait.envs.step_kernels.measure``)
        and returns ``self._out`` as floats.
        """
        length, single, double = self._upcoming()
        sensed = self._sensed()
        self._controller_sensordata = sensed[2]
        status = step_kernels.measure(
            self._qpos, self._qvel, self._sensordata, *sensed, self._row, self._joints, length, single, double,
            self._params, self._reward_params, self._addresses, self._state, failed, self._stabilizer_params,
            self._stabilizer_state, self._obs, self._out,
        )  # fmt: skip
        self._check_measurement(status)
        self._contact_overflow = status == step_kernels.TOO_MANY_CONTACTS
        if self._steps_by_action:
            self._step_observation()
        self._values = self._out.tolist()
        return self._values

    def _step_observation(self) -> None:
        """The ``task+step`` entries of the observation (:data:`STEP_OBSERVATIONS`) at the current row."""
        assert self._generator is not None and self._stepper is not None
        self._obs[OBS_SIZE:] = self._stepper.observation(self._generator, self._tick, self._row)

    def _upcoming(self) -> tuple[float, float, float]:
        """The next walking step's command at the current row: length [m], T_ss [s], T_ds [s] (the observation's)."""
        assert self._generator is not None
        upcoming = self._generator.command(max(int(self._row[STEP]), 0) + 1)
        return float(upcoming.length), float(upcoming.single_support), float(upcoming.double_support)

    def _check_measurement(self, status: int) -> None:
        """Raise for a failed measurement (``status`` of ``residual_gait.envs.step_kernels.measure``; a sole with more
        than ``MAX_CONTACTS`` floor contacts ends the episode instead, ``contact_overflow``)."""
        if status == step_kernels.NOMINAL_UNREACHABLE:
            self._nominal.joints(self._row, self._joints)  # raises UnreachableError with the details

    def _next_row(self) -> None:
        """Move to the next control tick's nominal row."""
        assert self._nominal is not None
        self._tick += 1
        self._row = self._nominal.row(self._tick)

    # -------------------------------------------------------------- physics
    def _physics_failure(self) -> tuple[str, str]:
        """A new MuJoCo warning, MuJoCo's sign of diverged physics.

        MuJoCo checks every step for NaN, infinite or huge positions,
        velocities and accelerations; on finding one it raises a warning and
        resets the state silently, so the warning counters are the reliable
        signal. Bad positions or velocities give ``non_finite_state``, other
        warnings (bad qacc, full contact buffer, ...) ``mujoco_warning``.
        """
        counts = self._warning_counts.tolist()
        if counts == self._warnings:
            return "none", ""
        first = mujoco.mjtWarning(next(i for i, (now, old) in enumerate(zip(counts, self._warnings)) if now > old))
        self._warnings = counts
        if first in (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL):
            return "non_finite_state", first.name
        return "mujoco_warning", first.name

    # ------------------------------------------------------------------ info
    def _info(self, reason: str, time: float) -> dict[str, Any]:
        """The info dict of the last :meth:`_measure` (see the class docstring)."""
        v = self._values
        info: dict[str, Any] = {
            "time": time,
            "step_index": int(v[OUT_STEP]),
            "support_phase": "double" if v[OUT_DOUBLE_SUPPORT] else "single",
            **{name: v[OUT[name]] for name in self._info_values},
            "termination_reason": reason,
            "push_impulse": self._push.impulse if self._push is not None else 0.0,
            "push_time": self._push.time if self._push is not None else NO_PUSH_TIME,
            **{f"reward_{term}": v[OUT[f"reward_{term}"]] for term in REWARD_TERMS},
        }
        if self._stepper is not None:
            info.update(self._stepper.info())
        if self.zmp_tick_mean:
            info.update(self._tick_mean_info(info["zmp_desired"]))
        keys = self._state_info_keys()
        if keys:
            st = self._stabilizer_state.tolist()
            for scalars, pairs in keys:
                info.update({key: st[index] for key, index in scalars})
                info.update({key: (st[index], st[index + 1]) for key, index in pairs})
        return info

    def _tick_mean_info(self, desired: float) -> dict[str, float]:
        """``zmp_tick_mean``, the centre of pressure of the last control step's contact impulse [m] (NaN at a reset
        or without contact), and ``zmp_tick_mean_error``: it less the desired ZMP at the step's mean physics time,
        interpolated between the previous tick's desired ZMP and this one's (a sole's sensors read each physics
        step's start, so the mean is ``(frame_skip - 1) / 2`` physics steps after the control step's start)."""
        force, moment = self._contact_impulse
        zmp = moment / force if force > 1e-6 else math.nan
        late = (self.frame_skip - 1) / (2 * self.frame_skip)
        before, self._zmp_desired_before = self._zmp_desired_before, desired
        return {"zmp_tick_mean": zmp, "zmp_tick_mean_error": zmp - ((1.0 - late) * before + late * desired)}

    def _state_info_keys(self) -> list[tuple[tuple, tuple]]:
        """(scalars, pairs) of the ``info`` keys read from the stabilizer's state: its own with it on, the touchdown
        adaptation's with that on."""
        keys = [(STABILIZER_SCALARS, STABILIZER_PAIRS)] if self.stabilizer != "none" else []
        return keys + ([(TOUCHDOWN_SCALARS, TOUCHDOWN_PAIRS)] if self.touchdown_adaptation else [])

    # ------------------------------------------------------------- rendering
    def render(self) -> np.ndarray | None:
        """``rgb_array``: an (height, width, 3) uint8 image from the tracking camera. ``human``: a viewer window.

        The right leg is blue and the left orange; green and red balls on the floor mark the desired and measured
        ZMP, and a yellow arrow at the torso shows a push while it acts."""
        if self.render_mode == "rgb_array":
            if self._renderer is None:
                self._renderer = mujoco.Renderer(self.model, self.height, self.width)
                self._scene_option = mujoco.MjvOption()
                self._scene_option.geomgroup[:4] = 1  # the collision geoms (group 3) are the robot's shape
            self._renderer.update_scene(self.data, camera=names.TRACKING_CAMERA, scene_option=self._scene_option)
            self._decorate(self._renderer.scene)
            return self._renderer.render().copy()
        if self.render_mode == "human":
            if self._viewer is None:
                from mujoco import viewer

                self._viewer = viewer.launch_passive(self.model, self.data)
            with self._viewer.lock():
                self._viewer.user_scn.ngeom = 0
                self._decorate(self._viewer.user_scn)
            self._viewer.sync()
        return None

    def _decorate(self, scene: mujoco.MjvScene) -> None:
        """Draw the desired (green) and measured (red) ZMP as balls on the floor, in front of the feet, and the
        push acting now as an arrow at the torso. Visual only: the geoms live in the scene, not the model."""
        v = self._values
        markers = [(v[step_kernels.ZMP_DESIRED], ZMP_DESIRED_RGBA), (v[step_kernels.ZMP_MEASURED],
                   ZMP_MEASURED_RGBA)] if v else []  # fmt: skip
        for x, rgba in markers:
            if np.isfinite(x) and scene.ngeom < scene.maxgeom:
                mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_SPHERE,
                                    np.full(3, ZMP_MARKER_RADIUS), np.array([x, ZMP_MARKER_Y, ZMP_MARKER_RADIUS]),
                                    np.eye(3).ravel(), rgba)  # fmt: skip
                scene.ngeom += 1
        if self._push is not None and scene.ngeom < scene.maxgeom:
            hip = self.data.xipos[self._torso]
            length = float(np.clip(self._push.force * PUSH_ARROW_M_PER_N, -0.6, 0.6))
            start = hip - np.array([length + np.sign(length) * 0.1, 0.0, 0.0])  # the arrow ends 10 cm off the hip
            geom = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(),
                                PUSH_RGBA)  # fmt: skip
            mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_ARROW, 0.025, start, start + [length, 0.0, 0.0])
            scene.ngeom += 1

    def close(self) -> None:
        """Release the renderer and viewer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_renderer"] = None  # GL contexts do not pickle; they are recreated on demand
        state["_scene_option"] = None
        state["_viewer"] = None
        for view in ("_qpos", "_qvel", "_act", "_ctrl", "_xfrc_applied", "_sensordata", "_warning_counts"):
            del state[view]  # views of self.data: rebound to the unpickled data
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._bind_data_views()
