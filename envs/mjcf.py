"""Generate the biped's MJCF from :class:`residual_gait.pattern.RobotParams`: one source of truth for the numbers.

Run ``python -m residual_gait.envs.mjcf`` to rewrite ``envs/assets/biped.xml`` (a test checks
that the committed file is what this module generates). ``scene.xml`` adds
the floor, light and sky and includes ``biped.xml``.

Physical choices for an 82 kg humanoid (documented in ``envs/assets/README.md``):

* timestep 1 ms with the implicit-fast integrator (at 2 ms the stiff servos
  chatter on the floor unless their damping is cut to a quarter);
* integrated-velocity servos (``intvelocity``): the control is the target
  joint velocity, MuJoCo integrates it into the position target (the
  actuator's activation) at every physics step, and the servo tracks that
  target: kp 20000 N m/rad on hips and knees and 10000 on ankles,
  kv 400 / 400 / 200 N m s/rad, torque limits 400 / 400 / 300 N m (stiff,
  harmonic-drive-like servos: softer ones let the stance leg sag enough for
  the swing foot to touch down early, and the robot then rocks on its feet);
* joint damping 2 N m s/rad and armature 0.05 kg m^2 (geared-motor scale);
* foot-floor friction 1.0, box feet foot_length x 0.10 m x 0.04 m sole plates.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from residual_gait.envs import names
from residual_gait.pattern.errors import InvalidParameterError
from residual_gait.pattern.kinematics import leg_ik
from residual_gait.pattern.params import RobotParams

ASSETS = Path(__file__).parent / "assets"
BIPED_XML = ASSETS / "biped.xml"
SCENE_XML = ASSETS / "scene.xml"


@dataclass(frozen=True)
class ActuatorGains:
    """Position-servo gains per joint kind: (hip, knee, ankle).

    Attributes:
        kp: stiffness [N m/rad].
        kv: damping on joint velocity [N m s/rad].
        torque_limit: force range [N m].
    """

    kp: tuple[float, float, float] = (20000.0, 20000.0, 10000.0)
    kv: tuple[float, float, float] = (400.0, 400.0, 200.0)
    torque_limit: tuple[float, float, float] = (400.0, 400.0, 300.0)

    def compliance(self) -> np.ndarray:
        """(6,) 1 / kp of the six joints, right leg then left [rad/(N m)]: a torque's servo target offset."""
        return 1.0 / np.array(self.kp * 2)


JOINT_RANGES = {"hip": (-1.6, 1.2), "knee": (0.0, 2.6), "ankle": (-1.2, 1.2)}
"""Joint limits [rad]. Hip pitch positive moves the thigh's lower end back."""

LEG_OFFSET_Y = 0.1
"""Lateral hip offset [m]; visual only, the model is planar."""

SOLE_THICKNESS = 0.04
SOLE_WIDTH = 0.10


def _inertial(pos: tuple[float, float, float], mass: float, pitch_inertia: float) -> str:
    # Planar model: only the pitch (y) inertia matters. The x and z inertias equal it, so they are plausible.
    i = max(pitch_inertia, 1e-6)
    m = max(mass, 1e-6)
    return (
        f'<inertial pos="{pos[0]:.6g} {pos[1]:.6g} {pos[2]:.6g}" mass="{m:.6g}" diaginertia="{i:.6g} {i:.6g} {i:.6g}"/>'
    )


LEG_COLOURS = {"right": "0.25 0.45 0.85 1", "left": "0.9 0.5 0.2 1"}
"""Limb colours per side (rgba): right blue, left orange, as Walker2d-v5 tells its legs apart. Visual only."""


def _leg(side: str, robot: RobotParams, y: float) -> str:
    l1, l2, h0 = robot.thigh_length, robot.shank_length, robot.ankle_height
    rgba = LEG_COLOURS[side]
    toe, heel = robot.ankle_to_toe, robot.ankle_to_heel
    sole_x = (toe - heel) / 2
    return f"""
      <body name="{side}_thigh" pos="0 {y:.4g} 0">
        <joint name="{side}_hip" class="hip"/>
        {_inertial((0.0, 0.0, -robot.thigh_com_fraction * l1), robot.thigh_mass, robot.thigh_inertia)}
        <geom name="{side}_thigh" class="limb" fromto="0 0 0 0 0 {-l1:.6g}" size="0.06" rgba="{rgba}"/>
        <body name="{side}_shank" pos="0 0 {-l1:.6g}">
          <joint name="{side}_knee" class="knee"/>
          {_inertial((0.0, 0.0, -robot.shank_com_fraction * l2), robot.shank_mass, robot.shank_inertia)}
          <geom name="{side}_shank" class="limb" fromto="0 0 0 0 0 {-l2:.6g}" size="0.045" rgba="{rgba}"/>
          <body name="{side}_foot" pos="0 0 {-l2:.6g}">
            <joint name="{side}_ankle" class="ankle"/>
            {_inertial((robot.foot_com_forward, 0.0, -h0 / 2), robot.foot_mass, robot.foot_inertia)}
            <site name="{side}_ankle" size="0.015"/>
            <geom name="{side}_ankle_link" class="visual" fromto="0 0 0 0 0 {-(h0 - SOLE_THICKNESS):.6g}" size="0.03"
              rgba="{rgba}"/>
            <geom name="{side}_sole" class="sole" pos="{sole_x:.6g} 0 {-(h0 - SOLE_THICKNESS / 2):.6g}"
              size="{robot.foot_length / 2:.6g} {SOLE_WIDTH / 2:.6g} {SOLE_THICKNESS / 2:.6g}"/>
          </body>
        </body>
      </body>"""


def biped_xml(robot: RobotParams | None = None, gains: ActuatorGains | None = None) -> str:
    """The robot's MJCF (no floor): planar root, three hinges per leg, box feet, position servos."""
    robot = robot or RobotParams()
    gains = gains or ActuatorGains()
    joint_defaults = "\n".join(
        f"""    <default class="{kind}">
      <joint range="{JOINT_RANGES[kind][0]} {JOINT_RANGES[kind][1]}"/>
      <intvelocity kp="{gains.kp[i]:g}" kv="{gains.kv[i]:g}"
        forcerange="{-gains.torque_limit[i]:g} {gains.torque_limit[i]:g}"
        actrange="{JOINT_RANGES[kind][0]} {JOINT_RANGES[kind][1]}"/>
    </default>"""
        for i, kind in enumerate(names.LEG_JOINTS)
    )
    legs = "".join(_leg(side, robot, y) for side, y in zip(names.SIDES, (-LEG_OFFSET_Y, LEG_OFFSET_Y)))
    actuators = "\n".join(
        f'    <intvelocity name="{joint}" joint="{joint}" class="{joint.split("_")[1]}"/>' for joint in names.JOINTS
    )
    hip_z = robot.hip_height
    return f"""<!-- Generated by `python -m residual_gait.envs.mjcf` from pattern.RobotParams; do not edit by hand. -->
<mujoco model="residual_gait_biped">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <joint type="hinge" axis="0 1 0" damping="2" armature="0.05"/>
    <geom contype="0" conaffinity="0" density="0" rgba="0.55 0.6 0.7 1"/>
{joint_defaults}
    <default class="visual">
      <geom type="capsule" group="2"/>
    </default>
    <default class="limb">
      <geom type="capsule" group="3" contype="1" conaffinity="0" rgba="0.55 0.6 0.7 1"/>
    </default>
    <default class="sole">
      <geom type="box" group="3" contype="1" conaffinity="0" friction="1.0 0.02 0.001" rgba="0.3 0.3 0.35 1"/>
    </default>
  </default>

  <worldbody>
    <body name="{names.TORSO}" pos="0 0 0">
      <camera name="{names.TRACKING_CAMERA}" mode="trackcom" pos="0 -2.6 0.1" xyaxes="1 0 0 0 0 1"/>
      <joint name="root_x" type="slide" axis="1 0 0" damping="0" armature="0" limited="false"/>
      <joint name="root_z" type="slide" axis="0 0 1" damping="0" armature="0" limited="false"/>
      <joint name="root_pitch" type="hinge" axis="0 1 0" damping="0" armature="0" limited="false"/>
      {_inertial((0.0, 0.0, robot.torso_com_above_hip), robot.body_mass, robot.torso_inertia)}
      <site name="hip" size="0.02"/>
      <geom name="torso" class="limb" fromto="0 0 0.05 0 0 0.5" size="0.12"/>
      <geom name="pelvis" class="limb" fromto="0 {-LEG_OFFSET_Y} 0 0 {LEG_OFFSET_Y} 0" size="0.06"/>{legs}
    </body>
  </worldbody>

  <actuator>
{actuators}
  </actuator>

  <sensor>
    <framepos name="torso_position" objtype="site" objname="hip"/>
    <framepos name="right_ankle_position" objtype="site" objname="right_ankle"/>
    <framepos name="left_ankle_position" objtype="site" objname="left_ankle"/>
    <subtreecom name="{names.COM_POSITION_SENSOR}" body="{names.TORSO}"/>
    <subtreelinvel name="{names.COM_VELOCITY_SENSOR}" body="{names.TORSO}"/>
  </sensor>

  <keyframe>
    <!-- Standing: hip at z_B = {hip_z} m straight above both ankles, feet flat. Written by envs.mjcf. -->
    <key name="{names.HOME_KEYFRAME}" qpos="{_home_qpos(robot)}" act="{_home_qpos(robot, joints_only=True)}"/>
  </keyframe>
</mujoco>
"""


def _home_qpos(robot: RobotParams, joints_only: bool = False) -> str:
    leg = leg_ik(np.array([0.0, robot.hip_height]), np.array([0.0, robot.ankle_height]), robot)
    joints = list(leg) * 2
    values = joints if joints_only else [0.0, robot.hip_height, 0.0, *joints]
    return " ".join(f"{v:.6f}" for v in values)


SCENE = """<mujoco model="residual_gait_scene">
  <include file="biped.xml"/>
  <statistic center="0 0 0.5" extent="1.6"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="90" elevation="-10" offwidth="1280" offheight="720"/>
  </visual>
  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
      markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.2"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" contype="0" conaffinity="1"
      friction="1.0 0.02 0.001"/>
  </worldbody>
  <sensor>
    <!-- Measured ZMP: each sole-floor contact force (contact frame, normal first) and position; a box on
         a plane makes at most 4 contacts, a box on a box's edge more. robot_floor counts all robot-floor
         contacts. -->
    <contact name="right_sole_floor" geom1="right_sole" geom2="floor" data="found force pos" num="32"/>
    <contact name="left_sole_floor" geom1="left_sole" geom2="floor" data="found force pos" num="32"/>
    <contact name="robot_floor" subtree1="torso" geom2="floor" data="found"/>
  </sensor>
</mujoco>
"""


def scene_xml(terrain: bool = False) -> str:
    """The scene; with ``terrain``, the ground of :mod:`residual_gait.envs.terrain` (its boxes, the floor plane as a
    safety net below) and contact sensors that read every geom outside the robot instead of the floor plane."""
    if not terrain:
        return SCENE
    from residual_gait.envs.terrain import SAFETY_FLOOR, bodies_xml

    scene = SCENE.replace('geom2="floor"', 'subtree2="world"')
    floor = '<geom name="floor" size="0 0 0.05"'
    scene = scene.replace(floor, floor.replace('size=', f'pos="0 0 {SAFETY_FLOOR:g}" size='))
    return scene.replace('friction="1.0 0.02 0.001"/>\n  </worldbody>',
                         'friction="1.0 0.02 0.001"/>\n' + bodies_xml() + "\n  </worldbody>")  # fmt: skip


SOLES: dict[str, tuple[float, float, float, float, float] | None] = {
    "rigid": None,
    "compliant": (0.5, 0.95, 0.005, 0.5, 2.0),
}
"""The env's ``sole`` keyword -> the soles' contact impedance, MuJoCo's ``solimp`` (dmin, dmax, width [m], midpoint,
power). None keeps MuJoCo's default, (0.9, 0.95, 0.001, 0.5, 2): "rigid", every id's. "compliant": the impedance
rises from 0.5 to 0.95 over the first 5 mm of penetration, so the standing robot's soles give about 2 mm instead
of under 0.5 mm (``tests/test_mjcf.py``), as a soft sole pad or a compliant ankle mount would (``docs/physics.md``)."""


def require_sole(sole: str) -> None:
    """Raise ``ValueError`` naming ``sole`` and the valid values unless it is a key of :data:`SOLES`."""
    if sole not in SOLES:
        raise InvalidParameterError(f"sole={sole!r} is unknown; valid values are {', '.join(map(repr, SOLES))}")


def set_sole(model: mujoco.MjModel, sole: str) -> None:
    """Give both soles the contact impedance of :data:`SOLES` ``[sole]``, with priority over the geoms they touch (the
    floor, the terrain's boxes), so that their contacts use it. "rigid" leaves the model as compiled.

    Raises:
        ValueError: an unknown ``sole``.
    """
    require_sole(sole)
    impedance = SOLES[sole]
    if impedance is None:
        return
    for name in names.FOOT_GEOMS:
        geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
        model.geom_solimp[geom] = impedance
        model.geom_priority[geom] = 1


def load_model(robot: RobotParams | None = None, gains: ActuatorGains | None = None,
               terrain: bool = False) -> mujoco.MjModel:  # fmt: skip
    """Compile the scene for these parameters (the robot file is passed to MuJoCo as an in-memory asset); see
    :func:`scene_xml` for ``terrain``."""
    return mujoco.MjModel.from_xml_string(scene_xml(terrain), assets={"biped.xml": biped_xml(robot, gains).encode()})


def write_assets() -> None:
    """Rewrite ``envs/assets/biped.xml`` and ``scene.xml`` from the default parameters."""
    BIPED_XML.write_text(biped_xml())
    SCENE_XML.write_text(SCENE)


if __name__ == "__main__":
    write_assets()
    print(f"wrote {BIPED_XML} and {SCENE_XML}")
