#include "hector/mission/study_loader.hpp"

#include <cmath>
#include <filesystem>

#include "hector/config/document.hpp"
#include "hector/config/sweep.hpp"
#include "hector/proto/study.pb.h"

namespace hector::mission {

namespace {

LoadedPerformanceStudy Convert(const std::string& path, config::LoadedDocument doc) {
  LoadedPerformanceStudy out;
  const bool ok = doc.ok();
  out.diagnostics = std::move(doc.diagnostics);
  const std::string want = doc::PerformanceStudy::descriptor()->full_name();
  if (doc.message != nullptr && doc.type_name != want) {
    out.diagnostics.push_back({config::Diagnostic::Severity::kError, {path, 1, 1}, "proto-message",
                               "value " + doc.type_name + " violates: a " + want + " document"});
    return out;
  }
  if (!ok) return out;
  const auto& s = dynamic_cast<const doc::PerformanceStudy&>(*doc.message);
  PerformanceStudyDefinition d;
  d.name = s.header().name();
  d.aircraft_path =
      (std::filesystem::path(path).parent_path() / s.aircraft()).lexically_normal().string();
  d.gross_masses_kg.assign(s.gross_masses_kg().begin(), s.gross_masses_kg().end());
  d.altitudes_m.assign(s.altitudes_m().begin(), s.altitudes_m().end());
  if (d.altitudes_m.empty()) d.altitudes_m = {0.0};
  d.isa_dev_K = s.isa_dev_k();
  d.speed_min_kt = s.speeds().min_kt();
  d.speed_step_kt = s.speeds().step_kt();
  d.speed_max_kt = s.speeds().max_kt();
  d.speeds_kt = ExpandSpeedGrid(d.speed_min_kt, d.speed_step_kt, d.speed_max_kt);
  d.ceiling_isa_devs_K.assign(s.ceiling_isa_devs_k().begin(), s.ceiling_isa_devs_k().end());
  d.concurrency = s.concurrency() > 0 ? s.concurrency() : 8;
  out.study = std::move(d);
  return out;
}

LoadedPayloadRangeStudy ConvertPayloadRange(const std::string& path, config::LoadedDocument doc) {
  LoadedPayloadRangeStudy out;
  const bool ok = doc.ok();
  out.diagnostics = std::move(doc.diagnostics);
  const std::string want = doc::PayloadRangeStudy::descriptor()->full_name();
  if (doc.message != nullptr && doc.type_name != want) {
    out.diagnostics.push_back({config::Diagnostic::Severity::kError, {path, 1, 1}, "proto-message",
                               "value " + doc.type_name + " violates: a " + want + " document"});
    return out;
  }
  if (!ok) return out;
  const auto& s = dynamic_cast<const doc::PayloadRangeStudy&>(*doc.message);
  PayloadRangeStudyDefinition d;
  d.name = s.header().name();
  d.aircraft_path =
      (std::filesystem::path(path).parent_path() / s.aircraft()).lexically_normal().string();
  if (!s.mass_model().empty()) d.mass_model = s.mass_model();
  d.payloads_kg.assign(s.payloads_kg().begin(), s.payloads_kg().end());
  d.payload_step_kg = s.payload_step_kg();
  if (s.cruise_altitude_m() != 0.0) d.cruise_altitude_m = s.cruise_altitude_m();
  d.reserve_kg = s.reserve_kg();
  if (s.cruise_time_step_s() > 0.0) d.cruise_time_step_s = s.cruise_time_step_s();
  d.concurrency = s.concurrency() > 0 ? s.concurrency() : 8;
  out.study = std::move(d);
  return out;
}

LoadedSweepStudy ConvertSweep(const std::string& path, config::LoadedDocument doc) {
  LoadedSweepStudy out;
  const bool ok = doc.ok();
  out.diagnostics = std::move(doc.diagnostics);
  const std::string want = doc::SweepStudy::descriptor()->full_name();
  if (doc.message != nullptr && doc.type_name != want) {
    out.diagnostics.push_back({config::Diagnostic::Severity::kError, {path, 1, 1}, "proto-message",
                               "value " + doc.type_name + " violates: a " + want + " document"});
    return out;
  }
  if (!ok) return out;
  const auto& s = dynamic_cast<const doc::SweepStudy&>(*doc.message);
  SweepStudyDefinition d;
  d.name = s.header().name();
  d.mission_path =
      (std::filesystem::path(path).parent_path() / s.mission()).lexically_normal().string();
  d.point_count = 1;
  for (const auto& a : s.axes()) {
    SweepAxisDefinition axis;
    axis.name = a.name();
    if (a.has_grid()) {
      axis.values = config::ExpandSweepGrid(a.grid().min(), a.grid().step(), a.grid().max());
    } else {
      axis.values.assign(a.values().begin(), a.values().end());
    }
    d.point_count *= axis.values.size();
    d.axes.push_back(std::move(axis));
  }
  d.concurrency = s.concurrency() > 0 ? s.concurrency() : 8;
  out.study = std::move(d);
  return out;
}

}  // namespace

LoadedSweepStudy LoadSweepStudy(const std::string& path) { return ConvertSweep(path, config::LoadDocument(path)); }

LoadedSweepStudy ParseSweepStudy(const std::string& path, const std::string& text) {
  return ConvertSweep(path, config::ParseDocument(path, text));
}

std::vector<double> SweepPointValues(const SweepStudyDefinition& study, std::uint64_t index) {
  std::vector<double> values(study.axes.size());
  for (std::size_t k = study.axes.size(); k-- > 0;) {
    const auto& v = study.axes[k].values;
    values[k] = v[index % v.size()];
    index /= v.size();
  }
  return values;
}

LoadedPayloadRangeStudy LoadPayloadRangeStudy(const std::string& path) {
  return ConvertPayloadRange(path, config::LoadDocument(path));
}

LoadedPayloadRangeStudy ParsePayloadRangeStudy(const std::string& path, const std::string& text) {
  return ConvertPayloadRange(path, config::ParseDocument(path, text));
}

std::vector<double> ExpandSpeedGrid(double min_kt, double step_kt, double max_kt) {
  std::vector<double> out;
  if (!(min_kt > 0.0 && step_kt > 0.0 && max_kt >= min_kt)) return out;
  for (int i = 0;; ++i) {
    const double v = min_kt + i * step_kt;
    if (v > max_kt * (1.0 + 1e-9) || i > 1000) break;
    out.push_back(v);
  }
  return out;
}

LoadedPerformanceStudy LoadPerformanceStudy(const std::string& path) {
  return Convert(path, config::LoadDocument(path));
}

LoadedPerformanceStudy ParsePerformanceStudy(const std::string& path, const std::string& text) {
  return Convert(path, config::ParseDocument(path, text));
}

}  // namespace hector::mission
