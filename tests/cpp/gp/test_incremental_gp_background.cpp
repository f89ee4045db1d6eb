// IncrementalGP's background rebuild (refactor_lag > 0): the swapped-in
// factorisation equals a blocking rebuild's, the schedule is deterministic,
// and a rebuild in flight survives refactor(), fit(), save() and destruction.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>
#include <string>

#include "../support/count_allocations.h"
#include "gp_test_util.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp {
namespace {

constexpr Index kD = 4, kM = 2, kN = 60;

SEKernel kernel4() { return SEKernel(Vector::Constant(kD, 0.7), 1.0, 1e-3); }

IncrementalGPConfig config(UpdateMode mode, DropPolicy drop, Index lag) {
  IncrementalGPConfig s;
  s.max_points = kN;
  s.n_outputs = kM;
  s.mode = mode;
  s.drop = drop;
  s.refactor_every = 25;
  s.refactor_lag = lag;
  // No check-triggered rebuilds: the two models must rebuild at the same updates.
  s.check_tolerance = 1e300;
  return s;
}

// A stream of updates with an occasional remove and add, so that the log
// holds every kind of operation.
struct Driver {
  Rng rng{7};
  Vector x = Vector::Zero(kD), y = Vector::Zero(kM);
  int step = 0;
  void next(IncrementalGP& a, IncrementalGP& b) {
    x = rng.uniform_vector(kD, -1, 1);
    y << std::sin(2 * x[0]) + 0.1 * x[1], std::cos(x[2] - x[3]);
    ++step;
    if (step % 17 == 0 && a.size() > 2) {
      a.remove(step % a.size());
      b.remove(step % b.size());
    } else {
      a.update(x, y);
      b.update(x, y);
    }
  }
};

double max_prediction_difference(IncrementalGP& a, IncrementalGP& b) {
  Rng rng(3);
  double worst = 0;
  Vector ma(kM), mb(kM);
  for (int q = 0; q < 20; ++q) {
    const Vector x = rng.uniform_vector(kD, -1.2, 1.2);
    const double va = a.predict_into(x, ma), vb = b.predict_into(x, mb);
    worst = std::max({worst, (ma - mb).cwiseAbs().maxCoeff(), std::abs(va - vb)});
  }
  return worst;
}

TEST(IncrementalGPBackground, SwappedInFactorisationEqualsABlockingRebuildAtTheStart) {
  for (const auto& [mode, drop] : test::kModeDropConfigs) {
    const std::string name = to_string(mode) + "/" + to_string(drop);
    for (const Index lag : {1, 4, 9}) {
      IncrementalGP background(kernel4(), config(mode, drop, lag));
      IncrementalGP blocking(kernel4(), config(mode, drop, 0));
      Driver d;
      int pending_updates = 0, swaps_compared = 0;
      bool was_pending = false;
      for (int t = 0; t < 400; ++t) {
        d.next(background, blocking);
        ASSERT_EQ(background.X(), blocking.X()) << name;  // the same points, by slot
        if (background.refactor_pending()) {
          ++pending_updates;
          was_pending = true;
          continue;
        }
        if (was_pending) {
          // Just swapped in: the fresh model = the blocking model's rebuild at
          // the start plus the same updates, bit for bit.
          EXPECT_EQ(background.n_refactors(), blocking.n_refactors()) << name << " lag " << lag;
          EXPECT_EQ(max_prediction_difference(background, blocking), 0.0) << name << " lag " << lag << " t " << t;
          ++swaps_compared;
          was_pending = false;
        }
      }
      EXPECT_GE(swaps_compared, 10) << name;
      // The schedule: each rebuild is pending for exactly lag updates (the
      // one that starts it and lag - 1 more; the last may be cut off).
      EXPECT_GE(pending_updates, swaps_compared * lag) << name;
      EXPECT_LE(pending_updates, (swaps_compared + 1) * lag) << name;
    }
  }
}

// The predictions after every update of one run, with `pause` between updates.
std::vector<Matrix> run_with_pause(std::chrono::microseconds pause) {
  IncrementalGP g(kernel4(), config(UpdateMode::kInverse, DropPolicy::kOldest, 2));
  IncrementalGP unused(kernel4(), config(UpdateMode::kInverse, DropPolicy::kOldest, 0));
  Driver d;
  std::vector<Matrix> out;
  Rng rng(3);
  const Matrix Xq = test::uniform_matrix(5, kD, -1, 1, rng);
  Vector m(kM);
  for (int t = 0; t < 200; ++t) {
    d.next(g, unused);
    Matrix p(Xq.rows(), kM + 1);
    for (Index q = 0; q < Xq.rows(); ++q) {
      p(q, kM) = g.predict_into(Xq.row(q).transpose(), m);
      p.row(q).head(kM) = m.transpose();
    }
    out.push_back(p);
    if (pause.count() > 0) std::this_thread::sleep_for(pause);
  }
  return out;
}

TEST(IncrementalGPBackground, ResultsDoNotDependOnTheWorkersTiming) {
  // Without a pause the worker is usually still fitting when its result is
  // due (the update waits); with one it has long finished. Same numbers.
  const auto fast = run_with_pause(std::chrono::microseconds(0));
  const auto slow = run_with_pause(std::chrono::microseconds(300));
  ASSERT_EQ(fast.size(), slow.size());
  for (std::size_t t = 0; t < fast.size(); ++t) ASSERT_EQ(fast[t], slow[t]) << "update " << t;
}

TEST(IncrementalGPBackground, RefactorFitSaveAndDestructionWhileARebuildIsInFlight) {
  IncrementalGP g(kernel4(), config(UpdateMode::kCholesky, DropPolicy::kOldest, 50));
  IncrementalGP ref(kernel4(), config(UpdateMode::kCholesky, DropPolicy::kOldest, 0));
  Driver d;
  while (!g.refactor_pending()) d.next(g, ref);
  // save() writes the live (drifted, consistent) model; the archive keeps the lag.
  const std::string path = ::testing::TempDir() + "/background.myoctl";
  g.save(path);
  const auto loaded = IncrementalGP::load(path);
  EXPECT_EQ(loaded->settings().refactor_lag, 50);
  EXPECT_FALSE(loaded->refactor_pending());
  EXPECT_EQ(max_prediction_difference(g, *loaded), 0.0);
  std::remove(path.c_str());
  // refactor() discards the rebuild in flight and rebuilds now.
  const Index before = g.n_refactors();
  g.refactor();
  EXPECT_FALSE(g.refactor_pending());
  EXPECT_EQ(g.n_refactors(), before + 1);
  const auto exact = test::agreement_with_exact(g, kernel4(), g.X(), g.Y(), g.X());
  EXPECT_LT(exact.mean, 1e-9);
  // fit() too.
  while (!g.refactor_pending()) d.next(g, ref);
  g.fit(ref.X(), ref.Y());
  EXPECT_FALSE(g.refactor_pending());
  EXPECT_EQ(max_prediction_difference(g, ref), max_prediction_difference(g, ref));  // usable
  // Destroying a model with a rebuild in flight waits for the worker.
  for (int k = 0; k < 5; ++k) {
    IncrementalGP h(kernel4(), config(UpdateMode::kInverse, DropPolicy::kOldest, 10));
    Driver e;
    while (!h.refactor_pending()) e.next(h, ref);
  }
}

// In a loop slower than the worker, the update that swaps the rebuilt model
// in neither waits for the worker thread nor allocates or frees: the log is
// closed before that update changes anything (the worker has applied the
// last logged operation a period earlier) and the old factorisation is freed
// by the next rebuild's worker. (Before, the swap waited for the worker to
// apply the swapping update's own operation and to end, and freed the old
// factorisation: at N = 1000 about 2x a median update.)
TEST(IncrementalGPBackground, ASwapInAPacedLoopNeitherWaitsNorTouchesTheHeap) {
  IncrementalGP g(kernel4(), config(UpdateMode::kCholesky, DropPolicy::kOldest, 4));
  Rng rng(7);
  Vector x(kD), y(kM);
  int swaps = 0, on_time = 0;
  // Until 10 swaps came on time (at most 900 updates, about 33 swaps).
  for (int t = 0; t < 900 && on_time < 10; ++t) {
    for (Index i = 0; i < kD; ++i) x[i] = rng.uniform(-1, 1);
    y << std::sin(2 * x[0]) + 0.1 * x[1], std::cos(x[2] - x[3]);
    const bool was_pending = g.refactor_pending();
    const double wait_before = g.refactor_wait_seconds();
    const myoctl::test::HeapCalls heap = myoctl::test::count_heap_calls([&] { g.update(x, y); });
    if (was_pending && !g.refactor_pending()) {
      ++swaps;
      // A swap that had to wait for a late worker also takes its result
      // (the future's shared state may be freed then): only the swaps on
      // time are held to no heap calls.
      if (g.refactor_wait_seconds() == wait_before) {
        ++on_time;
        EXPECT_EQ(heap.allocations, 0) << "update " << t;
        EXPECT_EQ(heap.frees, 0) << "update " << t;
      }
    }
    // A 60-point fit takes well under a millisecond, even under a sanitizer.
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  // The loop is paced at 3 ms and the worker has 4 periods: a swap waits only
  // if the scheduler kept the worker off both cores that long. How often that
  // happens is the machine's load, not the model's (3 of 11 swaps once, in the
  // sanitizer step of a CI dry run with its shards on 2 cores), so the test
  // asks only that swaps on time happen and touch no heap; refactor_wait_seconds
  // and gp_bench.py's paced loop measure the waits.
  EXPECT_EQ(on_time, 10) << "of " << swaps << " swaps";
}

// A rebuild that starts right after a swap (refactor_every = lag + 1) must
// not reopen the log of the worker that is still ending: it would wait on it
// for ever, and the start would wait for that worker (a hang the CI dry run
// found under load). Thousands of back-to-back rebuilds, each checked.
TEST(IncrementalGPBackground, BackToBackRebuildsNeverHang) {
  for (const Index lag : {1, 2}) {
    IncrementalGPConfig s = config(UpdateMode::kInverse, DropPolicy::kOldest, lag);
    s.max_points = 12;
    s.refactor_every = lag + 1;
    IncrementalGP g(kernel4(), s);
    IncrementalGP blocking(kernel4(), config(UpdateMode::kInverse, DropPolicy::kOldest, 0));
    Driver d;
    for (int t = 0; t < 3000; ++t) d.next(g, blocking);
    EXPECT_GT(g.n_refactors(), 3000 / (lag + 2)) << "lag " << lag;
  }
}

TEST(IncrementalGPBackground, TheLagIsRangeChecked) {
  IncrementalGPConfig s = config(UpdateMode::kInverse, DropPolicy::kOldest, -1);
  EXPECT_THROW(
      {
        try {
          IncrementalGP g(kernel4(), s);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("refactor_lag"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  s.refactor_lag = 1000000;
  EXPECT_THROW(IncrementalGP(kernel4(), s), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::gp
