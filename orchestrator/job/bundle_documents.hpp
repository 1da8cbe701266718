#pragma once
// What a mission job and a study job share (mission_job.cpp, study_job.cpp): reading documents
// into a bundle (the aircraft and its resolved engine), checking and parsing the bundled aircraft
// and engine back into models, the model references the requests carry, and the aircraft figures
// the mission loop checks. Internal to hector_mission_job.
#include <memory>
#include <string>
#include <vector>

#include "engine_msgs.h"
#include "hector/config/diagnostic.hpp"
#include "hector/engine/engine_model.hpp"
#include "hector/mission/mission_runner.hpp"
#include "hector/proto/aircraft.pb.h"
#include "hector/proto/bundle.pb.h"
#include "hector/trim/aircraft_model.hpp"
#include "mission_job.hpp"

namespace hector::job::detail {

/// Throws std::runtime_error: `what`, then every error diagnostic on its own line.
[[noreturn]] void Fail(const std::string& what, const config::Diagnostics& diagnostics);
/// The whole file; throws naming the path.
std::string ReadFile(const std::string& path);
/// `path` relative to the file `referring`.
std::string Relative(const std::string& referring, const std::string& path);
v1::ModelRef Ref(const std::string& kind, const std::string& name, const std::string& sha);
/// Throws when a bundled document's text does not hash to its sha256.
void CheckHash(const doc::BundledDocument& document);

/// Puts the aircraft document at `aircraft_path` (already loaded as `aircraft`) and its resolved
/// powerplant.engine into the bundle. Throws with the diagnostics of a document that does not load.
void BundleAircraftAndEngine(const std::string& aircraft_path, const doc::Aircraft& aircraft,
                             doc::MissionBundle& bundle);

/// The bundle's aircraft and engine, hash-checked and parsed.
struct BundledModels {
  std::shared_ptr<const trim::AircraftModel> aircraft;
  v1::ModelRef aircraft_ref;
  std::shared_ptr<const doc::Aircraft> aircraft_document;  // the message (mass block, fuel)
  std::shared_ptr<const engine::EngineModel> engine;
  v1::ModelRef engine_ref;
  std::vector<LoadedJob::Document> documents;  // aircraft, engine: what the holder serves
};
BundledModels LoadAircraftAndEngine(const doc::MissionBundle& bundle);

/// The aircraft figures of the mission loop, at an operating mass (the document's, or a mass
/// model's).
mission::AircraftLimits AircraftLimitsOf(const BundledModels& models, double operating_mass_kg);

/// The mission part of LoadJob: parses `mission_text` (named `mission_name`) into job.mission and
/// job.profile and sets job.options from the run options, the mission's reserve policy and mass
/// model and the aircraft limits of `models`, evaluating `calibrations`. The caller holds the
/// document overlay of the bundled aircraft. A sweep point uses it on its own mission text.
void LoadJobMission(const std::string& mission_name, const std::string& mission_text,
                    const doc::RunOptions& run_options, const BundledModels& models,
                    const std::vector<std::string>& calibrations, LoadedJob& job);

}  // namespace hector::job::detail
