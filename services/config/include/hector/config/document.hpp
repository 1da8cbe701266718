#pragma once
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "hector/config/diagnostic.hpp"

namespace hector::config {

/// A parsed document: the message, its type and every diagnostic (syntax or semantic).
struct LoadedDocument {
  std::string path;
  std::string type_name;   // full protobuf name, e.g. hector.doc.Mission
  std::unique_ptr<google::protobuf::Message> message;
  Diagnostics diagnostics;
  bool ok() const { return message != nullptr && !HasErrors(diagnostics); }
};

/// The type named by the document's `# proto-message: <Type>` line (first comment lines), or "".
/// A bare name (Mission) means hector.doc.Mission.
std::string ProtoMessageLine(const std::string& text);

/// Parses text-format `text` (of `file`, for the messages) into `message`, recording field
/// locations in `tree`. Syntax errors become diagnostics with file:line:column; false when the
/// text does not parse. The one parser of every document loader (missions, aircraft, engines,
/// combustors, calibrations).
bool ParseTextFormat(const std::string& file, const std::string& text,
                     google::protobuf::Message* message,
                     google::protobuf::TextFormat::ParseInfoTree* tree, Diagnostics* out);

/// Reads and parses a text-format document and runs the semantic validator registered for its
/// type. `type` overrides the `# proto-message:` line. Never throws for a bad document: every
/// problem is a diagnostic (parsing stops at the first syntax error; semantics report all).
LoadedDocument LoadDocument(const std::string& path, const std::optional<std::string>& type = {});

/// Same on text already in memory (`path` names it in diagnostics).
LoadedDocument ParseDocument(const std::string& path, const std::string& text,
                             const std::optional<std::string>& type = {});

/// While alive (on this thread), LoadDocument(path) takes the text of `path` from `texts`
/// instead of the file system: a submitted bundle is validated (references included) without
/// opening any path (architecture §1: a remote orchestrator never opens paths in a request).
class ScopedDocumentOverlay {
 public:
  explicit ScopedDocumentOverlay(std::map<std::string, std::string> texts);
  ~ScopedDocumentOverlay();
  ScopedDocumentOverlay(const ScopedDocumentOverlay&) = delete;
  ScopedDocumentOverlay& operator=(const ScopedDocumentOverlay&) = delete;

 private:
  std::map<std::string, std::string> texts_;
  const std::map<std::string, std::string>* previous_;
};

/// The document types hector knows (full names).
std::vector<std::string> KnownDocumentTypes();

}  // namespace hector::config
