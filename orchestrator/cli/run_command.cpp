// `hector run MISSION`: the main job (architecture §1). The mission and every document it
// references are bundled here; with --in-process the mission loop runs in this process on the
// models directly (no DDS participant), otherwise the bundle is submitted to hector-orchestrator
// over the command topics and the result comes back in protobuf chunks. Both paths write the
// JSON, CSV, plots and summary with the same writer (orchestrator/report).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <thread>

#include "commands.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/sha256.hpp"
#include "hector/config/document.hpp"
#include "hector/mission/report.hpp"
#include "mission_job.hpp"
#include "hector/proto/mission.pb.h"
#include "orchestrator_session.hpp"
#include "result_writers.hpp"
#include "study_session.hpp"

namespace hector::cli {

namespace {

struct RunArgs {
  ResultPaths out;  // --json, --csv, ... and --quiet
  std::string mission;
  std::string schedule = "sequential";
  bool in_process = false;
  std::string services = "auto";
  double tolerance = 1.0e-4;
  int max_iterations = 20;
  double timeout_s = 600.0;
  int replicas = 1;
};

const std::vector<std::string> kRoles = {"trim", "engine", "emissions", "orchestrator"};

void Progress(bool quiet, const std::string& text) { ProgressLine("hector run", quiet, text); }

/// The mission document's published_comparisons (methodology §6), read here for the summary only:
/// the mission loop never sees them.
std::vector<mission::PublishedComparison> PublishedComparisons(const std::string& mission_path,
                                                               const std::string& mission_text) {
  std::vector<mission::PublishedComparison> out;
  auto parsed = config::ParseDocument(mission_path, mission_text);
  const auto* m = dynamic_cast<const doc::Mission*>(parsed.message.get());
  if (m == nullptr) return out;
  for (const auto& p : m->published_comparisons()) {
    mission::PublishedComparison c;
    c.label = p.label();
    c.source = p.source();
    auto opt = [](bool has, double v) { return has ? std::optional<double>(v) : std::nullopt; };
#define HECTOR_COPY(f) c.f = opt(p.has_##f(), p.f())
    HECTOR_COPY(time_s);
    HECTOR_COPY(range_km);
    HECTOR_COPY(fuel_burn_kg);
    HECTOR_COPY(co2_kg);
    HECTOR_COPY(h2o_kg);
    HECTOR_COPY(nox_foca_approx_kg);
    HECTOR_COPY(nox_foca_lower_rel_pct);
    HECTOR_COPY(nox_foca_upper_rel_pct);
    HECTOR_COPY(p_mean_per_engine_hp);
    HECTOR_COPY(wf_mean_per_engine_kg_per_s);
    HECTOR_COPY(ei_nox_mean_foca_approx_g_per_kg);
    HECTOR_COPY(ei_nox_mean_foca_lower_g_per_kg);
    HECTOR_COPY(ei_nox_mean_foca_upper_g_per_kg);
    HECTOR_COPY(re_fuel_burn_pct);
    HECTOR_COPY(re_nox_foca_approx_pct);
    HECTOR_COPY(re_nox_foca_lower_pct);
    HECTOR_COPY(re_nox_foca_upper_pct);
    HECTOR_COPY(idle_power_per_engine_hp);
    HECTOR_COPY(idle_time_fraction);
#undef HECTOR_COPY
    out.push_back(std::move(c));
  }
  return out;
}

int Run(const RunArgs& args, const dds::CommonFlags& flags) {
  job::RunSettings settings;
  settings.schedule = args.schedule;
  settings.tolerance = args.tolerance;
  settings.max_iterations = args.max_iterations;
  settings.run_id = RandomUuid();
  const auto bundle = job::BuildBundle(args.mission, settings);
  const auto started = std::chrono::steady_clock::now();

  if (args.in_process) {
    auto job = job::LoadJob(bundle);
    auto ports = job::MakeInProcessPorts(job);
    auto options = job.options;
    options.on_progress = [&args](const mission::MissionProgress& m) {
      Progress(args.out.quiet, job::DescribeProgress(m));
    };
    auto result = mission::RunMission(job.mission.name, job.profile, ports.ports(), options);
    job::FillModelProvenance(job, result);
    result.provenance.strings["services"] = "in-process";
    result.provenance.strings["run_id"] = settings.run_id;
    result.provenance.services.push_back({"trim", "in-process", ports.trim->counters().requests,
                                          ports.trim->counters().points});
    result.provenance.services.push_back({"engine", "in-process",
                                          ports.engine->counters().requests,
                                          ports.engine->counters().points});
    result.provenance.services.push_back({"emissions", "in-process",
                                          ports.emissions->counters().requests,
                                          ports.emissions->counters().points});
    result.provenance.numbers["client_wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!args.out.quiet && StderrIsTerminal()) std::fputs("\n", stderr);
    return WriteMissionResult(args.out, result, bundle.mission_name(), bundle.mission_text());
  }

  auto session = OpenServices(args.services, args.replicas, flags, settings.run_id, kRoles,
                              [&args](const std::string& t) { Progress(args.out.quiet, t); });
  auto result = job::ParseResult(SubmitAndFetch(
      *session.participant, bundle, args.timeout_s,
      [&args](const std::string& t) { Progress(args.out.quiet, t); }));
  result.provenance.numbers["client_wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  result.provenance.strings["namespace"] = session.use.namespace_name;
  if (!args.out.quiet && StderrIsTerminal()) std::fputs("\n", stderr);
  const int killed = session.Close();
  if (killed > 0) std::fprintf(stderr, "hector run: %d service(s) needed SIGKILL\n", killed);
  return WriteMissionResult(args.out, result, bundle.mission_name(), bundle.mission_text());
}

}  // namespace

int WriteMissionResult(const ResultPaths& paths, const mission::MissionResult& result,
                       const std::string& mission_name, const std::string& mission_text) {
  if (!paths.json_path.empty()) mission::WriteTextFile(paths.json_path, mission::WriteJson(result));
  if (!paths.csv_path.empty()) mission::WriteTextFile(paths.csv_path, mission::WriteCsv(result));
  if (!paths.plots_dir.empty()) {
    for (const auto& p : mission::WritePlots(result, paths.plots_dir)) {
      if (!paths.quiet) std::fprintf(stderr, "hector: wrote %s\n", p.string().c_str());
    }
  }
  std::fputs(mission::FormatSummary(result).c_str(), stdout);
  for (const auto& c : PublishedComparisons(mission_name, mission_text)) {
    std::fputs(mission::FormatComparison(result, c).c_str(), stdout);
  }
  std::fflush(stdout);
  return result.status == mission::MissionStatus::kConverged ? kExitOk : kExitInvalid;
}

void AddRunCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "evaluate a mission: fuel burn, emissions, time histories");
  cmd->add_option("MISSION", args->mission, "mission document")->required();
  cmd->add_option("--schedule", args->schedule, "sequential | parallel")
      ->check(CLI::IsMember({"sequential", "parallel"}))
      ->capture_default_str();
  AddWhereFlags(cmd, args->in_process, args->services, args->replicas, args->timeout_s, args->out.quiet, "run");
  cmd->add_option("--json", args->out.json_path, "write the result document (JSON)");
  cmd->add_option("--csv", args->out.csv_path, "write one row per segment (CSV)");
  cmd->add_option("--plots", args->out.plots_dir, "write the time-history plots (gnuplot, SVG)");
  cmd->add_option("--tolerance", args->tolerance, "relative change of mission fuel burn")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "fuel iterations")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([&run, &flags, args] { run = [&flags, args] { return Run(*args, flags); }; });
}

}  // namespace hector::cli
