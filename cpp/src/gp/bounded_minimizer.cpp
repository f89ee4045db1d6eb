#include "myoctl/gp/bounded_minimizer.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "myoctl/core/errors.h"
#include "myoctl/core/timer.h"

namespace myoctl::gp {

struct BoundedMinimizer::Impl {
  nlopt_opt opt = nullptr;
  Vector lower, upper;
  MinimizerConfig config;
  bool gradient = false;
  // One solve's state, sized once.
  std::vector<double> x;
  Vector best_x;
  double best_value = 0.0;
  bool have_best = false;
  Index n_evaluations = 0;
  const BoundedObjective* f = nullptr;
  std::exception_ptr error;
  std::string last_status;

  ~Impl() {
    if (opt != nullptr) nlopt_destroy(opt);
  }

  // The only function NLopt calls: nothing propagates out of it.
  static double trampoline(unsigned n, const double* x, double* grad, void* data) {
    auto& m = *static_cast<Impl*>(data);
    // After a failure NLopt may call a few more times before it sees the stop.
    if (m.error) return std::numeric_limits<double>::quiet_NaN();
    try {
      const Eigen::Map<const Vector> xm(x, static_cast<Index>(n));
      Eigen::Map<Vector> gm(grad, grad != nullptr ? static_cast<Index>(n) : 0);
      const double value = (*m.f)(xm, gm);
      ++m.n_evaluations;
      if (std::isfinite(value) && (!m.have_best || value < m.best_value)) {
        m.best_value = value;
        m.best_x = xm;
        m.have_best = true;
      }
      return value;
    } catch (...) {
      m.error = std::current_exception();
      nlopt_force_stop(m.opt);
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
};

namespace {

std::string result_name(nlopt_result r) {
  const char* s = nlopt_result_to_string(r);
  return s != nullptr ? std::string(s) : "NLOPT_RESULT_" + std::to_string(static_cast<int>(r));
}

std::string joined_algorithm_names() {
  std::string out;
  for (const std::string& a : BoundedMinimizer::algorithm_names()) out += (out.empty() ? "" : ", ") + a;
  return out;
}

// The algorithm of that name, looked up among the valid enumerators:
// nlopt_algorithm_from_string returns -1 for an unknown name, which is no
// value of the enum (loading it is undefined behaviour: clang's UBSan stops
// there).
nlopt_algorithm algorithm_named(const std::string& name) {
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (s != nullptr && name == s) return static_cast<nlopt_algorithm>(a);
  }
  throw_argument_error("algorithm", "unknown NLopt algorithm '" + name + "'; known: " + joined_algorithm_names());
}

}  // namespace

std::vector<std::string> BoundedMinimizer::algorithm_names() {
  std::vector<std::string> names;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (s != nullptr) names.emplace_back(s);
  }
  return names;
}

BoundedMinimizer::BoundedMinimizer(const VectorRef& lower, const VectorRef& upper, const MinimizerConfig& config)
    : impl_(std::make_unique<Impl>()) {
  const Index n = lower.size();
  check_at_least("lower size", n, 1);
  check_size("upper", upper.size(), n);
  for (Index i = 0; i < n; ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || !(lower[i] <= upper[i])) {
      throw_argument_error("lower", "must be <= upper, without NaN, at every index (index " + std::to_string(i) + ")");
    }
  }
  check_at_least("max_evaluations", config.max_evaluations, 1);
  check_non_negative("max_seconds", config.max_seconds);
  check_non_negative("ftol_rel", config.ftol_rel);
  check_non_negative("xtol_rel", config.xtol_rel);
  const nlopt_algorithm algorithm = algorithm_named(config.algorithm);
  const bool global = config.algorithm[0] == 'G';
  if (global && !(lower.allFinite() && upper.allFinite())) {
    throw_argument_error("lower", "global algorithm " + config.algorithm + " needs finite bounds");
  }
  Impl& m = *impl_;
  m.lower = lower;
  m.upper = upper;
  m.config = config;
  m.gradient = config.algorithm.size() > 1 && config.algorithm[1] == 'D';
  m.x.resize(static_cast<std::size_t>(n));
  m.best_x.resize(n);
  m.opt = nlopt_create(algorithm, static_cast<unsigned>(n));
  if (m.opt == nullptr) throw std::bad_alloc();
  bool ok = nlopt_set_lower_bounds(m.opt, m.lower.data()) > 0 && nlopt_set_upper_bounds(m.opt, m.upper.data()) > 0 &&
            nlopt_set_min_objective(m.opt, &Impl::trampoline, &m) > 0 && nlopt_set_maxeval(m.opt, config.max_evaluations) > 0 &&
            nlopt_set_maxtime(m.opt, config.max_seconds) > 0 && nlopt_set_ftol_rel(m.opt, config.ftol_rel) > 0 &&
            nlopt_set_xtol_rel(m.opt, config.xtol_rel) > 0;
  if (!ok) throw std::invalid_argument("algorithm: NLopt refused the settings of " + config.algorithm);
}

BoundedMinimizer::~BoundedMinimizer() = default;
BoundedMinimizer::BoundedMinimizer(BoundedMinimizer&&) noexcept = default;
BoundedMinimizer& BoundedMinimizer::operator=(BoundedMinimizer&&) noexcept = default;

Index BoundedMinimizer::n() const { return impl_->lower.size(); }
const Vector& BoundedMinimizer::lower() const { return impl_->lower; }
const Vector& BoundedMinimizer::upper() const { return impl_->upper; }
const MinimizerConfig& BoundedMinimizer::config() const { return impl_->config; }
bool BoundedMinimizer::uses_gradient() const { return impl_->gradient; }
const std::string& BoundedMinimizer::last_status() const { return impl_->last_status; }

MinimizeResult BoundedMinimizer::minimize(const BoundedObjective& f, Eigen::Ref<Vector> x) {
  Impl& m = *impl_;
  const Index n = m.lower.size();
  check_size("x", x.size(), n);
  check_finite("x", x);
  for (Index i = 0; i < n; ++i) m.x[static_cast<std::size_t>(i)] = std::clamp(x[i], m.lower[i], m.upper[i]);
  m.f = &f;
  m.error = nullptr;
  m.have_best = false;
  m.n_evaluations = 0;
  Timer timer;
  double value = 0.0;
  const nlopt_result r = nlopt_optimize(m.opt, m.x.data(), &value);
  MinimizeResult out;
  out.seconds = timer.seconds();
  out.status = result_name(r);
  out.n_evaluations = m.n_evaluations;
  m.f = nullptr;
  m.last_status = out.status;
  if (m.error) {
    // The objective's own error, unchanged (its type included); the stop it
    // caused is last_status().
    m.last_status = out.status;
    std::rethrow_exception(m.error);
  }
  if (r == NLOPT_INVALID_ARGS) {
    throw std::logic_error("NLopt INVALID_ARGS (" + m.config.algorithm + "): NLopt rejected the problem");
  }
  if (!m.have_best) {
    throw std::runtime_error("NLopt " + out.status + " (" + m.config.algorithm + "): the objective was never finite (" +
                             std::to_string(m.n_evaluations) + " evaluations)");
  }
  out.capped = r == NLOPT_MAXEVAL_REACHED || r == NLOPT_MAXTIME_REACHED;
  out.failed = r < 0;
  out.value = m.best_value;
  x = m.best_x;
  return out;
}

}  // namespace myoctl::gp
