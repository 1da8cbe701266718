#pragma once
// Input rules of requests and command-line values, and the one formatter of a broken rule:
// "<field>: value <value> violates: <rule>" — the wording of the document validators
// (hector::config::Checker), so a bad trim point, a bad flag and a bad mission field read alike.
// Every range check rejects NaN and ±Inf first: a comparison with NaN is false, so a bare
// `v < lo || v > hi` would let NaN through.
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace hector {

/// Shortest round-trip text of a number ("1e+308", "nan", "-inf", "0.25").
std::string FormatNumber(double value);

/// "<field>: value <value> violates: <rule>" (without "value …" when `value` is empty).
std::string FormatRuleViolation(std::string_view field, std::string_view value,
                                std::string_view rule);

/// The rule text of a closed range: "lo <= field <= hi".
std::string RangeRule(std::string_view field, double lo, double hi);

/// Collects the violations of one request point or one command line. Each check returns whether
/// the value passed; `first()` is the first violation, `all()` every one. Field names are
/// prefixed with `prefix` ("points[3]" gives "points[3].airspeed_m_per_s").
class InputCheck {
 public:
  explicit InputCheck(std::string prefix = "") : prefix_(std::move(prefix)) {}

  /// `ok`, else records "<field>: value <value> violates: <rule>".
  bool Check(bool ok, std::string_view field, double value, std::string_view rule);
  bool Check(bool ok, std::string_view field, std::string_view value, std::string_view rule);
  /// finite and lo <= value <= hi.
  bool InRange(std::string_view field, double value, double lo, double hi);
  /// finite and 0 < value <= hi.
  bool PositiveUpTo(std::string_view field, double value, double hi);
  /// finite.
  bool Finite(std::string_view field, double value);

  bool ok() const { return violations_.empty(); }
  const std::string& first() const;
  const std::vector<std::string>& all() const { return violations_; }
  /// "; "-joined violations.
  std::string Joined() const;

 private:
  std::string Name(std::string_view field) const;
  std::string prefix_;
  std::vector<std::string> violations_;
};

/// "points[<i>]" — the field path of a request's point `i`, used in every per-point message.
std::string PointPath(std::size_t i);

/// The first non-finite value among named outputs ({"total_power_W", v}, …), as
/// "<prefix>.<name> = nan is not finite (model failure)"; empty when all are finite. A model
/// output that is not finite is a failed point, never a converged one.
struct NamedValue {
  const char* name;
  double value;
};
std::string NonFiniteOutput(std::string_view prefix, std::initializer_list<NamedValue> outputs);

}  // namespace hector
