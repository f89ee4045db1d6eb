<!--
  arm7_pam17: the tracking paper's real robot (Hartmann et al.): a human-like
  7-DOF arm driven by 17 pneumatic artificial muscles (McKibben PAMs), some
  spanning two joints, watched by a camera in the head.

  A fixed torso (shoulder at (0, -0.2, 1.4), the right arm) carries the arm,
  hanging at rest (all muscles vented):
    shoulder: "sh_flex" (forward, -0.5..1.6 rad), "sh_abd" (sideways,
              -0.2..1.4 rad), "sh_rot" (about the upper arm, +-0.8 rad)
    elbow:    "elbow" (flexion, 0..2.2 rad; straight at rest)
    forearm:  "pronation" (about the forearm, +-1.0 rad)
    wrist:    "wrist_flex" (+-0.8 rad), "wrist_dev" (+-0.4 rad)
  Links: upper arm 0.28 m / 0.9 kg, forearm 0.25 m / 0.6 kg, hand 0.12 m /
  0.3 kg. Reach 0.65 m from the shoulder.

  Muscles: each pulls a cable over the joint pulleys it spans (fixed tendons
  "t_<muscle>", coefficients = moment arms in m/rad, negative = turns the
  joint towards +q). Pairs: shoulder flexors/extensors, abductor/adductor,
  inner/outer rotator; elbow brachialis/triceps; supinator/pronator; wrist
  flexor/extensor, radial/ulnar deviator; two-joint muscles: biceps and
  long triceps (shoulder + elbow) and brachioradialis (elbow + forearm).
  17 commands: desired pressures in bar, [0, 6] (Festo-class muscles,
  r0 = 8 mm at the shoulder and for the two-joint arm muscles, 5 / 4 mm
  distally; 23 deg braid; rest lengths 0.15-0.40 m; home contractions chosen
  so that every muscle stays between -2 % and 25 % contraction over the joint
  ranges); parameters in "pam:*" below. Above 6 bar a command is rejected.

  Sensors: 17 cable lengths (0.2 mm noise, 0.1 mm steps: string
  potentiometers), 17 pressures (0.01 bar noise, 5 mbar steps), joint angles
  (0.1 deg noise, 0.05 deg steps), the hand marker "marker_hand" (the site
  of an AprilTag, tag36h11 id 10, 60 mm black square, on the palm; site z is
  the tag's outward normal) with 2 mm / 1 deg noise as a stand-in for
  tracking it by camera; "head_camera" looks forward and down at the space in
  front of the arm (the vision core renders it and tracks the tag).

  Workspace (tests/cpp/sim/test_models.cpp, random pressures held 0.5 s): the
  hand covers 0.70 x 0.85 x 0.82 m.
  Physics step 1 ms (Euler); default control period 100 ms (the real arm's step);
  dead time 10 ms on top of the valves' 15 ms.
-->
<mujoco model="arm7_pam17">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <custom>
    <numeric name="myoctl_control_dt" data="0.1"/>
    <numeric name="myoctl_dead_time" data="0.01"/>
    <numeric name="myoctl_workspace" data="0.70 0.85 0.82"/>
    <numeric name="noise:length" data="2e-4"/>
    <numeric name="quant:length" data="1e-4"/>
    <numeric name="noise:pressure" data="0.01"/>
    <numeric name="quant:pressure" data="0.005"/>
    <numeric name="noise:joint_position" data="1.75e-3"/>
    <numeric name="quant:joint_position" data="8.7e-4"/>
    <numeric name="noise:marker_position" data="0.002"/>
    <numeric name="noise:marker_rotation" data="0.0175"/>
    <numeric name="tag:marker_hand" data="10 0.06"/>
    <text name="pam:defaults" data="radius_m=0.005 braid_angle_deg=23 rest_length_m=0.30 tondu_k=1.25
      home_contraction=0.10 damping_Ns_per_m=40 friction_N=1 friction_N_per_bar=2 presliding_m=5e-4
      passive_N_per_strain=10000 p_max_bar=6 lag_inflate_s=0.08 lag_deflate_s=0.06 valve_dead_time_s=0.015"/>
    <text name="pam:pam_sh_flex" data="radius_m=0.008 rest_length_m=0.40 home_contraction=0.08"/>
    <text name="pam:pam_sh_ext" data="radius_m=0.008 rest_length_m=0.40 home_contraction=0.15"/>
    <text name="pam:pam_sh_abd" data="radius_m=0.008 rest_length_m=0.35 home_contraction=0.08"/>
    <text name="pam:pam_sh_add" data="radius_m=0.008 rest_length_m=0.35 home_contraction=0.15"/>
    <text name="pam:pam_sh_rot_in" data="rest_length_m=0.25"/>
    <text name="pam:pam_sh_rot_out" data="rest_length_m=0.25"/>
    <text name="pam:pam_biceps" data="radius_m=0.008 rest_length_m=0.40 home_contraction=0.06"/>
    <text name="pam:pam_triceps_long" data="radius_m=0.008 rest_length_m=0.40 home_contraction=0.17"/>
    <text name="pam:pam_brachialis" data="home_contraction=0.05"/>
    <text name="pam:pam_triceps" data="home_contraction=0.20"/>
    <text name="pam:pam_supinator" data="radius_m=0.004 rest_length_m=0.20"/>
    <text name="pam:pam_pronator" data="radius_m=0.004 rest_length_m=0.20"/>
    <text name="pam:pam_wrist_flex" data="radius_m=0.004 rest_length_m=0.20"/>
    <text name="pam:pam_wrist_ext" data="radius_m=0.004 rest_length_m=0.20"/>
    <text name="pam:pam_wrist_rad" data="radius_m=0.004 rest_length_m=0.15"/>
    <text name="pam:pam_wrist_uln" data="radius_m=0.004 rest_length_m=0.15"/>
    <text name="pam:pam_brachioradialis" data="rest_length_m=0.35 home_contraction=0.06"/>
  </custom>
  <default>
    <joint damping="0.05" frictionloss="0.02" armature="0.005"/>
    <geom rgba="0.75 0.75 0.78 1" contype="0" conaffinity="0"/>
    <site size="0.008" rgba="0.8 0.2 0.2 1"/>
  </default>
  <!-- AprilTag (added by the vision core): a thin box whose +z face lies on
       the "marker_hand" site. MuJoCo 2.2 maps a 2D texture on a box
       (texrepeat 1 1, texuniform false) linearly over the box's local x and y
       extent: the PNG's columns run along +x, its top row at +y, so the +z face
       shows the tag upright and unmirrored; the box's axes are the site's (the
       tag frame). 60 mm black square -> 75 mm printed tag with its white border.
       Regenerate the PNG with models/textures/make_textures.py. -->
  <asset>
    <texture name="tag36h11_00010" type="2d" file="textures/tag36h11_00010.png"/>
    <material name="tag36h11_00010" texture="tag36h11_00010" specular="0" shininess="0" reflectance="0"/>
    <!-- A checkered floor, seen only in rollout videos (no contacts: contype 0). -->
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.26 0.27 0.29" rgb2="0.34 0.35 0.38" width="256" height="256"/>
    <material name="floor_grid" texture="floor_grid" texrepeat="10 10" specular="0" reflectance="0"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 0.0" size="1.5 1.5 0.01" material="floor_grid" rgba="1 1 1 1" contype="0" conaffinity="0"/>
    <light pos="0.5 0 2.5" dir="0 0 -1"/>
    <light pos="1.5 -1 2" dir="-1 0.5 -1"/>
    <!-- "overview": an oblique view of the whole robot for rollout videos (--video). -->
    <camera name="overview" pos="1.6 -1.4 1.7" fovy="45" xyaxes="0.6 0.8 0 -0.2473 0.1855 0.9510"/>
    <body name="torso" pos="0 0 0">
      <geom name="torso_geom" type="box" pos="0 0 1.15" size="0.1 0.17 0.3" rgba="0.45 0.45 0.5 1"/>
      <geom name="neck" type="capsule" fromto="0 0 1.45 0 0 1.55" size="0.04" rgba="0.45 0.45 0.5 1"/>
      <geom name="head" type="sphere" pos="0 0 1.64" size="0.1" rgba="0.45 0.45 0.5 1"/>
      <!-- The head camera: 0.1 m in front of the head centre, looking forward
           (+x) and 40 deg down, turned 15 deg towards the right arm. -->
      <camera name="head_camera" pos="0.1 -0.03 1.64" fovy="60"
              xyaxes="-0.259 -0.966 0 0.621 -0.166 0.766"/>
    </body>
    <body name="upper_arm" pos="0 -0.2 1.4">
      <joint name="sh_flex" type="hinge" axis="0 -1 0" range="-0.5 1.6"/>
      <joint name="sh_abd" type="hinge" axis="-1 0 0" range="-0.2 1.4"/>
      <joint name="sh_rot" type="hinge" axis="0 0 1" range="-0.8 0.8"/>
      <geom name="shoulder_geom" type="sphere" size="0.045" mass="0.2"/>
      <geom name="upper_arm_geom" type="capsule" fromto="0 0 0 0 0 -0.28" size="0.035" mass="0.7"/>
      <body name="forearm" pos="0 0 -0.28">
        <joint name="elbow" type="hinge" axis="0 -1 0" range="0 2.2"/>
        <joint name="pronation" type="hinge" axis="0 0 1" range="-1.0 1.0"/>
        <geom name="forearm_geom" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.03" mass="0.6"/>
        <body name="hand" pos="0 0 -0.25">
          <joint name="wrist_flex" type="hinge" axis="0 -1 0" range="-0.8 0.8"/>
          <joint name="wrist_dev" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
          <geom name="hand_geom" type="box" pos="0 0 -0.06" size="0.015 0.04 0.06" mass="0.3"/>
          <!-- AprilTag site (tag36h11 id 10): on the palm face (+x of the hand,
               1 mm off it), z = outward normal, x along the hand's +y. -->
          <site name="marker_hand" pos="0.016 0 -0.06" xyaxes="0 1 0 0 0 1" size="0.01" rgba="0.1 0.6 0.1 1"/>
          <geom name="tag_hand" type="box" pos="0.0155 0 -0.06" xyaxes="0 1 0 0 0 1" size="0.0375 0.0375 0.0005" material="tag36h11_00010" rgba="1 1 1 1" mass="0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="t_sh_flex"><joint joint="sh_flex" coef="-0.03"/></fixed>
    <fixed name="t_sh_ext"><joint joint="sh_flex" coef="0.03"/></fixed>
    <fixed name="t_sh_abd"><joint joint="sh_abd" coef="-0.03"/></fixed>
    <fixed name="t_sh_add"><joint joint="sh_abd" coef="0.03"/></fixed>
    <fixed name="t_sh_rot_in"><joint joint="sh_rot" coef="-0.02"/></fixed>
    <fixed name="t_sh_rot_out"><joint joint="sh_rot" coef="0.02"/></fixed>
    <fixed name="t_biceps"><joint joint="sh_flex" coef="-0.015"/><joint joint="elbow" coef="-0.02"/></fixed>
    <fixed name="t_triceps_long"><joint joint="sh_flex" coef="0.015"/><joint joint="elbow" coef="0.02"/></fixed>
    <fixed name="t_brachialis"><joint joint="elbow" coef="-0.025"/></fixed>
    <fixed name="t_triceps"><joint joint="elbow" coef="0.025"/></fixed>
    <fixed name="t_supinator"><joint joint="pronation" coef="0.015"/></fixed>
    <fixed name="t_pronator"><joint joint="pronation" coef="-0.015"/></fixed>
    <fixed name="t_wrist_flex"><joint joint="wrist_flex" coef="-0.015"/></fixed>
    <fixed name="t_wrist_ext"><joint joint="wrist_flex" coef="0.015"/></fixed>
    <fixed name="t_wrist_rad"><joint joint="wrist_dev" coef="-0.012"/></fixed>
    <fixed name="t_wrist_uln"><joint joint="wrist_dev" coef="0.012"/></fixed>
    <fixed name="t_brachioradialis"><joint joint="elbow" coef="-0.02"/><joint joint="pronation" coef="0.006"/></fixed>
  </tendon>
  <actuator>
    <general name="pam_sh_flex" tendon="t_sh_flex"/>
    <general name="pam_sh_ext" tendon="t_sh_ext"/>
    <general name="pam_sh_abd" tendon="t_sh_abd"/>
    <general name="pam_sh_add" tendon="t_sh_add"/>
    <general name="pam_sh_rot_in" tendon="t_sh_rot_in"/>
    <general name="pam_sh_rot_out" tendon="t_sh_rot_out"/>
    <general name="pam_biceps" tendon="t_biceps"/>
    <general name="pam_triceps_long" tendon="t_triceps_long"/>
    <general name="pam_brachialis" tendon="t_brachialis"/>
    <general name="pam_triceps" tendon="t_triceps"/>
    <general name="pam_supinator" tendon="t_supinator"/>
    <general name="pam_pronator" tendon="t_pronator"/>
    <general name="pam_wrist_flex" tendon="t_wrist_flex"/>
    <general name="pam_wrist_ext" tendon="t_wrist_ext"/>
    <general name="pam_wrist_rad" tendon="t_wrist_rad"/>
    <general name="pam_wrist_uln" tendon="t_wrist_uln"/>
    <general name="pam_brachioradialis" tendon="t_brachioradialis"/>
  </actuator>
</mujoco>
