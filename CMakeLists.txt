cmake_minimum_required(VERSION 3.25)
project(myoctl VERSION 0.1.0 DESCRIPTION "Learned control of muscle-driven robots" LANGUAGES C CXX)

option(MYOCTL_BUILD_PYTHON "Build the Python bindings (myoctl._core)" OFF)
option(MYOCTL_BUILD_TESTS "Build the GoogleTest suite and register the pytest suite with ctest" OFF)
option(MYOCTL_BUILD_EXAMPLES "Build and test cpp/examples against a staging install" OFF)
option(MYOCTL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# libFuzzer targets in fuzz/ (clang only; `make fuzz` builds and runs them).
option(MYOCTL_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
# The C++ timing helpers of benchmarks/gp_bench.py (myoctl._bench, needs
# MYOCTL_BUILD_PYTHON): built into the build tree's package, never installed;
# on with the tests, which run the benchmarks on a short setting.
option(MYOCTL_BUILD_BENCHMARKS "Build the benchmark module myoctl._bench (not installed)" ${MYOCTL_BUILD_TESTS})

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Before any target: MYOCTL_SANITIZE compiles every target with ASan + UBSan.
include(cmake/sanitizers.cmake)

# --- dependencies: each through its own CMake config or pkg-config ----------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)          # Debian: NLopt::nlopt_cxx; upstream: NLopt::nlopt
if(TARGET NLopt::nlopt_cxx)
  set(MYOCTL_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(MYOCTL_NLOPT_TARGET NLopt::nlopt)
endif()
find_package(mujoco 2.2 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(apriltag REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)          # crc32_z: the archives' checksum (core/archive.h); the tag textures' PNGs

# --- where things are installed ----------------------------------------------
if(SKBUILD)
  # A wheel: everything lives in the package directory myoctl/ of site-packages.
  set(MYOCTL_LIB_DIR myoctl)
  set(MYOCTL_MODELS_DIR myoctl/models)
else()
  set(MYOCTL_LIB_DIR ${CMAKE_INSTALL_LIBDIR})
  set(MYOCTL_MODELS_DIR ${CMAKE_INSTALL_DATADIR}/myoctl/models)
endif()
# The Python package's directory (MYOCTL_PYTHON_INSTALL_DIR) is set in
# bindings/CMakeLists.txt from the Python found there.
# The library finds its bundled models relative to its own file.
file(RELATIVE_PATH MYOCTL_MODELS_RELDIR "/root/${MYOCTL_LIB_DIR}" "/root/${MYOCTL_MODELS_DIR}")

# --- the library ------------------------------------------------------------
add_subdirectory(cpp)

if(MYOCTL_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()

# --- install and export -------------------------------------------------------
install(DIRECTORY models/ DESTINATION ${MYOCTL_MODELS_DIR} FILES_MATCHING PATTERN "*.xml" PATTERN "*.png")

if(NOT SKBUILD)
  install(DIRECTORY cpp/include/myoctl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(MYOCTL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/myoctl)
  install(EXPORT myoctlTargets NAMESPACE myoctl:: DESTINATION ${MYOCTL_CMAKE_DIR})
  configure_package_config_file(cmake/myoctlConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/myoctlConfig.cmake INSTALL_DESTINATION ${MYOCTL_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/myoctlConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/myoctlConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/myoctlConfigVersion.cmake DESTINATION ${MYOCTL_CMAKE_DIR})
endif()

if(MYOCTL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(MYOCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
