#include "hector/config/diagnostic.hpp"

#include <algorithm>

namespace hector::config {

std::string Diagnostic::ToString() const {
  std::string s = where.ToString() + ": ";
  if (severity == Severity::kWarning) s += "warning: ";
  if (!field.empty()) s += field + ": ";
  return s + message;
}

bool HasErrors(const Diagnostics& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(), [](const Diagnostic& d) {
    return d.severity == Diagnostic::Severity::kError;
  });
}

}  // namespace hector::config
