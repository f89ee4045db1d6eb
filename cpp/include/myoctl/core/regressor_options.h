// Typed options of the online-regressor registry (online_regressor.h), and
// the one reader every factory uses to take them apart.
//
// An option is a flag, a whole number, a real number, a name (the value of
// an enum, e.g. "mode": "cholesky") or a list of real numbers (one per input,
// e.g. "lengthscales"). From Python, bool, int, float, str and a sequence or
// 1-D array of numbers map to these five; a whole number keeps all 64 bits (a
// seed above 2^53 stays exact).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace myoctl {

using RegressorOption = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

// Options for a factory: name -> value.
using RegressorOptions = std::map<std::string, RegressorOption>;

// "bool", "int", "float", "str" or "list" (the Python names: the options
// mostly come from Python).
std::string option_type_name(const RegressorOption& value);
// The value as an error message shows it: true, 30, 2.5, "tanh", [0.5, 2].
std::string option_to_string(const RegressorOption& value);

// Reads one model's options by type. Every error is std::invalid_argument
// naming the model, the option, what was expected and the value given, e.g.
//   "incremental_gp: option 'max_points': expected an int >= 1, got 2.5 (float)".
// An absent option gives the fallback. Holds a reference to `options`: use
// it while they live (inside a factory call).
class RegressorOptionReader {
 public:
  // Throws if `options` holds a name not in `known` (and lists the known ones).
  RegressorOptionReader(std::string model, const RegressorOptions& options, const std::vector<std::string>& known);

  // A finite real number: a float, or an int of at most 2^53 in magnitude.
  double real(const std::string& key, double fallback) const;
  // An int >= minimum.
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t minimum) const;
  // An int >= 0, all 63 bits kept.
  std::uint64_t seed(const std::string& key, std::uint64_t fallback) const;
  // A bool.
  bool flag(const std::string& key, bool fallback) const;
  // A list of exactly `size` finite reals, each > 0 when `positive`; nullptr
  // when absent (the caller has its own fallback).
  const std::vector<double>* reals(const std::string& key, std::size_t size, bool positive) const;
  // A str naming an enum value, turned into it by the enum's own parser:
  // parse(where, name) -> T, which throws std::invalid_argument naming
  // `where` ("<model>: option '<key>'") for a name it does not know (e.g.
  // gp::parse_update_mode).
  template <class T, class Parse>
  T choice(const std::string& key, Parse parse, T fallback) const {
    const std::string* name = text(key);
    return name == nullptr ? fallback : parse(where(key), *name);
  }

  // Whether `key` was given; the model's name.
  bool has(const std::string& key) const { return find(key) != nullptr; }
  const std::string& model() const { return model_; }

 private:
  // The str option `key`, nullptr when absent; throws for another type.
  const std::string* text(const std::string& key) const;
  std::string where(const std::string& key) const { return model_ + ": option '" + key + "'"; }
  const RegressorOption* find(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& expected, const RegressorOption& got) const;

  std::string model_;
  const RegressorOptions& options_;
};

}  // namespace myoctl
