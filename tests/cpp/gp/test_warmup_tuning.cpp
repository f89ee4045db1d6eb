// The registry's hyperparameter warm-up: WarmupTunedRegressor's phases, its
// equality with a model tuned up front, the tuners, the options.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>

#include "../support/scratch_path.h"
#include "myoctl/core/errors.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/core/rng.h"
#include "myoctl/core/stream_evaluation.h"
#include "myoctl/core/warmup_tuned_regressor.h"
#include "myoctl/gp/hyperparameters.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/lwpr.h"
#include "myoctl/gp/se_kernel.h"
#include "myoctl/gp/warmup_tuning.h"

namespace myoctl::gp {
namespace {

using Phase = WarmupTunedRegressor::Phase;

struct Stream {
  Matrix X, Y;
};

// y = sin(3 x0) x1 + noise, x2 irrelevant: a stream where the kernel matters.
Stream make_stream(Index T, std::uint64_t seed) {
  Rng rng(seed);
  Stream s{Matrix(T, 3), Matrix(T, 1)};
  for (Index t = 0; t < T; ++t) {
    s.X.row(t) << rng.normal(), rng.normal(), rng.normal();
    s.Y(t, 0) = std::sin(3.0 * s.X(t, 0)) * s.X(t, 1) + 0.05 * rng.normal();
  }
  return s;
}

WarmupTunedRegressor& as_warmup(OnlineRegressor& m) { return dynamic_cast<WarmupTunedRegressor&>(m); }

RegressorOptions with(RegressorOptions o, const RegressorOptions& more) {
  for (const auto& [k, v] : more) o[k] = v;
  return o;
}

double nmse(const Matrix& P, const Matrix& Y, Index from) {
  const Index n = Y.rows() - from;
  const auto T = Y.bottomRows(n).array();
  const double var = (T - T.mean()).square().mean();
  return (P.bottomRows(n).array() - T).square().mean() / var;
}

TEST(WarmupTuning, RegistryDefaultsTuneTheGpFamilyAndLwprUnlessAHyperparameterIsGiven) {
  for (const char* name : {"incremental_gp", "local_gp_set", "ssgpr", "lwpr"}) {
    auto m = make_regressor(name, 3, 1);
    ASSERT_NE(dynamic_cast<WarmupTunedRegressor*>(m.get()), nullptr) << name;
    EXPECT_EQ(m->name(), name);
    EXPECT_EQ(as_warmup(*m).phase(), Phase::kWarmingUp);
    auto given = make_regressor(name, 3, 1, {{"hyperparameters", std::string("given")}});
    EXPECT_EQ(dynamic_cast<WarmupTunedRegressor*>(given.get()), nullptr) << name;
  }
  EXPECT_NE(dynamic_cast<IncrementalGP*>(make_regressor("incremental_gp", 3, 1, {{"lengthscale", 0.5}}).get()), nullptr);
  EXPECT_NE(dynamic_cast<LWPR*>(make_regressor("lwpr", 3, 1, {{"init_d", 0.5}}).get()), nullptr);
  // A given kernel with hyperparameters="warmup" is the fit's start: still tuned.
  auto start = make_regressor("ssgpr", 3, 1, {{"lengthscale", 0.5}, {"hyperparameters", std::string("warmup")}});
  EXPECT_NE(dynamic_cast<WarmupTunedRegressor*>(start.get()), nullptr);
  // The first early fit: 25 samples (lag 25), the local GPs' 100 (lag 50), LWPR's 100 (lag 100).
  for (const auto& [name, samples, lag] : {std::tuple{"incremental_gp", 25, 25}, std::tuple{"ssgpr", 25, 25},
                                           std::tuple{"local_gp_set", 100, 50}, std::tuple{"lwpr", 100, 100}}) {
    auto d = make_regressor(name, 3, 1);
    EXPECT_EQ(as_warmup(*d).config().first_samples, samples) << name;
    EXPECT_EQ(as_warmup(*d).config().first_lag, lag) << name;
  }
  // The provisional kernel: lengthscale sqrt(D) unless one is given (then it is the provisional's and the start).
  for (const Index D : {Index{1}, Index{3}, Index{21}}) {
    auto d = make_regressor("incremental_gp", D, 1);
    const auto& k = dynamic_cast<const SEKernel&>(dynamic_cast<const IncrementalGP&>(as_warmup(*d).current()).kernel());
    EXPECT_EQ(k.lengthscales(), Vector::Constant(D, std::sqrt(static_cast<double>(D)))) << D;
  }
  auto given_start = make_regressor("incremental_gp", 3, 1, {{"lengthscale", 0.5}, {"hyperparameters", std::string("warmup")}});
  EXPECT_EQ(dynamic_cast<const SEKernel&>(dynamic_cast<const IncrementalGP&>(as_warmup(*given_start).current()).kernel())
                .lengthscales(),
            Vector::Constant(3, 0.5));
  EXPECT_THROW(provisional_lengthscale(0), std::invalid_argument);
  // The reservoirs are not tuned (their defaults work on a standardised stream).
  EXPECT_EQ(dynamic_cast<WarmupTunedRegressor*>(make_regressor("pcesn", 3, 1).get()), nullptr);
}

// Population standard deviation of column j of the first n rows (the tuner's unit of lengthscale).
double column_sd(const Matrix& X, Index n, Index j) {
  const auto c = X.col(j).head(n).array();
  return std::sqrt((c - c.mean()).square().mean());
}

TEST(WarmupTuning, TheLengthscaleUpperBoundIsASetting) {
  const Stream s = make_stream(60, 4);
  const RegressorOptions free = fit_se_kernel_options(s.X, s.Y, {40, 0.3});
  const RegressorOptions bounded = fit_se_kernel_options(s.X, s.Y, {40, 0.3, 5.0});
  const auto& lf = std::get<std::vector<double>>(free.at("lengthscales"));
  const auto& lb = std::get<std::vector<double>>(bounded.at("lengthscales"));
  const double sd2 = column_sd(s.X, 60, 2);
  EXPECT_GT(lf[2], 20.0 * sd2);  // x2 is irrelevant: unbounded, the fit lets it go
  for (Index j = 0; j < 3; ++j) EXPECT_LE(lb[j], 5.0 * column_sd(s.X, 60, j) * (1 + 1e-12)) << j;
  for (const double bad : {0.3, 0.1, std::numeric_limits<double>::infinity()}) {
    try {
      fit_se_kernel_options(s.X, s.Y, {40, 0.3, bad});
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("max_lengthscale"), std::string::npos) << e.what();
    }
  }
}

// The local GPs' early fits bound every lengthscale at 10 standard deviations, their final fit and the other
// learners' early fits at 1000: an early fit with x2 irrelevant lets x2 go beyond 10 only in the latter.
TEST(WarmupTuning, TheLocalGpsEarlyFitsKeepEveryInputInView) {
  const Stream s = make_stream(200, 3);
  const RegressorOptions o{{"warmup_first_samples", std::int64_t{40}}, {"warmup_first_lag", std::int64_t{10}},
                           {"warmup_samples", std::int64_t{80}}, {"warmup_stride", std::int64_t{1}},
                           {"warmup_lag", std::int64_t{10}}, {"warmup_evaluations", std::int64_t{40}}};
  const auto x2_after = [&](const char* name, const RegressorOptions& options, int stage) {
    auto m = make_regressor(name, 3, 1, options);
    auto& w = as_warmup(*m);
    for (Index t = 0; t < s.X.rows() && w.stage() < stage; ++t) m->update(s.X.row(t).transpose(), s.Y.row(t).transpose());
    EXPECT_EQ(w.stage(), stage) << name;
    return std::get<std::vector<double>>(w.tuned_options().at("lengthscales"))[2];
  };
  const double early_sd = column_sd(s.X, 40, 2), final_sd = column_sd(s.X, 80, 2);
  EXPECT_LE(x2_after("local_gp_set", o, 1), 10.0 * early_sd * (1 + 1e-12));
  EXPECT_GT(x2_after("incremental_gp", o, 1), 10.0 * early_sd);
  EXPECT_GT(x2_after("local_gp_set", o, 2), 10.0 * final_sd);
  // Given, it is the early fits' bound of any learner.
  EXPECT_LE(x2_after("incremental_gp", with(o, {{"warmup_early_max_lengthscale", 10.0}}), 1),
            10.0 * early_sd * (1 + 1e-12));
}

TEST(WarmupTuning, BadOptionsNameTheOption) {
  const auto message = [](const RegressorOptions& o) {
    try {
      make_regressor("incremental_gp", 3, 1, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"hyperparameters", std::string("auto")}}).find("'hyperparameters'"), std::string::npos);
  EXPECT_NE(message({{"warmup_samples", std::int64_t{0}}}).find("'warmup_samples'"), std::string::npos);
  EXPECT_NE(message({{"warmup_samples", std::int64_t{1}}}).find("'warmup_samples'"), std::string::npos);
  EXPECT_NE(message({{"warmup_lag", std::int64_t{-1}}}).find("'warmup_lag'"), std::string::npos);
  EXPECT_NE(message({{"warmup_stride", std::int64_t{0}}}).find("'warmup_stride'"), std::string::npos);
  EXPECT_NE(message({{"warmup_first_samples", std::int64_t{1}}}).find("'warmup_first_samples'"), std::string::npos);
  EXPECT_NE(message({{"warmup_first_lag", std::int64_t{-2}}}).find("'warmup_first_lag'"), std::string::npos);
  EXPECT_NE(message({{"warmup_min_lengthscale", 0.0}}).find("'warmup_min_lengthscale'"), std::string::npos);
  EXPECT_NE(message({{"warmup_early_max_lengthscale", 0.2}}).find("'warmup_early_max_lengthscale'"), std::string::npos);
  EXPECT_NE(message({{"warmup_typo", 1.0}}).find("warmup_typo"), std::string::npos);
  EXPECT_NE(message({{"lengthscale", 1.0}, {"warmup_samples", std::int64_t{50}}}).find("hyperparameters=\"warmup\""),
            std::string::npos);
  // The learner's own options are checked when it is made, not at the swap.
  EXPECT_NE(message({{"max_points", std::int64_t{0}}}).find("'max_points'"), std::string::npos);
  EXPECT_THROW(make_regressor("lwpr", 3, 1, {{"warmup_evaluations", std::int64_t{5}}}), std::invalid_argument);
}

TEST(WarmupTuning, SwapsAtAFixedSampleToTheModelTunedUpFrontFedTheSameSamples) {
  const Stream s = make_stream(260, 1);
  // 50 samples fitted, every second of the first 100; the swap 60 samples later.
  const RegressorOptions o{{"max_points", std::int64_t{120}}, {"warmup_samples", std::int64_t{50}},
                           {"warmup_stride", std::int64_t{2}}, {"warmup_lag", std::int64_t{60}},
                           {"warmup_evaluations", std::int64_t{30}}, {"warmup_first_samples", std::int64_t{0}}};
  auto m = make_regressor("incremental_gp", 3, 1, o);
  auto& w = as_warmup(*m);
  // The reference: the provisional model (isotropic lengthscale sqrt(3)) for samples 0..159, then the tuned one
  // from sample 0.
  auto provisional = make_regressor("incremental_gp", 3, 1, {{"max_points", std::int64_t{120}},
                                                             {"lengthscale", std::sqrt(3.0)},
                                                             {"hyperparameters", std::string("given")}});
  Matrix fit_X(50, 3), fit_Y(50, 1);
  for (Index i = 0; i < 50; ++i) fit_X.row(i) = s.X.row(2 * i), fit_Y.row(i) = s.Y.row(2 * i);
  const RegressorOptions fitted = fit_se_kernel_options(fit_X, fit_Y, {30, 0.3});
  auto tuned = make_regressor("incremental_gp", 3, 1,
                              with(fitted, {{"max_points", std::int64_t{120}}, {"hyperparameters", std::string("given")}}));
  Vector a(1), b(1);
  for (Index t = 0; t < s.X.rows(); ++t) {
    const Vector x = s.X.row(t).transpose(), y = s.Y.row(t).transpose();
    const double va = m->predict_into(x, a);
    const double vb = (t <= 160 ? *provisional : *tuned).predict_into(x, b);
    ASSERT_EQ(a[0], b[0]) << "sample " << t;
    ASSERT_EQ(va, vb) << "sample " << t;
    EXPECT_EQ(w.phase(), t < 100 ? Phase::kWarmingUp : t <= 160 ? Phase::kTuning : Phase::kTuned) << t;
    m->update(x, y);
    provisional->update(x, y);
    tuned->update(x, y);
  }
  EXPECT_EQ(w.n_updates(), 260);
  EXPECT_EQ(w.tuned_options(), fitted);
  EXPECT_GT(w.tuning_seconds(), 0.0);
  EXPECT_GE(w.wait_seconds(), 0.0);
  const auto& kernel = dynamic_cast<const SEKernel&>(dynamic_cast<const IncrementalGP&>(w.current()).kernel());
  const auto& l = std::get<std::vector<double>>(fitted.at("lengthscales"));
  EXPECT_EQ(kernel.lengthscales(), Eigen::Map<const Vector>(l.data(), 3));
}

// A robot at rest for its first 30 samples (x repeated), then moving. The early fit (10 distinct samples, lag
// 10; no second one: 20 is not fewer than the final fit's 20) and the final one (every 3rd of 60 distinct
// samples, lag 15): each swap gives the model fitted on exactly
// those samples and fed every kept sample (the repeats are skipped until the final fit starts).
TEST(WarmupTuning, TwoFitsSkipRepeatsAndEachSwapGivesTheModelTunedOnItsSamples) {
  Stream s = make_stream(160, 9);
  for (Index t = 1; t < 30; ++t) {
    s.X.row(t) = s.X.row(0);
    s.Y(t, 0) = s.Y(0, 0) + 0.01 * static_cast<double>(t);  // the targets may change: x decides a repeat
  }
  const RegressorOption given = std::string("given");
  const RegressorOptions learner{{"max_points", std::int64_t{200}}};
  RegressorOptions o = with(learner, {{"warmup_first_samples", std::int64_t{10}}, {"warmup_first_lag", std::int64_t{10}},
                                      {"warmup_samples", std::int64_t{20}}, {"warmup_stride", std::int64_t{3}},
                                      {"warmup_lag", std::int64_t{15}}, {"warmup_evaluations", std::int64_t{20}}});
  auto m = make_regressor("incremental_gp", 3, 1, o);
  auto& w = as_warmup(*m);
  // Kept sample k: sample 0, then sample 29 + k. The early fit starts after sample 38 (10 kept) and swaps at
  // update 49; the final one starts after sample 88 (60 kept) and swaps at update 104.
  const auto kept = [](Index k) { return k == 0 ? Index{0} : 29 + k; };
  const auto fit_on = [&](Index points, Index stride) {
    Matrix X(points, 3), Y(points, 1);
    for (Index i = 0; i < points; ++i) X.row(i) = s.X.row(kept(i * stride)), Y.row(i) = s.Y.row(kept(i * stride));
    return fit_se_kernel_options(X, Y, {20, 0.3});
  };
  const auto fed = [&](const RegressorOptions& kernel, Index swap) {  // kept samples before the swap, then all
    auto r = make_regressor("incremental_gp", 3, 1, with(with(learner, kernel), {{"hyperparameters", given}}));
    for (Index t = 0; t < swap; ++t) {
      if (t == 0 || t >= 30) r->update(s.X.row(t).transpose(), s.Y.row(t).transpose());
    }
    return r;
  };
  auto ref0 = make_regressor("incremental_gp", 3, 1,
                             with(learner, {{"lengthscale", std::sqrt(3.0)}, {"hyperparameters", given}}));
  auto ref1 = fed(fit_on(10, 1), 49);
  auto ref2 = fed(fit_on(20, 3), 104);
  Vector a(1), b(1);
  for (Index t = 0; t < s.X.rows(); ++t) {
    const Vector x = s.X.row(t).transpose(), y = s.Y.row(t).transpose();
    OnlineRegressor& ref = t <= 49 ? *ref0 : t <= 104 ? *ref1 : *ref2;
    m->predict_into(x, a);
    ref.predict_into(x, b);
    ASSERT_EQ(a[0], b[0]) << "sample " << t;
    EXPECT_EQ(w.stage(), t <= 49 ? 0 : t <= 104 ? 1 : 2) << t;
    EXPECT_EQ(w.phase(), t <= 88 ? Phase::kWarmingUp : t <= 104 ? Phase::kTuning : Phase::kTuned) << t;
    m->update(x, y);
    ref0->update(x, y);
    if (t >= 49) ref1->update(x, y);
    if (t >= 104) ref2->update(x, y);
  }
  EXPECT_EQ(w.tuned_options(), fit_on(20, 3));
}

// The early fits double: 6 samples (lag 4), 12 (lag 8), 24 (lag 16), none at 48 (not fewer than the final
// fit's 40), then the final fit (every 2nd of 80, lag 10). Each swap gives the model fitted on the first
// samples of its fit and fed every sample before it; the stages count the swaps.
TEST(WarmupTuning, EarlyFitsDoubleUntilTheFinalFitAndEachSwapsInItsOwnModel) {
  const Stream s = make_stream(140, 13);
  const RegressorOptions learner{{"max_points", std::int64_t{200}}};
  auto m = make_regressor("incremental_gp", 3, 1,
                          with(learner, {{"warmup_first_samples", std::int64_t{6}}, {"warmup_first_lag", std::int64_t{4}},
                                         {"warmup_samples", std::int64_t{40}}, {"warmup_stride", std::int64_t{2}},
                                         {"warmup_lag", std::int64_t{10}}, {"warmup_evaluations", std::int64_t{15}}}));
  auto& w = as_warmup(*m);
  const auto fit_on = [&](Index points, Index stride) {
    Matrix X(points, 3), Y(points, 1);
    for (Index i = 0; i < points; ++i) X.row(i) = s.X.row(i * stride), Y.row(i) = s.Y.row(i * stride);
    return fit_se_kernel_options(X, Y, {15, 0.3});
  };
  // A fit starts after the update that keeps its last sample (6, 12, 24, 80 samples: updates 5, 11, 23, 79)
  // and swaps in at the update a lag later, before it learns: 10, 20, 40 (the 24-sample fit starts after update
  // 23 only if the 12-sample one has swapped: it has, at 20), 90; the prediction after a swap is the new model's.
  struct Swap {
    Index at;
    RegressorOptions kernel;
  };
  const std::vector<Swap> swaps{{10, fit_on(6, 1)}, {20, fit_on(12, 1)}, {40, fit_on(24, 1)}, {90, fit_on(40, 2)}};
  std::vector<std::unique_ptr<OnlineRegressor>> refs;
  refs.push_back(make_regressor("incremental_gp", 3, 1,
                                with(learner, {{"lengthscale", std::sqrt(3.0)}, {"hyperparameters", std::string("given")}})));
  for (const Swap& sw : swaps) {
    refs.push_back(make_regressor("incremental_gp", 3, 1,
                                  with(with(learner, sw.kernel), {{"hyperparameters", std::string("given")}})));
  }
  Vector a(1), b(1);
  for (Index t = 0; t < s.X.rows(); ++t) {
    const Vector x = s.X.row(t).transpose(), y = s.Y.row(t).transpose();
    int stage = 0;
    while (stage < 4 && t > swaps[static_cast<std::size_t>(stage)].at) ++stage;  // a swap is in an update
    m->predict_into(x, a);
    refs[static_cast<std::size_t>(stage)]->predict_into(x, b);
    ASSERT_EQ(a[0], b[0]) << "sample " << t;
    EXPECT_EQ(w.stage(), stage) << t;
    EXPECT_EQ(w.phase(), t <= 79 ? Phase::kWarmingUp : t <= 90 ? Phase::kTuning : Phase::kTuned) << t;
    m->update(x, y);
    for (auto& r : refs) r->update(x, y);  // every reference is fed every sample (no repeats here)
  }
  EXPECT_EQ(w.tuned_options(), swaps.back().kernel);
}

TEST(WarmupTuning, TheKernelFitIsMlIiWithBoundsScaledByTheData) {
  Stream s = make_stream(150, 2);
  s.X.col(1) *= 100.0;  // an input in other units: its bounds and start scale with it
  const RegressorOptions o = fit_se_kernel_options(s.X, s.Y, {60, 0.3});
  const auto& l = std::get<std::vector<double>>(o.at("lengthscales"));
  ASSERT_EQ(l.size(), 3u);
  // Higher marginal likelihood than the unit kernel and the start.
  const SEKernel fitted(Eigen::Map<const Vector>(l.data(), 3), std::get<double>(o.at("signal_var")),
                        std::get<double>(o.at("noise_var")));
  EXPECT_GT(log_marginal_likelihood(fitted, s.X, s.Y), log_marginal_likelihood(SEKernel(Vector::Ones(3), 1.0, 0.01), s.X, s.Y));
  const double sd1 = std::sqrt((s.X.col(1).array() - s.X.col(1).mean()).square().mean());
  EXPECT_GE(l[1], 0.3 * sd1 * (1 - 1e-9));
  for (int d = 0; d < 3; ++d) {
    const double sd = std::sqrt((s.X.col(d).array() - s.X.col(d).mean()).square().mean());
    EXPECT_LE(l[d], 1e3 * sd * (1 + 1e-9)) << d;
  }
  EXPECT_LT(l[0], l[2]);  // the relevant input is shorter than the irrelevant one
  EXPECT_LT(l[1] / sd1, l[2]);
  // A given start outside the bounds is clipped into them; the fit still runs.
  const RegressorOptions from = fit_se_kernel_options(s.X, s.Y, {5, 0.3}, {{"lengthscale", 1e-9}});
  const double sd0 = std::sqrt((s.X.col(0).array() - s.X.col(0).mean()).square().mean());
  EXPECT_GE(std::get<std::vector<double>>(from.at("lengthscales"))[0], 0.3 * sd0 * (1 - 1e-9));
}

TEST(WarmupTuning, LwprTakesTheGridValueWithTheLowestOnlineError) {
  const Stream s = make_stream(300, 3);
  const RegressorOptions given{{"max_receptive_fields", std::int64_t{40}}};
  const std::vector<double> grid{0.1, 1.0, 5.0};
  const double chosen = std::get<double>(choose_lwpr_init_d(s.X, s.Y, given, grid).at("init_d"));
  double best = 0.0, best_nmse = 1e300;
  for (double d : grid) {
    auto m = make_regressor("lwpr", 3, 1, with(given, {{"init_d", d}}));
    const double e = nmse(evaluate_stream(*m, s.X, s.Y, {}).predictions, s.Y, 0);
    if (e < best_nmse) best_nmse = e, best = d;
  }
  EXPECT_EQ(chosen, best);
}

TEST(WarmupTuning, TunedDefaultsBeatUnitDefaultsOnAStreamWhereTheKernelMatters) {
  const Stream s = make_stream(900, 4);
  for (const char* name : {"incremental_gp", "ssgpr"}) {
    auto warm = make_regressor(name, 3, 1, {{"warmup_samples", std::int64_t{200}}, {"warmup_stride", std::int64_t{2}},
                                                 {"warmup_lag", std::int64_t{100}}});
    auto unit = make_regressor(name, 3, 1, {{"hyperparameters", std::string("given")}});
    const double e_warm = nmse(evaluate_stream(*warm, s.X, s.Y, {}).predictions, s.Y, 500);
    const double e_unit = nmse(evaluate_stream(*unit, s.X, s.Y, {}).predictions, s.Y, 500);
    EXPECT_EQ(as_warmup(*warm).phase(), Phase::kTuned) << name;
    EXPECT_LT(e_warm, 0.7 * e_unit) << name;
  }
}

// A tuner that waits until it is released: the updates of the lag run while it is blocked, so the fit is off
// the update path.
TEST(WarmupTuning, UpdatesDuringTheLagDoNotWaitForTheTuner) {
  std::mutex mutex;
  std::condition_variable cv;
  bool released = false;
  std::atomic<bool> started{false};
  WarmupTunedConfig c;
  c.model = "incremental_gp";
  c.n_inputs = 3;
  c.n_outputs = 1;
  c.given = {{"max_points", std::int64_t{50}}};
  c.warmup_samples = 20;
  c.stride = 1;
  c.lag = 30;
  WarmupTunedRegressor w(c, [&](const Matrix&, const Matrix&) {
    started = true;
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return released; });
    return RegressorOptions{{"lengthscale", 2.0}};
  });
  const Stream s = make_stream(80, 5);
  for (Index t = 0; t < 50; ++t) w.update(s.X.row(t).transpose(), s.Y.row(t).transpose());
  EXPECT_EQ(w.phase(), Phase::kTuning);  // 30 updates of the lag done, the tuner still blocked
  {
    std::lock_guard<std::mutex> lock(mutex);
    released = true;
  }
  cv.notify_all();
  for (Index t = 50; t < 80; ++t) w.update(s.X.row(t).transpose(), s.Y.row(t).transpose());
  EXPECT_TRUE(started);
  EXPECT_EQ(w.phase(), Phase::kTuned);
  EXPECT_EQ(std::get<double>(w.tuned_options().at("lengthscale")), 2.0);
  const auto& kernel = dynamic_cast<const SEKernel&>(dynamic_cast<const IncrementalGP&>(w.current()).kernel());
  EXPECT_EQ(kernel.lengthscales(), Vector::Constant(3, 2.0));
}

TEST(WarmupTuning, AFailedTunerKeepsTheProvisionalModelAndSaysWhy) {
  WarmupTunedConfig c;
  c.model = "incremental_gp";
  c.n_inputs = 3;
  c.n_outputs = 1;
  c.warmup_samples = 10;
  c.stride = 1;
  c.lag = 0;  // the update right after the start waits for the worker
  WarmupTunedRegressor w(c, [](const Matrix&, const Matrix&) -> RegressorOptions {
    throw std::runtime_error("not positive definite");
  });
  const Stream s = make_stream(30, 6);
  for (Index t = 0; t < 30; ++t) w.update(s.X.row(t).transpose(), s.Y.row(t).transpose());
  EXPECT_EQ(w.phase(), Phase::kFailed);
  EXPECT_EQ(w.tuning_error(), "not positive definite");
  EXPECT_EQ(dynamic_cast<const IncrementalGP&>(w.current()).size(), 30);  // learning went on
  const std::string path = test::scratch_path("warmup_failed.bin");
  try {
    w.save(path);
    FAIL() << "save of a failed warm-up";
  } catch (const StateError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos);
  }
  // A tuner whose options the learner rejects fails the same way.
  WarmupTunedRegressor bad(c, [](const Matrix&, const Matrix&) { return RegressorOptions{{"lengthscale", -1.0}}; });
  for (Index t = 0; t < 12; ++t) bad.update(s.X.row(t).transpose(), s.Y.row(t).transpose());
  EXPECT_EQ(bad.phase(), Phase::kFailed);
  EXPECT_NE(bad.tuning_error().find("lengthscale"), std::string::npos);
}

TEST(WarmupTuning, SavesTheTunedModelOnceTunedAndNotBefore) {
  const Stream s = make_stream(120, 7);
  auto m = make_regressor("incremental_gp", 3, 1, {{"warmup_samples", std::int64_t{40}}, {"warmup_stride", std::int64_t{1}}, {"warmup_lag", std::int64_t{10}},
                                                   {"warmup_evaluations", std::int64_t{10}},
                                                   {"warmup_first_samples", std::int64_t{0}}});
  const std::string path = test::scratch_path("warmup_tuned.bin");
  for (Index t = 0; t < 45; ++t) m->update(s.X.row(t).transpose(), s.Y.row(t).transpose());
  try {
    m->save(path);
    FAIL() << "save while tuning";
  } catch (const StateError& e) {
    EXPECT_NE(std::string(e.what()).find("5 samples from now"), std::string::npos) << e.what();
  }
  for (Index t = 45; t < 120; ++t) m->update(s.X.row(t).transpose(), s.Y.row(t).transpose());
  m->save(path);
  auto loaded = load_regressor(path);
  ASSERT_NE(dynamic_cast<IncrementalGP*>(loaded.get()), nullptr);
  Vector a(1), b(1);
  const Vector x = s.X.row(3).transpose();
  EXPECT_EQ(m->predict_into(x, a), loaded->predict_into(x, b));
  EXPECT_EQ(a, b);
  std::filesystem::remove(path);
}

TEST(WarmupTuning, BadSamplesChangeNothingAndADestroyedModelStopsItsWorker) {
  auto m = make_regressor("ssgpr", 3, 1, {{"warmup_samples", std::int64_t{5}}, {"warmup_stride", std::int64_t{1}},
                                          {"warmup_lag", std::int64_t{1000}}});
  auto& w = as_warmup(*m);
  EXPECT_THROW(m->update(Vector::Zero(2), Vector::Zero(1)), std::invalid_argument);
  EXPECT_THROW(m->update(Vector::Constant(3, std::nan("")), Vector::Zero(1)), std::invalid_argument);
  EXPECT_THROW(m->update(Vector::Zero(3), Vector::Zero(2)), std::invalid_argument);
  EXPECT_EQ(w.n_updates(), 0);
  const Stream s = make_stream(8, 8);
  for (Index t = 0; t < 8; ++t) m->update(s.X.row(t).transpose(), s.Y.row(t).transpose());
  EXPECT_EQ(w.phase(), Phase::kTuning);
  m.reset();  // the worker waits for log rows that never come: the destructor stops it
  WarmupTunedConfig c;
  c.model = "incremental_gp";
  c.n_inputs = 3;
  c.n_outputs = 1;
  c.warmup_samples = 0;
  EXPECT_THROW(WarmupTunedRegressor(c, [](const Matrix&, const Matrix&) { return RegressorOptions{}; }),
               std::invalid_argument);
  c.warmup_samples = 5;
  c.stride = 0;
  EXPECT_THROW(WarmupTunedRegressor(c, [](const Matrix&, const Matrix&) { return RegressorOptions{}; }),
               std::invalid_argument);
  c.stride = 1;
  c.warmup_samples = 0;
  EXPECT_THROW(WarmupTunedRegressor(c, [](const Matrix&, const Matrix&) { return RegressorOptions{}; }),
               std::invalid_argument);
  c.warmup_samples = 5;
  EXPECT_THROW(WarmupTunedRegressor(c, WarmupTuner{}), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::gp
