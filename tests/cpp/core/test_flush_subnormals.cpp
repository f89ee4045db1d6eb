// FlushSubnormals: subnormal results read as 0 while the object lives, the
// thread's previous mode comes back after it, a thread already running is
// untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "myoctl/core/flush_subnormals.h"

namespace myoctl {
namespace {

// volatile: the products are computed at run time, under the current mode.
double tiny_product() {
  volatile double a = std::numeric_limits<double>::min();  // smallest normal
  volatile double b = 0.25;
  return a * b;  // subnormal in IEEE arithmetic
}

TEST(FlushSubnormals, FlushesWhileAliveAndRestoresTheModeAfter) {
  if (!FlushSubnormals::active()) GTEST_SKIP() << "this target does not flush";
  ASSERT_EQ(std::fpclassify(tiny_product()), FP_SUBNORMAL);
  // A thread started before the flush computes while it is on.
  std::mutex m;
  std::condition_variable cv;
  bool go = false;
  double other = 0.0;
  std::thread running([&] {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return go; });
    other = tiny_product();
  });
  {
    const FlushSubnormals flush;
    EXPECT_EQ(tiny_product(), 0.0);
    {
      const FlushSubnormals nested;
      EXPECT_EQ(tiny_product(), 0.0);
    }
    EXPECT_EQ(tiny_product(), 0.0);  // the outer object still flushes
    // The control register is per thread: the running thread computes as IEEE.
    {
      const std::lock_guard<std::mutex> lock(m);
      go = true;
    }
    cv.notify_one();
    running.join();
  }
  // Classified after the flush: with denormals-are-zero on, even reading a
  // subnormal input sees 0.
  EXPECT_EQ(std::fpclassify(other), FP_SUBNORMAL);
  EXPECT_EQ(std::fpclassify(tiny_product()), FP_SUBNORMAL);
}

}  // namespace
}  // namespace myoctl
