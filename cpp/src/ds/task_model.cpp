#include "myoctl/ds/task_model.h"

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "myoctl/core/errors.h"

namespace myoctl::ds {
namespace {

// The acceleration model's state (x, x_d) is assembled on the stack.
constexpr Index kMaxState = 32;

std::vector<Index> range(Index from, Index count) {
  std::vector<Index> out(static_cast<std::size_t>(count));
  std::iota(out.begin(), out.end(), from);
  return out;
}

}  // namespace

GaussianMixtureRegression TaskModel::make_regression(const GaussianMixture& joint, TaskModelKind kind, Index n_task) {
  check_at_least("n_task", n_task, 1);
  // Bounded by the mixture's size before any arithmetic on it: 3 * n_task
  // of a hostile size overflows (UBSan, make test-sanitize).
  if (n_task > joint.n_dims()) {
    throw_argument_error("n_task", "must be at most the mixture's " + std::to_string(joint.n_dims()) +
                                       " dimensions, got " + std::to_string(n_task));
  }
  const Index expected = kind == TaskModelKind::kVelocity ? 1 + n_task : 3 * n_task;
  if (joint.n_dims() != expected) {
    throw_argument_error("joint", std::string(kind == TaskModelKind::kVelocity ? "a velocity" : "an acceleration") +
                                      " model of a " + std::to_string(n_task) + "-D task needs a mixture over " +
                                      std::to_string(expected) + " dimensions, got " + std::to_string(joint.n_dims()));
  }
  if (kind == TaskModelKind::kAcceleration && 2 * n_task > kMaxState) {
    throw_argument_error("n_task", "at most " + std::to_string(kMaxState / 2) + " task dimensions");
  }
  if (kind == TaskModelKind::kVelocity) return GaussianMixtureRegression(joint, {0}, range(1, n_task));
  return GaussianMixtureRegression(joint, range(0, 2 * n_task), range(2 * n_task, n_task));
}

TaskModel::TaskModel(const GaussianMixture& joint, TaskModelKind kind, Index n_task, double tau)
    : kind_(kind), n_task_(n_task), tau_(tau), gmr_(make_regression(joint, kind, n_task)) {
  check_positive("tau", tau);
}

void TaskModel::velocity(double t, const VectorRef& x, const VectorRef& x_d, GaussianMixtureRegression::Workspace& ws,
                         Eigen::Ref<Vector> out) const {
  check_size("x", x.size(), n_task_);
  check_size("x_d", x_d.size(), n_task_);
  check_size("out", out.size(), n_task_);
  if (kind_ == TaskModelKind::kVelocity) {
    if (!std::isfinite(t)) throw_argument_error("t", "not finite");
    const Vector::ConstMapType query(&t, 1);
    gmr_.predict(query, ws, out);
    return;
  }
  check_finite("x", x);
  check_finite("x_d", x_d);
  double buf[kMaxState];  // (x, x_d) without an allocation
  Eigen::Map<Vector> state(buf, 2 * n_task_);
  state.head(n_task_) = x;
  state.tail(n_task_) = x_d;
  gmr_.predict(state, ws, out);  // x_dd^m
  out = x_d + tau_ * out;
}

}  // namespace myoctl::ds
