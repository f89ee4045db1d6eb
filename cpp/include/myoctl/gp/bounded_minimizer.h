// Bound-constrained minimisation with any NLopt algorithm, chosen by name.
//
// One BoundedMinimizer owns one NLopt optimiser (created once: algorithm,
// dimension, bounds and stopping criteria), so a controller that solves a
// small problem every control period pays only for the solve. The objective
// is called through myoctl's trampoline: an exception it throws is caught
// there (never thrown through NLopt's C code), NLopt is force-stopped, and
// the exception is rethrown unchanged from minimize() once NLopt has
// returned (last_status() then says "FORCED_STOP"). Every other outcome is
// returned with NLopt's
// status; the result is the best point evaluated, also when NLopt stops on a
// round-off limit or a cap.
//
// Allocation: minimize() allocates nothing itself, but NLopt's algorithms
// allocate their work arrays inside each nlopt_optimize call (LD_MMA: a few
// O(n) arrays), so a solve is not allocation-free.
//
// Threading: not thread-safe (one solve at a time per object); distinct
// objects are independent.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "myoctl/core/types.h"

namespace myoctl::gp {

// f(x, grad): the objective at x; writes its gradient (dim n) into grad when
// grad.size() == n (derivative-free algorithms pass an empty grad). May throw.
using BoundedObjective = std::function<double(const VectorRef& x, Eigen::Ref<Vector> grad)>;

struct MinimizerConfig {
  // NLopt's algorithm name without the NLOPT_ prefix: "LD_MMA", "LD_SLSQP",
  // "LD_LBFGS", "LN_COBYLA", "LN_BOBYQA", "GN_DIRECT_L", ... (LD_/GD_ use
  // the gradient, LN_/GN_ do not; G* are global and need finite bounds).
  std::string algorithm = "LD_MMA";
  int max_evaluations = 100;  // objective calls per solve, >= 1
  double max_seconds = 0.0;   // wall time per solve, s, >= 0 (0 = no cap)
  double ftol_rel = 1e-10;    // relative tolerance on f, >= 0
  double xtol_rel = 1e-8;     // relative tolerance on x, >= 0
};

struct MinimizeResult {
  double value = 0.0;       // f at the returned point
  Index n_evaluations = 0;  // objective calls
  std::string status;       // NLopt's result: "FTOL_REACHED", "XTOL_REACHED", "MAXEVAL_REACHED", ...
  bool capped = false;      // stopped by max_evaluations or max_seconds, not by a tolerance
  bool failed = false;      // NLopt reported a failure (a negative result other than a forced stop)
  double seconds = 0.0;     // wall time of the solve
};

class BoundedMinimizer {
 public:
  // lower, upper: dim n >= 1, lower <= upper, no NaN (±inf allowed for the
  // local algorithms). Throws std::invalid_argument naming the argument, or
  // naming the unknown algorithm and listing the known ones.
  BoundedMinimizer(const VectorRef& lower, const VectorRef& upper, const MinimizerConfig& config = {});
  ~BoundedMinimizer();
  BoundedMinimizer(const BoundedMinimizer&) = delete;
  BoundedMinimizer& operator=(const BoundedMinimizer&) = delete;
  BoundedMinimizer(BoundedMinimizer&&) noexcept;
  BoundedMinimizer& operator=(BoundedMinimizer&&) noexcept;

  Index n() const;
  const Vector& lower() const;
  const Vector& upper() const;
  const MinimizerConfig& config() const;
  bool uses_gradient() const;  // LD_* / GD_*
  // NLopt's result of the last minimize(), also when it threw ("" before any).
  const std::string& last_status() const;

  // x (dim n, finite): the start in (clipped into the box), the best point
  // evaluated out. If the objective was never finite, x is left at the
  // clipped start and std::runtime_error names the status.
  MinimizeResult minimize(const BoundedObjective& f, Eigen::Ref<Vector> x);

  // The algorithm names NLopt 2.7 knows (for error messages and studies).
  static std::vector<std::string> algorithm_names();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace myoctl::gp
