<mujoco model="residual_gait_scene">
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
