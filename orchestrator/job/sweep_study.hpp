#pragma once
// The sweep study kind (issue 15 item 1), internal to hector_mission_job: the functions of its
// row in StudyKinds() (study_job.cpp). See study_job.hpp and idl/hector/proto/study.proto.
#include <atomic>
#include <string>
#include <vector>

#include "bundle_documents.hpp"
#include "hector/mission/study_loader.hpp"
#include "hector/proto/mission.pb.h"
#include "study_job.hpp"

namespace hector::job {

/// What a sweep needs to build and run its points.
struct SweepPlan {
  mission::SweepStudyDefinition definition;
  doc::Mission base;            // the base mission document
  std::string mission_name;     // its bundled path (the base of its aircraft path)
  doc::RunOptions run_options;  // the bundle's
  detail::BundledModels models;
  std::string aircraft_name, aircraft_text;  // the bundled aircraft (the points' overlay)
  std::vector<std::string> calibrations;
  std::map<std::string, v1::ModelRef> combustor_refs;
  int takeoff_fuel_axis = -1;  // index of the takeoff_fuel_kg axis, -1: none
};

namespace detail {

/// The base mission path a sweep document names (resolved; validating the document).
std::string SweepMissionOf(const std::string& name, const std::string& text);
/// The aircraft path of that mission (the bundle's aircraft).
std::string SweepAircraftOf(const std::string& name, const std::string& text);
/// Loads the sweep (the bundle's mission and combustors as LoadJob loads them) into `study`.
void LoadSweep(const doc::MissionBundle& bundle, const BundledModels& models, LoadedStudy& study);
/// Runs every point (concurrency in flight together), consulting and feeding `checkpoint`.
void RunSweep(const LoadedStudy& study, const mission::MissionPorts& ports,
              const StudyProgressFn& progress, const std::atomic<bool>* cancel,
              StudyCheckpoint* checkpoint, StudyResult& result);
/// One point's mission run (never throws: a point that cannot be built or run is a result with
/// status failure and the reason).
mission::MissionResult RunSweepPoint(const SweepPlan& plan, const std::vector<double>& values,
                                     const mission::MissionPorts& ports,
                                     const std::atomic<bool>* cancel);

}  // namespace detail
}  // namespace hector::job
