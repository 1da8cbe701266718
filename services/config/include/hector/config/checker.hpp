#pragma once
#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <string>

#include "hector/config/diagnostic.hpp"

namespace hector::config {

/// Semantic checks on one (sub)message of a parsed document. Each failed check adds a diagnostic
/// at the field's own text position (or its parent's when the field is absent), so a validator
/// reports every violation, not only the first.
class Checker {
 public:
  Checker(const std::string& file, const google::protobuf::Descriptor* descriptor,
          const google::protobuf::TextFormat::ParseInfoTree* tree, Diagnostics* out,
          std::string path = "", SourceLocation fallback = {});

  /// Adds an error "value <value> violates: <rule>" at `field` unless `ok`.
  bool Check(bool ok, const std::string& field, const std::string& value, const std::string& rule);
  bool Check(bool ok, const std::string& field, double value, const std::string& rule);
  /// The same for element `index` of the `count` elements of a repeated scalar field (path
  /// `field[index]`): at the element's own position when each element is written as its own
  /// `field: value`, else at the field's first occurrence (a list `[a, b]` has one position).
  bool CheckElement(bool ok, const std::string& field, int index, int count, double value,
                    const std::string& rule);
  /// Adds a warning at `field` unless `ok`.
  void Warn(bool ok, const std::string& field, const std::string& message);
  /// Checks `lo <= value <= hi` (inclusive, with a rule text naming the bounds).
  bool InRange(const std::string& field, double value, double lo, double hi);
  /// Checks `value > 0`.
  bool Positive(const std::string& field, double value);

  /// The checker of a nested message field (index for repeated fields).
  Checker Child(const std::string& field, int index = -1) const;

  SourceLocation LocationOf(const std::string& field, int index = -1) const;
  std::string PathOf(const std::string& field, int index = -1) const;
  /// The document being checked (to resolve paths relative to it).
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  const google::protobuf::Descriptor* descriptor_;
  const google::protobuf::TextFormat::ParseInfoTree* tree_;
  Diagnostics* out_;
  std::string path_;
  SourceLocation fallback_;
};

/// Formats a double for messages (shortest round-trip form).
std::string FormatValue(double value);

}  // namespace hector::config
