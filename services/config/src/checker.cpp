#include "hector/config/checker.hpp"

#include "hector/common/input_check.hpp"

namespace hector::config {

namespace gp = google::protobuf;

std::string FormatValue(double value) { return FormatNumber(value); }

Checker::Checker(const std::string& file, const gp::Descriptor* descriptor,
                 const gp::TextFormat::ParseInfoTree* tree, Diagnostics* out, std::string path,
                 SourceLocation fallback)
    : file_(file),
      descriptor_(descriptor),
      tree_(tree),
      out_(out),
      path_(std::move(path)),
      fallback_(fallback) {
  if (fallback_.file.empty()) fallback_.file = file_;
}

std::string Checker::PathOf(const std::string& field, int index) const {
  std::string p = path_.empty() ? field : path_ + "." + field;
  if (index >= 0) p += "[" + std::to_string(index) + "]";
  return p;
}

SourceLocation Checker::LocationOf(const std::string& field, int index) const {
  const gp::FieldDescriptor* fd = descriptor_ ? descriptor_->FindFieldByName(field) : nullptr;
  if (fd != nullptr && tree_ != nullptr) {
    auto loc = tree_->GetLocation(fd, fd->is_repeated() ? (index < 0 ? 0 : index) : -1);
    if (loc.line >= 0) return {file_, loc.line + 1, loc.column + 1};  // protobuf is 0-based
  }
  return fallback_;
}

bool Checker::Check(bool ok, const std::string& field, const std::string& value,
                    const std::string& rule) {
  if (ok) return true;
  std::string message = value.empty() ? "violates: " + rule : "value " + value + " violates: " + rule;
  out_->push_back({Diagnostic::Severity::kError, LocationOf(field), PathOf(field), message});
  return false;
}

bool Checker::Check(bool ok, const std::string& field, double value, const std::string& rule) {
  return Check(ok, field, FormatValue(value), rule);
}

bool Checker::CheckElement(bool ok, const std::string& field, int index, int count, double value,
                           const std::string& rule) {
  if (ok) return true;
  SourceLocation where = fallback_;
  const gp::FieldDescriptor* fd = descriptor_ ? descriptor_->FindFieldByName(field) : nullptr;
  if (fd != nullptr && fd->is_repeated() && tree_ != nullptr) {
    // The parser records one location per `field:` occurrence, and a list `[a, b]` is one: the
    // element's own location only when every element was written on its own, else the first.
    int locations = 0;
    while (tree_->GetLocation(fd, locations).line >= 0) ++locations;
    const int at = locations == count && index < count ? index : 0;
    auto loc = tree_->GetLocation(fd, at);
    if (loc.line >= 0) where = {file_, loc.line + 1, loc.column + 1};
  }
  out_->push_back({Diagnostic::Severity::kError, where, PathOf(field, index),
                   "value " + FormatValue(value) + " violates: " + rule});
  return false;
}

void Checker::Warn(bool ok, const std::string& field, const std::string& message) {
  if (ok) return;
  out_->push_back({Diagnostic::Severity::kWarning, LocationOf(field), PathOf(field), message});
}

bool Checker::InRange(const std::string& field, double value, double lo, double hi) {
  return Check(value >= lo && value <= hi, field, value,
               FormatValue(lo) + " <= " + field + " <= " + FormatValue(hi));
}

bool Checker::Positive(const std::string& field, double value) {
  return Check(value > 0.0, field, value, field + " > 0");
}

Checker Checker::Child(const std::string& field, int index) const {
  const gp::FieldDescriptor* fd = descriptor_ ? descriptor_->FindFieldByName(field) : nullptr;
  const gp::TextFormat::ParseInfoTree* sub = nullptr;
  const gp::Descriptor* sub_desc = nullptr;
  if (fd != nullptr && fd->type() == gp::FieldDescriptor::TYPE_MESSAGE) {
    sub_desc = fd->message_type();
    if (tree_ != nullptr) {
      sub = tree_->GetTreeForNested(fd, fd->is_repeated() ? (index < 0 ? 0 : index) : -1);
    }
  }
  return Checker(file_, sub_desc, sub, out_, PathOf(field, index), LocationOf(field, index));
}

}  // namespace hector::config
