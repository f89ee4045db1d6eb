# The headers nearly every GoogleTest file includes, precompiled once per test
# executable. Parsing GoogleTest and Eigen's dense modules took about 2.5 s of
# each test file's compile here, and there are some 70 test files: on CI's two
# cores that is over a minute of every build that compiles the suite (`make
# test`, and again under the sanitizers). Only external, stable headers: a
# change to a myoctl header never rebuilds the precompiled one.
function(myoctl_precompile_test_headers target)
  target_precompile_headers(${target} PRIVATE
    <gtest/gtest.h>
    <Eigen/Dense>
    <algorithm>
    <cmath>
    <filesystem>
    <limits>
    <string>
    <vector>)
endfunction()
