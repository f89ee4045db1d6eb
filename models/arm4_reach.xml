<!--
  arm4_reach: the ds_reaching paper's setting (Hersch et al.): the 4-DOF arm
  of a small humanoid (shoulder 3, elbow 1; a HOAP-3-sized robot) in front of
  a table with an open box and a chess piece.

  A fixed torso puts the right shoulder at (0, -0.1, 0.65). Joints, all
  PID servos as on the paper's robot (myoctl's joint PID at every 2 ms
  physics step, joint_pid.h, through a <motor>: P 40 / 40 / 15 / 25 N m/rad,
  I 4 x P per second (no steady-state sag under gravity), D 0.5 N m s/rad on
  the error, torque limits 4 / 4 / 2 / 3 N m; joint damping 0.1 N m s/rad):
  "sh_flex" (forward, -0.5..2.0 rad), "sh_abd" (sideways, -0.3..1.5 rad), "sh_rot"
  (about the upper arm, +-1.2 rad), "elbow" (flexion, 0..2.2 rad). Upper arm
  0.18 m / 0.3 kg, forearm with hand 0.20 m / 0.25 kg; reach 0.38 m. At rest
  the arm hangs straight down. Commands (4): target angles in rad.

  Scene: table top (0.16 .. 0.56 m in x, -0.40 .. 0.20 m in y) at
  z = 0.40 m; an open box (inside 10 x 10 cm, walls 6 cm high; body "box",
  fixed to the world and moved in the table plane between or during motions
  with Plant.set_body_offset, undone by clear_faults) on it at (0.28, -0.25),
  its opening marked by site "target_box"; a chess piece (a
  30 g king, 8 cm tall, free body "chess_piece") standing at (0.26, 0.0),
  its grasp point marked by site "target_piece". The hand: a palm
  ("hand_geom"), two fingers on its -y side ("finger_index",
  "finger_middle") and an opposed thumb on its +y side ("thumb"), 30 mm
  apart across the elbow axis, rigid, 80 g in all; site "grasp_center" marks
  the point between thumb and fingers that a grasp brings to the piece's
  target_piece. Palm, fingers and thumb collide with the table, the box and
  the piece; the piece with the table, the box and the floor (a piece
  knocked off the table lands there). The hand marker "marker_hand" is at
  the palm. The object the box
  task puts into the box (a 3 cm cube, 20 g, free body "object") starts in
  the hand at grasp_center, held by the weld constraint "grasp"
  (Plant.set_equality_active("grasp", False) releases it; clear_faults
  restores it); it collides with everything but the hand.

  Sensors: joint encoders (0.0005 rad noise, 0.001 rad steps), the hand
  marker.

  Workspace (tests/cpp/sim/test_models.cpp, random targets held 0.5 s): the
  hand covers 0.34 x 0.45 x 0.44 m (holds that end touching the scene not
  counted).
  Physics step 2 ms (Euler); default control period 10 ms; dead time 10 ms.
-->
<mujoco model="arm4_reach">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  <custom>
    <numeric name="myoctl_control_dt" data="0.01"/>
    <numeric name="myoctl_dead_time" data="0.01"/>
    <numeric name="myoctl_workspace" data="0.34 0.45 0.44"/>
    <numeric name="noise:joint_position" data="5e-4"/>
    <numeric name="quant:joint_position" data="1e-3"/>
    <text name="pid:defaults" data="kd_Nms_per_rad=0.5"/>
    <text name="pid:pid_sh_flex" data="kp_Nm_per_rad=40 ki_Nm_per_rad_s=160"/>
    <text name="pid:pid_sh_abd" data="kp_Nm_per_rad=40 ki_Nm_per_rad_s=160"/>
    <text name="pid:pid_sh_rot" data="kp_Nm_per_rad=15 ki_Nm_per_rad_s=60"/>
    <text name="pid:pid_elbow" data="kp_Nm_per_rad=25 ki_Nm_per_rad_s=100"/>
  </custom>
  <default>
    <joint armature="0.01" damping="0.1"/>
    <geom rgba="0.8 0.8 0.85 1" contype="0" conaffinity="0"/>
    <site size="0.01" rgba="0.8 0.2 0.2 1"/>
    <default class="scene">
      <geom contype="1" conaffinity="1" rgba="0.55 0.4 0.25 1" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <light pos="0.3 0 1.5" dir="0 0 -1"/>
    <geom name="floor" class="scene" type="plane" size="1.5 1.5 0.01" rgba="0.9 0.9 0.9 1"/>
    <body name="torso" pos="0 0 0">
      <geom name="torso_geom" type="box" pos="-0.05 0 0.55" size="0.05 0.09 0.15" rgba="0.4 0.4 0.45 1"/>
      <geom name="head" type="sphere" pos="-0.05 0 0.8" size="0.06" rgba="0.4 0.4 0.45 1"/>
    </body>
    <!-- table -->
    <geom name="table_top" class="scene" type="box" pos="0.36 -0.1 0.39" size="0.2 0.3 0.01"/>
    <geom name="table_leg" class="scene" type="box" pos="0.36 -0.1 0.19" size="0.03 0.03 0.19"/>
    <!-- open box: floor and four walls, one body fixed to the world that the
         experiment moves in the table plane with Plant.set_body_offset -->
    <body name="box" pos="0.28 -0.25 0.40">
      <geom name="box_floor" class="scene" type="box" pos="0 0 0.003" size="0.055 0.055 0.003" rgba="0.2 0.4 0.7 1"/>
      <geom name="box_wall_px" class="scene" type="box" pos="0.053 0 0.03" size="0.003 0.055 0.03" rgba="0.2 0.4 0.7 1"/>
      <geom name="box_wall_nx" class="scene" type="box" pos="-0.053 0 0.03" size="0.003 0.055 0.03" rgba="0.2 0.4 0.7 1"/>
      <geom name="box_wall_py" class="scene" type="box" pos="0 0.053 0.03" size="0.055 0.003 0.03" rgba="0.2 0.4 0.7 1"/>
      <geom name="box_wall_ny" class="scene" type="box" pos="0 -0.053 0.03" size="0.055 0.003 0.03" rgba="0.2 0.4 0.7 1"/>
      <site name="target_box" pos="0 0 0.12" size="0.012" rgba="0.2 0.4 0.9 1"/>
    </body>
    <!-- chess piece (a king) standing on the table -->
    <body name="chess_piece" pos="0.26 0 0.40">
      <freejoint name="chess_piece_free"/>
      <geom name="piece_foot" class="scene" type="cylinder" pos="0 0 0.006" size="0.015 0.006" mass="0.012" rgba="0.1 0.1 0.1 1"/>
      <geom name="piece_body" class="scene" type="capsule" fromto="0 0 0.012 0 0 0.06" size="0.009" mass="0.012" rgba="0.1 0.1 0.1 1"/>
      <geom name="piece_head" class="scene" type="sphere" pos="0 0 0.068" size="0.012" mass="0.006" rgba="0.1 0.1 0.1 1"/>
      <site name="target_piece" pos="0 0 0.05" size="0.008" rgba="0.9 0.7 0.1 1"/>
    </body>
    <!-- the arm -->
    <body name="upper_arm" pos="0 -0.1 0.65">
      <joint name="sh_flex" type="hinge" axis="0 -1 0" range="-0.5 2.0"/>
      <joint name="sh_abd" type="hinge" axis="-1 0 0" range="-0.3 1.5"/>
      <joint name="sh_rot" type="hinge" axis="0 0 1" range="-1.2 1.2"/>
      <geom name="shoulder_geom" type="sphere" size="0.03" mass="0.05"/>
      <geom name="upper_arm_geom" type="capsule" fromto="0 0 0 0 0 -0.18" size="0.022" mass="0.25"/>
      <body name="forearm" pos="0 0 -0.18">
        <joint name="elbow" type="hinge" axis="0 -1 0" range="0 2.2"/>
        <geom name="forearm_geom" type="capsule" fromto="0 0 0 0 0 -0.14" size="0.018" mass="0.17"/>
        <geom name="hand_geom" type="box" pos="0 0 -0.17" size="0.012 0.025 0.035" mass="0.058"
              contype="1" conaffinity="1" friction="1 0.005 0.0001"/>
        <!-- two fingers on the palm's -y side and an opposed thumb on its +y
             side (across the elbow axis, so that with the arm reaching over
             the table the thumb-finger line is horizontal): a fork around
             grasp_center that a standing chess piece fits in, 30 mm wide -->
        <geom name="finger_index" type="capsule" fromto="0.008 -0.021 -0.2 0.008 -0.021 -0.25" size="0.006"
              mass="0.007" contype="1" conaffinity="1" friction="1 0.005 0.0001"/>
        <geom name="finger_middle" type="capsule" fromto="-0.008 -0.021 -0.2 -0.008 -0.021 -0.25" size="0.006"
              mass="0.007" contype="1" conaffinity="1" friction="1 0.005 0.0001"/>
        <geom name="thumb" type="capsule" fromto="0 0.022 -0.19 0 0.022 -0.245" size="0.007"
              mass="0.008" contype="1" conaffinity="1" friction="1 0.005 0.0001"/>
        <site name="grasp_center" pos="0 0 -0.228" size="0.006" rgba="0.9 0.7 0.1 1"/>
        <site name="marker_hand" pos="0 0 -0.18" size="0.012" rgba="0.1 0.6 0.1 1"/>
      </body>
    </body>
    <!-- the object the box task carries (a 3 cm cube, 20 g), held at
         grasp_center by the weld "grasp" until the experiment releases it -->
    <body name="object" pos="0 -0.1 0.242">
      <freejoint name="object_free"/>
      <geom name="object_geom" class="scene" type="box" size="0.015 0.015 0.015" mass="0.02" rgba="0.85 0.35 0.2 1"/>
    </body>
  </worldbody>
  <contact>
    <!-- held, the object sits inside the hand's fork -->
    <exclude body1="object" body2="forearm"/>
  </contact>
  <equality>
    <!-- its relative pose is the one at the reference configuration: the
         object at grasp_center with the arm hanging straight down -->
    <weld name="grasp" body1="object" body2="forearm" active="true"/>
  </equality>
  <actuator>
    <motor name="pid_sh_flex" joint="sh_flex" forcerange="-4 4"/>
    <motor name="pid_sh_abd" joint="sh_abd" forcerange="-4 4"/>
    <motor name="pid_sh_rot" joint="sh_rot" forcerange="-2 2"/>
    <motor name="pid_elbow" joint="elbow" forcerange="-3 3"/>
  </actuator>
  <keyframe>
    <!-- chess piece free joint (position, quaternion), the four arm joints,
         then the object's free joint at the home pose's grasp_center -->
    <key name="home" qpos="0.26 0 0.40 1 0 0 0  0.3 0.2 0 1.3  0.279677 -0.147877 0.489286 0.693226 -0.087612 -0.713772 0.047863"/>
  </keyframe>
</mujoco>
