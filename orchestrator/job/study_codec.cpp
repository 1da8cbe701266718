// StudyResult <-> hector.doc.StudyResultMsg (idl/hector/proto/result.proto), field by field: every
// field of PerformanceStudy and the structs it holds (performance.hpp), and of PayloadRange and its
// points (payload_range.hpp; a point's mission as its mission document text), and of SweepResult
// and its points (study_job.hpp). Keep in step with the
// structs: the round-trip test (tests/run/study_codec_test.cpp) fills every field with a distinct
// value and compares the bits.
#include "hector/proto/result.pb.h"
#include "result_codec_detail.hpp"
#include "study_job.hpp"

namespace hector::job {

namespace {

template <typename Repeated>
std::vector<double> Vec(const Repeated& r) {
  return {r.begin(), r.end()};
}

template <typename Repeated>
void Set(Repeated* out, const std::vector<double>& v) {
  out->Clear();
  for (double x : v) out->Add(x);
}

// ---- to the message
void ToMsg(const mission::PerformanceStudyRequest& v, doc::PerformanceStudyRequestMsg* m) {
  Set(m->mutable_gross_masses_kg(), v.gross_masses_kg);
  Set(m->mutable_altitudes_m(), v.altitudes_m);
  m->set_isa_dev_k(v.isa_dev_K);
  Set(m->mutable_speeds_kt(), v.speeds_kt);
  Set(m->mutable_ceiling_isa_devs_k(), v.ceiling_isa_devs_K);
  m->set_ige_skid_height_m(v.ige_skid_height_m);
  m->set_engine_count(v.engine_count);
  m->set_transmission_takeoff_per_engine_w(v.transmission_takeoff_per_engine_W);
  m->set_transmission_mcp_per_engine_w(v.transmission_mcp_per_engine_W);
  m->set_concurrency(v.concurrency);
}

void ToMsg(const mission::PerformanceCurveRequest& v, doc::PerformanceCurveRequestMsg* m) {
  m->set_gross_mass_kg(v.gross_mass_kg);
  m->set_altitude_m(v.altitude_m);
  m->set_isa_dev_k(v.isa_dev_K);
  Set(m->mutable_speeds_kt(), v.speeds_kt);
  m->set_search_tolerance_kt(v.search_tolerance_kt);
  m->set_max_search_evaluations(v.max_search_evaluations);
  m->set_power_limits(v.power_limits);
  m->set_transmission_mcp_per_engine_w(v.transmission_mcp_per_engine_W);
  m->set_max_speed_search_limit_kt(v.max_speed_search_limit_kt);
  m->set_climb_tolerance_m_per_s(v.climb_tolerance_m_per_s);
}

void ToMsg(const mission::PerformancePoint& v, doc::PerformancePointMsg* m) {
  m->set_airspeed_kt(v.airspeed_kt);
  m->set_total_power_kw(v.total_power_kW);
  m->set_engine_power_hp(v.engine_power_hp);
  m->set_fuel_flow_kg_per_h(v.fuel_flow_kg_per_h);
  m->set_specific_range_km_per_kg(v.specific_range_km_per_kg);
  m->set_feasible(v.feasible);
  m->set_flags(v.flags);
  m->set_reason(v.reason);
}

void ToMsg(const mission::SpeedOptimum& v, doc::SpeedOptimumMsg* m) {
  m->set_airspeed_kt(v.airspeed_kt);
  m->set_value(v.value);
  m->set_evaluations(v.evaluations);
  m->set_at_grid_edge(v.at_grid_edge);
}

void ToMsg(const mission::PowerAvailable& v, doc::PowerAvailableMsg* m) {
  m->set_ok(v.ok);
  m->set_message(v.message);
  m->set_total_w(v.total_W);
  m->set_limited_by(v.limited_by);
}

void ToMsg(const mission::PerformanceCurve& v, doc::PerformanceCurveMsg* m) {
  ToMsg(v.request, m->mutable_request());
  for (const auto& p : v.points) ToMsg(p, m->add_points());
  if (v.vbe) ToMsg(*v.vbe, m->mutable_vbe());
  if (v.vbr) ToMsg(*v.vbr, m->mutable_vbr());
  if (v.hover_fuel_flow_kg_per_h) m->set_hover_fuel_flow_kg_per_h(*v.hover_fuel_flow_kg_per_h);
  m->set_hover_reason(v.hover_reason);
  if (v.max_speed_kt) m->set_max_speed_kt(*v.max_speed_kt);
  m->set_max_speed_limited_by(v.max_speed_limited_by);
  m->set_max_speed_reason(v.max_speed_reason);
  if (v.max_rate_of_climb_m_per_s) m->set_max_rate_of_climb_m_per_s(*v.max_rate_of_climb_m_per_s);
  m->set_rate_of_climb_reason(v.rate_of_climb_reason);
  if (v.mcp_at_vbe) ToMsg(*v.mcp_at_vbe, m->mutable_mcp_at_vbe());
}

void ToMsg(const mission::HoverCeilingRequest& v, doc::HoverCeilingRequestMsg* m) {
  m->set_gross_mass_kg(v.gross_mass_kg);
  m->set_isa_dev_k(v.isa_dev_K);
  m->set_ige_skid_height_m(v.ige_skid_height_m);
  m->set_max_altitude_m(v.max_altitude_m);
  m->set_tolerance_m(v.tolerance_m);
  m->set_max_evaluations(v.max_evaluations);
}

void ToMsg(const mission::CeilingValue& v, doc::CeilingValueMsg* m) {
  if (v.altitude_m) m->set_altitude_m(*v.altitude_m);
  m->set_limited_by(v.limited_by);
  m->set_reason(v.reason);
  m->set_evaluations(v.evaluations);
}

void ToMsg(const mission::HoverCeiling& v, doc::HoverCeilingMsg* m) {
  ToMsg(v.request, m->mutable_request());
  ToMsg(v.oge, m->mutable_oge());
  ToMsg(v.ige, m->mutable_ige());
  ToMsg(v.oge_power_minus5, m->mutable_oge_power_minus5());
  ToMsg(v.oge_power_plus5, m->mutable_oge_power_plus5());
  ToMsg(v.ige_power_minus5, m->mutable_ige_power_minus5());
  ToMsg(v.ige_power_plus5, m->mutable_ige_power_plus5());
  m->set_limited_by(v.limited_by);
}

void ToMsg(const mission::PerformanceStudy& v, doc::PerformanceStudyMsg* m) {
  ToMsg(v.request, m->mutable_request());
  for (const auto& c : v.curves) ToMsg(c, m->add_curves());
  for (const auto& c : v.ceilings) ToMsg(c, m->add_ceilings());
}

void ToMsg(const mission::PayloadRangePoint& v, const std::string& document,
           doc::PayloadRangePointMsg* m) {
  m->set_payload_kg(v.payload_kg);
  m->set_fuel_kg(v.fuel_kg);
  m->set_takeoff_mass_kg(v.takeoff_mass_kg);
  m->set_range_km(v.range_km);
  m->set_cruise_speed_kt(v.cruise_speed_kt);
  m->set_climb_speed_kt(v.climb_speed_kt);
  m->set_fuel_burn_kg(v.fuel_burn_kg);
  m->set_reserve_kg(v.reserve_kg);
  m->set_time_s(v.time_s);
  m->set_limited_by(v.limited_by);
  m->set_corner(v.corner);
  m->set_converged(v.converged);
  m->set_reason(v.reason);
  m->set_secant_iterations(v.secant_iterations);
  m->set_residual(v.residual);
  m->set_mean_aum_kg(v.mean_aum_kg);
  m->set_segments(v.segments);
  m->set_trim_points(v.trim_points);
  m->set_engine_points(v.engine_points);
  m->set_wall_time_s(v.wall_time_s);
  m->set_mission_name(v.mission.name);
  m->set_mission_document(document);
}

void ToMsg(const mission::PayloadRange& v, const std::vector<std::string>& documents,
           doc::PayloadRangeMsg* m) {
  if (documents.size() != v.points.size()) {
    throw std::logic_error("payload-range result: " + std::to_string(documents.size()) +
                           " mission documents for " + std::to_string(v.points.size()) + " points");
  }
  m->set_mass_model(v.mass_model);
  m->set_operating_mass_kg(v.operating_mass_kg);
  m->set_max_takeoff_mass_kg(v.max_takeoff_mass_kg);
  m->set_usable_fuel_kg(v.usable_fuel_kg);
  m->set_reserve_kg(v.reserve_kg);
  for (std::size_t i = 0; i < v.points.size(); ++i) ToMsg(v.points[i], documents[i], m->add_points());
  m->set_max_payload_kg(v.max_payload_kg);
  m->set_max_range_km(v.max_range_km);
  if (v.fuel_capacity_corner_payload_kg) {
    m->set_fuel_capacity_corner_payload_kg(*v.fuel_capacity_corner_payload_kg);
  }
  m->set_converged(v.converged);
  m->set_message(v.message);
  m->set_wall_time_s(v.wall_time_s);
  m->set_missions(v.missions);
  m->set_trim_points(v.trim_points);
  m->set_engine_points(v.engine_points);
}

void ToMsg(const SweepResult& v, doc::SweepMsg* m) {
  m->set_mission(v.mission);
  for (const auto& a : v.axes) m->add_axes(a);
  for (const auto& p : v.points) {
    auto* q = m->add_points();
    q->set_index(p.index);
    Set(q->mutable_values(), p.values);
    q->set_status(p.status);
    q->set_reason(p.reason);
    q->set_iterations(p.iterations);
    q->set_fuel_burn_kg(p.fuel_burn_kg);
    q->set_takeoff_fuel_kg(p.takeoff_fuel_kg);
    q->set_reserve_kg(p.reserve_kg);
    q->set_takeoff_mass_kg(p.takeoff_mass_kg);
    q->set_time_s(p.time_s);
    q->set_range_km(p.range_km);
    q->set_co2_kg(p.co2_kg);
    q->set_h2o_kg(p.h2o_kg);
    for (const auto& [k, x] : p.nox_kg) (*q->mutable_nox_kg())[k] = x;
    q->set_p_mean_hp(p.p_mean_hp);
    q->set_wf_mean_kg_per_s(p.wf_mean_kg_per_s);
  }
}

// ---- from the message
void FromMsg(const doc::PerformanceStudyRequestMsg& m, mission::PerformanceStudyRequest* v) {
  v->gross_masses_kg = Vec(m.gross_masses_kg());
  v->altitudes_m = Vec(m.altitudes_m());
  v->isa_dev_K = m.isa_dev_k();
  v->speeds_kt = Vec(m.speeds_kt());
  v->ceiling_isa_devs_K = Vec(m.ceiling_isa_devs_k());
  v->ige_skid_height_m = m.ige_skid_height_m();
  v->engine_count = m.engine_count();
  v->transmission_takeoff_per_engine_W = m.transmission_takeoff_per_engine_w();
  v->transmission_mcp_per_engine_W = m.transmission_mcp_per_engine_w();
  v->concurrency = m.concurrency();
}

void FromMsg(const doc::PerformanceCurveRequestMsg& m, mission::PerformanceCurveRequest* v) {
  v->gross_mass_kg = m.gross_mass_kg();
  v->altitude_m = m.altitude_m();
  v->isa_dev_K = m.isa_dev_k();
  v->speeds_kt = Vec(m.speeds_kt());
  v->search_tolerance_kt = m.search_tolerance_kt();
  v->max_search_evaluations = m.max_search_evaluations();
  v->power_limits = m.power_limits();
  v->transmission_mcp_per_engine_W = m.transmission_mcp_per_engine_w();
  v->max_speed_search_limit_kt = m.max_speed_search_limit_kt();
  v->climb_tolerance_m_per_s = m.climb_tolerance_m_per_s();
}

void FromMsg(const doc::PerformancePointMsg& m, mission::PerformancePoint* v) {
  v->airspeed_kt = m.airspeed_kt();
  v->total_power_kW = m.total_power_kw();
  v->engine_power_hp = m.engine_power_hp();
  v->fuel_flow_kg_per_h = m.fuel_flow_kg_per_h();
  v->specific_range_km_per_kg = m.specific_range_km_per_kg();
  v->feasible = m.feasible();
  v->flags = m.flags();
  v->reason = m.reason();
}

mission::SpeedOptimum FromMsg(const doc::SpeedOptimumMsg& m) {
  mission::SpeedOptimum v;
  v.airspeed_kt = m.airspeed_kt();
  v.value = m.value();
  v.evaluations = m.evaluations();
  v.at_grid_edge = m.at_grid_edge();
  return v;
}

mission::PowerAvailable FromMsg(const doc::PowerAvailableMsg& m) {
  mission::PowerAvailable v;
  v.ok = m.ok();
  v.message = m.message();
  v.total_W = m.total_w();
  v.limited_by = m.limited_by();
  return v;
}

void FromMsg(const doc::PerformanceCurveMsg& m, mission::PerformanceCurve* v) {
  FromMsg(m.request(), &v->request);
  for (const auto& p : m.points()) FromMsg(p, &v->points.emplace_back());
  if (m.has_vbe()) v->vbe = FromMsg(m.vbe());
  if (m.has_vbr()) v->vbr = FromMsg(m.vbr());
  if (m.has_hover_fuel_flow_kg_per_h()) v->hover_fuel_flow_kg_per_h = m.hover_fuel_flow_kg_per_h();
  v->hover_reason = m.hover_reason();
  if (m.has_max_speed_kt()) v->max_speed_kt = m.max_speed_kt();
  v->max_speed_limited_by = m.max_speed_limited_by();
  v->max_speed_reason = m.max_speed_reason();
  if (m.has_max_rate_of_climb_m_per_s()) v->max_rate_of_climb_m_per_s = m.max_rate_of_climb_m_per_s();
  v->rate_of_climb_reason = m.rate_of_climb_reason();
  if (m.has_mcp_at_vbe()) v->mcp_at_vbe = FromMsg(m.mcp_at_vbe());
}

void FromMsg(const doc::HoverCeilingRequestMsg& m, mission::HoverCeilingRequest* v) {
  v->gross_mass_kg = m.gross_mass_kg();
  v->isa_dev_K = m.isa_dev_k();
  v->ige_skid_height_m = m.ige_skid_height_m();
  v->max_altitude_m = m.max_altitude_m();
  v->tolerance_m = m.tolerance_m();
  v->max_evaluations = m.max_evaluations();
}

void FromMsg(const doc::CeilingValueMsg& m, mission::CeilingValue* v) {
  if (m.has_altitude_m()) v->altitude_m = m.altitude_m();
  v->limited_by = m.limited_by();
  v->reason = m.reason();
  v->evaluations = m.evaluations();
}

void FromMsg(const doc::HoverCeilingMsg& m, mission::HoverCeiling* v) {
  FromMsg(m.request(), &v->request);
  FromMsg(m.oge(), &v->oge);
  FromMsg(m.ige(), &v->ige);
  FromMsg(m.oge_power_minus5(), &v->oge_power_minus5);
  FromMsg(m.oge_power_plus5(), &v->oge_power_plus5);
  FromMsg(m.ige_power_minus5(), &v->ige_power_minus5);
  FromMsg(m.ige_power_plus5(), &v->ige_power_plus5);
  v->limited_by = m.limited_by();
}

void FromMsg(const doc::PerformanceStudyMsg& m, mission::PerformanceStudy* v) {
  FromMsg(m.request(), &v->request);
  for (const auto& c : m.curves()) FromMsg(c, &v->curves.emplace_back());
  for (const auto& c : m.ceilings()) FromMsg(c, &v->ceilings.emplace_back());
}

void FromMsg(const doc::PayloadRangePointMsg& m, mission::PayloadRangePoint* v) {
  v->payload_kg = m.payload_kg();
  v->fuel_kg = m.fuel_kg();
  v->takeoff_mass_kg = m.takeoff_mass_kg();
  v->range_km = m.range_km();
  v->cruise_speed_kt = m.cruise_speed_kt();
  v->climb_speed_kt = m.climb_speed_kt();
  v->fuel_burn_kg = m.fuel_burn_kg();
  v->reserve_kg = m.reserve_kg();
  v->time_s = m.time_s();
  v->limited_by = m.limited_by();
  v->corner = m.corner();
  v->converged = m.converged();
  v->reason = m.reason();
  v->secant_iterations = m.secant_iterations();
  v->residual = m.residual();
  v->mean_aum_kg = m.mean_aum_kg();
  v->segments = m.segments();
  v->trim_points = m.trim_points();
  v->engine_points = m.engine_points();
  v->wall_time_s = m.wall_time_s();
  v->mission.name = m.mission_name();  // the mission itself travels as its document
}

void FromMsg(const doc::PayloadRangeMsg& m, mission::PayloadRange* v,
             std::vector<std::string>* documents) {
  v->mass_model = m.mass_model();
  v->operating_mass_kg = m.operating_mass_kg();
  v->max_takeoff_mass_kg = m.max_takeoff_mass_kg();
  v->usable_fuel_kg = m.usable_fuel_kg();
  v->reserve_kg = m.reserve_kg();
  for (const auto& p : m.points()) {
    FromMsg(p, &v->points.emplace_back());
    documents->push_back(p.mission_document());
  }
  v->max_payload_kg = m.max_payload_kg();
  v->max_range_km = m.max_range_km();
  if (m.has_fuel_capacity_corner_payload_kg()) {
    v->fuel_capacity_corner_payload_kg = m.fuel_capacity_corner_payload_kg();
  }
  v->converged = m.converged();
  v->message = m.message();
  v->wall_time_s = m.wall_time_s();
  v->missions = m.missions();
  v->trim_points = m.trim_points();
  v->engine_points = m.engine_points();
}

void FromMsg(const doc::SweepMsg& m, SweepResult* v) {
  v->mission = m.mission();
  v->axes.assign(m.axes().begin(), m.axes().end());
  for (const auto& q : m.points()) {
    auto& p = v->points.emplace_back();
    p.index = q.index();
    p.values = Vec(q.values());
    p.status = q.status();
    p.reason = q.reason();
    p.iterations = q.iterations();
    p.fuel_burn_kg = q.fuel_burn_kg();
    p.takeoff_fuel_kg = q.takeoff_fuel_kg();
    p.reserve_kg = q.reserve_kg();
    p.takeoff_mass_kg = q.takeoff_mass_kg();
    p.time_s = q.time_s();
    p.range_km = q.range_km();
    p.co2_kg = q.co2_kg();
    p.h2o_kg = q.h2o_kg();
    p.nox_kg = {q.nox_kg().begin(), q.nox_kg().end()};
    p.p_mean_hp = q.p_mean_hp();
    p.wf_mean_kg_per_s = q.wf_mean_kg_per_s();
  }
}

}  // namespace

std::string SerializeStudyResult(const StudyResult& result) {
  doc::StudyResultMsg m;
  m.set_kind(result.kind);
  m.set_name(result.name);
  detail::ProvenanceToMsg(result.provenance, m.mutable_provenance());
  if (result.performance) ToMsg(*result.performance, m.mutable_performance());
  if (result.payload_range) {
    ToMsg(*result.payload_range, result.mission_documents, m.mutable_payload_range());
  }
  if (result.sweep) ToMsg(*result.sweep, m.mutable_sweep());
  return detail::SerializeDeterministic(m, "study result");
}

StudyResult ParseStudyResult(const std::string& bytes) {
  doc::StudyResultMsg m;
  if (!m.ParseFromString(bytes) || m.kind().empty()) {
    throw std::runtime_error("the study result (" + std::to_string(bytes.size()) +
                             " bytes) is not a valid hector.doc.StudyResultMsg");
  }
  StudyResult r;
  r.kind = m.kind();
  r.name = m.name();
  detail::ProvenanceFromMsg(m.provenance(), &r.provenance);
  switch (m.study_case()) {
    case doc::StudyResultMsg::kPerformance:
      FromMsg(m.performance(), &r.performance.emplace());
      break;
    case doc::StudyResultMsg::kPayloadRange:
      FromMsg(m.payload_range(), &r.payload_range.emplace(), &r.mission_documents);
      break;
    case doc::StudyResultMsg::kSweep:
      FromMsg(m.sweep(), &r.sweep.emplace());
      break;
    case doc::StudyResultMsg::STUDY_NOT_SET:
      throw std::runtime_error("the study result of kind '" + r.kind + "' carries no study");
  }
  return r;
}

}  // namespace hector::job
