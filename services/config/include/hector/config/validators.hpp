#pragma once
#include <google/protobuf/message.h>

#include <functional>
#include <map>
#include <string>

#include "hector/config/checker.hpp"

namespace hector::config {

/// A semantic validator of one document type: adds a diagnostic for every violation.
using Validator = std::function<void(const google::protobuf::Message&, Checker&)>;

/// Document type (full protobuf name) → {kind expected in the header, validator}.
struct DocumentType {
  std::string kind;
  const google::protobuf::Descriptor* descriptor = nullptr;
  Validator validate;
};
const std::map<std::string, DocumentType>& DocumentTypes();

/// Checks a DocumentHeader (kind, name, version, provenance) under `checker` (the header field).
void ValidateHeader(const google::protobuf::Message& header, const std::string& expected_kind,
                    Checker& checker);

}  // namespace hector::config
