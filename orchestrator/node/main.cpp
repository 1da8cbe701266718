// hector-orchestrator: serves hector/v1/orchestrator/command (submit, status, cancel, results).
// A submitted mission bundle is loaded into models, its documents are served by hash to the
// services (hector/v1/model/*), and the mission loop of orchestrator/core runs against DDS ports
// (many requests in flight, spread over every live replica, re-sent on timeout). Progress goes
// to hector/v1/mission/progress and per-segment records to hector/v1/mission/segment while it
// runs; the result (protobuf, in chunks) is fetched with `results`. A bundle that carries a study
// (issue 14: `hector performance`) runs the study instead (orchestrator/job/study_job), with its
// tasks in flight together over the same DDS ports, progress on the same topic.
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "hector/common/logging.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/service_main.hpp"
#include "hector/dds/topic_writer.hpp"
#include "mission_job.hpp"
#include "study_job.hpp"
#include "orchestrator_msgsPubSubTypes.h"
#include "run_registry.hpp"

namespace hector {
namespace {

using ProgressWriter = dds::TopicWriter<v1::MissionProgress, v1::MissionProgressPubSubType>;
using SegmentWriter = dds::TopicWriter<v1::MissionSegment, v1::MissionSegmentPubSubType>;

struct Settings {
  double replica_wait_s = 10.0;
  double request_timeout_s = 30.0;
};

/// Runs one bundle through the DDS ports.
class Executor {
 public:
  Executor(dds::Participant& participant, dds::ModelHolder& holder, std::string instance,
           Settings settings)
      : participant_(participant),
        holder_(holder),
        instance_(std::move(instance)),
        settings_(settings),
        progress_(participant, dds::topics::kMissionProgress, dds::kProgressWriterProfile),
        segments_(participant, dds::topics::kMissionSegment, dds::kSegmentWriterProfile) {}

  std::string Run(const std::string& bytes, orchestrator::RunContext& context) {
    const auto started = std::chrono::steady_clock::now();
    doc::MissionBundle bundle;
    if (!bundle.ParseFromString(bytes)) {
      throw std::runtime_error("the submitted bundle is not a hector.doc.MissionBundle");
    }
    if (job::IsStudyBundle(bundle)) return RunStudy(bundle, context, started);
    auto job = job::LoadJob(bundle);
    for (const auto& d : job.documents) holder_.Add(d.kind, d.name, d.text);
    const auto po = PortOptions(context);
    ports::DdsTrimPort trim(participant_, job.aircraft_ref, job.aircraft->power.engine_count, po);
    ports::DdsEnginePort engine(participant_, job.engine_ref, po);
    ports::DdsEmissionsPort emissions(participant_, job.combustor_refs, po);
    RequireReplicas({{"trim", [&](Ms w) { return trim.client().WaitForReplicas(1, w); }},
                     {"engine", [&](Ms w) { return engine.client().WaitForReplicas(1, w); }},
                     {"emissions", [&](Ms w) { return emissions.client().WaitForReplicas(1, w); }}});
    auto options = job.options;
    options.cancel = context.cancel;
    v1::MissionProgress p;
    p.orchestrator_instance(instance_);
    p.run_id(context.run_id);
    p.mission(job.mission.name);
    p.segments_total(static_cast<std::uint32_t>(job.profile.segments.size()));
    p.state("running");
    options.on_progress = [&](const mission::MissionProgress& m) {
      p.iteration(static_cast<std::uint32_t>(m.iteration));
      p.segments_done(static_cast<std::uint32_t>(m.segment));
      p.state(std::string("running:") + mission::StageName(m.stage));
      progress_.Write(p);
      context.set_progress(job::DescribeProgress(m));
    };
    options.on_segment = [&](int iteration, const mission::SegmentRecord& r) {
      v1::MissionSegment s;
      s.orchestrator_instance(instance_);
      s.run_id(context.run_id);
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
    prov.strings["run_id"] = context.run_id;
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
    return job::SerializeResult(result);
  }

 private:
  using Ms = std::chrono::milliseconds;

  ports::DdsPortOptions PortOptions(const orchestrator::RunContext& context) const {
    ports::DdsPortOptions po;
    po.run_id = context.run_id;
    po.timeout = Ms(static_cast<long>(settings_.request_timeout_s * 1000));
    return po;
  }

  /// Waits up to --replica-wait for a ready replica behind each client; throws naming every
  /// one without.
  void RequireReplicas(const std::vector<std::pair<std::string, std::function<bool(Ms)>>>& clients) const {
    const Ms wait(static_cast<long>(settings_.replica_wait_s * 1000));
    std::string missing;
    for (const auto& [name, ready] : clients) {
      if (!ready(wait)) missing += " " + name;
    }
    if (!missing.empty()) {
      throw std::runtime_error("no ready replica of:" + missing + " in namespace '" +
                               participant_.options().namespace_name + "' within " +
                               std::to_string(static_cast<int>(settings_.replica_wait_s)) + " s");
    }
  }

  /// A study bundle: the study's tasks against DDS ports (concurrency tasks in flight, each a
  /// chain of requests), progress as tasks done / total on the progress topic and the status.
  std::string RunStudy(const doc::MissionBundle& bundle, orchestrator::RunContext& context,
                       std::chrono::steady_clock::time_point started) {
    auto study = job::LoadStudy(bundle);
    for (const auto& d : study.documents) holder_.Add(d.kind, d.name, d.text);
    const auto po = PortOptions(context);
    ports::DdsTrimPort trim(participant_, study.aircraft_ref, study.aircraft->power.engine_count, po);
    ports::DdsEnginePort engine(participant_, study.engine_ref, po);
    // A study that runs the emissions model (a sweep's missions): the port of the mission path.
    std::optional<ports::DdsEmissionsPort> emissions;
    if (study.needs_emissions) emissions.emplace(participant_, study.combustor_refs, po);
    // Power available travels on its own topic pair (hector/v1/engine/rating/*), its own client.
    std::vector<std::pair<std::string, std::function<bool(Ms)>>> needed = {
        {"trim", [&](Ms w) { return trim.client().WaitForReplicas(1, w); }},
        {"engine", [&](Ms w) { return engine.client().WaitForReplicas(1, w); }},
        {"engine(rating)", [&](Ms w) { return engine.rating_client().WaitForReplicas(1, w); }}};
    if (emissions) needed.push_back({"emissions", [&](Ms w) { return emissions->client().WaitForReplicas(1, w); }});
    RequireReplicas(needed);
    v1::MissionProgress p;
    p.orchestrator_instance(instance_);
    p.run_id(context.run_id);
    p.mission(study.kind + ":" + study.name);
    p.segments_total(static_cast<std::uint32_t>(study.task_count));
    p.state("running:study");
    progress_.Write(p);
    const auto begun = std::chrono::steady_clock::now();
    auto on_progress = [&](int done, int total) {
      p.segments_done(static_cast<std::uint32_t>(done));
      p.segments_total(static_cast<std::uint32_t>(total));
      progress_.Write(p);
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begun).count();
      context.set_progress(
          job::DescribeStudyProgress(study, done, total, trim.counters().points, elapsed));
    };
    context.set_progress(job::DescribeStudyProgress(study, 0, study.task_count, 0, 0.0));
    auto result = job::RunStudy(study, {&trim, &engine, emissions ? &*emissions : nullptr}, on_progress,
                                context.cancel);
    auto& prov = result.provenance;
    prov.strings["orchestrator"] = instance_;
    prov.strings["run_id"] = context.run_id;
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
    p.state("done");
    progress_.Write(p);
    return job::SerializeStudyResult(result);
  }

  dds::Participant& participant_;
  dds::ModelHolder& holder_;
  std::string instance_;
  Settings settings_;
  ProgressWriter progress_;
  SegmentWriter segments_;
};

int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::OrchestratorCommand, v1::OrchestratorCommandPubSubType,
                                    v1::OrchestratorCommandReply,
                                    v1::OrchestratorCommandReplyPubSubType>;
  auto settings = std::make_shared<Settings>();
  dds::ServiceSpec spec;
  spec.role = "orchestrator";
  spec.description = "hector orchestrator (mission segments and the fuel-burn loop)";
  spec.add_flags = [settings](CLI::App& app) {
    app.add_option("--replica-wait", settings->replica_wait_s,
                   "seconds to wait for a ready trim, engine and emissions replica")
        ->capture_default_str();
    app.add_option("--request-timeout", settings->request_timeout_s,
                   "seconds per service request, all attempts")
        ->capture_default_str();
  };
  spec.make_servers = [settings](dds::Participant& participant, dds::WorkQueue& queue,
                                 const std::string& instance) {
    struct State {
      std::unique_ptr<dds::ModelHolder> holder;
      std::unique_ptr<Executor> executor;
      std::unique_ptr<orchestrator::RunRegistry> registry;
      ~State() {
        registry.reset();  // joins the run worker before the ports' participant goes
        executor.reset();
        holder.reset();
      }
    };
    auto state = std::make_shared<State>();
    state->holder = std::make_unique<dds::ModelHolder>(participant, queue, instance);
    state->executor = std::make_unique<Executor>(participant, *state->holder, instance, *settings);
    state->registry = std::make_unique<orchestrator::RunRegistry>(
        [ex = state->executor.get()](const std::string& bundle, orchestrator::RunContext& c) {
          return ex->Run(bundle, c);
        });
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kOrchestratorCommand,
        dds::topics::kOrchestratorCommandReply, instance,
        [state](const v1::OrchestratorCommand& command, v1::OrchestratorCommandReply& reply) {
          return state->registry->Handle(command, reply);
        }));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
