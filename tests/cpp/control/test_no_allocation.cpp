// The control step never allocates: GoalBabbling::learn_step through the
// babbling stage and track_step, after the hyperparameter fit (which may
// allocate), with every heap allocation of the process counted (the C
// allocator, interposed by tests/cpp/support/count_allocations.cpp, linked
// once into myoctl_tests).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/count_allocations.h"
#include "myoctl/control/goal_babbling.h"

namespace myoctl::control {
namespace {

// A toy arm: 4 commands, 3 muscle lengths, a 2-D hand that moves by the
// antagonists' difference. All buffers are sized once, so the loop allocates
// only what GoalBabbling allocates.
struct ToyArm {
  Matrix sensors = Matrix::Zero(2, 3);  // esn_substeps × n_sensors
  Vector pos = Vector::Zero(2);
  void apply(const Vector& u) {
    pos[0] = std::tanh(pos[0] + 0.02 * (u[0] - u[1]));
    pos[1] = std::tanh(pos[1] + 0.02 * (u[2] - u[3]));
    for (Index k = 0; k < sensors.rows(); ++k) {
      sensors(k, 0) = 1.0 + pos[0];
      sensors(k, 1) = 1.0 - pos[0];
      sensors(k, 2) = 1.0 + 0.5 * pos[1] + 0.01 * static_cast<double>(k);
    }
  }
};

GoalBabblingConfig config(InverseKernel kernel, bool random_babbling) {
  GoalBabblingConfig c;
  c.learner.esn.n_units = 20;
  c.learner.delay = 2;
  c.learner.kernel = kernel;
  c.learner.gps.max_models = 4;
  c.learner.gps.model.max_points = 15;  // so babbling fills the models and replaces points
  c.learner.gps.n_pred = 2;
  c.learner.gps.min_closeness = 0.6;
  c.warmup_steps = 10;
  c.opt_obs = 30;
  c.fit_evaluations = 20;
  c.learn_steps = 400;
  c.goal_timeout = 12;
  c.home_every = 60;
  c.home_steps = 4;
  c.noise.hold_steps = 3;
  c.random_babbling = random_babbling;
  c.seed = 3;
  return c;
}

// Rebuild events of all local models so far: the one documented exception
// to "never allocates" in IncrementalGP. With refactor_lag = 0 the rebuild
// (O(N³), O(N²) temporaries) runs in the step; with a lag (the tracking
// default) the step that starts it allocates the worker thread (the swap
// neither allocates nor frees: test_incremental_gp_background.cpp). Each
// start and each swap changes this count.
Index rebuild_events(const GoalBabbling& b) {
  const gp::LocalGPSet& gps = b.learner().gps();
  Index r = 0;
  for (Index k = 0; k < gps.n_models(); ++k) r += 2 * gps.model(k).n_refactors() + (gps.model(k).refactor_pending() ? 1 : 0);
  return r;
}

struct Count {
  long allocations = 0;  // in steps without a refactor
  int steps = 0, refactor_steps = 0;
};

// Runs step() while more() holds, counting the allocations of each step;
// a step in which a local GP started or finished a rebuild is counted apart.
template <class More, class Step>
Count count_steps(const GoalBabbling& b, More more, Step step) {
  Count c;
  while (more()) {
    const Index before = rebuild_events(b);
    const long n = test::count_allocations(step);
    ++c.steps;
    if (rebuild_events(b) != before) {
      ++c.refactor_steps;
    } else {
      c.allocations += n;
    }
  }
  return c;
}

TEST(ControlNoAllocation, LearnStepWhileBabblingAndTrackStepNeverAllocate) {
  Matrix goals(4, 2);
  goals << 0.1, 0.0, 0.0, 0.1, -0.1, 0.0, 0.0, -0.1;
  const Vector cmin = Vector::Zero(4), cmax = Vector::Ones(4);
  for (InverseKernel kernel : {InverseKernel::kSE, InverseKernel::kLinear}) {
    for (bool random : {false, true}) {
      SCOPED_TRACE(std::string(kernel == InverseKernel::kSE ? "SE" : "linear") + (random ? ", random" : ", goal"));
      GoalBabbling b(3, 2, cmin, cmax, goals, config(kernel, random));
      ToyArm arm;
      // Warm-up, collection and the fit (allowed to allocate).
      while (b.stage() != BabblingStage::kBabble) arm.apply(b.learn_step(arm.sensors, arm.pos));
      const Count babbling = count_steps(
          b, [&] { return b.stage() == BabblingStage::kBabble; },
          [&] { arm.apply(b.learn_step(arm.sensors, arm.pos)); });
      EXPECT_EQ(babbling.allocations, 0) << "over " << babbling.steps << " babbling steps";
      EXPECT_EQ(babbling.steps, 400);
      // Refactors (drift control, O(N³), allocating) are rare; bounding their
      // cost is issue 13's. How many fall in the window depends on the schedule.
      EXPECT_LE(babbling.refactor_steps, babbling.steps / 20);
      // The steps covered full local models replacing points (and, with the
      // SE kernel, opening every local model).
      const gp::LocalGPSet& gps = b.learner().gps();
      if (kernel == InverseKernel::kSE) {
        EXPECT_EQ(gps.n_models(), 4);
      }
      EXPECT_GT(b.n_learned(), gps.size());

      Vector goal(2);
      int t = 0;
      const Count tracking = count_steps(
          b, [&] { return t < 300; },
          [&] {
            goal[0] = 0.08 * std::cos(0.05 * t);
            goal[1] = 0.08 * std::sin(0.05 * t);
            arm.apply(b.track_step(arm.sensors, arm.pos, goal));
            ++t;
          });
      EXPECT_EQ(tracking.allocations, 0) << "over " << tracking.steps << " tracking steps";
      EXPECT_LE(tracking.refactor_steps, tracking.steps / 20);
    }
  }
}

}  // namespace
}  // namespace myoctl::control
