# ctest script: stage-install myoctl, build the standalone example against it
# with find_package(myoctl), then run it. Fails on the first failing step.
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)

file(REMOVE_RECURSE ${STAGE_DIR} ${STAGE_DIR}-example)
run_step(${CMAKE_COMMAND} --install ${MYOCTL_BINARY_DIR} --prefix ${STAGE_DIR})
run_step(${CMAKE_COMMAND} -S ${EXAMPLE_SOURCE_DIR} -B ${STAGE_DIR}-example
         -DCMAKE_PREFIX_PATH=${STAGE_DIR} -DCMAKE_BUILD_TYPE=Release)
run_step(${CMAKE_COMMAND} --build ${STAGE_DIR}-example)
# The staged library finds the staged models relative to itself.
run_step(${STAGE_DIR}-example/myoctl_controller arm2_muscle4)
