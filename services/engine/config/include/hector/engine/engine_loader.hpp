#pragma once
// Engine document (hector.doc.Engine + its hector.doc.EngineCalibration + the map files) ->
// hector::engine::EngineModel. Models travel as data: ResolveEngineDocument turns the document,
// its calibration file and its maps into ONE self-contained text (calibration merged, map JSON
// inlined) whose SHA-256 is the model identity; ParseEngineModel reads that text (the service
// does exactly this), and LoadEngineModel(path) = resolve + parse, so the CLI in-process and the
// service solve the same model bit for bit.
#include <optional>
#include <string>

#include "hector/config/diagnostic.hpp"
#include "hector/engine/calibration.hpp"
#include "hector/engine/engine_model.hpp"

namespace hector::engine {

struct ResolvedEngine {
  std::string name;          // the header name
  std::string text;          // self-contained document text (empty on error)
  config::Diagnostics diagnostics;
  bool ok() const { return !text.empty() && !config::HasErrors(diagnostics); }
};

/// Reads the engine document at `path`, its calibration file and its maps (paths relative to
/// the document). Never throws; problems are diagnostics with file:line:column.
ResolvedEngine ResolveEngineDocument(const std::string& path);

struct LoadedEngine {
  std::optional<EngineModel> engine;      // designed (map scalars fixed)
  std::optional<EngineDefinition> definition;
  CalibrationTargets targets;             // from the design block
  std::string resolved_text;              // what was parsed (LoadEngineModel)
  config::Diagnostics diagnostics;
};

/// Parses a resolved (or plain) engine text; `name` names it in diagnostics; `base_dir` resolves
/// map and calibration paths when they are not inlined (empty: inlined only).
LoadedEngine ParseEngineModel(const std::string& name, const std::string& text,
                              const std::string& base_dir = "");

/// Resolve + parse.
LoadedEngine LoadEngineModel(const std::string& path);

/// The definition for `hector engine calibrate`: like LoadEngineModel but the calibration file
/// may be absent (the knobs then start from the document's fixed knobs, bypass 0.1, scale 0.96),
/// and no design is run. `calibration_path` is where the document says the file lives.
struct CalibrationSetup {
  std::optional<EngineDefinition> definition;
  CalibrationTargets targets;
  std::string calibration_path;
  config::Diagnostics diagnostics;
};
CalibrationSetup LoadCalibrationSetup(const std::string& path);

/// The text of an EngineCalibration document recording `result` (header, knobs, report).
std::string CalibrationDocumentText(const std::string& engine_name, const CalibrationResult& result,
                                    const std::string& date);

}  // namespace hector::engine
