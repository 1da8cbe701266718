#include "mission_job.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "bundle_documents.hpp"
#include "emissions_wire.hpp"
#include "engine_wire.hpp"
#include "hector/common/build_info.hpp"
#include "hector/common/sha256.hpp"
#include "hector/config/document.hpp"
#include "hector/config/mass_model.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/mission/mission_loader.hpp"
#include "hector/proto/aircraft.pb.h"
#include "hector/proto/mission.pb.h"
#include "hector/dds/convert.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "hector/trim/trim.hpp"
#include "study_job.hpp"
#include "trim_wire.hpp"

namespace hector::job {

// The orchestrator core names the trim model's wire flag bits without including the trim core
// (ports.hpp trim_flags); here, where both are visible, they must agree.
static_assert(mission::trim_flags::kAboveMaxTakeoffMass == trim::kFlagAboveMaxTakeoffMass);
static_assert(mission::trim_flags::kAboveVne == trim::kFlagAboveVne);
static_assert(mission::trim_flags::kPowerAboveAvailable == trim::kFlagPowerAboveAvailable);
static_assert(mission::trim_flags::kNoConvergence == trim::kFlagNoConvergence);
static_assert(mission::trim_flags::kInvalidInput == trim::kFlagInvalidInput);
static_assert(mission::trim_flags::kAdvancingTipSupersonic == trim::kFlagAdvancingTipSupersonic);

using detail::CheckHash;
using detail::Fail;
using detail::ReadFile;
using detail::Ref;
using detail::Relative;

doc::MissionBundle BuildBundle(const std::string& mission_path, const RunSettings& settings) {
  return BuildBundleFromText(mission_path, ReadFile(mission_path), settings);
}

doc::MissionBundle BuildBundleFromText(const std::string& mission_path, const std::string& mission_text,
                                       const RunSettings& settings) {
  doc::MissionBundle bundle;
  bundle.set_mission_name(mission_path);
  bundle.set_mission_text(mission_text);
  auto mission = mission::ParseMission(mission_path, mission_text);
  if (!mission.mission) Fail("mission " + mission_path + " does not load", mission.diagnostics);

  // The aircraft and its powerplant references.
  const std::string aircraft_path = mission.mission->aircraft_path;
  auto aircraft_doc = config::LoadDocument(aircraft_path);
  if (!aircraft_doc.ok()) Fail("aircraft " + aircraft_path + " does not load", aircraft_doc.diagnostics);
  const auto* aircraft = dynamic_cast<const doc::Aircraft*>(aircraft_doc.message.get());
  if (aircraft == nullptr) {
    throw std::runtime_error(aircraft_path + ": the mission's aircraft is a " +
                             aircraft_doc.type_name + ", not a hector.doc.Aircraft");
  }
  const auto& pp = aircraft->powerplant();
  if (pp.engine().empty() || pp.combustor().empty() || pp.combustor_calibrations().empty()) {
    throw std::runtime_error(
        aircraft_path + ": field powerplant violates: a mission run needs powerplant.engine, "
                        "powerplant.combustor and at least one powerplant.combustor_calibrations");
  }
  detail::BundleAircraftAndEngine(aircraft_path, *aircraft, bundle);

  const std::string combustor_path = Relative(aircraft_path, pp.combustor());
  for (const auto& c : pp.combustor_calibrations()) {
    const std::string cal_path = Relative(aircraft_path, c);
    auto combustor = emissions::LoadCombustor(combustor_path, cal_path);
    if (!combustor.ok()) {
      Fail("combustor " + combustor_path + " with calibration " + cal_path + " does not load",
           combustor.diagnostics);
    }
    auto* d = bundle.add_combustors();
    d->set_kind("combustor");
    d->set_name(cal_path);
    d->set_text(combustor.resolved_text);
    d->set_sha256(combustor.sha256);
    d->set_label(combustor.data_set);
  }
  auto* o = bundle.mutable_options();
  o->set_schedule(settings.schedule);
  o->set_tolerance(settings.tolerance);
  o->set_max_iterations(settings.max_iterations);
  o->set_run_id(settings.run_id);
  return bundle;
}

doc::MissionBundle BuildAnyBundle(const std::string& name, const std::string& text, const RunSettings& settings) {
  if (config::ProtoMessageLine(text) == "hector.doc.Mission") return BuildBundleFromText(name, text, settings);
  return BuildStudyBundle(name, text, settings);
}

doc::MissionBundle BuildAnyBundleFromFile(const std::string& path, const RunSettings& settings) {
  return BuildAnyBundle(path, ReadFile(path), settings);
}

namespace detail {

void LoadJobMission(const std::string& mission_name, const std::string& mission_text,
                    const doc::RunOptions& run_options, const BundledModels& models,
                    const std::vector<std::string>& calibrations, LoadedJob& job) {
  auto mission = mission::ParseMission(mission_name, mission_text);
  if (!mission.mission) Fail("mission " + mission_name + " does not load", mission.diagnostics);
  job.mission = *mission.mission;
  job.profile = mission::SegmentMission(job.mission);

  auto& o = job.options;
  o = mission::MissionRunOptions{};
  o.schedule = mission::ParseSchedule(run_options.schedule().empty() ? "sequential" : run_options.schedule());
  if (run_options.tolerance() > 0.0) o.tolerance = run_options.tolerance();
  if (run_options.max_iterations() > 0) o.max_iterations = run_options.max_iterations();
  o.isa_deviation_K = job.mission.isa_deviation_K;
  o.calibrations = calibrations;
  {
    // Reserve policy (mission.proto ReservePolicy; the mission struct does not carry it).
    auto mdoc = config::ParseDocument(mission_name, mission_text);
    if (const auto* m = dynamic_cast<const doc::Mission*>(mdoc.message.get())) {
      const auto& r = m->reserve();
      using R = mission::ReservePolicy::Kind;
      switch (r.policy_case()) {
        case doc::ReservePolicy::kFixedKg: o.reserve = {R::kFixed, r.fixed_kg()}; break;
        case doc::ReservePolicy::kTimeS: o.reserve = {R::kTime, r.time_s()}; break;
        case doc::ReservePolicy::kFraction: o.reserve = {R::kFraction, r.fraction()}; break;
        case doc::ReservePolicy::POLICY_NOT_SET: break;
      }
    }
  }
  double operating_mass_kg = models.aircraft->operating_mass_kg;
  if (!job.mission.mass_model.empty()) {
    // The mission's mass model (mission.proto `mass_model`; the validator has checked the name).
    const auto ow = config::MassModelOperatingMass_kg(*models.aircraft_document, job.mission.mass_model);
    if (!ow) {
      throw std::runtime_error(mission_name + ": field mass_model violates: a mass model "
                               "of the aircraft's mass block (\"" + job.mission.mass_model + "\")");
    }
    operating_mass_kg = *ow;
  }
  o.aircraft = AircraftLimitsOf(models, operating_mass_kg);
}

}  // namespace detail

LoadedJob LoadJob(const doc::MissionBundle& bundle) {
  LoadedJob job;
  // The mission's aircraft reference resolves to the bundled text, never to a local file.
  config::ScopedDocumentOverlay overlay(
      std::map<std::string, std::string>{{bundle.aircraft().name(), bundle.aircraft().text()}});
  const auto models = detail::LoadAircraftAndEngine(bundle);
  job.aircraft = models.aircraft;
  job.aircraft_ref = models.aircraft_ref;
  job.engine = models.engine;
  job.engine_ref = models.engine_ref;
  job.documents = models.documents;

  std::vector<std::string> calibrations;
  for (const auto& c : bundle.combustors()) {
    CheckHash(c);
    auto combustor = emissions::ParseResolvedCombustor(c.name(), c.text());
    if (!combustor.ok()) Fail("combustor " + c.name() + " does not load", combustor.diagnostics);
    const std::string label = c.label().empty() ? combustor.data_set : c.label();
    if (job.combustors.count(label) != 0) {
      throw std::runtime_error("combustor calibration '" + label + "' appears twice (" + c.name() + ")");
    }
    job.combustors[label] = std::make_shared<const emissions::CombustorModel>(*combustor.model);
    job.combustor_refs[label] = Ref("combustor", c.name(), c.sha256());
    job.documents.push_back({"combustor", c.name(), c.text()});
    calibrations.push_back(label);
  }
  detail::LoadJobMission(bundle.mission_name(), bundle.mission_text(), bundle.options(), models,
                         calibrations, job);
  return job;
}

std::unique_ptr<ports::InProcessTrimPort> MakeInProcessTrimPort(
    std::shared_ptr<const trim::AircraftModel> aircraft, v1::ModelRef ref) {
  const int engines = aircraft->power.engine_count;
  return std::make_unique<ports::InProcessTrimPort>(
      [aircraft](const v1::TrimRequest& rq, v1::TrimReply& rp) {
        auto s = trim::SolveTrimBatch(*aircraft, rq, rp);
        rp.status(dds::ToWire(s));
        return s;
      },
      std::move(ref), engines);
}

std::unique_ptr<ports::InProcessEnginePort> MakeInProcessEnginePort(
    std::shared_ptr<const engine::EngineModel> engine, v1::ModelRef ref) {
  return std::make_unique<ports::InProcessEnginePort>(
      [engine](const v1::EngineRequest& rq, v1::EngineReply& rp) {
        auto s = engine::SolveEngineBatch(*engine, rq, rp);
        rp.status(dds::ToWire(s));
        return s;
      },
      std::move(ref),
      [engine](const v1::EngineRatingRequest& rq, v1::EngineRatingReply& rp) {
        auto s = engine::SolveRatingBatch(*engine, rq, rp);
        rp.status(dds::ToWire(s));
        return s;
      });
}

std::unique_ptr<ports::InProcessEmissionsPort> MakeInProcessEmissionsPort(
    const std::map<std::string, std::shared_ptr<const emissions::CombustorModel>>& combustors,
    const std::map<std::string, v1::ModelRef>& refs) {
  std::map<std::string, ports::CombustorBinding> bindings;
  for (const auto& [label, model] : combustors) {
    auto m = model;
    bindings[label] = {refs.at(label),
                       [m](const v1::EmissionsRequest& rq, v1::EmissionsReply& rp) {
                         auto s = emissions::SolveEmissionsBatch(*m, rq, rp);
                         rp.status(dds::ToWire(s));
                         return s;
                       }};
  }
  return std::make_unique<ports::InProcessEmissionsPort>(std::move(bindings));
}

InProcessPorts MakeInProcessPorts(const LoadedJob& job) {
  InProcessPorts p;
  p.trim = MakeInProcessTrimPort(job.aircraft, job.aircraft_ref);
  p.engine = MakeInProcessEnginePort(job.engine, job.engine_ref);
  p.emissions = MakeInProcessEmissionsPort(job.combustors, job.combustor_refs);
  return p;
}

std::string DescribeProgress(const mission::MissionProgress& m) {
  char text[160];
  std::snprintf(text, sizeof text, "%s iteration %d segment %d/%d residual %.3g",
                mission::StageName(m.stage), m.iteration, m.segment, m.segment_count,
                m.last_residual);
  return text;
}

void FillModelProvenance(const LoadedJob& job, mission::MissionResult& result) {
  result.provenance.strings["hector_version"] = std::string(Version());
  result.provenance.strings["interface_hash"] = std::string(InterfaceHash());
  auto& m = result.provenance.models;
  m["aircraft"] = job.aircraft_ref.name() + " sha256:" + job.aircraft_ref.sha256();
  m["engine"] = job.engine_ref.name() + " sha256:" + job.engine_ref.sha256();
  for (const auto& [label, ref] : job.combustor_refs) {
    m["combustor." + label] = ref.name() + " sha256:" + ref.sha256();
  }
}

}  // namespace hector::job
