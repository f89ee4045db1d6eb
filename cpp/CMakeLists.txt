# libmyoctl: one shared library, one source list per area (no globbing).
include(src/core/sources.cmake)
include(src/sim/sources.cmake)
include(src/gp/sources.cmake)
include(src/reservoir/sources.cmake)
include(src/vision/sources.cmake)
include(src/control/sources.cmake)
include(src/bodyscheme/sources.cmake)
include(src/ds/sources.cmake)

add_library(myoctl SHARED
  ${MYOCTL_CORE_SOURCES}
  ${MYOCTL_SIM_SOURCES}
  ${MYOCTL_GP_SOURCES}
  ${MYOCTL_RESERVOIR_SOURCES}
  ${MYOCTL_VISION_SOURCES}
  ${MYOCTL_CONTROL_SOURCES}
  ${MYOCTL_BODYSCHEME_SOURCES}
  ${MYOCTL_DS_SOURCES}
)
add_library(myoctl::myoctl ALIAS myoctl)
set_target_properties(myoctl PROPERTIES EXPORT_NAME myoctl)
if(NOT SKBUILD)
  # Wheels cannot hold symlinks: a versioned soname there would be three copies.
  set_target_properties(myoctl PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
target_include_directories(myoctl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(myoctl PRIVATE
  MYOCTL_VERSION="${PROJECT_VERSION}"
  MYOCTL_MODELS_RELDIR="${MYOCTL_MODELS_RELDIR}")
target_link_libraries(myoctl
  PUBLIC Eigen3::Eigen mujoco::mujoco
  PRIVATE ${MYOCTL_NLOPT_TARGET} ${OpenCV_LIBS} apriltag::apriltag PkgConfig::EGL PkgConfig::OSMESA
          Threads::Threads ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_compile_options(myoctl PRIVATE -Wall -Wextra $<$<BOOL:${MYOCTL_WARNINGS_AS_ERRORS}>:-Werror>)
target_link_options(myoctl PRIVATE -Wl,--no-undefined -Wl,--as-needed)
if(SKBUILD)
  set_target_properties(myoctl PROPERTIES INSTALL_RPATH "$ORIGIN")
endif()

install(TARGETS myoctl EXPORT myoctlTargets
  LIBRARY DESTINATION ${MYOCTL_LIB_DIR} COMPONENT runtime NAMELINK_COMPONENT development
  ARCHIVE DESTINATION ${MYOCTL_LIB_DIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
