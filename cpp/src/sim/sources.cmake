# Sources of the sim area (cpp/include/myoctl/sim), relative to cpp/; also
# read by fuzz/CMakeLists.txt, whose sanitized GoogleTest run covers it.
set(MYOCTL_SIM_SOURCES
  src/sim/command_delay.cpp
  src/sim/configuration_check.cpp
  src/sim/custom_fields.cpp
  src/sim/faults.cpp
  src/sim/model_files.cpp
  src/sim/mujoco_handles.cpp
  src/sim/joint_pid.cpp
  src/sim/pam.cpp
  src/sim/plant.cpp
  src/sim/plant_description.cpp
  src/sim/sensor_noise.cpp
  src/sim/site_kinematics.cpp
)
