#include "hector/results/result_json.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

#include "hector/mission/report.hpp"
#include "mission_job.hpp"
#include "sweep_writer.hpp"

namespace hector::results {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

template <typename T>
void Optional(Json& j, const char* key, const std::optional<T>& v) {
  if (v) j[key] = *v;
}

void Reason(Json& j, const char* key, const std::string& v) {
  if (!v.empty()) j[key] = v;
}

Json CurveJson(const mission::PerformanceCurve& c) {
  Json j;
  j["gross_kg"] = c.request.gross_mass_kg;
  j["altitude_m"] = c.request.altitude_m;
  j["isa_dev_K"] = c.request.isa_dev_K;
  j["points"] = Json::array();
  for (const auto& p : c.points) {
    Json q = {{"airspeed_kt", p.airspeed_kt},
              {"total_power_kW", p.total_power_kW},
              {"engine_power_hp", p.engine_power_hp},
              {"fuel_flow_kg_per_h", p.fuel_flow_kg_per_h},
              {"specific_range_km_per_kg", p.specific_range_km_per_kg},
              {"feasible", p.feasible},
              {"flags", p.flags}};
    Reason(q, "reason", p.reason);
    j["points"].push_back(q);
  }
  if (c.vbe) {
    j["vbe_kt"] = c.vbe->airspeed_kt;
    j["min_fuel_flow_kg_per_h"] = c.vbe->value;
    if (c.vbe->at_grid_edge) j["vbe_at_grid_edge"] = true;
  }
  if (c.vbr) {
    j["vbr_kt"] = c.vbr->airspeed_kt;
    j["max_specific_range_km_per_kg"] = c.vbr->value;
    if (c.vbr->at_grid_edge) j["vbr_at_grid_edge"] = true;
  }
  Optional(j, "max_speed_kt", c.max_speed_kt);
  Reason(j, "max_speed_limited_by", c.max_speed_limited_by);
  Reason(j, "max_speed_reason", c.max_speed_reason);
  Optional(j, "hover_fuel_flow_kg_per_h", c.hover_fuel_flow_kg_per_h);
  Reason(j, "hover_reason", c.hover_reason);
  Optional(j, "max_rate_of_climb_m_per_s", c.max_rate_of_climb_m_per_s);
  Reason(j, "rate_of_climb_reason", c.rate_of_climb_reason);
  if (c.mcp_at_vbe && c.mcp_at_vbe->ok) {
    j["mcp_at_vbe_kW"] = c.mcp_at_vbe->total_W / 1e3;
    j["mcp_at_vbe_limited_by"] = c.mcp_at_vbe->limited_by;
  }
  return j;
}

Json CeilingJson(const mission::HoverCeiling& c) {
  Json j;
  j["gross_kg"] = c.request.gross_mass_kg;
  j["isa_dev_K"] = c.request.isa_dev_K;
  Optional(j, "hover_ceiling_oge_m", c.oge.altitude_m);
  Optional(j, "hover_ceiling_ige_m", c.ige.altitude_m);
  j["limited_by"] = c.limited_by;
  j["ige_skid_height_m"] = c.request.ige_skid_height_m;
  Reason(j, "ige_limited_by", c.ige.limited_by);
  Reason(j, "oge_reason", c.oge.reason);
  Reason(j, "ige_reason", c.ige.reason);
  // Sensitivity to the hover power required scaled by 0.95 and 1.05.
  Optional(j, "hover_ceiling_oge_power_minus5_m", c.oge_power_minus5.altitude_m);
  Optional(j, "hover_ceiling_oge_power_plus5_m", c.oge_power_plus5.altitude_m);
  Optional(j, "hover_ceiling_ige_power_minus5_m", c.ige_power_minus5.altitude_m);
  Optional(j, "hover_ceiling_ige_power_plus5_m", c.ige_power_plus5.altitude_m);
  Reason(j, "oge_power_minus5_reason", c.oge_power_minus5.reason);
  Reason(j, "oge_power_plus5_reason", c.oge_power_plus5.reason);
  Reason(j, "ige_power_minus5_reason", c.ige_power_minus5.reason);
  Reason(j, "ige_power_plus5_reason", c.ige_power_plus5.reason);
  return j;
}

}  // namespace

std::string PerformanceResultJson(const job::LoadedStudy& loaded, const job::StudyResult& result) {
  if (!result.performance) {
    throw std::invalid_argument("the result of study " + result.name + " is a " + result.kind +
                                ", not a performance study");
  }
  const auto& study = *result.performance;
  Json out;
  out["curves"] = Json::array();
  for (const auto& c : study.curves) out["curves"].push_back(CurveJson(c));
  out["ceilings"] = Json::array();
  for (const auto& c : study.ceilings) out["ceilings"].push_back(CeilingJson(c));
  const auto& prov = result.provenance;
  Json p;
  p["hector_version"] =
      prov.strings.count("hector_version") ? prov.strings.at("hector_version") : "";
  p["aircraft"] = loaded.aircraft_ref.name();
  p["engine"] = loaded.engine_ref.name();
  p["services"] = prov.strings.count("services") ? prov.strings.at("services") : "";
  p["study"] = result.name;
  p["study_kind"] = result.kind;
  p["models"] = prov.models;
  for (const auto& [k, v] : prov.strings) {
    if (!p.contains(k)) p[k] = v;
  }
  for (const auto& [k, v] : prov.numbers) p[k] = v;
  const auto counters = job::StudyCountersJson(prov);  // kept alive: items() refers into it
  for (const auto& [k, v] : counters.items()) p[k] = v;
  out["provenance"] = p;
  return out.dump(2);
}

std::string PayloadRangeResultJson(const job::LoadedStudy& loaded, const job::StudyResult& result,
                                   const std::vector<std::string>& mission_files,
                                   const std::string& json_dir) {
  if (!result.payload_range) {
    throw std::invalid_argument("the result of study " + result.name + " is a " + result.kind +
                                ", not a payload-range diagram");
  }
  const auto& study = *result.payload_range;
  const auto& rq = loaded.payload_range;
  const std::string aircraft_path = loaded.aircraft_ref.name();
  Json out;
  out["mass_model"] = study.mass_model;
  out["operating_mass_kg"] = study.operating_mass_kg;
  out["max_takeoff_mass_kg"] = study.max_takeoff_mass_kg;
  out["usable_fuel_kg"] = study.usable_fuel_kg;
  out["reserve_kg"] = study.reserve_kg;
  out["cruise_altitude_m"] = rq.cruise_altitude_agl_m;
  out["points"] = Json::array();
  // fs::absolute("") throws: the directory of a bare file name is the current one.
  const fs::path dir = json_dir.empty() ? fs::path(".") : fs::path(json_dir);
  for (std::size_t i = 0; i < study.points.size(); ++i) {
    const auto& p = study.points[i];
    Json q = {{"payload_kg", p.payload_kg},
              {"fuel_kg", p.fuel_kg},
              {"takeoff_mass_kg", p.takeoff_mass_kg},
              {"range_km", p.range_km},
              {"cruise_speed_kt", p.cruise_speed_kt},
              {"climb_speed_kt", p.climb_speed_kt},
              {"fuel_burn_kg", p.fuel_burn_kg},
              {"time_s", p.time_s},
              {"limited_by", p.limited_by},
              {"converged", p.converged},
              {"corner", p.corner},
              {"reason", p.reason},
              {"reserve_kg", p.reserve_kg},
              {"secant_iterations", p.secant_iterations},
              {"residual", p.residual},
              {"mean_aum_kg", p.mean_aum_kg},
              {"segments", p.segments},
              {"trim_points", p.trim_points},
              {"engine_points", p.engine_points},
              {"wall_time_s", p.wall_time_s}};
    if (i < mission_files.size() && !mission_files[i].empty()) {
      std::error_code ec;
      const auto rel = fs::relative(fs::absolute(mission_files[i]), fs::absolute(dir), ec);
      q["mission_file"] = rel.empty() ? mission_files[i] : rel.string();
    }
    out["points"].push_back(q);
  }
  out["max_payload_kg"] = study.max_payload_kg;
  out["max_range_km"] = study.max_range_km;
  if (study.fuel_capacity_corner_payload_kg) {
    out["fuel_capacity_corner_payload_kg"] = *study.fuel_capacity_corner_payload_kg;
  } else {
    out["fuel_capacity_corner_payload_kg"] = nullptr;
  }
  out["converged"] = study.converged;
  out["message"] = study.message;
  const auto& prov = result.provenance;
  Json pj;
  pj["hector_version"] =
      prov.strings.count("hector_version") ? prov.strings.at("hector_version") : "";
  pj["aircraft"] = aircraft_path;
  pj["engine"] = loaded.engine_ref.name();
  pj["services"] = prov.strings.count("services") ? prov.strings.at("services") : "";
  pj["study"] = result.name;
  pj["study_kind"] = result.kind;
  pj["models"] = prov.models;
  for (const auto& [k, v] : prov.strings) {
    if (!pj.contains(k)) pj[k] = v;
  }
  for (const auto& [k, v] : prov.numbers) pj[k] = v;
  pj["time_step_s"] = rq.time_step_s;
  pj["cruise_time_step_s"] = rq.cruise_time_step_s;
  pj["tolerance"] = rq.tolerance;
  pj["concurrency"] = rq.concurrency;
  pj["missions"] = study.missions;
  pj["trim_points"] = study.trim_points;
  pj["engine_points"] = study.engine_points;
  pj["wall_time_s"] = study.wall_time_s;
  pj["trim_requests"] = prov.trim_counters.requests;
  pj["engine_requests"] = prov.engine_counters.requests;
  pj["max_trim_requests_in_flight"] = prov.trim_counters.max_in_flight;
  pj["service_records"] = Json::array();
  for (const auto& sr : prov.services) {
    pj["service_records"].push_back({{"service", sr.service},
                                     {"instance_id", sr.instance_id},
                                     {"requests", sr.requests},
                                     {"points", sr.points}});
  }
  out["provenance"] = pj;
  return out.dump(2);
}

std::string JobResultJson(const doc::MissionBundle& bundle, const std::string& result_bytes) {
  if (!job::IsStudyBundle(bundle)) return mission::WriteJson(job::ParseResult(result_bytes));
  const auto loaded = job::LoadStudy(bundle);
  const auto result = job::ParseStudyResult(result_bytes);
  if (loaded.kind == job::kPerformanceStudyKind) return PerformanceResultJson(loaded, result);
  if (loaded.kind == job::kPayloadRangeStudyKind) return PayloadRangeResultJson(loaded, result);
  if (loaded.kind == job::kSweepStudyKind) return job::WriteSweepJson(result);
  throw std::runtime_error("no JSON writer for study kind " + loaded.kind + " (study " +
                           loaded.name + ")");
}

Json JobStatusJson(const client::JobStatus& s) {
  Json j;
  j["job"] = s.job;
  j["orchestrator"] = s.orchestrator;
  j["kind"] = s.kind;
  j["name"] = s.name;
  j["state"] = s.state;
  j["points_done"] = s.points_done;
  j["points_total"] = s.points_total;
  j["submitted_at"] = client::IsoUtc(s.submitted_at_ms);
  j["finished_at"] = s.finished_at_ms ? Json(client::IsoUtc(*s.finished_at_ms)) : Json(nullptr);
  j["message"] = s.message;
  j["priority"] = s.priority;
  j["failure"] = s.failure.empty() ? Json(nullptr) : Json(s.failure);
  j["has_result"] = s.has_result;
  j["started_at"] = s.started_at_ms ? Json(client::IsoUtc(*s.started_at_ms)) : Json(nullptr);
  return j;
}

Json JobEventJson(const client::JobEvent& e) {
  Json j = JobStatusJson(e.status);
  j["event"] = e.point ? "point" : "state";
  j["stage"] = e.stage;
  j["iteration"] = e.iteration;
  if (e.point) {
    j["point"] = {{"index", e.point_index},
                  {"label", e.point_label},
                  {"status", e.point_status},
                  {"fuel_burn_kg", e.point_fuel_burn_kg}};
  }
  return j;
}

}  // namespace hector::results
