// Argument checks that hold in every build type.
//
// Public functions validate their inputs and throw std::invalid_argument with a
// message that names the argument and says what was expected, e.g.
//   "x: wrong size: expected 20, got 19".
// The bindings map std::invalid_argument to Python ValueError and
// std::runtime_error to RuntimeError. Internal invariants use assert().
// A call the object is not ready for throws StateError (below).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "myoctl/core/types.h"

namespace myoctl {

// A call the object is not ready for: a model used before it is fitted or
// holds any data, a stage-bound call in the wrong stage. An error of call
// order by the caller, not a failure of the library; the message says what
// to call first. Python: myoctl.StateError, a RuntimeError.
class StateError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Throws std::invalid_argument("<name>: <what>").
[[noreturn]] void throw_argument_error(const std::string& name, const std::string& what);

// `v` has exactly `expected` entries.
void check_size(const std::string& name, Index actual, Index expected);

// Every entry of `m` is finite (no NaN, no Inf).
void check_finite(const std::string& name, const Eigen::Ref<const Eigen::MatrixXd>& m);

// A scalar is finite and strictly positive.
void check_positive(const std::string& name, double value);

// A scalar is finite and >= 0.
void check_non_negative(const std::string& name, double value);

// lo <= value <= hi (both inclusive); value finite.
void check_in_range(const std::string& name, double value, double lo, double hi);

// A count (size, number of units, ...) is at least `minimum`.
void check_at_least(const std::string& name, long long value, long long minimum);

// `value / unit` rounded to the nearest integer, which must lie in [lo, hi]:
// the check comes before the conversion, so a huge or non-finite value is
// reported as given instead of as a wrapped integer. E.g. a period in s
// counted in physics steps of `unit` s.
long long rounded_count(const std::string& name, double value, double unit, long long lo, long long hi);

// `m` has the given shape; pass -1 for a dimension that may be anything.
void check_shape(const std::string& name, const Eigen::Ref<const Eigen::MatrixXd>& m,
                 Index rows, Index cols);

}  // namespace myoctl
