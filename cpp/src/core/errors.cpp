#include "myoctl/core/errors.h"

namespace myoctl {

void throw_argument_error(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

void check_size(const std::string& name, Index actual, Index expected) {
  if (actual != expected) {
    std::ostringstream s;
    s << "wrong size: expected " << expected << ", got " << actual;
    throw_argument_error(name, s.str());
  }
}

void check_finite(const std::string& name, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  if (!m.allFinite()) {
    for (Index j = 0; j < m.cols(); ++j) {
      for (Index i = 0; i < m.rows(); ++i) {
        if (!std::isfinite(m(i, j))) {
          std::ostringstream s;
          s << "must be finite, found " << m(i, j) << " at ";
          if (m.cols() == 1) {
            s << "index " << i;
          } else {
            s << "(" << i << ", " << j << ")";
          }
          throw_argument_error(name, s.str());
        }
      }
    }
  }
}

void check_positive(const std::string& name, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream s;
    s << "must be finite and > 0, got " << value;
    throw_argument_error(name, s.str());
  }
}

void check_non_negative(const std::string& name, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    std::ostringstream s;
    s << "must be finite and >= 0, got " << value;
    throw_argument_error(name, s.str());
  }
}

void check_in_range(const std::string& name, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    std::ostringstream s;
    s << "must be in [" << lo << ", " << hi << "], got " << value;
    throw_argument_error(name, s.str());
  }
}

void check_at_least(const std::string& name, long long value, long long minimum) {
  if (value < minimum) {
    std::ostringstream s;
    s << "must be >= " << minimum << ", got " << value;
    throw_argument_error(name, s.str());
  }
}

long long rounded_count(const std::string& name, double value, double unit, long long lo, long long hi) {
  const double count = std::isfinite(value) && unit > 0.0 ? std::round(value / unit) : std::nan("");
  // Compared as doubles: lo and hi are far inside the range a double holds
  // exactly enough, and a NaN fails both comparisons.
  if (!(count >= static_cast<double>(lo) && count <= static_cast<double>(hi))) {
    std::ostringstream s;
    s << "must be finite and round to " << lo << " .. " << hi << " steps of " << unit << ", got " << value;
    throw_argument_error(name, s.str());
  }
  return static_cast<long long>(count);
}

void check_shape(const std::string& name, const Eigen::Ref<const Eigen::MatrixXd>& m,
                 Index rows, Index cols) {
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols)) {
    std::ostringstream s;
    s << "wrong shape: expected (" << (rows >= 0 ? std::to_string(rows) : "any") << ", "
      << (cols >= 0 ? std::to_string(cols) : "any") << "), got (" << m.rows() << ", "
      << m.cols() << ")";
    // Python's 1-D arrays arrive as one column: say so, rather than leave the
    // user looking for the (n, 1) array they never made.
    if (m.cols() == 1 && cols > 1) {
      s << " (a 1-D array of length " << m.rows() << " is read as one column; pass shape (n, " << cols
        << "), e.g. x[None, :] for one row)";
    }
    throw_argument_error(name, s.str());
  }
}

}  // namespace myoctl
