# ctest script: install myoctl into a staging prefix and import the package
# with the Python it was built for, from the directory that Python's own
# posix_prefix scheme gives for that prefix (no PYTHONPATH guessed by hand).
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)

file(REMOVE_RECURSE ${STAGE_DIR})
run_step(${CMAKE_COMMAND} --install ${MYOCTL_BINARY_DIR} --prefix ${STAGE_DIR})
set(ENV{LD_LIBRARY_PATH} "${STAGE_DIR}/${LIB_DIR}")
run_step(${PYTHON} -c "import site, sys, sysconfig
stage = sys.argv[1]
site.addsitedir(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': stage, 'platbase': stage}))
import myoctl
assert myoctl.__file__.startswith(stage), myoctl.__file__
assert 'incremental_gp' in myoctl.registered_regressors()
import importlib.util
assert importlib.util.find_spec('myoctl._bench') is None, 'the benchmark module must not be installed'
print('imported', myoctl.__file__)" ${STAGE_DIR})
