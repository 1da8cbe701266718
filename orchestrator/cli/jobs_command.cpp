// The job verbs of issue 15: `hector submit FILE`, `hector status [JOB]` (alias `hector jobs`),
// `hector watch JOB`, `hector cancel JOB`, `hector results JOB`. Each talks to the orchestrators of
// the namespace through the job client (orchestrator/client): a submit goes to a ready
// orchestrator (the next when one is full or stopping), every later command to the orchestrator
// the job id names; `watch` follows the progress topic (no polling); `results` fetches the bundle
// and the result and writes them with the writer of the command that runs that kind of job.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hector/client/job_client.hpp"
#include "hector/common/identity.hpp"
#include "hector/mission/report.hpp"
#include "hector/results/result_json.hpp"
#include "mission_job.hpp"
#include "orchestrator_session.hpp"
#include "result_writers.hpp"
#include "study_job.hpp"

namespace hector::cli {

namespace {

using Json = nlohmann::ordered_json;

struct JobArgs {
  std::string file;
  std::string job;
  int priority = 0;
  bool json = false;
  double timeout_s = 3600.0;
  std::string schedule = "sequential";
  double tolerance = 1.0e-4;
  int max_iterations = 20;
  ResultPaths paths;
  long long point = -1;
  std::string orchestrator;
};

std::unique_ptr<dds::Participant> MakeParticipant(const dds::CommonFlags& flags) {
  return std::make_unique<dds::Participant>(dds::ToParticipantOptions(flags, "cli", MakeInstanceId("cli", "")));
}

Json StatusJson(const client::JobStatus& s) { return results::JobStatusJson(s); }

/// The exit code of a job's outcome (README "Exit codes").
int OutcomeCode(const client::JobStatus& s) {
  if (s.state == "succeeded") return kExitOk;
  if (s.state == "cancelled") return kExitCancelled;
  return kExitInvalid;
}

/// A JobError's exit code: nobody answered → 3, else 1.
int ErrorCode(const client::JobError& e) {
  return e.code() == "kTimeout" || e.code() == "kUnavailable" ? kExitTimeout : kExitInvalid;
}

template <class F>
int Guard(const char* verb, F&& f) {
  try {
    return f();
  } catch (const client::JobError& e) {
    std::fprintf(stderr, "hector %s: %s\n", verb, e.what());
    return ErrorCode(e);
  }
}

int Submit(const JobArgs& args, const dds::CommonFlags& flags) {
  job::RunSettings settings;
  settings.schedule = args.schedule;
  settings.tolerance = args.tolerance;
  settings.max_iterations = args.max_iterations;
  settings.run_id = RandomUuid();
  const auto bundle = job::BuildAnyBundleFromFile(args.file, settings);  // no DDS before it validates
  std::string bytes;
  bundle.SerializeToString(&bytes);
  auto participant = MakeParticipant(flags);
  client::JobClient jobs(*participant);
  return Guard("submit", [&] {
    const auto s = jobs.Submit(bytes, args.priority, settings.run_id, args.orchestrator);
    for (const auto& r : jobs.refusals()) std::fprintf(stderr, "hector submit: refused by %s\n", r.c_str());
    if (args.json) {
      Json j;
      j["job"] = s.job;
      j["orchestrator"] = s.orchestrator;
      j["state"] = s.state;
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s\n", s.job.c_str());
    }
    return kExitOk;
  });
}

std::string Cell(const std::string& s, std::size_t width) {
  return s.size() <= width ? s : s.substr(0, width - 1) + "~";
}

int StatusCommand(const JobArgs& args, const dds::CommonFlags& flags) {
  auto participant = MakeParticipant(flags);
  client::JobClient jobs(*participant);
  return Guard("status", [&] {
    if (!args.job.empty()) {
      const auto s = jobs.Status(args.job);
      if (args.json) {
        std::printf("%s\n", StatusJson(s).dump(2).c_str());
      } else {
        std::printf("%s %s %s %s: %s (%llu/%llu) %s\n", s.job.c_str(), s.kind.c_str(), s.name.c_str(),
                    s.state.c_str(), s.message.c_str(), static_cast<unsigned long long>(s.points_done),
                    static_cast<unsigned long long>(s.points_total),
                    s.finished_at_ms ? ("finished " + client::IsoUtc(*s.finished_at_ms)).c_str() : "");
      }
      return kExitOk;
    }
    jobs.RequireOrchestrators();
    const auto all = jobs.List();
    if (args.json) {
      Json j;
      j["jobs"] = Json::array();
      for (const auto& s : all) j["jobs"].push_back(StatusJson(s));
      std::printf("%s\n", j.dump(2).c_str());
      return kExitOk;
    }
    std::printf("%-44s %-13s %-22s %-9s %11s %-24s %s\n", "JOB", "KIND", "NAME", "STATE", "POINTS",
                "SUBMITTED", "MESSAGE");
    for (const auto& s : all) {
      const std::string points = std::to_string(s.points_done) + "/" + std::to_string(s.points_total);
      std::printf("%-44s %-13s %-22s %-9s %11s %-24s %s\n", Cell(s.job, 44).c_str(), s.kind.c_str(),
                  Cell(s.name, 22).c_str(), s.state.c_str(), points.c_str(),
                  client::IsoUtc(s.submitted_at_ms).c_str(), Cell(s.message, 60).c_str());
    }
    std::printf("%zu job(s)\n", all.size());
    return kExitOk;
  });
}

int Watch(const JobArgs& args, const dds::CommonFlags& flags) {
  auto participant = MakeParticipant(flags);
  client::JobClient jobs(*participant);
  InterruptWatch interrupt;
  return Guard("watch", [&] {
    auto on_event = [&](const client::JobEvent& e) {
      if (args.json) {
        std::printf("%s\n", results::JobEventJson(e).dump().c_str());
      } else if (e.point) {
        std::printf("%s point %llu %s: %s, fuel %.3f kg\n", e.status.job.c_str(),
                    static_cast<unsigned long long>(e.point_index), e.point_label.c_str(), e.point_status.c_str(),
                    e.point_fuel_burn_kg);
      } else {
        std::printf("%s %s %llu/%llu %s\n", e.status.job.c_str(), e.status.state.c_str(),
                    static_cast<unsigned long long>(e.status.points_done),
                    static_cast<unsigned long long>(e.status.points_total), e.status.message.c_str());
      }
      std::fflush(stdout);
    };
    const auto s = jobs.Watch(args.job, on_event, [&] { return interrupt.requested(); },
                              std::chrono::milliseconds(static_cast<long long>(args.timeout_s * 1000)));
    if (!s.terminal()) {
      std::fprintf(stderr, "hector watch: detached from %s (still %s)\n", s.job.c_str(), s.state.c_str());
      return kExitInterrupted;
    }
    return OutcomeCode(s);
  });
}

int Cancel(const JobArgs& args, const dds::CommonFlags& flags) {
  auto participant = MakeParticipant(flags);
  client::JobClient jobs(*participant);
  return Guard("cancel", [&] {
    const auto s = jobs.Cancel(args.job);
    if (args.json) {
      std::printf("%s\n", StatusJson(s).dump(2).c_str());
    } else {
      std::printf("%s %s: %s\n", s.job.c_str(), s.state.c_str(), s.message.c_str());
    }
    return kExitOk;
  });
}

int Results(const JobArgs& args, const dds::CommonFlags& flags) {
  auto participant = MakeParticipant(flags);
  client::JobClient jobs(*participant);
  return Guard("results", [&] {
    const auto status = jobs.Status(args.job);
    doc::MissionBundle bundle;
    if (!bundle.ParseFromString(jobs.Bundle(args.job))) {
      throw client::JobError("kFailed", "job " + args.job + ": its bundle is not a hector.doc.MissionBundle");
    }
    if (args.point >= 0) {
      const auto r = job::ParseResult(jobs.PointResult(args.job, static_cast<std::uint64_t>(args.point)));
      return WriteMissionResult(args.paths, r, bundle.mission_name(), bundle.mission_text());
    }
    if (!status.has_result) {
      std::fprintf(stderr, "hector results: job %s is %s without a result: %s\n", args.job.c_str(),
                   status.state.c_str(), status.message.c_str());
      return status.state == "cancelled" ? kExitCancelled : kExitInvalid;
    }
    const std::string bytes = jobs.Result(args.job);
    if (job::IsStudyBundle(bundle)) {
      const auto loaded = job::LoadStudy(bundle);
      return WriteStudyResult(args.paths, loaded, job::ParseStudyResult(bytes));
    }
    return WriteMissionResult(args.paths, job::ParseResult(bytes), bundle.mission_name(), bundle.mission_text());
  });
}

CLI::App* JobOption(CLI::App* cmd, JobArgs& a) {
  cmd->add_option("JOB", a.job, "job id (as `hector submit` printed it: <orchestrator>/<n>)")->required();
  return cmd;
}

}  // namespace

int WriteStudyResult(const ResultPaths& paths, const job::LoadedStudy& loaded, const job::StudyResult& result) {
  if (loaded.kind == job::kPerformanceStudyKind) return WritePerformanceResult(paths, loaded, result);
  if (loaded.kind == job::kPayloadRangeStudyKind) return WritePayloadRangeResult(paths, loaded, result);
  if (loaded.kind == job::kSweepStudyKind) return WriteSweepResult(paths, loaded, result);
  throw std::runtime_error("no result writer for study kind " + loaded.kind);
}

void AddJobCommands(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto args = std::make_shared<JobArgs>();
  auto* submit = app.add_subcommand("submit", "submit a mission or study document as a job; prints its id");
  submit->add_option("FILE", args->file, "mission, performance, payload-range or sweep document")->required();
  submit->add_option("--priority", args->priority, "higher runs first")->capture_default_str();
  submit->add_flag("--json", args->json, "print {job, orchestrator, state}");
  submit->add_option("--orchestrator", args->orchestrator,
                     "the orchestrator (instance id) to try first; a full or stopping one passes it on");
  submit->add_option("--schedule", args->schedule, "missions: sequential | parallel")
      ->check(CLI::IsMember({"sequential", "parallel"}))
      ->capture_default_str();
  submit->add_option("--tolerance", args->tolerance, "missions: relative change of mission fuel burn")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  submit->add_option("--max-iterations", args->max_iterations, "missions: fuel iterations")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  submit->callback([&run, &flags, args] { run = [&flags, args] { return Submit(*args, flags); }; });

  for (const char* name : {"status", "jobs"}) {
    auto* status = app.add_subcommand(name, std::string(name) == "status"
                                                ? "one job, or every job of every orchestrator in the namespace"
                                                : "alias of status");
    status->add_option("JOB", args->job, "job id (default: every job)");
    status->add_flag("--json", args->json, "JSON: {jobs: [...]} or one job");
    status->callback([&run, &flags, args] { run = [&flags, args] { return StatusCommand(*args, flags); }; });
  }

  auto* watch = JobOption(app.add_subcommand("watch", "follow a job's progress until it ends (Ctrl-C detaches)"), *args);
  watch->add_flag("--json", args->json, "one JSON object per event");
  watch->add_option("--timeout", args->timeout_s, "seconds to wait for the job to end")->capture_default_str();
  watch->callback([&run, &flags, args] { run = [&flags, args] { return Watch(*args, flags); }; });

  auto* cancel = JobOption(app.add_subcommand("cancel", "cancel a job (a running one stops at its next point boundary)"), *args);
  cancel->add_flag("--json", args->json, "print the job's status");
  cancel->callback([&run, &flags, args] { run = [&flags, args] { return Cancel(*args, flags); }; });

  auto* results = JobOption(app.add_subcommand("results", "write a finished job's result (the writer of `hector run`)"), *args);
  results->add_option("--json", args->paths.json_path, "write the result document (JSON)");
  results->add_option("--csv", args->paths.csv_path, "write the CSV");
  results->add_option("--plots", args->paths.plots_dir, "write the plots (SVG)");
  results->add_option("--missions", args->paths.missions_dir, "payload-range: one mission document per point");
  results->add_option("--point", args->point, "sweep: the full mission result of this point")
      ->check(CLI::NonNegativeNumber);
  results->add_flag("--quiet", args->paths.quiet, "no 'wrote' lines on stderr");
  results->callback([&run, &flags, args] { run = [&flags, args] { return Results(*args, flags); }; });
}

}  // namespace hector::cli
