#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../support/file_bytes.h"
#include "../support/scratch_path.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/core/rng.h"
#include "myoctl/gp/lwpr.h"

namespace myoctl::gp {
namespace {

Vector v1(double a) { return Vector::Constant(1, a); }

// One field, one projection, fixed metric, no forgetting: what Table 3 of the
// paper gives by hand.
LwprConfig by_hand() {
  LwprConfig c;
  c.n_inputs = 1;
  c.n_outputs = 1;
  c.init_d = 1.0;
  c.learning_rate = 0.0;
  c.forgetting = c.final_forgetting = 1.0;
  c.init_projections = c.max_projections = 1;
  c.w_gen = 0.5;
  c.w_cutoff = 1e-3;
  c.bound = 1.0;
  return c;
}

TEST(LWPR, HandComputedSingleFieldUpdates) {
  LWPR m(by_hand());
  m.update(v1(0.0), v1(1.0));  // creates the field at 0: x0 = 0, beta0 = 1, W = 1
  ASSERT_EQ(m.n_receptive_fields(0), 1);
  EXPECT_EQ(m.weight_sum(0, 0), 1.0);
  EXPECT_EQ(m.center(0, 0)[0], 0.0);
  // w = exp(-1/2 * 1 * 0.5^2) > w_gen: no new field.
  m.update(v1(0.5), v1(2.0));
  ASSERT_EQ(m.n_receptive_fields(0), 1);
  const double w = std::exp(-0.125);
  EXPECT_DOUBLE_EQ(m.weight_sum(0, 0), 1.0 + w);
  // x0 = 0.5 w / (1 + w), beta0 = (1 + 2 w) / (1 + w); z = 0.5 / (1 + w), res = 1 / (1 + w), so
  // u = w z res > 0, s = z, beta1 = SR / SS = res / z = 2 and p1 = SZ / SS = 1: the line through both points.
  Vector mean(1);
  m.predict_mean_into(v1(0.25), mean);
  EXPECT_NEAR(mean[0], 1.5, 1e-12);
  m.predict_mean_into(v1(-0.5), mean);
  EXPECT_NEAR(mean[0], 0.0, 1e-12);
  // At x = 2 the line says 5; the field has learned targets in [1, 2] and bound = 1 clips it to 2 + 1.
  m.predict_mean_into(v1(2.0), mean);
  EXPECT_DOUBLE_EQ(mean[0], 3.0);
  // Far away no field is active: the running mean of the targets.
  m.predict_mean_into(v1(100.0), mean);
  EXPECT_DOUBLE_EQ(mean[0], 1.5);
  // A sample below w_gen everywhere makes a second field there.
  m.update(v1(3.0), v1(0.0));
  EXPECT_EQ(m.n_receptive_fields(0), 2);
  EXPECT_EQ(m.center(0, 1)[0], 3.0);
}

TEST(LWPR, ForgettingDiscountsOldSamplesAndAnneals) {
  LwprConfig c = by_hand();
  c.forgetting = 0.5;
  c.final_forgetting = 1.0;
  c.forgetting_tau = 0.0;  // lambda jumps to 1 after the first update
  LWPR m(c);
  m.update(v1(0.0), v1(1.0));
  m.update(v1(0.0), v1(3.0));  // lambda = 1 now: W = 1 + 1
  EXPECT_DOUBLE_EQ(m.weight_sum(0, 0), 2.0);
  c.forgetting_tau = 1.0;  // lambda stays 0.5
  LWPR k(c);
  k.update(v1(0.0), v1(1.0));
  k.update(v1(0.0), v1(3.0));
  EXPECT_DOUBLE_EQ(k.weight_sum(0, 0), 1.5);
  Vector mean(1);
  k.predict_mean_into(v1(0.0), mean);
  EXPECT_NEAR(mean[0], (0.5 * 1.0 + 3.0) / 1.5, 1e-12);  // the forgotten weighted mean
}

double sine_nmse(const LwprConfig& c, Index* fields) {
  LWPR m(c);
  Rng rng(3);
  for (int i = 0; i < 5000; ++i) {
    const double x = rng.uniform(-M_PI, M_PI);
    m.update(v1(x), v1(std::sin(2 * x) + 0.05 * rng.normal()));
  }
  double se = 0.0, var = 0.0;
  Vector mean(1);
  for (int i = 0; i < 200; ++i) {
    const double x = -M_PI + 2 * M_PI * i / 199.0;
    m.predict_mean_into(v1(x), mean);
    se += std::pow(mean[0] - std::sin(2 * x), 2);
    var += std::pow(std::sin(2 * x), 2);
  }
  if (fields != nullptr) *fields = m.n_receptive_fields(0);
  return se / var;
}

TEST(LWPR, LearnsAOneDimensionalFunctionAndAdaptsATooWideMetric) {
  LwprConfig c;
  c.init_d = 1.0;  // fields too wide for sin(2x)
  Index fields = 0;
  const double adapted = sine_nmse(c, &fields);
  EXPECT_LT(adapted, 0.1);
  EXPECT_GT(fields, 3);
  c.learning_rate = 0.0;
  const double fixed = sine_nmse(c, nullptr);
  EXPECT_GT(fixed, 0.3);  // without the metric step the wide fields cannot follow the sine
  c.init_d = 25.0;        // a good width: fine either way
  EXPECT_LT(sine_nmse(c, nullptr), 0.01);
}

TEST(LWPR, ALinearFunctionIsFittedByOneFieldWithFullProjections) {
  LwprConfig c;
  c.n_inputs = 2;
  c.init_d = 1e-3;  // one field covers the data
  c.learning_rate = 0.0;
  c.init_projections = 2;
  LWPR m(c);
  Rng rng(4);
  for (int i = 0; i < 3000; ++i) {
    const Vector x = rng.uniform_vector(2, -1, 1);
    m.update(x, v1(1.0 + 2.0 * x[0] - 3.0 * x[1]));
  }
  EXPECT_EQ(m.n_receptive_fields(0), 1);
  Vector mean(1);
  for (int i = 0; i < 20; ++i) {
    const Vector x = rng.uniform_vector(2, -0.8, 0.8);
    m.predict_mean_into(x, mean);
    // Incremental PLS mixes statistics gathered along earlier directions u_r; they fade with the forgetting.
    EXPECT_NEAR(mean[0], 1.0 + 2.0 * x[0] - 3.0 * x[1], 0.05);
  }
}

TEST(LWPR, FieldsAreBoundedAndPrunedAndPredictionsStayInRange) {
  LwprConfig c;
  c.n_inputs = 3;
  c.n_outputs = 2;
  c.init_d = 4.0;
  c.max_receptive_fields = 5;
  LWPR m(c);
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    const Vector x = rng.uniform_vector(3, -3, 3);
    Vector y(2);
    y << std::sin(x[0]) * x[1], x.squaredNorm() > 4 ? 1.0 : -1.0;
    m.update(x, y);
  }
  for (Index o = 0; o < 2; ++o) EXPECT_LE(m.n_receptive_fields(o), 5);
  Vector mean(2);
  for (int i = 0; i < 500; ++i) {
    m.predict_mean_into(rng.uniform_vector(3, -30, 30), mean);
    // Every field predicts within its targets' range +- 1x it: |y0| <= 3 * 3, |y1| <= 3.
    EXPECT_LE(std::abs(mean[0]), 9.0 + 1e-9);
    EXPECT_LE(std::abs(mean[1]), 3.0 + 1e-9);
  }
  // Two fields both above w_prune: one goes.
  LwprConfig p = by_hand();
  p.w_gen = 0.96;
  p.w_prune = 0.97;
  LWPR q(p);
  q.update(v1(0.0), v1(0.0));
  q.update(v1(0.3), v1(0.0));  // w = exp(-0.045) = 0.956 < w_gen: a second field
  ASSERT_EQ(q.n_receptive_fields(0), 2);
  q.update(v1(0.15), v1(0.0));  // both fields at w = 0.989 > w_prune
  EXPECT_EQ(q.n_receptive_fields(0), 1);
}

// Three fields at 0, 3 and 6 (the bound), the one at 3 least recently the
// most activated; then a sample at 30, far from every field.
std::vector<double> centres_after_a_new_region(LWPR& m) {
  for (int pass = 0; pass < 3; ++pass) {
    for (const double x : {0.0, 3.0, 6.0}) m.update(v1(x), v1(1.0 + x / 3.0));
  }
  m.update(v1(0.0), v1(1.0));
  m.update(v1(6.0), v1(3.0));
  m.update(v1(30.0), v1(4.0));
  std::vector<double> c;
  for (Index k = 0; k < m.n_receptive_fields(0); ++k) c.push_back(m.center(0, k)[0]);
  std::sort(c.begin(), c.end());
  return c;
}

TEST(LWPR, AtTheBoundANewRegionReplacesTheFieldLeastRecentlyTheMostActivated) {
  LwprConfig c = by_hand();
  c.max_receptive_fields = 3;
  LWPR m(c);
  EXPECT_EQ(centres_after_a_new_region(m), (std::vector<double>{0.0, 6.0, 30.0}));
  Vector mean(1);
  for (const auto& [x, y] : {std::pair{0.0, 1.0}, std::pair{6.0, 3.0}, std::pair{30.0, 4.0}}) {
    m.predict_mean_into(v1(x), mean);
    EXPECT_NEAR(mean[0], y, 1e-9) << x;
  }
  // Without replacement the bound keeps the old fields, and the new region,
  // which none reaches, is predicted by the targets' running mean however
  // often it is learned.
  c.replace_at_bound = false;
  LWPR keep(c);
  EXPECT_EQ(centres_after_a_new_region(keep), (std::vector<double>{0.0, 3.0, 6.0}));
  for (int i = 0; i < 20; ++i) keep.update(v1(30.0), v1(4.0));
  keep.predict_mean_into(v1(30.0), mean);
  EXPECT_LT(mean[0], 3.5);
  // The registry's option.
  auto r = make_regressor("lwpr", 1, 1, {{"hyperparameters", std::string("given")}, {"replace_at_bound", false},
                                         {"max_receptive_fields", std::int64_t{3}}});
  EXPECT_FALSE(static_cast<const LWPR&>(*r).config().replace_at_bound);
}

TEST(LWPR, SaveLoadRoundTripsExactly) {
  LwprConfig c;
  c.n_inputs = 2;
  c.n_outputs = 2;
  c.init_d = 3.0;
  c.max_receptive_fields = 3;  // the bound is reached: the loaded model must replace the same fields
  LWPR m(c);
  Rng rng(6);
  for (int i = 0; i < 300; ++i) {
    const Vector x = rng.uniform_vector(2, -1, 1);
    m.update(x, Vector::Constant(2, std::cos(3 * x[0]) + x[1]));
  }
  ASSERT_EQ(m.n_receptive_fields(0), 3);
  const std::string a = test::scratch_path("lwpr_a.bin");
  const std::string b = test::scratch_path("lwpr_b.bin");
  m.save(a);
  auto loaded = load_regressor(a);
  ASSERT_EQ(loaded->name(), "lwpr");
  loaded->save(b);
  EXPECT_EQ(test::read_file(a), test::read_file(b));
  Vector p1(2), p2(2);
  for (int i = 0; i < 50; ++i) {
    const Vector x = rng.uniform_vector(2, -1, 1);
    const double v1_ = m.predict_into(x, p1);
    const double v2_ = loaded->predict_into(x, p2);
    EXPECT_EQ(p1, p2);
    EXPECT_EQ(v1_, v2_);
    m.update(x, p1);
    loaded->update(x, p1);
  }
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(LWPR, RejectsBadArgumentsAndSettingsByName) {
  LWPR m(by_hand());
  Vector mean(1);
  EXPECT_THROW(m.update(Vector::Zero(2), v1(0.0)), std::invalid_argument);
  EXPECT_THROW(m.update(v1(0.0), Vector::Zero(2)), std::invalid_argument);
  EXPECT_THROW(m.update(v1(std::numeric_limits<double>::quiet_NaN()), v1(0.0)), std::invalid_argument);
  EXPECT_THROW(m.update(v1(0.0), v1(1e300)), std::invalid_argument);
  EXPECT_THROW(m.predict_mean_into(v1(1e300), mean), std::invalid_argument);
  EXPECT_EQ(m.n_updates(), 0);
  EXPECT_EQ(m.n_receptive_fields(0), 0);
  EXPECT_THROW(m.n_receptive_fields(1), std::invalid_argument);
  auto expect_named = [](LwprConfig c, const char* name) {
    try {
      LWPR bad(c);
      FAIL() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  LwprConfig c;
  c.init_d = 0.0;
  expect_named(c, "init_d");
  c = LwprConfig{};
  c.w_prune = 0.05;
  expect_named(c, "w_prune");
  c = LwprConfig{};
  c.w_cutoff = 0.2;
  expect_named(c, "w_cutoff");
  c = LwprConfig{};
  c.final_forgetting = 0.5;
  expect_named(c, "final_forgetting");
  c = LwprConfig{};
  c.max_projections = 2;
  expect_named(c, "max_projections");
  EXPECT_THROW(make_regressor("lwpr", 2, 1, {{"init_dd", 1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::gp
