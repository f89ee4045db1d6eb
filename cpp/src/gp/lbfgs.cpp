#include "myoctl/gp/lbfgs.h"

#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <vector>

#include "myoctl/core/errors.h"

namespace myoctl::gp {
namespace {

struct Context {
  const Objective* f = nullptr;
  nlopt::opt* opt = nullptr;
  std::exception_ptr error;
  Vector grad_scratch;
  Vector best_x;
  double best_value = std::numeric_limits<double>::infinity();
  Index n_evaluations = 0;
};

// The only function NLopt calls: nothing propagates out of it.
double trampoline(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  // After a failure NLopt may still call a few times before it sees the
  // stop request; the objective is not called again.
  if (c->error) return std::numeric_limits<double>::quiet_NaN();
  try {
    Eigen::Map<const Vector> xm(x, static_cast<Index>(n));
    double value;
    if (grad != nullptr) {
      Eigen::Map<Vector> gm(grad, static_cast<Index>(n));
      value = (*c->f)(xm, gm);
    } else {
      value = (*c->f)(xm, c->grad_scratch);
    }
    ++c->n_evaluations;
    if (value < c->best_value) {
      c->best_value = value;
      c->best_x = xm;
    }
    return value;
  } catch (...) {
    c->error = std::current_exception();
    c->opt->force_stop();
    return std::numeric_limits<double>::quiet_NaN();
  }
}

std::string status_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    default: return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

}  // namespace

LbfgsResult minimize_lbfgs(const Objective& f, const VectorRef& x0, const VectorRef& lower, const VectorRef& upper,
                           const LbfgsConfig& settings) {
  const Index n = x0.size();
  check_at_least("x0 size", n, 1);
  check_size("lower", lower.size(), n);
  check_size("upper", upper.size(), n);
  check_finite("x0", x0);
  for (Index i = 0; i < n; ++i) {
    if (!(lower[i] <= upper[i]) || std::isnan(lower[i]) || std::isnan(upper[i])) {
      throw_argument_error("lower", "must be <= upper at every index (index " + std::to_string(i) + ")");
    }
  }
  check_at_least("max_evaluations", settings.max_evaluations, 1);
  check_positive("ftol_rel", settings.ftol_rel);
  check_non_negative("xtol_rel", settings.xtol_rel);

  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(n));
  Context ctx;
  ctx.f = &f;
  ctx.opt = &opt;
  ctx.grad_scratch.resize(n);
  opt.set_min_objective(&trampoline, &ctx);
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
  opt.set_maxeval(settings.max_evaluations);
  opt.set_ftol_rel(settings.ftol_rel);
  opt.set_xtol_rel(settings.xtol_rel);

  std::vector<double> x(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = std::min(std::max(x0[i], lower[i]), upper[i]);
  double value = 0.0;
  LbfgsResult result;
  try {
    result.status = status_name(opt.optimize(x, value));
  } catch (const nlopt::forced_stop&) {
    result.status = "forced_stop";
  } catch (const nlopt::roundoff_limited&) {
    result.status = "roundoff_limited";
  } catch (const std::invalid_argument&) {
    throw;  // our own arguments were wrong: a bug, not an outcome
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::runtime_error&) {
    result.status = "failure";  // e.g. the line search gave up; keep the best point
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  if (ctx.best_x.size() == 0) {
    throw std::runtime_error("minimize_lbfgs: the objective was never finite and below +inf (" +
                             std::to_string(ctx.n_evaluations) + " evaluations, status " + result.status + ")");
  }
  result.x = ctx.best_x;
  result.value = ctx.best_value;
  result.n_evaluations = ctx.n_evaluations;
  return result;
}

}  // namespace myoctl::gp
