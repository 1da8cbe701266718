#pragma once
// A study job (issue 14 item 4): a study document and the aircraft and engine documents it needs,
// bundled in a hector.doc.MissionBundle (its `study` field), loaded into models and run against
// ports — by `hector performance --in-process` on in-process ports and by hector-orchestrator on
// DDS ports, so both paths run the same code on the same documents.
//
// Study kinds are dispatched on the study document's header kind through one table
// (study_job.cpp, StudyKinds()): a kind names its document type, whether it needs the emissions
// model, and its run function; its result is one member of hector.doc.StudyResultMsg. Kinds:
// performance-study (mission::RunPerformanceStudy) and payload-range-study
// (mission::RunPayloadRange, its points in flight together, each point's mission returned as a
// mission document) and sweep-study (sweep_study.cpp: the base mission at every point of the
// axes' cartesian product, each point a mission run by mission::RunMission with the bundle's
// run options, points in flight together; a StudyCheckpoint stores and restores the points'
// full mission results).
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hector/mission/mission_result.hpp"
#include "hector/mission/payload_range.hpp"
#include "hector/mission/performance.hpp"
#include "hector/mission/ports.hpp"
#include "hector/proto/bundle.pb.h"
#include "mission_job.hpp"

namespace hector::job {

inline constexpr const char* kPerformanceStudyKind = "performance-study";
inline constexpr const char* kPayloadRangeStudyKind = "payload-range-study";
inline constexpr const char* kSweepStudyKind = "sweep-study";

/// The study document `study_text` (named `study_name`: its path, or "<flags>" when built in
/// memory; the base of its relative aircraft path) with the aircraft and the aircraft's resolved
/// engine document. Throws std::runtime_error with every diagnostic (file:line:col).
doc::MissionBundle BuildStudyBundle(const std::string& study_name, const std::string& study_text,
                                    const std::string& run_id);
/// The same with the run options of the missions a study runs (a sweep's points: schedule,
/// tolerance, maximum iterations, as `hector run` takes them; the other kinds ignore them). A
/// sweep bundles its base mission exactly as BuildBundle does (mission text, aircraft, engine,
/// combustors) plus the study.
doc::MissionBundle BuildStudyBundle(const std::string& study_name, const std::string& study_text,
                                    const RunSettings& settings);
/// The same from a file.
doc::MissionBundle BuildStudyBundleFromFile(const std::string& path, const std::string& run_id);
doc::MissionBundle BuildStudyBundleFromFile(const std::string& path, const RunSettings& settings);

/// True when the bundle carries a study (not a mission).
bool IsStudyBundle(const doc::MissionBundle& bundle);

/// What a sweep needs to build and run its points (sweep_study.cpp).
struct SweepPlan;

/// A study bundle parsed into models.
struct LoadedStudy {
  std::string kind;  // the study document's header kind
  std::string name;  // its header name
  std::shared_ptr<const trim::AircraftModel> aircraft;
  v1::ModelRef aircraft_ref;
  std::shared_ptr<const engine::EngineModel> engine;
  v1::ModelRef engine_ref;
  std::vector<LoadedJob::Document> documents;  // what the document holder serves
  bool needs_emissions = false;
  mission::PerformanceStudyRequest performance;  // kind performance-study
  mission::PayloadRangeRequest payload_range;    // kind payload-range-study
  /// Kind sweep-study: the base mission, its axes and run options, the bundled models.
  std::shared_ptr<const SweepPlan> sweep;
  /// The bundled combustors by calibration label (studies that need emissions: a sweep).
  std::map<std::string, std::shared_ptr<const emissions::CombustorModel>> combustors;
  std::map<std::string, v1::ModelRef> combustor_refs;
  /// Tasks of the study (progress total).
  int task_count = 0;
};

/// Parses the study and every document of the bundle (hashes checked; the study's aircraft
/// reference resolves to the bundled text, never to a local file). Throws std::runtime_error
/// naming the document and its diagnostics, or the unknown study kind.
LoadedStudy LoadStudy(const doc::MissionBundle& bundle);

/// One point of a sweep: its axis values and its mission's totals (the names of `hector run
/// --json`). The point's full mission result is not here (StudyCheckpoint::Completed gets it).
struct SweepPointResult {
  std::uint64_t index = 0;
  std::vector<double> values;  // one per axis, in axis order
  std::string status;          // mission::MissionStatusName: converged | not_converged | ...
  std::string reason;          // the mission's message when it did not converge, else ""
  int iterations = 0;
  double fuel_burn_kg = 0.0;
  double takeoff_fuel_kg = 0.0;
  double reserve_kg = 0.0;
  double takeoff_mass_kg = 0.0;
  double time_s = 0.0;
  double range_km = 0.0;
  double co2_kg = 0.0;
  double h2o_kg = 0.0;
  std::map<std::string, double> nox_kg;  // per calibration data set
  double p_mean_hp = 0.0;
  double wf_mean_kg_per_s = 0.0;
};

/// The result table of a sweep: one row per point, by index.
struct SweepResult {
  std::string mission;            // the base mission's name
  std::vector<std::string> axes;  // axis names, in axis order
  std::vector<SweepPointResult> points;
};

/// "payload_kg=300 isa_dev_K=10": a point's label (shortest round-trip values).
std::string SweepPointLabel(const std::vector<std::string>& axes, const std::vector<double>& values);

/// A point of a study as it completes (a sweep's points).
struct StudyPoint {
  std::uint64_t index = 0;
  std::string label;         // "payload_kg=300 isa_dev_K=10"
  std::string status;        // mission::MissionStatusName of the point's mission
  double fuel_burn_kg = 0.0;
  std::string result;        // job::SerializeResult of the point's mission
};

/// Where a study keeps its points' full results, so an interrupted run resumes from its last
/// completed point (the orchestrator's store) and every point's mission result is retrievable.
class StudyCheckpoint {
 public:
  virtual ~StudyCheckpoint() = default;
  /// The stored result bytes of point `index` from an earlier interrupted run (nullopt: compute
  /// it). Called from the study's threads.
  virtual std::optional<std::string> Stored(std::uint64_t index) = 0;
  /// A point completed (called from the study's threads; serialize inside if needed). Not called
  /// for points restored by Stored() nor for points stopped by a cancel.
  virtual void Completed(const StudyPoint& point) = 0;
};

/// The result of a study of any kind: exactly one member is set, as `kind` says.
struct StudyResult {
  std::string kind;
  std::string name;
  std::optional<mission::PerformanceStudy> performance;
  /// Kind payload-range-study. Its points' `mission` carries the name only after a round trip
  /// through the codec; the missions travel as `mission_documents`.
  std::optional<mission::PayloadRange> payload_range;
  /// One mission document per payload-range point (empty: the point built no mission), its
  /// `aircraft` field the bundled aircraft path (mission_document rebased by the writer).
  std::vector<std::string> mission_documents;
  /// Kind sweep-study.
  std::optional<SweepResult> sweep;
  mission::Provenance provenance;
};

/// Progress of a study run: tasks done of the total.
using StudyProgressFn = std::function<void(int done, int total)>;

/// Runs the study against the ports (thread-safe ports; emissions may be null unless
/// needs_emissions) and fills the model provenance. When `*cancel` turns true, every later
/// request fails, no new point starts, and the run throws "cancelled" once the tasks in flight
/// have stopped. `checkpoint` (kinds with points: a sweep) is asked for each point's stored
/// result before the point runs (a stored one is used as the point's result, bit-identical) and
/// told of each newly computed point; null: every point is computed and nothing is kept.
StudyResult RunStudy(const LoadedStudy& study, const mission::MissionPorts& ports,
                     const StudyProgressFn& progress = {},
                     const std::atomic<bool>* cancel = nullptr,
                     StudyCheckpoint* checkpoint = nullptr);

/// "performance-study bo105-chart tasks 3/12 points 450 elapsed 4.1 s ETA 12 s": the CLI's
/// progress line and the orchestrator's status message (ETA from the mean time per task).
std::string DescribeStudyProgress(const LoadedStudy& study, int done, int total,
                                  std::uint64_t points, double elapsed_s);

/// The result as one serialized protobuf message (hector.doc.StudyResultMsg) and back; doubles
/// bit-identical. Parse throws std::runtime_error on bytes that are not a study result.
std::string SerializeStudyResult(const StudyResult& result);
StudyResult ParseStudyResult(const std::string& bytes);

}  // namespace hector::job
