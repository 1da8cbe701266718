#include "hector/common/errors.hpp"

namespace hector {

std::string SourceLocation::ToString() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

std::string FormatViolation(const SourceLocation& where, const std::string& field,
                            const std::string& value, const std::string& rule) {
  std::string s = where.ToString() + ": " + field + ": ";
  if (!value.empty()) s += "value " + value + " ";
  s += "violates: " + rule;
  return s;
}

ConfigError::ConfigError(SourceLocation where, std::string field, std::string value,
                         std::string rule)
    : std::runtime_error(FormatViolation(where, field, value, rule)),
      where_(std::move(where)),
      field_(std::move(field)),
      value_(std::move(value)),
      rule_(std::move(rule)) {}

ModelError::ModelError(std::string model, std::string field, std::string value, std::string rule)
    : std::runtime_error(model + ": " + field + ": value " + value + " violates: " + rule) {}

}  // namespace hector
