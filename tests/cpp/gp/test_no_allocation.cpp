// The online GPs never allocate in update or predict: this binary counts
// every heap allocation of the process (the C allocator, which operator new
// and Eigen both end in) while those calls run. It replaces malloc for the
// whole process, hence its own executable (tests/cpp/gp/tests.cmake).
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <functional>
#include <utility>

#include "../support/count_allocations.h"
#include "myoctl/core/rng.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/local_gp_set.h"
#include "myoctl/gp/lwpr.h"
#include "myoctl/gp/se_kernel.h"
#include "myoctl/gp/ssgpr.h"


namespace myoctl::gp {
namespace {

constexpr Index kD = 6, kM = 4;

long allocations(const std::function<void()>& f) { return test::count_allocations(f); }

struct Samples {
  std::vector<Vector> x, y;
  Samples(int n, std::uint64_t seed) {
    Rng rng(seed);
    for (int i = 0; i < n; ++i) {
      x.push_back(rng.uniform_vector(kD, -1, 1));
      y.push_back(rng.uniform_vector(kM, -1, 1));
    }
  }
};

SEKernel kernel() { return SEKernel(Vector::Constant(kD, 0.9), 1.0, 1e-2); }

TEST(GpNoAllocation, CountingSeesAnAllocation) {
  EXPECT_GE(allocations([] { Vector v = Vector::Zero(100); (void)v; }), 1);
}

TEST(GpNoAllocation, IncrementalGPAddReplaceRemoveUpdateAndPredictDoNotAllocate) {
  for (UpdateMode mode : {UpdateMode::kInverse, UpdateMode::kCholesky}) {
    for (DropPolicy drop : {DropPolicy::kOldest, DropPolicy::kLeastChange}) {
      IncrementalGPConfig s;
      s.max_points = 300;
      s.n_outputs = kM;
      s.mode = mode;
      s.drop = drop;
      s.refactor_every = 0;
      IncrementalGP g(kernel(), s);
      const Samples data(700, 1);
      for (int i = 0; i < 250; ++i) g.update(data.x[static_cast<std::size_t>(i)], data.y[static_cast<std::size_t>(i)]);
      const Index refactors = g.n_refactors();
      Vector mean(kM);
      IncrementalGP::Workspace ws = g.make_workspace();
      double sink = 0;
      const long n = allocations([&] {
        for (int i = 250; i < 700; ++i) {  // 50 adds, then replaces
          g.update(data.x[static_cast<std::size_t>(i)], data.y[static_cast<std::size_t>(i)]);
          sink += g.predict_into(data.x[static_cast<std::size_t>(i - 1)], mean);
          sink += std::as_const(g).predict_into(data.x[static_cast<std::size_t>(i)], mean, ws);
          g.predict_mean_into(data.x[static_cast<std::size_t>(i)], mean);
          std::as_const(g).predict_mean_into(data.x[static_cast<std::size_t>(i - 1)], mean, ws);
          sink += mean[0];
        }
        g.replace(7, data.x[0], data.y[0]);
        g.remove(3);
        g.add(data.x[1], data.y[1]);
      });
      EXPECT_EQ(n, 0) << to_string(mode) << "/" << to_string(drop);
      EXPECT_EQ(g.n_refactors(), refactors);
      EXPECT_TRUE(std::isfinite(sink));
    }
  }
}

TEST(GpNoAllocation, LocalGPSetAndSSGPRUpdateAndPredictDoNotAllocate) {
  LocalGPSetConfig ls;
  ls.max_models = 6;
  ls.model.max_points = 40;
  ls.min_closeness = 0.6;
  ls.n_pred = 3;
  ls.model.n_outputs = kM;
  ls.model.refactor_every = 0;
  LocalGPSet set(kernel(), ls);
  SSGPRConfig ss;
  ss.n_features = 50;
  ss.n_outputs = kM;
  SSGPR sparse(kernel(), ss);
  const Samples data(600, 2);
  for (int i = 0; i < 100; ++i) set.update(data.x[static_cast<std::size_t>(i)], data.y[static_cast<std::size_t>(i)]);
  Vector mean(kM);
  LocalGPSet::Workspace set_ws = set.make_workspace();
  SSGPR::Workspace sparse_ws = sparse.make_workspace();
  double sink = 0;
  const long n = allocations([&] {
    for (int i = 100; i < 600; ++i) {
      set.update(data.x[static_cast<std::size_t>(i)], data.y[static_cast<std::size_t>(i)]);
      sink += set.predict_into(data.x[static_cast<std::size_t>(i - 1)], mean);
      sink += std::as_const(set).predict_into(data.x[static_cast<std::size_t>(i)], mean, set_ws);
      sparse.update(data.x[static_cast<std::size_t>(i)], data.y[static_cast<std::size_t>(i)]);
      sink += sparse.predict_into(data.x[static_cast<std::size_t>(i - 1)], mean);
      sink += std::as_const(sparse).predict_into(data.x[static_cast<std::size_t>(i)], mean, sparse_ws);
      set.predict_mean_into(data.x[static_cast<std::size_t>(i)], mean);
      std::as_const(set).predict_mean_into(data.x[static_cast<std::size_t>(i - 1)], mean, set_ws);
      sparse.predict_mean_into(data.x[static_cast<std::size_t>(i)], mean);
      sink += mean[0];
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(GpNoAllocation, LWPRUpdateAndPredictDoNotAllocate) {
  LwprConfig c;
  c.n_inputs = kD;
  c.n_outputs = kM;
  c.init_d = 2.0;
  c.max_receptive_fields = 30;
  c.penalty = 1e-4;  // the metric step's penalty term too
  LWPR m(c);
  const Samples data(1500, 4);
  for (int i = 0; i < 100; ++i) m.update(data.x[static_cast<std::size_t>(i)], data.y[static_cast<std::size_t>(i)]);
  Vector mean(kM);
  double sink = 0;
  const long n = allocations([&] {
    // Fields are created, adapted, pruned and the bound reached inside the counted loop.
    for (int i = 100; i < 1500; ++i) {
      m.update(data.x[static_cast<std::size_t>(i)], data.y[static_cast<std::size_t>(i)]);
      sink += m.predict_into(data.x[static_cast<std::size_t>(i - 1)], mean);
      m.predict_mean_into(data.x[static_cast<std::size_t>(i)], mean);
      sink += mean[0];
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(m.n_receptive_fields(0), 30);
}

TEST(GpNoAllocation, ExactGPPredictionsWithGradientsDoNotAllocate) {
  const Samples data(200, 3);
  Matrix X(200, kD), Y(200, kM);
  for (Index i = 0; i < 200; ++i) {
    X.row(i) = data.x[static_cast<std::size_t>(i)].transpose();
    Y.row(i) = data.y[static_cast<std::size_t>(i)].transpose();
  }
  GaussianProcess g(kernel());
  g.fit(X, Y);
  Vector mean(kM), J_var(kD);
  Matrix J_mean(kM, kD);
  const Samples queries(50, 4);
  GaussianProcess::Workspace ws = g.make_workspace();
  double sink = 0;
  const long n = allocations([&] {
    for (int i = 0; i < 50; ++i) {
      sink += g.predict_into(data.x[static_cast<std::size_t>(i)], mean);
      sink += g.predict_with_grad_into(queries.x[static_cast<std::size_t>(i)], mean, J_mean, J_var);
      sink += std::as_const(g).predict_into(queries.x[static_cast<std::size_t>(i)], mean, ws);
      sink += std::as_const(g).predict_with_grad_into(data.x[static_cast<std::size_t>(i)], mean, J_mean, J_var, ws);
      g.predict_mean_into(queries.x[static_cast<std::size_t>(i)], mean, ws);
      sink += mean[0];
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace myoctl::gp
