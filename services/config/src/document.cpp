#include <map>
#include "hector/config/document.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <sstream>

#include "hector/config/checker.hpp"
#include "hector/config/validators.hpp"

namespace hector::config {

namespace gp = google::protobuf;

namespace {
class Collector final : public gp::io::ErrorCollector {
 public:
  Collector(std::string file, Diagnostics* out) : file_(std::move(file)), out_(out) {}
  void AddError(int line, gp::io::ColumnNumber column, const std::string& message) override {
    out_->push_back({Diagnostic::Severity::kError, {file_, line + 1, column + 1}, "", message});
  }
  void AddWarning(int line, gp::io::ColumnNumber column, const std::string& message) override {
    out_->push_back({Diagnostic::Severity::kWarning, {file_, line + 1, column + 1}, "", message});
  }

 private:
  std::string file_;
  Diagnostics* out_;
};
}  // namespace

bool ParseTextFormat(const std::string& file, const std::string& text, gp::Message* message,
                     gp::TextFormat::ParseInfoTree* tree, Diagnostics* out) {
  Collector collector(file, out);
  gp::TextFormat::Parser parser;
  parser.RecordErrorsTo(&collector);
  parser.WriteLocationsTo(tree);
  if (parser.ParseFromString(text, message)) return true;
  if (!HasErrors(*out)) {
    out->push_back({Diagnostic::Severity::kError, {file, 0, 0}, "", "text-format parse failed"});
  }
  return false;
}

std::string ProtoMessageLine(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  const std::string key = "proto-message:";
  while (std::getline(in, line)) {
    auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] != '#') break;  // only the leading comment block
    auto pos = line.find(key, first);
    if (pos == std::string::npos) continue;
    auto name = line.substr(pos + key.size());
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t\r") + 1);
    if (!name.empty() && name.find('.') == std::string::npos) name = "hector.doc." + name;
    return name;
  }
  return "";
}

std::vector<std::string> KnownDocumentTypes() {
  std::vector<std::string> out;
  for (const auto& [name, t] : DocumentTypes()) out.push_back(name);
  return out;
}

LoadedDocument ParseDocument(const std::string& path, const std::string& text,
                             const std::optional<std::string>& type) {
  LoadedDocument doc;
  doc.path = path;
  std::string type_name = type ? *type : ProtoMessageLine(text);
  if (type && !type_name.empty() && type_name.find('.') == std::string::npos) {
    type_name = "hector.doc." + type_name;
  }
  std::string known;
  for (const auto& n : KnownDocumentTypes()) known += (known.empty() ? "" : ", ") + n;
  if (type_name.empty()) {
    doc.diagnostics.push_back({Diagnostic::Severity::kError, {path, 1, 1}, "proto-message",
                               "the document must start with a `# proto-message: <Type>` line "
                               "(or pass --type); known types: " + known});
    return doc;
  }
  auto types = DocumentTypes();
  auto it = types.find(type_name);
  if (it == types.end()) {
    doc.diagnostics.push_back({Diagnostic::Severity::kError, {path, 1, 1}, "proto-message",
                               "value " + type_name + " violates: one of " + known});
    return doc;
  }
  doc.type_name = type_name;
  const auto& dt = it->second;
  std::unique_ptr<gp::Message> message(
      gp::MessageFactory::generated_factory()->GetPrototype(dt.descriptor)->New());
  gp::TextFormat::ParseInfoTree tree;
  if (!ParseTextFormat(path, text, message.get(), &tree, &doc.diagnostics)) return doc;
  Checker root(path, dt.descriptor, &tree, &doc.diagnostics, "", {path, 1, 1});
  const auto* header_field = dt.descriptor->FindFieldByName("header");
  if (header_field != nullptr) {
    const auto* reflection = message->GetReflection();
    root.Check(reflection->HasField(*message, header_field), "header", "",
               "every document starts with a header {kind, name, version, provenance}");
    if (reflection->HasField(*message, header_field)) {
      auto hc = root.Child("header");
      ValidateHeader(reflection->GetMessage(*message, header_field), dt.kind, hc);
    }
  }
  dt.validate(*message, root);
  doc.message = std::move(message);
  return doc;
}

namespace {
thread_local const std::map<std::string, std::string>* g_overlay = nullptr;
}  // namespace

ScopedDocumentOverlay::ScopedDocumentOverlay(std::map<std::string, std::string> texts)
    : texts_(std::move(texts)), previous_(g_overlay) {
  g_overlay = &texts_;
}

ScopedDocumentOverlay::~ScopedDocumentOverlay() { g_overlay = previous_; }

LoadedDocument LoadDocument(const std::string& path, const std::optional<std::string>& type) {
  if (g_overlay != nullptr) {
    auto it = g_overlay->find(path);
    if (it != g_overlay->end()) return ParseDocument(path, it->second, type);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadedDocument doc;
    doc.path = path;
    doc.diagnostics.push_back(
        {Diagnostic::Severity::kError, {path, 0, 0}, "", "cannot open the file for reading"});
    return doc;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  return ParseDocument(path, buf.str(), type);
}

}  // namespace hector::config
