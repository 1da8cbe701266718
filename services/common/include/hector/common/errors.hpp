#pragma once
#include <stdexcept>
#include <string>

namespace hector {

/// Where a configuration value came from: file and 1-based line/column (0 = unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  /// "file:line:column" (omits unknown parts).
  std::string ToString() const;
};

/// A configuration or input error: place, field, value and the rule it broke.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(SourceLocation where, std::string field, std::string value, std::string rule);
  const SourceLocation& where() const { return where_; }
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  SourceLocation where_;
  std::string field_;
  std::string value_;
  std::string rule_;
};

/// A model precondition violated at run time (a caller passed an impossible state).
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string model, std::string field, std::string value, std::string rule);
};

/// Formats "file:line:column: field: value <value> breaks rule: <rule>".
std::string FormatViolation(const SourceLocation& where, const std::string& field,
                            const std::string& value, const std::string& rule);

}  // namespace hector
