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
// mission document).
#include <atomic>
#include <cstdint>
#include <functional>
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

/// The study document `study_text` (named `study_name`: its path, or "<flags>" when built in
/// memory; the base of its relative aircraft path) with the aircraft and the aircraft's resolved
/// engine document. Throws std::runtime_error with every diagnostic (file:line:col).
doc::MissionBundle BuildStudyBundle(const std::string& study_name, const std::string& study_text,
                                    const std::string& run_id);
/// The same from a file.
doc::MissionBundle BuildStudyBundleFromFile(const std::string& path, const std::string& run_id);

/// True when the bundle carries a study (not a mission).
bool IsStudyBundle(const doc::MissionBundle& bundle);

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
  /// Tasks of the study (progress total).
  int task_count = 0;
};

/// Parses the study and every document of the bundle (hashes checked; the study's aircraft
/// reference resolves to the bundled text, never to a local file). Throws std::runtime_error
/// naming the document and its diagnostics, or the unknown study kind.
LoadedStudy LoadStudy(const doc::MissionBundle& bundle);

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
  mission::Provenance provenance;
};

/// Progress of a study run: tasks done of the total.
using StudyProgressFn = std::function<void(int done, int total)>;

/// Runs the study against the ports (thread-safe ports; emissions may be null unless
/// needs_emissions) and fills the model provenance. When `*cancel` turns true, every later
/// request fails and the run throws "cancelled" once the tasks in flight have stopped.
StudyResult RunStudy(const LoadedStudy& study, const mission::MissionPorts& ports,
                     const StudyProgressFn& progress = {},
                     const std::atomic<bool>* cancel = nullptr);

/// "performance-study bo105-chart tasks 3/12 points 450 elapsed 4.1 s ETA 12 s": the CLI's
/// progress line and the orchestrator's status message (ETA from the mean time per task).
std::string DescribeStudyProgress(const LoadedStudy& study, int done, int total,
                                  std::uint64_t points, double elapsed_s);

/// The result as one serialized protobuf message (hector.doc.StudyResultMsg) and back; doubles
/// bit-identical. Parse throws std::runtime_error on bytes that are not a study result.
std::string SerializeStudyResult(const StudyResult& result);
StudyResult ParseStudyResult(const std::string& bytes);

}  // namespace hector::job
