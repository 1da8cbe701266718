// hector-orchestrator: the durable job server of issue 15 on hector/v2/job/command (submit,
// status, list, cancel, fetch), its jobs kept in a SQLite store under --state-dir (job_server.hpp).
// A job's bundle is loaded into models, its documents are served by hash to the services
// (hector/v1/model/*), and the mission loop of orchestrator/core (or a study of
// orchestrator/job/study_job) runs against DDS ports (many requests in flight, spread over every
// live replica, re-sent on timeout). Each job's state goes to hector/v2/job/progress (keyed by job,
// TRANSIENT_LOCAL) and each completed study point to hector/v2/job/point; a mission also feeds the
// v1 monitor topics hector/v1/mission/progress and /segment.
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "hector/common/errors.hpp"
#include "hector/common/logging.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/service_main.hpp"
#include "hector/dds/topic_writer.hpp"
#include "dds_ports.hpp"
#include "mission_job.hpp"
#include "study_job.hpp"
#include "job_msgsPubSubTypes.h"
#include "job_server.hpp"
#include "orchestrator_msgsPubSubTypes.h"

namespace hector {
namespace {

using ProgressWriter = dds::TopicWriter<v1::MissionProgress, v1::MissionProgressPubSubType>;
using SegmentWriter = dds::TopicWriter<v1::MissionSegment, v1::MissionSegmentPubSubType>;

using JobProgressWriter = dds::TopicWriter<v2::JobProgress, v2::JobProgressPubSubType>;
using JobPointWriter = dds::TopicWriter<v2::JobPointEvent, v2::JobPointEventPubSubType>;

struct Settings {
  double replica_wait_s = 10.0;
  int expect_replicas = 1;  // per role: a job waits (up to replica_wait_s) for this many ready
  double request_timeout_s = 30.0;
  std::string state_dir;
  double grace_period_s = 20.0;
  orchestrator::JobServerOptions jobs;
};

/// A study's points kept in the job store as they complete (a restart resumes after the last one;
/// `hector results JOB --point N` serves each), each announced on hector/v2/job/point.
class JobCheckpoint final : public job::StudyCheckpoint {
 public:
  JobCheckpoint(orchestrator::JobContext& context, std::uint64_t total) : context_(context), total_(total) {}
  std::optional<std::string> Stored(std::uint64_t index) override { return context_.stored_point(index); }
  void Completed(const job::StudyPoint& p) override {
    std::lock_guard lock(mutex_);
    context_.completed_point(p.index, total_, p.label, p.status, p.fuel_burn_kg, p.result);
  }

 private:
  orchestrator::JobContext& context_;
  std::uint64_t total_;
  std::mutex mutex_;
};

/// Runs one bundle through the DDS ports.
class Executor final : public orchestrator::JobExecutor {
 public:
  Executor(dds::Participant& participant, dds::ModelHolder& holder, std::string instance,
           Settings settings)
      : participant_(participant),
        holder_(holder),
        instance_(std::move(instance)),
        settings_(settings),
        progress_(participant, dds::topics::kMissionProgress, dds::kProgressWriterProfile),
        segments_(participant, dds::topics::kMissionSegment, dds::kSegmentWriterProfile) {}

  orchestrator::JobDescription Describe(const std::string& bytes) override {
    const auto bundle = Parse(bytes);
    orchestrator::JobDescription d;
    if (job::IsStudyBundle(bundle)) {
      const auto study = job::LoadStudy(bundle);
      // "performance-study" -> "performance", "payload-range-study" -> "payload_range", ...
      d.kind = study.kind.substr(0, study.kind.rfind("-study"));
      std::replace(d.kind.begin(), d.kind.end(), '-', '_');
      d.name = study.name;
      d.points_total = static_cast<std::uint64_t>(study.task_count);
    } else {
      const auto job = job::LoadJob(bundle);
      d.kind = "mission";
      d.name = job.mission.name;
      d.points_total = job.profile.segments.size();
    }
    return d;
  }

  orchestrator::JobOutcome Run(const std::string& bytes, orchestrator::JobContext& context) override {
    const auto started = std::chrono::steady_clock::now();
    const auto bundle = Parse(bytes);
    if (job::IsStudyBundle(bundle)) return RunStudy(bundle, context, started);
    auto job = job::LoadJob(bundle);
    for (const auto& d : job.documents) holder_.Add(d.kind, d.name, d.text);
    JobPorts job_ports;
    RequireReplicas([&] {
      return job_ports.Open(participant_, job.aircraft_ref, job.aircraft->power.engine_count, job.engine_ref,
                        &job.combustor_refs, /*rating=*/false, PortOptions(context));
    });
    auto& trim = *job_ports.trim;
    auto& engine = *job_ports.engine;
    auto& emissions = *job_ports.emissions;
    auto options = job.options;
    options.cancel = context.cancel;
    v1::MissionProgress p;
    p.orchestrator_instance(instance_);
    p.run_id(context.job);
    p.mission(job.mission.name);
    p.segments_total(static_cast<std::uint32_t>(job.profile.segments.size()));
    p.state("running");
    options.on_progress = [&](const mission::MissionProgress& m) {
      p.iteration(static_cast<std::uint32_t>(m.iteration));
      p.segments_done(static_cast<std::uint32_t>(m.segment));
      p.state(std::string("running:") + mission::StageName(m.stage));
      progress_.Write(p);
      context.progress(static_cast<std::uint64_t>(m.segment), static_cast<std::uint64_t>(m.segment_count),
                       mission::StageName(m.stage), static_cast<std::uint32_t>(m.iteration),
                       job::DescribeProgress(m));
    };
    options.on_segment = [&](int iteration, const mission::SegmentRecord& r) {
      v1::MissionSegment s;
      s.orchestrator_instance(instance_);
      s.run_id(context.job);
      s.iteration(static_cast<std::uint32_t>(iteration));
      s.index(static_cast<std::uint32_t>(r.index));
      s.t_start_s(r.t_start_s);
      s.t_end_s(r.t_end_s);
      s.altitude_m(r.altitude_msl_m);
      s.airspeed_m_per_s(r.airspeed_m_per_s);
      s.mass_kg(r.aum_kg);
      s.engine_power_W(r.engine_power_W);
      s.fuel_flow_kg_per_s(r.fuel_flow_kg_per_s);
      auto it = r.ei_nox_g_per_kg.begin();
      s.ei_nox_g_per_kg(it == r.ei_nox_g_per_kg.end() ? 0.0 : it->second);
      segments_.Write(s);
    };
    auto result = mission::RunMission(job.mission.name, job.profile,
                                      {&trim, &engine, &emissions}, options);
    job::FillModelProvenance(job, result);
    auto& prov = result.provenance;
    prov.strings["orchestrator"] = instance_;
    prov.strings["job"] = context.job;
    prov.strings["services"] = "dds";
    for (auto& r : trim.records()) prov.services.push_back(r);
    for (auto& r : engine.records()) prov.services.push_back(r);
    for (auto& r : emissions.records()) prov.services.push_back(r);
    prov.numbers["resent_requests"] = static_cast<double>(
        trim.client().counters().resent + engine.client().counters().resent +
        emissions.client().counters().resent);
    prov.numbers["orchestrator_wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    p.state(mission::MissionStatusName(result.status));
    p.fuel_burn_kg(result.fuel_burn_kg);
    progress_.Write(p);
    if (result.status == mission::MissionStatus::kCancelled) {
      throw std::runtime_error("cancelled");  // the job server ends it cancelled (or queued again)
    }
    orchestrator::JobOutcome out;
    out.result = job::SerializeResult(result);
    if (result.status == mission::MissionStatus::kConverged) {
      out.state = store::JobState::kSucceeded;
      out.message = "converged in " + std::to_string(result.iterations) + " iteration(s)";
    } else {
      // An infeasible or diverged mission is a result with its reason (DEVELOPERS.md): the job
      // fails and its result is served.
      out.state = store::JobState::kFailed;
      out.failure = mission::MissionStatusName(result.status);
      out.message = out.failure + ": " + result.message;
    }
    return out;
  }

 private:
  using Ms = std::chrono::milliseconds;

  static doc::MissionBundle Parse(const std::string& bytes) {
    doc::MissionBundle bundle;
    if (!bundle.ParseFromString(bytes)) {
      throw std::runtime_error("the submitted bundle is not a hector.doc.MissionBundle");
    }
    return bundle;
  }

  ports::DdsPortOptions PortOptions(const orchestrator::JobContext& context) const {
    ports::DdsPortOptions po;
    po.run_id = context.job;
    po.timeout = Ms(static_cast<long>(settings_.request_timeout_s * 1000));
    return po;
  }

  /// How to wait for the replicas behind one client, and why there are none.
  struct ReplicaWait {
    std::function<bool(std::size_t, Ms)> ready;
    std::function<std::string()> report;  // why not (RequestClient::ReadinessReport)
  };
  template <class Client>
  static ReplicaWait WaitOn(Client& c) {
    return {[&c](std::size_t n, Ms w) { return c.WaitForReplicas(n, w); }, [&c] { return c.ReadinessReport(); }};
  }
  using Needed = std::vector<std::pair<std::string, ReplicaWait>>;

  /// The DDS ports of one job. Open creates them (the previous ones, if any, go first) and names
  /// the clients whose replicas the job needs; power available travels on its own topic pair
  /// (hector/v1/engine/rating/*) with its own client (`rating`: studies).
  struct JobPorts {
    std::optional<ports::DdsTrimPort> trim;
    std::optional<ports::DdsEnginePort> engine;
    std::optional<ports::DdsEmissionsPort> emissions;

    Needed Open(dds::Participant& participant, const v1::ModelRef& aircraft, int engine_count,
                const v1::ModelRef& engine_model, const std::map<std::string, v1::ModelRef>* combustors,
                bool rating, const ports::DdsPortOptions& po) {
      emissions.reset();
      engine.reset();
      trim.reset();
      trim.emplace(participant, aircraft, engine_count, po);
      engine.emplace(participant, engine_model, po);
      if (combustors != nullptr) emissions.emplace(participant, *combustors, po);
      Needed needed = {{"trim", WaitOn(trim->client())}, {"engine", WaitOn(engine->client())}};
      if (rating) needed.push_back({"engine(rating)", WaitOn(engine->rating_client())});
      if (emissions) needed.push_back({"emissions", WaitOn(emissions->client())});
      return needed;
    }
  };
  /// Creates the job's ports (`make_ports`) and requires their replicas (MissingReplicas). When a
  /// role has none, the ports are created once more and the wait repeated before the job fails:
  /// on a secure bus under load a job's fresh endpoints were seen to match none of one service's
  /// within the 10 s (SecureBus.Roles: "request writer matched 0 reader(s)" with the service
  /// ready for 20 s), and new endpoints are discovered afresh.
  void RequireReplicas(const std::function<Needed()>& make_ports) const {
    std::string error = MissingReplicas(make_ports());
    if (error.empty()) return;
    spdlog::warn("{}: creating the job's endpoints again and waiting once more", error);
    error = MissingReplicas(make_ports());
    if (!error.empty()) throw std::runtime_error(error + " (twice, the second time with new endpoints)");
  }

  /// At least one ready replica of each client's role (else the roles missing, with a report
  /// of each), then up to --expect-replicas of each within the same wait: a set started with N
  /// replicas is used whole, not by whichever replica answered its first ping (a job that
  /// started with fewer goes on, with a warning).
  std::string MissingReplicas(const Needed& clients) const {
    const Ms wait(static_cast<long>(settings_.replica_wait_s * 1000));
    std::string missing;
    std::string reports;
    for (const auto& [name, w] : clients) {
      if (!w.ready(1, wait)) {
        missing += " " + name;
        reports += "; " + name + ": " + w.report();
      }
    }
    if (missing.empty() && settings_.expect_replicas > 1) {
      const auto n = static_cast<std::size_t>(settings_.expect_replicas);
      for (const auto& [name, w] : clients) {
        if (!w.ready(n, wait)) {
          spdlog::warn("fewer than {} ready replicas of {} within {} s: the job goes on with fewer", n,
                       name, settings_.replica_wait_s);
        }
      }
    }
    if (missing.empty()) return {};
    return "no ready replica of:" + missing + " in namespace '" + participant_.options().namespace_name +
           "' within " + std::to_string(static_cast<int>(settings_.replica_wait_s)) + " s" + reports;
  }

  /// A study bundle: the study's tasks against DDS ports (concurrency tasks in flight, each a
  /// chain of requests), progress as tasks done / total on the progress topic and the status.
  orchestrator::JobOutcome RunStudy(const doc::MissionBundle& bundle, orchestrator::JobContext& context,
                                    std::chrono::steady_clock::time_point started) {
    auto study = job::LoadStudy(bundle);
    for (const auto& d : study.documents) holder_.Add(d.kind, d.name, d.text);
    JobPorts job_ports;
    // A study that runs the emissions model (a sweep's missions) has the mission path's port.
    RequireReplicas([&] {
      return job_ports.Open(participant_, study.aircraft_ref, study.aircraft->power.engine_count, study.engine_ref,
                        study.needs_emissions ? &study.combustor_refs : nullptr, /*rating=*/true,
                        PortOptions(context));
    });
    auto& trim = *job_ports.trim;
    auto& engine = *job_ports.engine;
    auto& emissions = job_ports.emissions;
    const auto begun = std::chrono::steady_clock::now();
    auto on_progress = [&](int done, int total) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begun).count();
      context.progress(static_cast<std::uint64_t>(done), static_cast<std::uint64_t>(total), study.kind, 0,
                       job::DescribeStudyProgress(study, done, total, trim.counters().points, elapsed));
    };
    on_progress(0, study.task_count);
    JobCheckpoint checkpoint(context, static_cast<std::uint64_t>(study.task_count));
    auto result = job::RunStudy(study, {&trim, &engine, emissions ? &*emissions : nullptr}, on_progress,
                                context.cancel, &checkpoint);
    auto& prov = result.provenance;
    prov.strings["orchestrator"] = instance_;
    prov.strings["job"] = context.job;
    prov.strings["services"] = "dds";
    for (auto& r : trim.records()) prov.services.push_back(r);
    for (auto& r : engine.records()) prov.services.push_back(r);
    if (emissions) {
      for (auto& r : emissions->records()) prov.services.push_back(r);
    }
    prov.numbers["resent_requests"] =
        static_cast<double>(trim.client().counters().resent + engine.client().counters().resent +
                            engine.rating_client().counters().resent +
                            (emissions ? emissions->client().counters().resent : 0));
    prov.numbers["orchestrator_wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    orchestrator::JobOutcome out;
    out.result = job::SerializeStudyResult(result);
    out.message = study.kind + " " + study.name + ": " + std::to_string(study.task_count) + " task(s) done";
    return out;
  }

  dds::Participant& participant_;
  dds::ModelHolder& holder_;
  std::string instance_;
  Settings settings_;
  ProgressWriter progress_;
  SegmentWriter segments_;
};

/// The job events on DDS: each job's state (keyed, TRANSIENT_LOCAL) and each study point.
class DdsJobEvents final : public orchestrator::JobEvents {
 public:
  explicit DdsJobEvents(dds::Participant& participant)
      : progress_(participant, dds::topics::kJobProgress, dds::kJobProgressWriterProfile),
        points_(participant, dds::topics::kJobPoint, dds::kSegmentWriterProfile) {}
  void State(const v2::JobInfo& info, const std::string& stage, std::uint32_t iteration) override {
    v2::JobProgress p;
    p.job(info.job());
    p.info(info);
    p.stage(stage);
    p.iteration(iteration);
    p.updated_at_ms(store::NowMs());
    progress_.Write(p);
  }
  void Point(const v2::JobPointEvent& event) override { points_.Write(event); }
  void Removed(const std::string& job) override {
    v2::JobProgress p;
    p.job(job);
    progress_.Unregister(p);
  }

 private:
  JobProgressWriter progress_;
  JobPointWriter points_;
};

/// --state-dir, default $XDG_STATE_HOME/hector/orchestrator/d<domain>-<namespace> (else
/// ~/.local/state/...).
std::filesystem::path StateDir(const Settings& settings, const dds::CommonFlags& flags) {
  if (!settings.state_dir.empty()) return settings.state_dir;
  std::filesystem::path base;
  if (const char* x = std::getenv("XDG_STATE_HOME"); x != nullptr && *x != '\0') {
    base = x;
  } else if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') {
    base = std::filesystem::path(h) / ".local" / "state";
  } else {
    throw ConfigError({"--state-dir"}, "state-dir", "", "neither XDG_STATE_HOME nor HOME is set: give --state-dir");
  }
  return base / "hector" / "orchestrator" /
         ("d" + std::to_string(flags.domain_id) + "-" + flags.namespace_name);
}

/// One orchestrator per store: an exclusive lock on <state-dir>/lock for the process's life.
void LockStateDir(const std::filesystem::path& dir) {
  const auto path = (dir / "lock").string();
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw ConfigError({"--state-dir"}, "state-dir", dir.string(), "a writable directory");
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = "";
    const auto n = pread(fd, pid, sizeof pid - 1, 0);
    close(fd);
    throw ConfigError({"--state-dir"}, "state-dir", dir.string(),
                      "a job store no other orchestrator uses (held by pid " +
                          std::string(pid, n > 0 ? static_cast<std::size_t>(n) : 0) +
                          "): give each orchestrator its own --state-dir");
  }
  const std::string me = std::to_string(getpid());
  if (ftruncate(fd, 0) != 0 || pwrite(fd, me.data(), me.size(), 0) < 0) {
    spdlog::warn("{}: cannot record this pid", path);
  }
  // The descriptor stays open (and locked) until the process exits.
}

int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v2::JobCommand, v2::JobCommandPubSubType, v2::JobCommandReply,
                                    v2::JobCommandReplyPubSubType>;
  auto settings = std::make_shared<Settings>();
  auto store = std::make_shared<std::unique_ptr<store::JobStore>>();
  auto server = std::make_shared<orchestrator::JobServer*>(nullptr);
  dds::ServiceSpec spec;
  spec.role = "orchestrator";
  spec.description = "hector orchestrator (durable jobs: missions, studies, sweeps)";
  spec.add_flags = [settings](CLI::App& app) {
    app.add_option("--replica-wait", settings->replica_wait_s,
                   "seconds to wait for a ready trim, engine and emissions replica")
        ->capture_default_str();
    app.add_option("--expect-replicas", settings->expect_replicas,
                   "ready replicas of each service a job waits for (up to --replica-wait) before it "
                   "starts; it starts with at least one")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    app.add_option("--request-timeout", settings->request_timeout_s,
                   "seconds per service request, all attempts")
        ->envname("HECTOR_REQUEST_TIMEOUT")
        ->capture_default_str();
    app.add_option("--state-dir", settings->state_dir,
                   "the job store's directory (default $XDG_STATE_HOME/hector/orchestrator/"
                   "d<domain>-<namespace>, else ~/.local/state/...)");
    app.add_option("--max-queued", settings->jobs.max_queued,
                   "queued jobs at most; a full queue answers busy (0 = unbounded)")
        ->capture_default_str();
    app.add_option("--max-concurrent-jobs", settings->jobs.max_concurrent_jobs, "jobs running together")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    app.add_option("--retain-days", settings->jobs.retain_days,
                   "finished jobs older than this are removed (0 = keep)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--retain-jobs", settings->jobs.retain_jobs,
                   "finished jobs kept at most, the newest (0 = keep all)")
        ->capture_default_str();
    app.add_option("--grace-period", settings->grace_period_s,
                   "seconds a stop waits for running jobs before it puts them back in the queue")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
  };
  spec.resolve_instance = [settings, store](const dds::CommonFlags& flags, const std::string& proposed) {
    const auto dir = StateDir(*settings, flags);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw ConfigError({"--state-dir"}, "state-dir", dir.string(), "a directory this user can create (" + ec.message() + ")");
    LockStateDir(dir);
    *store = std::make_unique<store::JobStore>((dir / "jobs.sqlite").string(), proposed);
    const std::string identity = (*store)->Identity(proposed);
    std::fprintf(stderr, "hector-orchestrator: job store %s (orchestrator %s)\n",
                 (*store)->path().c_str(), identity.c_str());
    return identity;
  };
  spec.before_stop = [settings, server] {
    if (*server != nullptr) {
      (*server)->Stop(std::chrono::milliseconds(static_cast<long>(settings->grace_period_s * 1000)));
    }
  };
  spec.make_servers = [settings, store, server](dds::Participant& participant, dds::WorkQueue& queue,
                                                const std::string& instance) {
    struct State {
      std::unique_ptr<store::JobStore> store;
      std::unique_ptr<dds::ModelHolder> holder;
      std::unique_ptr<Executor> executor;
      std::unique_ptr<DdsJobEvents> events;
      std::unique_ptr<orchestrator::JobServer> jobs;
      ~State() {
        jobs.reset();  // joins the workers (interrupting a running job) before the ports' participant goes
        events.reset();
        executor.reset();
        holder.reset();
      }
    };
    auto state = std::make_shared<State>();
    state->store = std::move(*store);
    state->holder = std::make_unique<dds::ModelHolder>(participant, queue, instance);
    state->executor = std::make_unique<Executor>(participant, *state->holder, instance, *settings);
    state->events = std::make_unique<DdsJobEvents>(participant);
    auto options = settings->jobs;
    options.instance = instance;
    state->jobs = std::make_unique<orchestrator::JobServer>(*state->store, *state->executor,
                                                            *state->events, options);
    state->jobs->Start();
    *server = state->jobs.get();
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kJobCommand, dds::topics::kJobCommandReply, instance,
        [state](const v2::JobCommand& command, v2::JobCommandReply& reply) {
          return state->jobs->Handle(command, reply);
        }));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
