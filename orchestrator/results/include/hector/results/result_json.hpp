#pragma once
// The JSON result documents of the job kinds as text (2-space indent, no trailing newline): the
// builders behind `hector performance --json`, `hector payload-range --json` and `hector results
// JOB --json`, shared with the Python module (Job.result()), so every client sees the same
// document. The mission document is mission::WriteJson (orchestrator/report). Also the job status
// and progress-event objects of `hector status --json` and `hector watch --json` (Job.status(),
// Job.progress()).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hector/client/job_client.hpp"
#include "hector/proto/bundle.pb.h"
#include "study_job.hpp"

namespace hector::results {

/// A performance-study result: {"curves", "ceilings", "provenance"}. Throws std::invalid_argument
/// when the result holds no performance study.
std::string PerformanceResultJson(const job::LoadedStudy& loaded, const job::StudyResult& result);

/// A payload-range-study result: the mass model, {"points"}, the corners and {"provenance"}.
/// `mission_files[i]`, when given and not empty, is the path point i's mission document was
/// written to: the point's "mission_file" names it relative to `json_dir` (the directory of the
/// JSON file; "" for the current one). Without mission files no point has "mission_file". Throws
/// std::invalid_argument when the result holds no payload-range diagram.
std::string PayloadRangeResultJson(const job::LoadedStudy& loaded, const job::StudyResult& result,
                                   const std::vector<std::string>& mission_files = {},
                                   const std::string& json_dir = "");

/// The result document of a job, as `hector results JOB --json FILE` writes it (without mission
/// files), from the job's bundle and its serialized result (a hector.doc.MissionResultMsg for a
/// mission, a StudyResultMsg for a study; a sweep's is job::WriteSweepJson). Throws
/// std::runtime_error when the bytes do not parse or the study kind has no JSON writer.
std::string JobResultJson(const doc::MissionBundle& bundle, const std::string& result_bytes);

/// One job as `hector status --json` lists it: job, orchestrator, kind, name, state, points_done,
/// points_total, submitted_at, finished_at (ISO 8601 UTC or null), message, priority, failure
/// (null unless failed), has_result, started_at (or null).
nlohmann::ordered_json JobStatusJson(const client::JobStatus& status);

/// A progress event as `hector watch --json` prints it: the status keys plus event ("state" or
/// "point"), stage, iteration and, for a point, point {index, label, status, fuel_burn_kg}.
nlohmann::ordered_json JobEventJson(const client::JobEvent& event);

}  // namespace hector::results
