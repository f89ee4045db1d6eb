<!--
  arm2_markers: the body_scheme paper's 2-DOF robot for Fig. 7 (Sturm et al.:
  a 2-DOF arm with known ground truth): two position-controlled pitch joints
  moving the arm in the vertical plane that faces one fixed camera 2 m away,
  with an AprilTag marker on the base and on each link.

  Chain (body frames along +z of each link at zero angles):
    base    (fixed, 0.10 m)              marker_base  (tag36h11 id 0)
    link1   "joint1" pitch (y), +-1.6    marker_link1 (id 1)   0.45 m, 1.5 kg
    link2   "joint2" pitch (y), +-2.3    marker_link2 (id 2)   0.35 m, 1.0 kg (at its tip)
  Both joints are position servos (MuJoCo <position>, P gain 400 / 150 N m/rad
  with joint damping as the D term and torque limits): command = target
  angle in rad within the joint's range. As on manipulator6_markers they lag
  and sag a little under gravity.

  Markers: each "marker_<link>" site sits at the centre of a tag on a flat
  grey mount plate (85 x 85 x 4 mm) on the link's -y face, 0.5 mm off the
  plate; site z = the tag's outward normal (-y: towards the camera at every
  posture, the joints turn about y), site x along the link's +x. The tag36h11
  id and the edge of the black square (60 mm) are in the numerics
  "tag:marker_<link>"; the vision core adds the textures. "scene_camera" is
  fixed at (0, -2.0, 0.55), looking along +y at the arm (fovy 38 deg).

  Sensors: joint encoders (0.0005 rad noise, 0.001 rad steps), the three
  marker poses (3 mm, 1.5 deg noise: a stand-in for the camera; the vision
  core measures them for real from rendered images).

  Workspace (tests/cpp/sim/test_models.cpp, random targets held 0.5 s): the
  tip marker covers 1.34 x 0.00 x 0.90 m (it moves in the x-z plane only).
  Physics step 2 ms (Euler); default control period 50 ms; dead time 20 ms.
-->
<mujoco model="arm2_markers">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  <custom>
    <numeric name="myoctl_control_dt" data="0.05"/>
    <numeric name="myoctl_dead_time" data="0.02"/>
    <numeric name="myoctl_workspace" data="1.34 0.0 0.90"/>
    <text name="myoctl_workspace_marker" data="marker_link2"/>
    <numeric name="noise:joint_position" data="5e-4"/>
    <numeric name="quant:joint_position" data="1e-3"/>
    <numeric name="noise:marker_position" data="0.003"/>
    <numeric name="noise:marker_rotation" data="0.026"/>
    <numeric name="tag:marker_base" data="0 0.06"/>
    <numeric name="tag:marker_link1" data="1 0.06"/>
    <numeric name="tag:marker_link2" data="2 0.06"/>
  </custom>
  <default>
    <joint armature="0.05"/>
    <geom rgba="0.85 0.55 0.2 1" contype="0" conaffinity="0"/>
    <site size="0.01" rgba="0.1 0.6 0.1 1"/>
    <default class="plate">
      <geom type="box" size="0.0425 0.002 0.0425" rgba="0.5 0.5 0.5 1" mass="0"/>
    </default>
  </default>
  <!-- AprilTags: as in manipulator6_markers (thin textured boxes whose +z
       face lies on the "marker_<link>" site; regenerate the PNGs with
       models/textures/make_textures.py). -->
  <asset>
    <texture name="tag36h11_00000" type="2d" file="textures/tag36h11_00000.png"/>
    <material name="tag36h11_00000" texture="tag36h11_00000" specular="0" shininess="0" reflectance="0"/>
    <texture name="tag36h11_00001" type="2d" file="textures/tag36h11_00001.png"/>
    <material name="tag36h11_00001" texture="tag36h11_00001" specular="0" shininess="0" reflectance="0"/>
    <texture name="tag36h11_00002" type="2d" file="textures/tag36h11_00002.png"/>
    <material name="tag36h11_00002" texture="tag36h11_00002" specular="0" shininess="0" reflectance="0"/>
  </asset>
  <worldbody>
    <light pos="0.4 -1.5 2.0" dir="0 0.6 -0.8"/>
    <light pos="0.4 0 2.5" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.01" rgba="0.9 0.9 0.9 1"/>
    <camera name="scene_camera" pos="0 -2.0 0.55" fovy="38" xyaxes="1 0 0 0 0 1"/>
    <body name="base" pos="0 0 0">
      <geom name="base_geom" type="box" pos="0 0 0.05" size="0.12 0.12 0.05" rgba="0.3 0.3 0.32 1"/>
      <geom name="base_plate" class="plate" pos="0 -0.122 0.05"/>
      <site name="marker_base" pos="0 -0.1245 0.05" xyaxes="1 0 0 0 0 1"/>
      <geom name="tag_base" type="box" pos="0 -0.12425 0.05" xyaxes="1 0 0 0 0 1" size="0.0375 0.0375 0.00025" material="tag36h11_00000" rgba="1 1 1 1" mass="0"/>
      <body name="link1" pos="0 0 0.1">
        <joint name="joint1" type="hinge" axis="0 1 0" range="-1.6 1.6" damping="40"/>
        <geom name="link1_geom" type="capsule" fromto="0 0 0 0 0 0.45" size="0.045" mass="1.5"/>
        <geom name="link1_plate" class="plate" pos="0 -0.047 0.30"/>
        <site name="marker_link1" pos="0 -0.0495 0.30" xyaxes="1 0 0 0 0 1"/>
        <geom name="tag_link1" type="box" pos="0 -0.04925 0.30" xyaxes="1 0 0 0 0 1" size="0.0375 0.0375 0.00025" material="tag36h11_00001" rgba="1 1 1 1" mass="0"/>
        <body name="link2" pos="0 0 0.45">
          <joint name="joint2" type="hinge" axis="0 1 0" range="-2.3 2.3" damping="15"/>
          <geom name="link2_geom" type="capsule" fromto="0 0 0 0 0 0.35" size="0.04" mass="1.0"/>
          <geom name="link2_plate" class="plate" pos="0 -0.042 0.30"/>
          <site name="marker_link2" pos="0 -0.0445 0.30" xyaxes="1 0 0 0 0 1"/>
          <geom name="tag_link2" type="box" pos="0 -0.04425 0.30" xyaxes="1 0 0 0 0 1" size="0.0375 0.0375 0.00025" material="tag36h11_00002" rgba="1 1 1 1" mass="0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="servo1" joint="joint1" kp="400" forcerange="-60 60"/>
    <position name="servo2" joint="joint2" kp="150" forcerange="-30 30"/>
  </actuator>
</mujoco>
