#pragma once
#include <string>
#include <vector>

#include "hector/common/errors.hpp"

namespace hector::config {

/// One problem found in a document: where (1-based line/column), which field (a path such as
/// `tasks[2].cruise.airspeed_m_per_s`), and what is wrong.
struct Diagnostic {
  enum class Severity { kError, kWarning };
  Severity severity = Severity::kError;
  SourceLocation where;
  std::string field;
  std::string message;
  /// "file:line:column: field: message" (warnings say "warning: " before the field).
  std::string ToString() const;
};

using Diagnostics = std::vector<Diagnostic>;

bool HasErrors(const Diagnostics& diagnostics);

}  // namespace hector::config
