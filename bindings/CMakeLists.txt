# myoctl._core: one binding file per C++ area, all in one private module.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

# Where `cmake --install` puts the package, relative to the prefix. A wheel:
# the root of site-packages. Otherwise by default where the Python found
# above looks for packages under a prefix: its posix_prefix scheme (e.g.
# lib/python3.11/site-packages), or Debian's deb_system scheme
# (lib/python3/dist-packages) when installing its own /usr/bin/python3 into /usr.
if(SKBUILD)
  set(MYOCTL_PYTHON_DIR .)
else()
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c "import sys, sysconfig
debian = 'deb_system' in sysconfig.get_scheme_names() and sys.argv[1] == '/usr' and sys.base_prefix == '/usr'
scheme = 'deb_system' if debian else 'posix_prefix'
print(sysconfig.get_path('platlib', scheme, vars={'base': '', 'platbase': ''}).lstrip('/'))" ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE MYOCTL_PYTHON_DEFAULT_DIR OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(MYOCTL_PYTHON_INSTALL_DIR "${MYOCTL_PYTHON_DEFAULT_DIR}" CACHE STRING
      "Install directory of the Python package, relative to the prefix (default: from ${Python_EXECUTABLE})")
  set(MYOCTL_PYTHON_DIR ${MYOCTL_PYTHON_INSTALL_DIR})
endif()

include(sources.cmake)

pybind11_add_module(_core ${MYOCTL_BINDING_SOURCES})
target_link_libraries(_core PRIVATE myoctl::myoctl)
target_compile_options(_core PRIVATE -Wall -Wextra $<$<BOOL:${MYOCTL_WARNINGS_AS_ERRORS}>:-Werror>)
# In the build tree the package is assembled under <build>/python/myoctl so
# ctest's pytest run imports it from there.
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/myoctl)
if(MYOCTL_BUILD_BENCHMARKS)
  pybind11_add_module(_bench bench.cpp)
  target_link_libraries(_bench PRIVATE myoctl::myoctl)
  target_compile_options(_bench PRIVATE -Wall -Wextra $<$<BOOL:${MYOCTL_WARNINGS_AS_ERRORS}>:-Werror>)
  set_target_properties(_bench PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/myoctl)
endif()
add_custom_target(myoctl_python_tree ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/python/myoctl ${PROJECT_BINARY_DIR}/python/myoctl
  COMMENT "Assembling the Python package in the build tree")
if(SKBUILD)
  set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN")
endif()

install(TARGETS _core LIBRARY DESTINATION ${MYOCTL_PYTHON_DIR}/myoctl COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/myoctl DESTINATION ${MYOCTL_PYTHON_DIR} COMPONENT python
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
