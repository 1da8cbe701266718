#include "hector/common/input_check.hpp"

#include <charconv>
#include <cmath>

namespace hector {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[400];
  const double magnitude = std::abs(value);
  // Plain digits in the range people write them (100000, 0.0258), else the shortest form (1e+308).
  if (magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15)) {
    auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::fixed);
    if (ec == std::errc()) return std::string(buf, end);
  }
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(value);
}

std::string FormatRuleViolation(std::string_view field, std::string_view value,
                                std::string_view rule) {
  std::string out(field);
  out += value.empty() ? ": violates: " : ": value ";
  if (!value.empty()) {
    out += value;
    out += " violates: ";
  }
  out += rule;
  return out;
}

std::string RangeRule(std::string_view field, double lo, double hi) {
  return FormatNumber(lo) + " <= " + std::string(field) + " <= " + FormatNumber(hi);
}

std::string InputCheck::Name(std::string_view field) const {
  if (prefix_.empty()) return std::string(field);
  return prefix_ + "." + std::string(field);
}

bool InputCheck::Check(bool ok, std::string_view field, std::string_view value,
                       std::string_view rule) {
  if (!ok) violations_.push_back(FormatRuleViolation(Name(field), value, rule));
  return ok;
}

bool InputCheck::Check(bool ok, std::string_view field, double value, std::string_view rule) {
  return Check(ok, field, FormatNumber(value), rule);
}

bool InputCheck::InRange(std::string_view field, double value, double lo, double hi) {
  return Check(std::isfinite(value) && value >= lo && value <= hi, field, value,
               RangeRule(field, lo, hi));
}

bool InputCheck::PositiveUpTo(std::string_view field, double value, double hi) {
  return Check(std::isfinite(value) && value > 0.0 && value <= hi, field, value,
               "0 < " + std::string(field) + " <= " + FormatNumber(hi));
}

bool InputCheck::Finite(std::string_view field, double value) {
  return Check(std::isfinite(value), field, value, std::string(field) + " is finite");
}

const std::string& InputCheck::first() const {
  static const std::string kNone;
  return violations_.empty() ? kNone : violations_.front();
}

std::string InputCheck::Joined() const {
  std::string out;
  for (const auto& v : violations_) out += (out.empty() ? "" : "; ") + v;
  return out;
}

std::string PointPath(std::size_t i) { return "points[" + std::to_string(i) + "]"; }

std::string NonFiniteOutput(std::string_view prefix, std::initializer_list<NamedValue> outputs) {
  for (const auto& o : outputs) {
    if (!std::isfinite(o.value)) {
      return std::string(prefix) + "." + o.name + " = " + FormatNumber(o.value) +
             " is not finite (model failure)";
    }
  }
  return {};
}

}  // namespace hector
