// `hector validate FILE…`: syntax and semantic checks, no DDS participant. Mission and aircraft
// documents go through the services/config registry; model documents (engine, combustor and
// their calibrations) resolve the files they reference (maps, thermo data, the document a
// calibration belongs to), so their own loaders validate them — with the diagnostics that
// `hector engine|emissions` and the services report for the same file.
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hector/proto/combustor.pb.h"
#include "commands.hpp"
#include "hector/proto/engine.pb.h"
#include "hector/config/document.hpp"
#include "hector/config/validators.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/engine/engine_loader.hpp"

namespace hector::cli {

namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// What a model-document check found: the diagnostics and, for a calibration, the document it was
/// checked with.
struct ModelCheck {
  config::Diagnostics diagnostics;
  std::string checked_with;
};

config::Diagnostic Error(const std::string& path, const std::string& field,
                         const std::string& message) {
  return {config::Diagnostic::Severity::kError, {path, 1, 1}, field, message};
}

/// The engine document in `calibration`'s directory whose calibration_file names it, or "".
std::string EngineOfCalibration(const std::string& calibration) {
  const fs::path cal = fs::path(calibration);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(cal.parent_path().empty() ? "." : cal.parent_path(), ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".textproto") continue;
    const std::string text = ReadText(entry.path().string());
    if (config::ProtoMessageLine(text) != "hector.doc.Engine") continue;
    doc::Engine engine;
    google::protobuf::TextFormat::Parser parser;
    parser.AllowPartialMessage(true);
    if (!parser.ParseFromString(text, &engine)) continue;
    if (!engine.calibration_file().empty() &&
        (entry.path().parent_path() / engine.calibration_file()).lexically_normal() ==
            cal.lexically_normal()) {
      return entry.path().string();
    }
  }
  return "";
}

const std::map<std::string, std::function<ModelCheck(const std::string&, const std::string&)>>&
ModelDocumentChecks() {
  static const std::map<std::string,
                        std::function<ModelCheck(const std::string&, const std::string&)>>
      kChecks = {
          {"hector.doc.Engine",
           [](const std::string& path, const std::string&) {
             return ModelCheck{engine::LoadEngineModel(path).diagnostics, ""};
           }},
          {"hector.doc.EngineCalibration",
           [](const std::string& path, const std::string&) {
             const std::string engine_path = EngineOfCalibration(path);
             if (engine_path.empty()) {
               return ModelCheck{
                   {Error(path, "calibration",
                          "no engine document beside it names this file in calibration_file; an "
                          "engine calibration is checked with its engine (hector validate "
                          "ENGINE.textproto)")},
                   ""};
             }
             return ModelCheck{engine::LoadEngineModel(engine_path).diagnostics, engine_path};
           }},
          {"hector.doc.Combustor",
           [](const std::string& path, const std::string&) {
             return ModelCheck{emissions::LoadCombustor(path).diagnostics, ""};
           }},
          {"hector.doc.CombustorCalibration",
           [](const std::string& path, const std::string& text) {
             doc::CombustorCalibration cal;
             google::protobuf::TextFormat::Parser parser;
             parser.AllowPartialMessage(true);
             if (!parser.ParseFromString(text, &cal) || cal.combustor().empty()) {
               // The loader reports the syntax error (or the missing field) with its place.
               return ModelCheck{emissions::LoadCombustor("", path).diagnostics, ""};
             }
             const std::string combustor =
                 (fs::path(path).parent_path() / cal.combustor()).lexically_normal().string();
             return ModelCheck{emissions::LoadCombustor(combustor, path).diagnostics, combustor};
           }},
      };
  return kChecks;
}

}  // namespace

void AddValidateCommand(CLI::App& app, std::function<int()>& run) {
  struct Args {
    std::vector<std::string> files;
    std::string type;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("validate", "check documents: syntax (file:line:column) and every "
                                             "semantic rule");
  cmd->add_option("files", args->files, "documents (text-format protobuf)")->required();
  cmd->add_option("--type", args->type,
                  "document type when the file has no `# proto-message:` line (e.g. Mission)");
  cmd->add_flag("-q,--quiet", args->quiet, "print only problems");
  cmd->callback([&run, args] {
    run = [args] {
      int bad = 0;
      for (const auto& f : args->files) {
        std::string type_name = args->type;
        if (!type_name.empty() && type_name.find('.') == std::string::npos) {
          type_name = "hector.doc." + type_name;
        }
        const std::string text = fs::is_regular_file(f) ? ReadText(f) : std::string();
        if (type_name.empty()) type_name = config::ProtoMessageLine(text);
        config::Diagnostics diagnostics;
        std::string checked_with;
        bool ok = false;
        if (auto it = ModelDocumentChecks().find(type_name);
            it != ModelDocumentChecks().end() && !text.empty()) {
          auto check = it->second(f, text);
          diagnostics = std::move(check.diagnostics);
          checked_with = check.checked_with;
          ok = !config::HasErrors(diagnostics);
        } else if (!type_name.empty() && config::DocumentTypes().count(type_name) == 0) {
          std::string known;
          for (const auto& n : config::KnownDocumentTypes()) known += (known.empty() ? "" : ", ") + n;
          for (const auto& [n, check] : ModelDocumentChecks()) known += ", " + n;
          diagnostics.push_back(Error(f, "proto-message", "value " + type_name + " violates: one of " + known));
        } else {
          auto doc = config::LoadDocument(
              f, args->type.empty() ? std::nullopt : std::optional<std::string>(args->type));
          ok = doc.ok();
          type_name = doc.type_name;
          diagnostics = std::move(doc.diagnostics);
        }
        for (const auto& d : diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
        if (ok) {
          if (!args->quiet) {
            std::printf("%s: ok (%s%s)\n", f.c_str(), type_name.c_str(),
                        checked_with.empty() ? "" : (", with " + checked_with).c_str());
          }
        } else {
          ++bad;
          std::size_t n = 0;
          for (const auto& d : diagnostics) n += d.severity == config::Diagnostic::Severity::kError;
          std::printf("%s: %zu error(s)\n", f.c_str(), n);
        }
      }
      return bad == 0 ? kExitOk : kExitInvalid;
    };
  });
}

}  // namespace hector::cli
