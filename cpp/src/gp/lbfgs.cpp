#include "myoctl/gp/lbfgs.h"

#include <algorithm>
#include <cctype>

#include "myoctl/core/errors.h"
#include "myoctl/gp/bounded_minimizer.h"

namespace myoctl::gp {

LbfgsResult minimize_lbfgs(const Objective& f, const VectorRef& x0, const VectorRef& lower, const VectorRef& upper,
                           const LbfgsConfig& settings) {
  const Index n = x0.size();
  check_at_least("x0 size", n, 1);
  check_size("lower", lower.size(), n);
  check_size("upper", upper.size(), n);
  check_finite("x0", x0);
  check_positive("ftol_rel", settings.ftol_rel);
  MinimizerConfig c;
  c.algorithm = "LD_LBFGS";
  c.max_evaluations = settings.max_evaluations;
  c.ftol_rel = settings.ftol_rel;
  c.xtol_rel = settings.xtol_rel;
  BoundedMinimizer minimizer(lower, upper, c);
  Vector x = x0;
  const MinimizeResult r = minimizer.minimize(f, x);
  LbfgsResult result;
  result.x = x;
  result.value = r.value;
  result.n_evaluations = r.n_evaluations;
  // NLopt's names in lower case ("ftol_reached", "roundoff_limited", "failure", ...).
  result.status = r.status;
  std::transform(result.status.begin(), result.status.end(), result.status.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return result;
}

}  // namespace myoctl::gp
