#pragma once
// The writers of each job kind's result (JSON, CSV, plots, the summary on stdout), shared by the
// command that ran the job (`hector run`, `performance`, `payload-range`, `sweep`) and by
// `hector results JOB`, so a result fetched later is written exactly as the run wrote it.
#include <string>

#include "hector/mission/mission_result.hpp"
#include "study_job.hpp"

namespace hector::cli {

struct ResultPaths {
  std::string json_path;
  std::string csv_path;
  std::string plots_dir;
  std::string missions_dir;  // payload-range: one mission document per point
  bool quiet = false;
};

/// A mission result; the published comparisons come from the mission document's text. Returns
/// the exit code (0 converged, 1 otherwise).
int WriteMissionResult(const ResultPaths& paths, const mission::MissionResult& result,
                       const std::string& mission_name, const std::string& mission_text);
/// A study result of the loaded study's kind (performance-study, payload-range-study, ...).
int WriteStudyResult(const ResultPaths& paths, const job::LoadedStudy& loaded, const job::StudyResult& result);

// Per kind (in the command files that own them).
int WritePerformanceResult(const ResultPaths& paths, const job::LoadedStudy& loaded, const job::StudyResult& result);
int WritePayloadRangeResult(const ResultPaths& paths, const job::LoadedStudy& loaded, const job::StudyResult& result);
int WriteSweepResult(const ResultPaths& paths, const job::LoadedStudy& loaded, const job::StudyResult& result);

}  // namespace hector::cli
