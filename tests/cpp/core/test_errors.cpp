#include <gtest/gtest.h>

#include <limits>

#include "myoctl/core/errors.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/se_kernel.h"
#include "myoctl/reservoir/ridge_readout.h"

namespace myoctl {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Errors, SizeMismatchNamesArgumentAndBothSizes) {
  EXPECT_EQ(message_of([] { check_size("x", 19, 20); }), "x: wrong size: expected 20, got 19");
  EXPECT_NO_THROW(check_size("x", 3, 3));
}

TEST(Errors, NonFiniteEntryIsLocated) {
  Vector v = Vector::Zero(4);
  v[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message_of([&] { check_finite("y", v); }), "y: must be finite, found nan at index 2");
  Matrix m = Matrix::Zero(2, 3);
  m(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message_of([&] { check_finite("X", m); }), "X: must be finite, found inf at (1, 2)");
}

TEST(Errors, RangeChecksRejectNaN) {
  EXPECT_THROW(check_positive("noise_var", 0.0), std::invalid_argument);
  EXPECT_THROW(check_positive("noise_var", std::nan("")), std::invalid_argument);
  EXPECT_NO_THROW(check_positive("noise_var", 1e-12));
  EXPECT_THROW(check_in_range("sparsity", 1.5, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(check_in_range("sparsity", std::nan(""), 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(check_non_negative("dead_time", -1e-9), std::invalid_argument);
  EXPECT_THROW(check_at_least("max_points", 0, 1), std::invalid_argument);
}

TEST(Errors, ShapeMessageShowsExpectedAndActual) {
  Matrix m = Matrix::Zero(2, 3);
  EXPECT_EQ(message_of([&] { check_shape("X", m, -1, 4); }), "X: wrong shape: expected (any, 4), got (2, 3)");
  EXPECT_NO_THROW(check_shape("X", m, 2, -1));
}

// A call the object is not ready for is a StateError (a std::logic_error),
// never a std::runtime_error, which signals a failure.
TEST(StateError, IsWhatAnUnreadyModelThrows) {
  static_assert(std::is_base_of_v<std::logic_error, StateError>);
  const gp::SEKernel kernel(Vector::Ones(2), 1.0, 0.1);
  const gp::GaussianProcess unfitted(kernel);
  EXPECT_THROW(unfitted.predict(Vector::Zero(2)), StateError);
  EXPECT_THROW(unfitted.predict_mean(Vector::Zero(2)), StateError);
  gp::IncrementalGPConfig c;
  c.max_points = 5;
  const gp::IncrementalGP empty(kernel, c);
  EXPECT_THROW(empty.drop_index(), StateError);
  reservoir::RidgeConfig r;
  r.n_features = 3;
  const reservoir::RidgeReadout readout(r);
  EXPECT_THROW(readout.predict(Matrix::Ones(2, 3)), StateError);
}

}  // namespace
}  // namespace myoctl
