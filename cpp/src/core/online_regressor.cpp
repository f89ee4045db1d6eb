#include "myoctl/core/online_regressor.h"

#include <mutex>
#include <stdexcept>

#include "myoctl/core/archive.h"
#include "myoctl/core/batch_update.h"
#include "myoctl/core/errors.h"

namespace myoctl {
namespace {

struct Entry {
  std::string archive_type;
  RegressorFactory factory;
  RegressorLoader loader;
};

// Function-local statics: safe to use from other translation units' static
// initialisers, which is how models register themselves.
std::map<std::string, Entry>& registry() {
  static std::map<std::string, Entry> r;
  return r;
}
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

std::string known_names() {
  std::string s;
  for (const auto& [name, entry] : registry()) s += (s.empty() ? "" : ", ") + name;
  return s.empty() ? "(none)" : s;
}

}  // namespace

void register_regressor(const std::string& name, const std::string& archive_type,
                        RegressorFactory factory, RegressorLoader loader) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  if (!registry().emplace(name, Entry{archive_type, std::move(factory), std::move(loader)}).second) {
    throw std::logic_error("regressor '" + name + "' registered twice");
  }
}

Prediction OnlineRegressor::predict(const VectorRef& x) {
  Prediction p;
  p.mean.resize(n_outputs());
  p.variance = predict_into(x, p.mean);
  return p;
}

Vector OnlineRegressor::predict_mean(const VectorRef& x) {
  Vector mean(n_outputs());
  predict_mean_into(x, mean);
  return mean;
}

void OnlineRegressor::update_sequence(const MatrixRef& X, const MatrixRef& Y) {
  check_shape("X", X, -1, n_inputs());
  check_shape("Y", Y, X.rows(), n_outputs());
  check_finite("X", X);
  check_finite("Y", Y);
  Vector x(n_inputs()), y(n_outputs());
  learn_rows_all_or_nothing(
      X.rows(),
      [&](Index t) {
        x = X.row(t).transpose();
        y = Y.row(t).transpose();
        update(x, y);
      },
      [] { return false; });  // no snapshot of a model in general
}

std::unique_ptr<OnlineRegressor> make_regressor(const std::string& name, Index n_inputs,
                                                Index n_outputs, const RegressorOptions& options) {
  RegressorFactory factory;
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    auto it = registry().find(name);
    if (it == registry().end()) throw_argument_error("name", "unknown regressor '" + name + "'; known: " + known_names());
    factory = it->second.factory;
  }
  check_at_least("n_inputs", n_inputs, 1);
  check_at_least("n_outputs", n_outputs, 1);
  return factory(n_inputs, n_outputs, options);
}

std::unique_ptr<OnlineRegressor> load_regressor(const std::string& path) {
  const std::string type = archive_type(path);
  RegressorLoader loader;
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    for (const auto& [name, entry] : registry()) {
      if (entry.archive_type == type) loader = entry.loader;
    }
  }
  if (!loader) throw FormatError(path + ": holds a " + type + ", which is not a registered online regressor");
  return loader(path);
}

std::vector<std::string> registered_regressors() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  std::vector<std::string> names;
  for (const auto& [name, entry] : registry()) names.push_back(name);
  return names;
}

}  // namespace myoctl
