<!--
  arm6_muscle12: the tracking paper's simulated arm "Sim2" (Hartmann et al.).

  arm2_muscle4 three times in series: a fixed upper cylinder (0.3 m) carries
  three moving capped cylinders (0.30 m / 0.6 kg, 0.25 m / 0.4 kg,
  0.20 m / 0.25 kg), each hanging from the one above by a 2-DOF universal
  joint (two perpendicular hinges, +-1 rad): 6 DOF. Each hinge is spanned by
  an antagonistic pair of Hill-type muscles (MuJoCo <muscle>) pulling over a
  4 cm pulley (fixed tendons: constant moment arm; 160 / 55 / 10 N peak force
  for joints 1 / 2 / 3, in proportion to the weight each joint carries):
  "m2_px" pulls segment 2 towards +x relative to segment 1, and so on. Every
  muscle works on the ascending limb of its force-length curve (normalised
  length 0.65 .. 1.0) over the whole joint range, so each command has one
  stable resting posture and co-contraction stiffens without moving (see
  arm2_muscle4 for why the earlier wrapping tendons did not). The distal
  joints are soft: the hand takes up to about 5 s to settle completely.
  Commands (12): activations in [0, 1]. Sensors: the 12 muscle lengths (m,
  relative to the hanging posture) and the hand marker site (exact, as in
  the paper's simulation). Gravity hangs the arm straight down (hand at
  z = 0.43 m) when all muscles are relaxed; one joint-1 muscle alone at
  activation 0.25 / 0.5 / 1 moves the hand 0.10 / 0.14 / 0.19 m sideways.

  Workspace (tests/cpp/sim/test_models.cpp, random activations held 0.5 s):
  the hand covers 0.63 x 0.64 x 0.11 m (x, y, z extent);
  the full reach is a spherical cap of radius 0.77 m around joint 1.
  Physics step 2 ms (Euler; MuJoCo integrates the joint damping implicitly);
  default control period 60 ms (the paper's step time).
-->
<mujoco model="arm6_muscle12">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  <custom>
    <numeric name="myoctl_control_dt" data="0.06"/>
    <numeric name="myoctl_workspace" data="0.63 0.64 0.11"/>
  </custom>
  <default>
    <joint damping="0.3" armature="0.01"/>
    <geom rgba="0.7 0.7 0.75 1" contype="0" conaffinity="0"/>
    <site size="0.008" rgba="0.8 0.2 0.2 1"/>
    <tendon width="0.005" rgba="0.8 0.3 0.3 1"/>
    <muscle ctrllimited="true" ctrlrange="0 1" range="0.65 1.0" lmin="0.5" lmax="1.6" timeconst="0.02 0.06"/>
  </default>
  <asset>
    <!-- A checkered floor, seen only in rollout videos (no contacts: contype 0). -->
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.26 0.27 0.29" rgb2="0.34 0.35 0.38" width="256" height="256"/>
    <material name="floor_grid" texture="floor_grid" texrepeat="10 10" specular="0" reflectance="0"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 0.0" size="1.2 1.2 0.01" material="floor_grid" rgba="1 1 1 1" contype="0" conaffinity="0"/>
    <light pos="0 0 2.5" dir="0 0 -1"/>
    <!-- "overview": an oblique view of the whole arm for rollout videos (--video). -->
    <camera name="overview" pos="1.25 -1.25 1.55" fovy="45" xyaxes="0.7071 0.7071 0 -0.2603 0.2603 0.9298"/>
    <body name="upper" pos="0 0 1.2">
      <geom name="upper_geom" type="capsule" fromto="0 0 0.3 0 0 0" size="0.03"/>
      <body name="seg1" pos="0 0 0">
        <joint name="j1_x" type="hinge" axis="0 1 0" range="-1 1"/>
        <joint name="j1_y" type="hinge" axis="-1 0 0" range="-1 1"/>
        <geom name="seg1_geom" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.025" mass="0.6"/>
        <body name="seg2" pos="0 0 -0.3">
          <joint name="j2_x" type="hinge" axis="0 1 0" range="-1 1"/>
          <joint name="j2_y" type="hinge" axis="-1 0 0" range="-1 1"/>
          <geom name="seg2_geom" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.021" mass="0.4"/>
          <body name="seg3" pos="0 0 -0.25">
            <joint name="j3_x" type="hinge" axis="0 1 0" range="-1 1"/>
            <joint name="j3_y" type="hinge" axis="-1 0 0" range="-1 1"/>
            <geom name="seg3_geom" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.018" mass="0.25"/>
            <site name="marker_hand" pos="0 0 -0.22" size="0.015" rgba="0.1 0.6 0.1 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <!-- jK_x > 0 tilts segment K towards -x, jK_y > 0 towards -y -->
    <fixed name="t1_px"><joint joint="j1_x" coef="0.04"/></fixed>
    <fixed name="t1_nx"><joint joint="j1_x" coef="-0.04"/></fixed>
    <fixed name="t1_py"><joint joint="j1_y" coef="0.04"/></fixed>
    <fixed name="t1_ny"><joint joint="j1_y" coef="-0.04"/></fixed>
    <fixed name="t2_px"><joint joint="j2_x" coef="0.04"/></fixed>
    <fixed name="t2_nx"><joint joint="j2_x" coef="-0.04"/></fixed>
    <fixed name="t2_py"><joint joint="j2_y" coef="0.04"/></fixed>
    <fixed name="t2_ny"><joint joint="j2_y" coef="-0.04"/></fixed>
    <fixed name="t3_px"><joint joint="j3_x" coef="0.04"/></fixed>
    <fixed name="t3_nx"><joint joint="j3_x" coef="-0.04"/></fixed>
    <fixed name="t3_py"><joint joint="j3_y" coef="0.04"/></fixed>
    <fixed name="t3_ny"><joint joint="j3_y" coef="-0.04"/></fixed>
  </tendon>
  <actuator>
    <!-- lengthrange: the fixed tendons' lengths over the joint range (+-1 rad) -->
    <muscle name="m1_px" tendon="t1_px" lengthrange="-0.04 0.04" force="160"/>
    <muscle name="m1_nx" tendon="t1_nx" lengthrange="-0.04 0.04" force="160"/>
    <muscle name="m1_py" tendon="t1_py" lengthrange="-0.04 0.04" force="160"/>
    <muscle name="m1_ny" tendon="t1_ny" lengthrange="-0.04 0.04" force="160"/>
    <muscle name="m2_px" tendon="t2_px" lengthrange="-0.04 0.04" force="55"/>
    <muscle name="m2_nx" tendon="t2_nx" lengthrange="-0.04 0.04" force="55"/>
    <muscle name="m2_py" tendon="t2_py" lengthrange="-0.04 0.04" force="55"/>
    <muscle name="m2_ny" tendon="t2_ny" lengthrange="-0.04 0.04" force="55"/>
    <muscle name="m3_px" tendon="t3_px" lengthrange="-0.04 0.04" force="10"/>
    <muscle name="m3_nx" tendon="t3_nx" lengthrange="-0.04 0.04" force="10"/>
    <muscle name="m3_py" tendon="t3_py" lengthrange="-0.04 0.04" force="10"/>
    <muscle name="m3_ny" tendon="t3_ny" lengthrange="-0.04 0.04" force="10"/>
  </actuator>
</mujoco>
