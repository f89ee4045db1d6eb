#include <gtest/gtest.h>

#include "gp_test_util.h"
#include "myoctl/core/archive.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/linear_kernel.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp {
namespace {

constexpr Index kD = 5, kM = 3;

SEKernel kernel5() { return SEKernel(Vector::Constant(kD, 0.8), 1.0, 1e-3); }

struct Stream {
  Rng rng;
  explicit Stream(std::uint64_t seed) : rng(seed) {}
  void next(Vector& x, Vector& y) {
    x = rng.uniform_vector(kD, -1, 1);
    Matrix X = x.transpose();
    y = test::smooth_targets(X, kM, 0.03, rng).row(0).transpose();
  }
};

IncrementalGPConfig settings(UpdateMode mode, DropPolicy drop, Index max_points) {
  IncrementalGPConfig s;
  s.max_points = max_points;
  s.n_outputs = kM;
  s.mode = mode;
  s.drop = drop;
  return s;
}

Matrix query_points(std::uint64_t seed) {
  Rng rng(seed);
  return test::uniform_matrix(40, kD, -1.1, 1.1, rng);
}

std::string config_name(UpdateMode m, DropPolicy p) { return to_string(m) + "/" + to_string(p); }

TEST(IncrementalGP, AddOneByOneEqualsTheExactGP) {
  for (const auto& [mode, drop] : test::kModeDropConfigs) {
    IncrementalGP g(kernel5(), settings(mode, drop, 120));
    Stream s(1);
    Vector x, y;
    for (int i = 0; i < 120; ++i) {
      s.next(x, y);
      g.add(x, y);
    }
    const auto a = test::agreement_with_exact(g, kernel5(), g.X(), g.Y(), query_points(2));
    EXPECT_LT(a.mean, 1e-10) << config_name(mode, drop);
    EXPECT_LT(a.variance, 1e-10) << config_name(mode, drop);
  }
}

TEST(IncrementalGP, MatchesExactGPAfterAThousandMixedAddReplaceRemoveOperations) {
  for (const auto& [mode, drop] : test::kModeDropConfigs) {
    IncrementalGP g(kernel5(), settings(mode, drop, 500));
    Stream s(3);
    Matrix X0(450, kD), Y0(450, kM);
    Vector x, y;
    for (Index i = 0; i < 450; ++i) {
      s.next(x, y);
      X0.row(i) = x.transpose();
      Y0.row(i) = y.transpose();
    }
    g.fit(X0, Y0);
    Rng ops(4);
    for (int op = 0; op < 1000; ++op) {
      s.next(x, y);
      const double u = ops.uniform();
      if (u < 0.4) {
        g.update(x, y);
      } else if (u < 0.7) {
        g.replace(static_cast<Index>(ops.integer(static_cast<std::uint64_t>(g.size()))), x, y);
      } else if (u < 0.85 && g.size() < g.max_points()) {
        g.add(x, y);
      } else if (g.size() > 400) {
        g.remove(static_cast<Index>(ops.integer(static_cast<std::uint64_t>(g.size()))));
      }
    }
    const auto a = test::agreement_with_exact(g, kernel5(), g.X(), g.Y(), query_points(5));
    EXPECT_LT(a.mean, 1e-8) << config_name(mode, drop);
    EXPECT_LT(a.variance, 1e-8) << config_name(mode, drop);
  }
}

TEST(IncrementalGP, MatchesExactGPAfterTwentyThousandUpdatesAtFiveHundredPoints) {
  struct Case {
    UpdateMode mode;
    Index refactor_every;
  };
  // (Drift without any refactor is measured by benchmarks/gp_bench.py.)
  for (const Case c : {Case{UpdateMode::kInverse, 1000}, Case{UpdateMode::kCholesky, 1000}}) {
    IncrementalGPConfig st = settings(c.mode, DropPolicy::kOldest, 500);
    st.refactor_every = c.refactor_every;
    IncrementalGP g(kernel5(), st);
    Stream s(6);
    Vector x, y;
    for (int i = 0; i < 500 + 20000; ++i) {
      s.next(x, y);
      g.update(x, y);
    }
    EXPECT_EQ(g.size(), 500);
    const auto a = test::agreement_with_exact(g, kernel5(), g.X(), g.Y(), query_points(7));
    EXPECT_LT(a.mean, 1e-6) << to_string(c.mode) << " refactor_every " << c.refactor_every;
    EXPECT_LT(a.variance, 1e-6) << to_string(c.mode) << " refactor_every " << c.refactor_every;
    if (c.refactor_every > 0) {
      EXPECT_GE(g.n_refactors(), 20);
    }
  }
}

TEST(IncrementalGP, ReplaceKeepsTheSlotAndRemoveShiftsLaterSlotsInBothModes) {
  for (const auto& [mode, drop] : test::kModeDropConfigs) {
    IncrementalGP g(kernel5(), settings(mode, drop, 30));
    Stream s(8);
    Vector x, y;
    for (int i = 0; i < 30; ++i) {
      s.next(x, y);
      g.add(x, y);
    }
    Matrix X = g.X(), Y = g.Y();
    s.next(x, y);
    g.replace(4, x, y);
    X.row(4) = x.transpose();
    Y.row(4) = y.transpose();
    EXPECT_EQ(g.X(), X);
    EXPECT_EQ(g.Y(), Y);
    g.remove(2);
    Matrix X2(29, kD), Y2(29, kM);
    X2 << X.topRows(2), X.bottomRows(27);
    Y2 << Y.topRows(2), Y.bottomRows(27);
    EXPECT_EQ(g.X(), X2);
    EXPECT_EQ(g.Y(), Y2);
    const auto a = test::agreement_with_exact(g, kernel5(), X2, Y2, query_points(9));
    EXPECT_LT(a.mean, 1e-10) << config_name(mode, drop);
    EXPECT_LT(a.variance, 1e-10) << config_name(mode, drop);
  }
}

TEST(IncrementalGP, OldestPolicyReplacesPointsInArrivalOrder) {
  for (UpdateMode mode : {UpdateMode::kInverse, UpdateMode::kCholesky}) {
    IncrementalGP g(kernel5(), settings(mode, DropPolicy::kOldest, 10));
    Stream s(10);
    Vector x, y;
    for (int i = 0; i < 10; ++i) {
      s.next(x, y);
      g.update(x, y);
    }
    for (Index expected : {0, 1, 2, 3}) {
      EXPECT_EQ(g.drop_index(), expected);
      s.next(x, y);
      g.update(x, y);
      EXPECT_EQ(Vector(g.X().row(expected).transpose()), x);
    }
  }
}

TEST(IncrementalGP, LeastChangePolicyDropsThePointWithTheSmallestLeaveOneOutResidual) {
  for (UpdateMode mode : {UpdateMode::kInverse, UpdateMode::kCholesky}) {
    IncrementalGP g(kernel5(), settings(mode, DropPolicy::kLeastChange, 25));
    Stream s(11);
    Vector x, y;
    for (int i = 0; i < 25 + 15; ++i) {  // 15 replacements exercise the score updates
      s.next(x, y);
      g.update(x, y);
    }
    // Brute force: refit without each point and measure its residual there.
    const Matrix X = g.X(), Y = g.Y();
    Index best = -1;
    double best_score = INFINITY;
    for (Index j = 0; j < X.rows(); ++j) {
      Matrix Xr(X.rows() - 1, kD), Yr(X.rows() - 1, kM);
      Xr << X.topRows(j), X.bottomRows(X.rows() - 1 - j);
      Yr << Y.topRows(j), Y.bottomRows(X.rows() - 1 - j);
      GaussianProcess loo(kernel5());
      loo.fit(Xr, Yr);
      const double score = (Y.row(j).transpose() - loo.predict(X.row(j).transpose()).mean).norm();
      if (score < best_score) {
        best_score = score;
        best = j;
      }
    }
    EXPECT_EQ(g.drop_index(), best) << to_string(mode);
  }
}

TEST(IncrementalGP, RefactorsEveryKUpdatesAndWhenTheCheapCheckFails) {
  for (UpdateMode mode : {UpdateMode::kInverse, UpdateMode::kCholesky}) {
    IncrementalGPConfig st = settings(mode, DropPolicy::kOldest, 40);
    st.refactor_every = 7;
    IncrementalGP g(kernel5(), st);
    Stream s(12);
    Vector x, y;
    for (int i = 0; i < 70; ++i) {
      s.next(x, y);
      g.update(x, y);
    }
    EXPECT_EQ(g.n_refactors(), 10) << to_string(mode);
    EXPECT_EQ(g.n_check_refactors(), 0) << to_string(mode);

    // Corrupt the prediction vector of a saved model: the first check after
    // loading must see it and rebuild.
    st.refactor_every = 0;
    IncrementalGP h(kernel5(), st);
    for (int i = 0; i < 40; ++i) {
      s.next(x, y);
      h.update(x, y);
    }
    const std::string path = test::temp_file("corrupt_" + to_string(mode) + ".bin");
    h.save(path);
    ASSERT_TRUE(test::scale_archive_matrix(path, mode == UpdateMode::kInverse ? "alpha" : "beta", 1.0 + 1e-3));
    auto bad = IncrementalGP::load(path);
    const auto before = test::agreement_with_exact(*bad, kernel5(), bad->X(), bad->Y(), query_points(13));
    EXPECT_GT(before.mean, 1e-7);
    s.next(x, y);
    bad->update(x, y);
    EXPECT_EQ(bad->n_check_refactors(), 1) << to_string(mode);
    const auto after = test::agreement_with_exact(*bad, kernel5(), bad->X(), bad->Y(), query_points(13));
    EXPECT_LT(after.mean, 1e-10) << to_string(mode);
    std::filesystem::remove(path);
  }
}

TEST(IncrementalGP, IllConditionedStreamNeitherStormsRefactorsNorLosesTheCholeskyModeAccuracy) {
  // A smooth trajectory with σ_n² = 1e-6: K_y is ill conditioned, and a single
  // inverse update already loses ~1e-5 of relative accuracy. The check must
  // widen instead of rebuilding on every update; the Cholesky mode stays
  // accurate.
  const Index D = 3, M = 2, N = 200;
  const SEKernel k(Vector::Constant(D, 1.0), 1.0, 1e-6);
  Rng rng(21);
  std::vector<Vector> xs, ys;
  Vector x = Vector::Zero(D), v = Vector::Zero(D);
  for (int i = 0; i < N + 1500; ++i) {
    v = 0.95 * v + 0.05 * rng.normal_vector(D);
    x = 0.99 * x + 0.1 * v;
    xs.push_back(x);
    Vector y(M);
    y << std::sin(3 * x[0]), std::cos(2 * x[1]);
    ys.push_back(y);
  }
  Matrix Xq(40, D);
  for (UpdateMode mode : {UpdateMode::kInverse, UpdateMode::kCholesky}) {
    IncrementalGPConfig st;
    st.max_points = N;
    st.n_outputs = M;
    st.mode = mode;
    IncrementalGP g(k, st);
    for (std::size_t i = 0; i < xs.size(); ++i) g.update(xs[i], ys[i]);
    EXPECT_LT(g.n_check_refactors(), 30) << to_string(mode);
    for (Index i = 0; i < Xq.rows(); ++i) Xq.row(i) = g.X().row((i * 5) % N) + 0.01 * rng.normal_vector(D).transpose();
    const auto a = test::agreement_with_exact(g, k, g.X(), g.Y(), Xq);
    if (mode == UpdateMode::kInverse) {
      EXPECT_LT(a.mean, 1e-3);
    } else {
      EXPECT_LT(a.mean, 1e-8);
      EXPECT_LT(a.variance, 1e-6);
      EXPECT_EQ(g.n_check_refactors(), 0);
    }
  }
}

TEST(IncrementalGP, VarianceIsNeverNegativeOnNearDuplicateInputs) {
  for (UpdateMode mode : {UpdateMode::kInverse, UpdateMode::kCholesky}) {
    IncrementalGPConfig st = settings(mode, DropPolicy::kOldest, 60);
    st.variance_floor = 1e-12;
    IncrementalGP g(SEKernel(Vector::Ones(kD), 1.0, 1e-10), st);
    Rng rng(14);
    Matrix base = test::uniform_matrix(3, kD, -1, 1, rng);
    Vector y = Vector::Zero(kM);
    for (int i = 0; i < 90; ++i) {  // 60 adds, 30 replaces, all near three points
      const Vector x = base.row(i % 3).transpose() + 1e-9 * rng.normal_vector(kD);
      y.setConstant(std::sin(static_cast<double>(i % 3)));
      g.update(x, y);
    }
    Vector mean(kM);
    for (int i = 0; i < 30; ++i) {
      const Vector x = base.row(i % 3).transpose() + 1e-9 * rng.normal_vector(kD);
      const double v = g.predict_into(x, mean);
      EXPECT_GE(v, 1e-12) << to_string(mode);
      EXPECT_TRUE(std::isfinite(v) && mean.allFinite()) << to_string(mode);
      EXPECT_NEAR(mean[0], std::sin(static_cast<double>(i % 3)), 1e-3) << to_string(mode);
    }
  }
}

TEST(IncrementalGP, BadInputIsRejectedByNameAndLeavesTheModelUnchanged) {
  IncrementalGP g(kernel5(), settings(UpdateMode::kInverse, DropPolicy::kOldest, 5));
  Stream s(15);
  Vector x, y;
  for (int i = 0; i < 5; ++i) {
    s.next(x, y);
    g.add(x, y);
  }
  const Vector q = Vector::Constant(kD, 0.2);
  const Prediction before = g.predict(q);
  Vector xn = x;
  xn[2] = NAN;
  try {
    g.update(xn, y);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x: must be finite"), std::string::npos) << e.what();
  }
  Vector yi = y;
  yi[1] = INFINITY;
  EXPECT_THROW(g.replace(0, x, yi), std::invalid_argument);
  EXPECT_THROW(g.update(x, Vector::Zero(2)), std::invalid_argument);
  EXPECT_THROW(g.replace(5, x, y), std::invalid_argument);
  EXPECT_THROW(g.remove(-1), std::invalid_argument);
  EXPECT_THROW(g.add(x, y), std::runtime_error);  // full
  EXPECT_THROW(g.predict(Vector::Zero(kD + 1)), std::invalid_argument);
  EXPECT_EQ(g.size(), 5);
  EXPECT_EQ(g.predict(q).mean, before.mean);
  EXPECT_EQ(g.predict(q).variance, before.variance);

  IncrementalGPConfig st = settings(UpdateMode::kInverse, DropPolicy::kOldest, 0);
  try {
    IncrementalGP bad(kernel5(), st);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_points"), std::string::npos) << e.what();
  }
  st.max_points = 10;
  try {
    IncrementalGP bad(SEKernel(Vector::Ones(kD), 1.0, 0.0), st);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("noise_var"), std::string::npos) << e.what();
  }
  EXPECT_THROW(IncrementalGP(LinearKernel(1.0, 0.1), st), std::invalid_argument);  // n_inputs needed
  st.n_inputs = 3;
  IncrementalGP linear(LinearKernel(1.0, 0.1), st);
  EXPECT_EQ(linear.n_inputs(), 3);
  EXPECT_THROW(parse_update_mode("mode", "qr"), std::invalid_argument);
}

TEST(IncrementalGP, SaveLoadRoundTripGivesIdenticalPredictionsAndIdenticalFutures) {
  for (const auto& [mode, drop] : test::kModeDropConfigs) {
    IncrementalGP g(kernel5(), settings(mode, drop, 30));
    Stream s(16);
    Vector x, y;
    for (int i = 0; i < 45; ++i) {  // ends with a pending rank-2 correction in inverse mode
      s.next(x, y);
      g.update(x, y);
    }
    const std::string path = test::temp_file("incremental.bin");
    g.save(path);
    auto h = IncrementalGP::load(path);
    const Matrix Xq = query_points(17);
    Vector m1(kM), m2(kM);
    for (int round = 0; round < 2; ++round) {
      for (Index i = 0; i < Xq.rows(); ++i) {
        const double v1 = g.predict_into(Xq.row(i).transpose(), m1);
        const double v2 = h->predict_into(Xq.row(i).transpose(), m2);
        ASSERT_EQ(m1, m2) << config_name(mode, drop);
        ASSERT_EQ(v1, v2) << config_name(mode, drop);
      }
      for (int i = 0; i < 10; ++i) {
        s.next(x, y);
        g.update(x, y);
        h->update(x, y);
      }
    }
    std::filesystem::remove(path);
  }
}

TEST(IncrementalGP, AnotherVersionOrATruncatedFileIsAClearError) {
  const std::string path = test::temp_file("incremental_version.bin");
  ArchiveWriter w("IncrementalGP", 3);  // a version after this build's (2)
  w.put("n", std::int64_t{0});
  w.save(path);
  try {
    IncrementalGP::load(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("version 3 is not supported"), std::string::npos) << e.what();
  }
  IncrementalGP g(kernel5(), settings(UpdateMode::kCholesky, DropPolicy::kOldest, 20));
  Stream s(18);
  Vector x, y;
  for (int i = 0; i < 20; ++i) {
    s.next(x, y);
    g.update(x, y);
  }
  g.save(path);
  test::truncate_file(path, 0.6);
  try {
    IncrementalGP::load(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(IncrementalGP, IsRegisteredAsAnOnlineRegressor) {
  auto m = make_regressor("incremental_gp", 2, 1, {{"max_points", 30}, {"mode", "cholesky"}, {"drop", "least_change"}, {"lengthscale", 0.5}});
  EXPECT_EQ(m->name(), "incremental_gp");
  auto* g = dynamic_cast<IncrementalGP*>(m.get());
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->settings().mode, UpdateMode::kCholesky);
  EXPECT_EQ(g->settings().drop, DropPolicy::kLeastChange);
  EXPECT_EQ(dynamic_cast<IncrementalGP&>(*make_regressor("incremental_gp", 2, 1, {{"hyperparameters", "given"}})).settings().mode,
            IncrementalGPConfig().mode);
  EXPECT_EQ(g->max_points(), 30);
  // The registry's own defaults (incremental_gp.h): 1,000 points, rebuilt in the background.
  const auto d = make_regressor("incremental_gp", 2, 1, {{"hyperparameters", "given"}});
  EXPECT_EQ(dynamic_cast<IncrementalGP&>(*d).settings().max_points, 1000);
  EXPECT_EQ(dynamic_cast<IncrementalGP&>(*d).settings().refactor_lag, 400);
  Rng rng(19);
  for (int i = 0; i < 50; ++i) {
    const Vector x = rng.uniform_vector(2, -1, 1);
    m->update(x, Vector::Constant(1, std::sin(3 * x[0])));
  }
  const std::string path = test::temp_file("incremental_registry.bin");
  m->save(path);
  auto loaded = load_regressor(path);
  EXPECT_EQ(loaded->name(), "incremental_gp");
  EXPECT_EQ(loaded->predict(Vector::Constant(2, 0.1)).mean, m->predict(Vector::Constant(2, 0.1)).mean);
  EXPECT_THROW(make_regressor("incremental_gp", 2, 1, {{"max_point", 30}}), std::invalid_argument);
  EXPECT_THROW(make_regressor("incremental_gp", 2, 1, {{"max_points", 2.5}}), std::invalid_argument);
  EXPECT_THROW(make_regressor("incremental_gp", 2, 1, {{"mode", "qr"}}), std::invalid_argument);
  EXPECT_THROW(make_regressor("incremental_gp", 2, 1, {{"mode", 1}}), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace myoctl::gp
