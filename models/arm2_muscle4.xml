<!--
  arm2_muscle4: the tracking paper's simulated arm "Sim1" (Hartmann et al.).

  A fixed upper cylinder (0.4 m) holds a lower cylinder (0.4 m, 1 kg) through a
  2-DOF universal joint (two perpendicular hinges, +-1 rad). Four Hill-type
  muscles (MuJoCo <muscle> actuators) form two antagonistic pairs, one per
  hinge; each pulls on a tendon over a 4 cm pulley (a fixed tendon: constant
  moment arm), so a muscle's length is linear in its joint's angle. Muscle
  "m_px" pulls the hand towards +x, "m_nx" towards -x, and so on. Gravity
  hangs the arm straight down when all muscles are relaxed.

  Why pulleys and this operating range: across the whole joint range every
  muscle works on the ascending limb of its force-length curve (normalised
  length 0.65 .. 1.0), where a stretched muscle pulls harder. Together with
  gravity this makes each command's resting posture unique and stable, and
  co-contraction stiffens the joint without moving it, as in a real
  antagonistic muscle arm. (An earlier version with spatial tendons wrapping a
  small sphere lost the stretched muscle's moment arm and worked on the
  descending limb: co-contraction snapped the arm to a joint limit and the
  resting posture depended on where the arm came from.)
  Measured, held 2 s from rest: one muscle alone at activation
  0.1 / 0.25 / 0.5 / 1 moves the hand 0.05 / 0.11 / 0.17 / 0.25 m sideways
  (graded, not bang-bang). A random command held from different start
  postures ends within 4 mm of the same point (tests/cpp/sim/test_models.cpp
  asserts 1 cm).
  Commands (4): activations in [0, 1]. Sensors: the four muscle lengths (m, relative to the
  hanging posture: a fixed tendon's length is coef x angle) and
  the hand marker site (exact, as in the paper's simulation),
  or the AprilTag on the hand through floor_camera (see below).
  Reach: the hand moves on a sphere of radius 0.43 m around the joint.
  Workspace (tests/cpp/sim/test_models.cpp, random activations held 0.5 s):
  the hand covers 0.40 x 0.39 x 0.09 m.
  Physics step 2 ms (implicit); default control period 20 ms (myoctl_control_dt).
-->
<mujoco model="arm2_muscle4">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="implicit"/>
  <size nuserdata="0"/>
  <custom>
    <numeric name="myoctl_control_dt" data="0.02"/>
    <numeric name="myoctl_workspace" data="0.40 0.39 0.09"/>
    <numeric name="tag:marker_hand" data="0 0.04"/>
  </custom>
  <!-- The hand carries an AprilTag (tag36h11 id 0, 40 mm black square, 50 mm
       printed) facing down, seen by "floor_camera" 0.57 m below it, looking
       up: the camera-in-the-loop variant of the tracking experiment. The tag
       is a thin box whose +z face lies on the "marker_hand" site (site z =
       the tag's outward normal, as the vision core expects). -->
  <asset>
    <texture name="tag36h11_00000" type="2d" file="textures/tag36h11_00000.png"/>
    <material name="tag36h11_00000" texture="tag36h11_00000" specular="0" shininess="0" reflectance="0"/>
    <!-- A checkered floor, seen only in rollout videos (no contacts: contype 0). -->
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.26 0.27 0.29" rgb2="0.34 0.35 0.38" width="256" height="256"/>
    <material name="floor_grid" texture="floor_grid" texrepeat="10 10" specular="0" reflectance="0"/>
  </asset>
  <default>
    <joint damping="0.3" armature="0.01"/>
    <geom rgba="0.7 0.7 0.75 1" contype="0" conaffinity="0"/>
    <site size="0.008" rgba="0.8 0.2 0.2 1"/>
    <tendon width="0.006" rgba="0.8 0.3 0.3 1"/>
    <muscle ctrllimited="true" ctrlrange="0 1" force="80" range="0.65 1.0" lmin="0.5" lmax="1.6" timeconst="0.02 0.06"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.01" size="1.0 1.0 0.01" material="floor_grid" rgba="1 1 1 1" contype="0" conaffinity="0"/>
    <light pos="0 0 2" dir="0 0 -1"/>
    <light pos="0.3 0.3 0.1" dir="-0.3 -0.3 0.9" diffuse="0.6 0.6 0.6"/>
    <camera name="floor_camera" pos="0 0 0" fovy="55" xyaxes="1 0 0 0 -1 0"/>
    <!-- "overview": an oblique view of the whole arm for rollout videos (--video). -->
    <camera name="overview" pos="0.75 -0.75 1.25" fovy="45" xyaxes="0.7071 0.7071 0 -0.2762 0.2762 0.9206"/>
    <body name="upper" pos="0 0 1.0">
      <geom name="upper_geom" type="capsule" fromto="0 0 0.4 0 0 0" size="0.03"/>
      <body name="lower" pos="0 0 0">
        <joint name="joint_x" type="hinge" axis="0 1 0" range="-1 1"/>
        <joint name="joint_y" type="hinge" axis="-1 0 0" range="-1 1"/>
        <geom name="lower_geom" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.025" mass="1"/>
        <geom name="tag_hand" type="box" pos="0 0 -0.42975" xyaxes="1 0 0 0 -1 0" size="0.025 0.025 0.00025"
              material="tag36h11_00000" rgba="1 1 1 1" mass="0"/>
        <site name="marker_hand" pos="0 0 -0.43" xyaxes="1 0 0 0 -1 0" size="0.015" rgba="0.1 0.6 0.1 0"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <!-- joint_x > 0 moves the hand towards -x, joint_y > 0 towards -y -->
    <fixed name="t_px"><joint joint="joint_x" coef="0.04"/></fixed>
    <fixed name="t_nx"><joint joint="joint_x" coef="-0.04"/></fixed>
    <fixed name="t_py"><joint joint="joint_y" coef="0.04"/></fixed>
    <fixed name="t_ny"><joint joint="joint_y" coef="-0.04"/></fixed>
  </tendon>
  <actuator>
    <muscle name="m_px" tendon="t_px" lengthrange="-0.04 0.04"/>
    <muscle name="m_nx" tendon="t_nx" lengthrange="-0.04 0.04"/>
    <muscle name="m_py" tendon="t_py" lengthrange="-0.04 0.04"/>
    <muscle name="m_ny" tendon="t_ny" lengthrange="-0.04 0.04"/>
  </actuator>
</mujoco>
