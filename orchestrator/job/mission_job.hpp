#pragma once
// A mission job: the mission document and every document it references, bundled (architecture
// §1: a remote orchestrator never opens paths), loaded into models, and run against ports. The
// same code serves `hector run --in-process` (in-process ports) and hector-orchestrator (DDS
// ports), so both paths build the same requests from the same documents.
#include <map>
#include <memory>
#include <string>

#include "emissions_msgs.h"
#include "engine_msgs.h"
#include "hector/emissions/reactor_chain.hpp"
#include "hector/engine/engine_model.hpp"
#include "hector/mission/mission.hpp"
#include "hector/mission/mission_runner.hpp"
#include "hector/mission/segmenter.hpp"
#include "hector/proto/bundle.pb.h"
#include "hector/trim/aircraft_model.hpp"
#include "mission_ports.hpp"
#include "trim_msgs.h"

namespace hector::job {

/// What the user asked for on the command line (or in a submit).
struct RunSettings {
  std::string schedule = "sequential";
  double tolerance = 1.0e-4;
  int max_iterations = 20;
  std::string run_id;
};

/// Reads the mission, its aircraft, the aircraft's engine and combustor calibrations (paths
/// relative to the referring file), resolves each model document with the files it references,
/// and returns the bundle. Throws hector::ConfigError with every diagnostic (file:line:col).
doc::MissionBundle BuildBundle(const std::string& mission_path, const RunSettings& settings);
/// The same from the mission's text (`mission_path` names it and is the base of its relative
/// paths).
doc::MissionBundle BuildBundleFromText(const std::string& mission_path, const std::string& mission_text,
                                       const RunSettings& settings);
/// A job's bundle from any document a job runs: a mission (hector.doc.Mission) or a study (its
/// proto-message line says which; studies take the run id only). `hector submit` and the Python
/// client use it.
doc::MissionBundle BuildAnyBundle(const std::string& name, const std::string& text, const RunSettings& settings);
doc::MissionBundle BuildAnyBundleFromFile(const std::string& path, const RunSettings& settings);

/// A bundle parsed into models, with the model references the requests carry.
struct LoadedJob {
  mission::Mission mission;
  mission::MissionProfile profile;
  std::shared_ptr<const trim::AircraftModel> aircraft;
  v1::ModelRef aircraft_ref;
  std::shared_ptr<const engine::EngineModel> engine;
  v1::ModelRef engine_ref;
  std::map<std::string, std::shared_ptr<const emissions::CombustorModel>> combustors;
  std::map<std::string, v1::ModelRef> combustor_refs;
  mission::MissionRunOptions options;   // without callbacks
  struct Document {
    std::string kind, name, text;
  };
  std::vector<Document> documents;  // every resolved model document (the holder serves them)
};

/// Parses every document of the bundle (hashes checked). Throws hector::ConfigError naming the
/// document and its diagnostics.
LoadedJob LoadJob(const doc::MissionBundle& bundle);

/// In-process ports on the job's models (no DDS participant).
struct InProcessPorts {
  std::unique_ptr<ports::InProcessTrimPort> trim;
  std::unique_ptr<ports::InProcessEnginePort> engine;
  std::unique_ptr<ports::InProcessEmissionsPort> emissions;
  mission::MissionPorts ports() const { return {trim.get(), engine.get(), emissions.get()}; }
};
InProcessPorts MakeInProcessPorts(const LoadedJob& job);

/// One in-process trim or engine port on a model (what MakeInProcessPorts builds; also for studies
/// and calibrations that vary a model, e.g. `hector trim calibrate`).
std::unique_ptr<ports::InProcessTrimPort> MakeInProcessTrimPort(
    std::shared_ptr<const trim::AircraftModel> aircraft, v1::ModelRef ref);
std::unique_ptr<ports::InProcessEnginePort> MakeInProcessEnginePort(
    std::shared_ptr<const engine::EngineModel> engine, v1::ModelRef ref);

/// An in-process emissions port on combustor models by calibration label (what
/// MakeInProcessPorts builds; also for studies that run missions, e.g. a sweep).
std::unique_ptr<ports::InProcessEmissionsPort> MakeInProcessEmissionsPort(
    const std::map<std::string, std::shared_ptr<const emissions::CombustorModel>>& combustors,
    const std::map<std::string, v1::ModelRef>& refs);

/// One line of progress ("flight iteration 2 segment 120/352 residual 1.6e-03"): the CLI's
/// progress line and the orchestrator's status message.
std::string DescribeProgress(const mission::MissionProgress& progress);

/// Fills the model references of the provenance (kind -> "name sha256").
void FillModelProvenance(const LoadedJob& job, mission::MissionResult& result);

/// The result as one serialized protobuf message (hector.doc.MissionResultMsg) and back.
std::string SerializeResult(const mission::MissionResult& result);
mission::MissionResult ParseResult(const std::string& bytes);

}  // namespace hector::job
