// Bound-constrained minimisation with NLopt's LD_LBFGS (a BoundedMinimizer,
// bounded_minimizer.h, made for one solve).
//
// An exception the objective throws is rethrown unchanged once NLopt has
// returned. Every other outcome is returned with
// NLopt's status; the result is the best point evaluated, also when NLopt
// stops on a round-off or line-search failure.
#pragma once

#include <functional>
#include <string>

#include "myoctl/core/types.h"

namespace myoctl::gp {

// f(x, grad): returns the objective at x and writes its gradient (dim n) into
// grad. May throw; see above.
using Objective = std::function<double(const VectorRef& x, Eigen::Ref<Vector> grad)>;

struct LbfgsConfig {
  int max_evaluations = 500;  // >= 1
  double ftol_rel = 1e-12;    // relative tolerance on f, > 0
  double xtol_rel = 1e-10;    // relative tolerance on x, >= 0
};

struct LbfgsResult {
  Vector x;                 // best point evaluated (dim n)
  double value = 0.0;       // f(x)
  Index n_evaluations = 0;  // objective calls
  std::string status;       // e.g. "ftol_reached", "maxeval_reached", "roundoff_limited", "failure"
};

// Minimises f over lower <= x <= upper (dims n; x0 is clipped into the box).
LbfgsResult minimize_lbfgs(const Objective& f, const VectorRef& x0, const VectorRef& lower, const VectorRef& upper,
                           const LbfgsConfig& settings = {});

}  // namespace myoctl::gp
