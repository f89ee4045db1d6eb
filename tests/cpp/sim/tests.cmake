# GoogleTest sources of the sim area, relative to tests/ (also built under
# ASan + UBSan by fuzz/CMakeLists.txt: make test-sanitize-cpp).
list(APPEND MYOCTL_CPP_TESTS
  cpp/sim/test_configuration_check.cpp
  cpp/sim/test_faults.cpp
  cpp/sim/test_joint_pid.cpp
  cpp/sim/test_model_files.cpp
  cpp/sim/test_models.cpp
  cpp/sim/test_no_allocation.cpp
  cpp/sim/test_pam.cpp
  cpp/sim/test_plant.cpp
  cpp/sim/test_plant_description.cpp
  cpp/sim/test_sim_parts.cpp
  cpp/sim/test_site_kinematics.cpp
)
