// `hector sweep` (issue 15 item 1): a hector.doc.SweepStudy document — a base mission and axes
// (payload, take-off fuel or reserve, ISA deviation, altitude offset, cruise airspeed) — whose
// points are missions run independently by the mission loop, `concurrency` in flight together.
// The study is bundled with the base mission and every document it references (as `hector run`
// bundles a mission) and runs where missions run: submitted to hector-orchestrator (--services
// auto|private|existing) or with --in-process here on the same code (orchestrator/job
// sweep_study.cpp). Both paths print the same table and write the same JSON and CSV
// (orchestrator/job/sweep_writer.hpp).
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "result_writers.hpp"
#include "hector/common/identity.hpp"
#include "study_job.hpp"
#include "study_session.hpp"
#include "sweep_writer.hpp"

namespace hector::cli {

namespace {

struct SweepArgs {
  ResultPaths out;  // --json, --csv, ... and --quiet
  std::string study;
  std::string schedule = "sequential";
  double tolerance = 1.0e-4;
  int max_iterations = 20;
  bool in_process = false;
  std::string services = "auto";
  int replicas = 1;
  double timeout_s = 1800.0;
};

constexpr const char* kName = "hector sweep";

bool WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!(f << text)) {
    std::fprintf(stderr, "%s: cannot write %s\n", kName, path.c_str());
    return false;
  }
  return true;
}

int Run(const SweepArgs& args, const dds::CommonFlags& flags) {
  job::RunSettings settings;
  settings.schedule = args.schedule;
  settings.tolerance = args.tolerance;
  settings.max_iterations = args.max_iterations;
  settings.run_id = RandomUuid();
  doc::MissionBundle bundle;
  job::LoadedStudy loaded;
  try {
    bundle = job::BuildStudyBundleFromFile(args.study, settings);
    loaded = job::LoadStudy(bundle);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return kExitInvalid;
  }
  if (loaded.kind != job::kSweepStudyKind) {
    std::fprintf(stderr, "%s: %s is a %s document, not a sweep study\n", kName, args.study.c_str(),
                 loaded.kind.c_str());
    return kExitInvalid;
  }
  job::StudyResult result;
  try {
    result = RunStudyWhereAsked(bundle, loaded,
                                {kName, args.in_process, args.services, args.replicas,
                                 args.timeout_s, args.out.quiet, settings.run_id},
                                flags);
  } catch (const Interrupted&) {
    throw;  // exit 130, the job cancelled
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return kExitInvalid;
  }
  return WriteSweepResult(args.out, loaded, result);
}

}  // namespace

int WriteSweepResult(const ResultPaths& paths, const job::LoadedStudy& /*loaded*/, const job::StudyResult& result) {
  if (!result.sweep) {
    std::fprintf(stderr, "%s: the result is a %s, not a sweep\n", kName, result.kind.c_str());
    return kExitInvalid;
  }
  std::fputs(job::WriteSweepSummary(result).c_str(), stdout);
  std::fflush(stdout);
  if (!paths.json_path.empty() && !WriteFile(paths.json_path, job::WriteSweepJson(result))) return kExitInvalid;
  if (!paths.csv_path.empty() && !WriteFile(paths.csv_path, job::WriteSweepCsv(result))) return kExitInvalid;
  for (const auto& p : result.sweep->points) {
    if (p.status != "converged") return kExitInvalid;  // as `hector run`: 1 unless every mission converged
  }
  return kExitOk;
}

void AddSweepCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand(
      "sweep", "a sweep study: the base mission at every point of its axes, each point a mission");
  cmd->add_option("FILE", args->study, "a hector.doc.SweepStudy document")->required();
  cmd->add_option("--schedule", args->schedule, "sequential | parallel (each point's mission)")
      ->check(CLI::IsMember({"sequential", "parallel"}))
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "relative change of mission fuel burn")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "fuel iterations of each point")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--json", args->out.json_path,
                  "write the sweep result (JSON: points and provenance)");
  cmd->add_option("--csv", args->out.csv_path, "write one row per point as CSV");
  AddWhereFlags(cmd, args->in_process, args->services, args->replicas, args->timeout_s, args->out.quiet, "sweep");
  cmd->callback([&run, &flags, args] { run = [&flags, args] { return Run(*args, flags); }; });
}

}  // namespace hector::cli
