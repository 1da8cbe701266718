#pragma once
#include <CLI/CLI.hpp>
// What `hector performance` and `hector payload-range` share: a loaded study bundle run in this
// process on in-process ports, or submitted to hector-orchestrator through the services of
// --services (trim, engine and an orchestrator make a complete set), with the progress line on
// stderr and the provenance of the path it took.
#include <string>

#include "hector/dds/common_flags.hpp"
#include "hector/proto/bundle.pb.h"
#include "study_job.hpp"

namespace hector::cli {

/// The flags of every command that runs a job where missions run: --in-process, --services,
/// --replicas, --timeout (seconds for `what` through the services), --quiet.
void AddWhereFlags(CLI::App* cmd, bool& in_process, std::string& services, int& replicas, double& timeout_s,
                   bool& quiet, const std::string& what);

/// Where and how a study runs (the commands' shared flags).
struct StudyRunOptions {
  std::string tool;  // "hector performance": the prefix of progress and messages
  bool in_process = false;
  std::string services = "auto";  // auto | private | existing
  int replicas = 1;
  double timeout_s = 600.0;
  bool quiet = false;
  std::string run_id;
};

/// Runs `loaded` (parsed from `bundle`) where `options` say; the result carries the provenance
/// (services, run id, service records, client wall time). Throws std::exception with a reason.
job::StudyResult RunStudyWhereAsked(const doc::MissionBundle& bundle, const job::LoadedStudy& loaded,
                                    const StudyRunOptions& options, const dds::CommonFlags& flags);

}  // namespace hector::cli
