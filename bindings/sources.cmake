# The sources of myoctl._core, relative to bindings/: one binding file per C++
# area. Also read by fuzz/CMakeLists.txt, which builds the sanitized bindings.
set(MYOCTL_BINDING_SOURCES
  module.cpp
  core.cpp
  sim.cpp
)
include(${CMAKE_CURRENT_LIST_DIR}/gp_sources.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/reservoir_sources.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/control_sources.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/vision_sources.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/bodyscheme_sources.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/ds_sources.cmake)
