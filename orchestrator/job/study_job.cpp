#include "study_job.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include "bundle_documents.hpp"
#include "hector/common/build_info.hpp"
#include "hector/common/sha256.hpp"
#include "hector/config/document.hpp"
#include "hector/config/mass_model.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/mission/mission_writer.hpp"
#include "hector/mission/study_loader.hpp"
#include "hector/proto/aircraft.pb.h"
#include "hector/trim/aircraft_loader.hpp"
#include "sweep_study.hpp"

namespace hector::job {

using detail::CheckHash;
using detail::Fail;
using detail::ReadFile;

namespace {

// ------------------------------------------------------------------------ performance study
std::string PerformanceAircraft(const std::string& name, const std::string& text) {
  auto loaded = mission::ParsePerformanceStudy(name, text);
  if (!loaded.study) Fail("study " + name + " does not load", loaded.diagnostics);
  return loaded.study->aircraft_path;
}

void LoadPerformance(const std::string& name, const std::string& text, const detail::BundledModels& /*models*/,
                     LoadedStudy& study) {
  auto loaded = mission::ParsePerformanceStudy(name, text);
  if (!loaded.study) Fail("study " + name + " does not load", loaded.diagnostics);
  const auto& d = *loaded.study;
  study.name = d.name;
  auto& r = study.performance;
  r.gross_masses_kg = d.gross_masses_kg;
  if (r.gross_masses_kg.empty()) r.gross_masses_kg = {study.aircraft->operating_mass_kg};
  r.altitudes_m = d.altitudes_m;
  r.isa_dev_K = d.isa_dev_K;
  r.speeds_kt = d.speeds_kt;
  r.ceiling_isa_devs_K = d.ceiling_isa_devs_K;
  r.engine_count = study.aircraft->power.engine_count;
  r.transmission_takeoff_per_engine_W = study.aircraft->power.power_available_per_engine_W;
  r.transmission_mcp_per_engine_W = study.aircraft->power.max_continuous_per_engine_W;
  if (study.aircraft->hover_ige_skid_height_m > 0.0) {
    r.ige_skid_height_m = study.aircraft->hover_ige_skid_height_m;
  }
  r.concurrency = d.concurrency;
  study.task_count =
      static_cast<int>(r.gross_masses_kg.size() * (r.altitudes_m.size() + r.ceiling_isa_devs_K.size()));
}

void RunPerformance(const LoadedStudy& study, const mission::MissionPorts& ports,
                    const StudyProgressFn& progress, const std::atomic<bool>* /*cancel*/,
                    StudyCheckpoint* /*checkpoint*/, StudyResult& result) {
  result.performance =
      mission::RunPerformanceStudy(*ports.trim, *ports.engine, study.performance, progress);
}

// ---------------------------------------------------------------------- payload-range study
std::string PayloadRangeAircraft(const std::string& name, const std::string& text) {
  auto loaded = mission::ParsePayloadRangeStudy(name, text);
  if (!loaded.study) Fail("study " + name + " does not load", loaded.diagnostics);
  return loaded.study->aircraft_path;
}

void LoadPayloadRange(const std::string& name, const std::string& text, const detail::BundledModels& models,
                      LoadedStudy& study) {
  auto loaded = mission::ParsePayloadRangeStudy(name, text);
  if (!loaded.study) Fail("study " + name + " does not load", loaded.diagnostics);
  const auto& d = *loaded.study;
  study.name = d.name;
  const auto& adoc = *models.aircraft_document;
  const auto ow = config::MassModelOperatingMass_kg(adoc, d.mass_model);
  if (!ow) {
    throw std::runtime_error(name + ": field mass_model value \"" + d.mass_model +
                             "\" violates: a mass model of the aircraft (" +
                             config::MassModelNames(adoc) + ")");
  }
  auto& rq = study.payload_range;
  rq.mass_model = d.mass_model;
  rq.aircraft_path = d.aircraft_path;
  rq.aircraft = detail::AircraftLimitsOf(models, *ow);  // as a mission job gets them
  rq.payloads_kg = d.payloads_kg;
  rq.payload_step_kg = d.payload_step_kg;
  rq.cruise_altitude_agl_m = d.cruise_altitude_m;
  rq.reserve_kg = d.reserve_kg;
  rq.cruise_time_step_s = d.cruise_time_step_s;
  rq.concurrency = d.concurrency;
  std::string why;
  if (!rq.IsValid(&why)) throw std::runtime_error(name + ": the payload-range request violates: " + why);
  // Points: the payloads and up to three corners (the exact count once the maximum payload is
  // known comes with the progress).
  study.task_count = static_cast<int>(rq.payloads_kg.empty() ? 11 : rq.payloads_kg.size()) + 3;
}

std::string Fixed(double v, int precision) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", precision, v);
  return text;
}

/// The point's mission as a mission document (`hector run` takes it), its aircraft field the
/// bundled aircraft path.
std::string PointMissionDocument(const mission::PayloadRangePoint& p, const std::string& aircraft,
                                 const std::string& mass_model) {
  if (p.mission.tasks.empty()) return "";
  mission::MissionDocumentInfo info;
  info.aircraft = aircraft;
  info.description = "payload-range point: payload " + Fixed(p.payload_kg, 3) +
                     " kg, take-off fuel " + Fixed(p.fuel_kg, 3) + " kg (" + p.limited_by +
                     "), mass model " + mass_model;
  info.provenance = {{"hector payload-range",
                      "built by the study (issue 14 item 3); " +
                          std::string(p.converged ? "converged" : "NOT converged: ") +
                          (p.converged ? "" : p.reason)}};
  info.comments = {
      "Written by `hector payload-range` (" + std::string(Version()) + "): one point of the",
      "payload-range study, a mission like any other (`hector run FILE --in-process`).",
      "Climb at Vbe " + Fixed(p.climb_speed_kt, 3) + " kt, cruise at Vbr " +
          Fixed(p.cruise_speed_kt, 3) + " kt of the mean AUM " + Fixed(p.mean_aum_kg, 3) +
          " kg; range " + Fixed(p.range_km, 4) + " km, burn " + Fixed(p.fuel_burn_kg, 4) + " kg."};
  return mission::FormatMissionDocument(p.mission, info);
}

void RunPayloadRangeKind(const LoadedStudy& study, const mission::MissionPorts& ports,
                         const StudyProgressFn& progress, const std::atomic<bool>* /*cancel*/,
                         StudyCheckpoint* /*checkpoint*/, StudyResult& result) {
  auto on_point = [&progress](const mission::PayloadRangeProgress& p) {
    if (p.point_done && progress) progress(p.point, p.point_count);
  };
  result.payload_range =
      mission::RunPayloadRange({ports.trim, ports.engine, nullptr}, study.payload_range, on_point);
  for (const auto& p : result.payload_range->points) {
    result.mission_documents.push_back(
        PointMissionDocument(p, study.aircraft_ref.name(), study.payload_range.mass_model));
  }
}

/// The study kinds: header kind, document type, whether the emissions model is needed, the
/// aircraft the document names (validating it), the base mission it names (nullptr: the kind
/// bundles no mission), its loader and its run.
struct StudyKind {
  const char* kind;
  const char* document_type;
  bool needs_emissions;
  std::string (*aircraft_of)(const std::string& name, const std::string& text);
  std::string (*mission_of)(const std::string& name, const std::string& text);
  /// Loads from the study document alone (nullptr: load_bundle).
  void (*load)(const std::string& name, const std::string& text, const detail::BundledModels& models,
               LoadedStudy& study);
  /// Loads from the whole bundle (a sweep: its mission and combustors; nullptr: load).
  void (*load_bundle)(const doc::MissionBundle& bundle, const detail::BundledModels& models,
                      LoadedStudy& study);
  void (*run)(const LoadedStudy& study, const mission::MissionPorts& ports,
              const StudyProgressFn& progress, const std::atomic<bool>* cancel,
              StudyCheckpoint* checkpoint, StudyResult& result);
};

const std::vector<StudyKind>& StudyKinds() {
  static const std::vector<StudyKind> kKinds = {
      {kPerformanceStudyKind, "hector.doc.PerformanceStudy", false, PerformanceAircraft, nullptr,
       LoadPerformance, nullptr, RunPerformance},
      {kPayloadRangeStudyKind, "hector.doc.PayloadRangeStudy", false, PayloadRangeAircraft, nullptr,
       LoadPayloadRange, nullptr, RunPayloadRangeKind},
      // Mission totals include NOx: the points run the emissions model.
      {kSweepStudyKind, "hector.doc.SweepStudy", true, detail::SweepAircraftOf, detail::SweepMissionOf,
       nullptr, detail::LoadSweep, detail::RunSweep},
  };
  return kKinds;
}

std::string KnownKinds(bool types) {
  std::string out;
  for (const auto& k : StudyKinds()) out += (out.empty() ? "" : ", ") + std::string(types ? k.document_type : k.kind);
  return out;
}

const StudyKind& KindOfType(const std::string& name, const std::string& type) {
  for (const auto& k : StudyKinds()) {
    if (type == k.document_type) return k;
  }
  throw std::runtime_error(name + ":1:1: proto-message: value " + (type.empty() ? "\"\"" : type) +
                           " violates: a study document, one of " + KnownKinds(true));
}

const StudyKind& KindNamed(const std::string& kind) {
  for (const auto& k : StudyKinds()) {
    if (kind == k.kind) return k;
  }
  throw std::runtime_error("the bundle's study kind '" + kind + "' is not one this orchestrator "
                           "runs (" + KnownKinds(false) + ")");
}

/// Ports that stop a study between requests once `cancel` is set (the study's tasks catch the
/// exception; RunPerformanceStudy rethrows the first one at the end).
class CancellableTrimPort final : public mission::TrimPort {
 public:
  CancellableTrimPort(mission::TrimPort& inner, const std::atomic<bool>* cancel)
      : inner_(inner), cancel_(cancel) {}
  std::future<std::vector<mission::TrimAnswer>> Submit(std::vector<mission::TrimQuery> q) override {
    if (cancel_ != nullptr && cancel_->load()) throw std::runtime_error("cancelled");
    return inner_.Submit(std::move(q));
  }
  mission::PortCounters counters() const override { return inner_.counters(); }

 private:
  mission::TrimPort& inner_;
  const std::atomic<bool>* cancel_;
};

class CancellableEnginePort final : public mission::EnginePort {
 public:
  CancellableEnginePort(mission::EnginePort& inner, const std::atomic<bool>* cancel)
      : inner_(inner), cancel_(cancel) {}
  std::future<std::vector<mission::EngineAnswer>> Submit(std::vector<mission::EngineQuery> q) override {
    Check();
    return inner_.Submit(std::move(q));
  }
  std::future<std::vector<mission::RatingAnswer>> SubmitRating(
      std::vector<mission::RatingQuery> q) override {
    Check();
    return inner_.SubmitRating(std::move(q));
  }
  mission::PortCounters counters() const override { return inner_.counters(); }

 private:
  void Check() const {
    if (cancel_ != nullptr && cancel_->load()) throw std::runtime_error("cancelled");
  }
  mission::EnginePort& inner_;
  const std::atomic<bool>* cancel_;
};

}  // namespace

doc::MissionBundle BuildStudyBundle(const std::string& study_name, const std::string& study_text,
                                    const RunSettings& settings) {
  const auto& kind = KindOfType(study_name, config::ProtoMessageLine(study_text));
  doc::MissionBundle bundle;
  if (kind.mission_of != nullptr) {
    // The base mission, bundled exactly as `hector run` bundles it.
    bundle = BuildBundle(kind.mission_of(study_name, study_text), settings);
  } else {
    const std::string aircraft_path = kind.aircraft_of(study_name, study_text);
    auto aircraft_doc = config::LoadDocument(aircraft_path);
    if (!aircraft_doc.ok()) Fail("aircraft " + aircraft_path + " does not load", aircraft_doc.diagnostics);
    const auto* aircraft = dynamic_cast<const doc::Aircraft*>(aircraft_doc.message.get());
    if (aircraft == nullptr || aircraft->powerplant().engine().empty()) {
      throw std::runtime_error(aircraft_path + ": field powerplant.engine violates: a study needs the "
                                               "aircraft's engine document");
    }
    detail::BundleAircraftAndEngine(aircraft_path, *aircraft, bundle);
    if (kind.needs_emissions) {
      throw std::logic_error("study kind " + std::string(kind.kind) +
                             ": bundling the combustors without a mission is not built");
    }
    bundle.mutable_options()->set_run_id(settings.run_id);
  }
  auto* s = bundle.mutable_study();
  s->set_kind(kind.kind);
  s->set_name(study_name);
  s->set_text(study_text);
  s->set_sha256(Sha256Hex(study_text));
  return bundle;
}

doc::MissionBundle BuildStudyBundle(const std::string& study_name, const std::string& study_text,
                                    const std::string& run_id) {
  RunSettings settings;
  settings.run_id = run_id;
  return BuildStudyBundle(study_name, study_text, settings);
}

doc::MissionBundle BuildStudyBundleFromFile(const std::string& path, const std::string& run_id) {
  return BuildStudyBundle(path, ReadFile(path), run_id);
}

doc::MissionBundle BuildStudyBundleFromFile(const std::string& path, const RunSettings& settings) {
  return BuildStudyBundle(path, ReadFile(path), settings);
}

bool IsStudyBundle(const doc::MissionBundle& bundle) { return bundle.has_study(); }

LoadedStudy LoadStudy(const doc::MissionBundle& bundle) {
  if (!bundle.has_study()) throw std::runtime_error("the bundle carries no study");
  const auto& kind = KindNamed(bundle.study().kind());
  LoadedStudy study;
  study.kind = kind.kind;
  study.needs_emissions = kind.needs_emissions;
  CheckHash(bundle.study());
  // The study's aircraft (and a sweep's mission) reference resolves to the bundled text, never
  // to a local file.
  std::map<std::string, std::string> texts{{bundle.aircraft().name(), bundle.aircraft().text()}};
  if (kind.mission_of != nullptr) texts[bundle.mission_name()] = bundle.mission_text();
  config::ScopedDocumentOverlay overlay(std::move(texts));
  const std::string aircraft_path = kind.aircraft_of(bundle.study().name(), bundle.study().text());
  if (aircraft_path != bundle.aircraft().name()) {
    throw std::runtime_error("study " + bundle.study().name() + " names the aircraft " + aircraft_path +
                             " but the bundle carries " + bundle.aircraft().name());
  }
  const auto models = detail::LoadAircraftAndEngine(bundle);
  study.aircraft = models.aircraft;
  study.aircraft_ref = models.aircraft_ref;
  study.engine = models.engine;
  study.engine_ref = models.engine_ref;
  study.documents = models.documents;
  if (kind.load_bundle != nullptr) {
    kind.load_bundle(bundle, models, study);
  } else {
    kind.load(bundle.study().name(), bundle.study().text(), models, study);
  }
  return study;
}

StudyResult RunStudy(const LoadedStudy& study, const mission::MissionPorts& ports,
                     const StudyProgressFn& progress, const std::atomic<bool>* cancel,
                     StudyCheckpoint* checkpoint) {
  const auto& kind = KindNamed(study.kind);
  if (ports.trim == nullptr || ports.engine == nullptr || (kind.needs_emissions && ports.emissions == nullptr)) {
    throw std::logic_error("RunStudy: a port the study needs is missing");
  }
  StudyResult result;
  result.kind = study.kind;
  result.name = study.name;
  const auto started = std::chrono::steady_clock::now();
  CancellableTrimPort trim(*ports.trim, cancel);
  CancellableEnginePort engine(*ports.engine, cancel);
  kind.run(study, {&trim, &engine, ports.emissions}, progress, cancel, checkpoint, result);
  // A study whose model outcomes are kept as results (payload-range points) still stops here.
  if (cancel != nullptr && cancel->load()) throw std::runtime_error("cancelled");
  auto& p = result.provenance;
  p.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  p.strings["hector_version"] = std::string(Version());
  p.strings["interface_hash"] = std::string(InterfaceHash());
  p.strings["study"] = study.name;
  p.strings["study_kind"] = study.kind;
  p.models["aircraft"] = study.aircraft_ref.name() + " sha256:" + study.aircraft_ref.sha256();
  p.models["engine"] = study.engine_ref.name() + " sha256:" + study.engine_ref.sha256();
  for (const auto& [label, ref] : study.combustor_refs) {
    p.models["combustor." + label] = ref.name() + " sha256:" + ref.sha256();
  }
  p.trim_counters = ports.trim->counters();
  p.engine_counters = ports.engine->counters();
  if (ports.emissions != nullptr) p.emissions_counters = ports.emissions->counters();
  return result;
}

std::string DescribeStudyProgress(const LoadedStudy& study, int done, int total,
                                  std::uint64_t points, double elapsed_s) {
  char eta[48] = "";
  if (done > 0 && done < total) {
    std::snprintf(eta, sizeof eta, " ETA %.0f s", elapsed_s / done * (total - done));
  }
  char text[256];
  std::snprintf(text, sizeof text, "%s %s tasks %d/%d points %llu elapsed %.1f s%s", study.kind.c_str(),
                study.name.c_str(), done, total, static_cast<unsigned long long>(points), elapsed_s, eta);
  return text;
}

}  // namespace hector::job
