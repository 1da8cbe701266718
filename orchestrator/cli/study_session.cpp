#include "study_session.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "orchestrator_session.hpp"

namespace hector::cli {

void AddWhereFlags(CLI::App* cmd, bool& in_process, std::string& services, int& replicas, double& timeout_s,
                   bool& quiet, const std::string& what) {
  cmd->add_flag("--in-process", in_process, "run the models here (no DDS participant)");
  cmd->add_option("--services", services,
                  "auto (use a complete ready set, else start a private one) | private | existing")
      ->check(CLI::IsMember({"auto", "private", "existing"}))
      ->capture_default_str();
  cmd->add_option("--replicas", replicas, "replicas of each service in a private set")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->add_option("--timeout", timeout_s, "seconds for the whole " + what + " through the services")
      ->capture_default_str();
  cmd->add_flag("--quiet", quiet, "no progress line on stderr");
}

job::StudyResult RunStudyWhereAsked(const doc::MissionBundle& bundle, const job::LoadedStudy& loaded,
                                    const StudyRunOptions& o, const dds::CommonFlags& flags) {
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  auto progress = [&o](const std::string& text) { ProgressLine(o.tool, o.quiet, text); };
  // The progress line is rewritten in place on a terminal: end it before anything else prints.
  auto end_line = [&o] {
    if (!o.quiet && StderrIsTerminal()) std::fputs("\n", stderr);
  };
  job::StudyResult result;
  try {
    if (o.in_process) {
      auto trim = job::MakeInProcessTrimPort(loaded.aircraft, loaded.aircraft_ref);
      auto engine = job::MakeInProcessEnginePort(loaded.engine, loaded.engine_ref);
      // The combustors of a study that runs the emissions model (a sweep's missions).
      std::unique_ptr<ports::InProcessEmissionsPort> emissions;
      if (loaded.needs_emissions) {
        emissions = job::MakeInProcessEmissionsPort(loaded.combustors, loaded.combustor_refs);
      }
      result = job::RunStudy(loaded, {trim.get(), engine.get(), emissions.get()}, [&](int done, int total) {
        progress(job::DescribeStudyProgress(loaded, done, total, trim->counters().points, elapsed()));
      });
      result.provenance.strings["services"] = "in-process";
      result.provenance.strings["run_id"] = o.run_id;
      result.provenance.services.push_back(
          {"trim", "in-process", trim->counters().requests, trim->counters().points});
      result.provenance.services.push_back(
          {"engine", "in-process", engine->counters().requests, engine->counters().points});
      if (emissions) {
        result.provenance.services.push_back(
            {"emissions", "in-process", emissions->counters().requests, emissions->counters().points});
      }
    } else {
      std::vector<std::string> needed{"trim", "engine", "orchestrator"};
      if (loaded.needs_emissions) needed.insert(needed.begin() + 2, "emissions");
      auto session = OpenServices(o.services, o.replicas, flags, o.run_id, needed, progress);
      result = job::ParseStudyResult(SubmitAndFetch(*session.participant, bundle, o.timeout_s, progress));
      result.provenance.strings["namespace"] = session.use.namespace_name;
      const int killed = session.Close();
      if (killed > 0) std::fprintf(stderr, "%s: %d service(s) needed SIGKILL\n", o.tool.c_str(), killed);
    }
  } catch (...) {
    end_line();
    throw;
  }
  result.provenance.numbers["client_wall_time_s"] = elapsed();
  end_line();
  return result;
}

}  // namespace hector::cli
