#include "myoctl/core/regressor_options.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "myoctl/core/errors.h"

namespace myoctl {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

}  // namespace

std::string option_type_name(const RegressorOption& value) {
  static const char* const kNames[] = {"bool", "int", "float", "str", "list"};
  static_assert(std::variant_size_v<RegressorOption> == 5, "a name for each alternative");
  return kNames[value.index()];
}

std::string option_to_string(const RegressorOption& value) {
  if (const auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* s = std::get_if<std::string>(&value)) return "\"" + *s + "\"";
  std::ostringstream out;
  out.precision(17);
  if (const auto* list = std::get_if<std::vector<double>>(&value)) {
    out << "[";
    for (std::size_t i = 0; i < list->size(); ++i) out << (i ? ", " : "") << (*list)[i];
    out << "]";
    return out.str();
  }
  out << std::get<double>(value);
  return out.str();
}

RegressorOptionReader::RegressorOptionReader(std::string model, const RegressorOptions& options,
                                             const std::vector<std::string>& known)
    : model_(std::move(model)), options_(options) {
  for (const auto& [key, value] : options_) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw_argument_error(model_, "unknown option '" + key + "'; known: " + join(known));
    }
  }
}

const RegressorOption* RegressorOptionReader::find(const std::string& key) const {
  const auto it = options_.find(key);
  return it == options_.end() ? nullptr : &it->second;
}

void RegressorOptionReader::fail(const std::string& key, const std::string& expected,
                                 const RegressorOption& got) const {
  throw_argument_error(where(key), "expected " + expected + ", got " + option_to_string(got) + " (" + option_type_name(got) + ")");
}

double RegressorOptionReader::real(const std::string& key, double fallback) const {
  const RegressorOption* v = find(key);
  if (v == nullptr) return fallback;
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  if (const auto* d = std::get_if<double>(v)) {
    if (std::isfinite(*d)) return *d;
  } else if (const auto* i = std::get_if<std::int64_t>(v)) {
    if (*i >= -kExact && *i <= kExact) return static_cast<double>(*i);
  }
  fail(key, "a finite float (or an int of at most 2^53 in magnitude)", *v);
}

std::int64_t RegressorOptionReader::integer(const std::string& key, std::int64_t fallback,
                                            std::int64_t minimum) const {
  const RegressorOption* v = find(key);
  if (v == nullptr) return fallback;
  const auto* i = std::get_if<std::int64_t>(v);
  if (i == nullptr || *i < minimum) fail(key, "an int >= " + std::to_string(minimum), *v);
  return *i;
}

std::uint64_t RegressorOptionReader::seed(const std::string& key, std::uint64_t fallback) const {
  const RegressorOption* v = find(key);
  if (v == nullptr) return fallback;
  const auto* i = std::get_if<std::int64_t>(v);
  if (i == nullptr || *i < 0) fail(key, "an int >= 0 (a seed)", *v);
  return static_cast<std::uint64_t>(*i);
}

bool RegressorOptionReader::flag(const std::string& key, bool fallback) const {
  const RegressorOption* v = find(key);
  if (v == nullptr) return fallback;
  const auto* b = std::get_if<bool>(v);
  if (b == nullptr) fail(key, "a bool", *v);
  return *b;
}

const std::vector<double>* RegressorOptionReader::reals(const std::string& key, std::size_t size,
                                                        bool positive) const {
  const RegressorOption* v = find(key);
  if (v == nullptr) return nullptr;
  const auto* list = std::get_if<std::vector<double>>(v);
  const bool ok = list != nullptr && list->size() == size &&
                  std::all_of(list->begin(), list->end(), [&](double x) { return std::isfinite(x) && (!positive || x > 0); });
  if (!ok) {
    fail(key, "a list of " + std::to_string(size) + (positive ? " finite reals > 0" : " finite reals"), *v);
  }
  return list;
}

const std::string* RegressorOptionReader::text(const std::string& key) const {
  const RegressorOption* v = find(key);
  if (v == nullptr) return nullptr;
  const auto* s = std::get_if<std::string>(v);
  if (s == nullptr) fail(key, "a str", *v);
  return s;
}

}  // namespace myoctl
