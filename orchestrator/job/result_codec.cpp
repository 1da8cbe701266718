// MissionResult <-> hector.doc.MissionResultMsg (idl/hector/proto/result.proto), field by field.
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "hector/proto/result.pb.h"
#include "mission_job.hpp"
#include "result_codec_detail.hpp"

namespace hector::job {

namespace {

// Generated from mission_result.hpp field lists (one-off; keep in step with the struct — the
// round-trip test in tests/orchestrator compares the JSON of a result before and after).
void ToMsg(const mission::PortCounters& v, doc::PortCountersMsg* m) {
  m->set_requests(v.requests);
  m->set_points(v.points);
  m->set_max_in_flight(v.max_in_flight);
}

void ToMsg(const mission::SegmentRecord& v, doc::SegmentRecordMsg* m) {
  m->set_index(v.index);
  m->set_task_index(v.task_index);
  m->set_task_label(v.task_label);
  m->set_kind(v.kind);
  m->set_idle(v.idle);
  m->set_t_start_s(v.t_start_s);
  m->set_t_end_s(v.t_end_s);
  m->set_time_s(v.time_s);
  m->set_duration_s(v.duration_s);
  m->set_latitude_deg(v.latitude_deg);
  m->set_longitude_deg(v.longitude_deg);
  m->set_altitude_agl_m(v.altitude_agl_m);
  m->set_altitude_msl_m(v.altitude_msl_m);
  m->set_airspeed_m_per_s(v.airspeed_m_per_s);
  m->set_ground_speed_m_per_s(v.ground_speed_m_per_s);
  m->set_climb_rate_m_per_s(v.climb_rate_m_per_s);
  m->set_turn_rate_deg_per_s(v.turn_rate_deg_per_s);
  m->set_heading_deg(v.heading_deg);
  m->set_distance_m(v.distance_m);
  m->set_mach(v.mach);
  m->set_ambient_pressure_pa(v.ambient_pressure_Pa);
  m->set_ambient_temperature_k(v.ambient_temperature_K);
  m->set_payload_kg(v.payload_kg);
  m->set_aum_kg(v.aum_kg);
  m->set_trim_converged(v.trim_converged);
  m->set_trim_iterations(v.trim_iterations);
  m->set_trim_flags(v.trim_flags);
  m->set_theta0_rad(v.theta0_rad);
  m->set_theta1s_rad(v.theta1s_rad);
  m->set_theta1c_rad(v.theta1c_rad);
  m->set_theta0_tail_rad(v.theta0_tail_rad);
  m->set_pitch_rad(v.pitch_rad);
  m->set_roll_rad(v.roll_rad);
  m->set_total_power_w(v.total_power_W);
  m->set_main_rotor_power_w(v.main_rotor_power_W);
  m->set_tail_rotor_power_w(v.tail_rotor_power_W);
  m->set_engine_power_w(v.engine_power_W);
  m->set_power_available_w(v.power_available_W);
  m->set_power_margin_w(v.power_margin_W);
  m->set_power_margin_total_w(v.power_margin_total_W);
  m->set_engine_converged(v.engine_converged);
  m->set_engine_iterations(v.engine_iterations);
  m->set_engine_flags(v.engine_flags);
  m->set_fuel_flow_kg_per_s(v.fuel_flow_kg_per_s);
  m->set_total_fuel_flow_kg_per_s(v.total_fuel_flow_kg_per_s);
  m->set_sfc_kg_per_j(v.sfc_kg_per_J);
  m->set_tet_k(v.tet_K);
  m->set_tot_k(v.tot_K);
  m->set_opr(v.opr);
  m->set_p3_pa(v.p3_Pa);
  m->set_t3_k(v.t3_K);
  m->set_w3_kg_per_s(v.w3_kg_per_s);
  m->set_n1_pct(v.n1_pct);
  for (const auto& [k, x] : v.ei_nox_g_per_kg) (*m->mutable_ei_nox_g_per_kg())[k] = x;
  for (const auto& [k, x] : v.nox_rate_kg_per_s) (*m->mutable_nox_rate_kg_per_s())[k] = x;
  for (const auto& [k, x] : v.exit_T_K) (*m->mutable_exit_t_k())[k] = x;
  m->set_ei_co2_g_per_kg(v.ei_co2_g_per_kg);
  m->set_ei_h2o_g_per_kg(v.ei_h2o_g_per_kg);
  m->set_co2_rate_kg_per_s(v.co2_rate_kg_per_s);
  m->set_h2o_rate_kg_per_s(v.h2o_rate_kg_per_s);
  m->set_cumulative_fuel_kg(v.cumulative_fuel_kg);
  m->set_cumulative_co2_kg(v.cumulative_co2_kg);
  m->set_cumulative_h2o_kg(v.cumulative_h2o_kg);
  for (const auto& [k, x] : v.cumulative_nox_kg) (*m->mutable_cumulative_nox_kg())[k] = x;
}

void ToMsg(const mission::Infeasibility& v, doc::InfeasibilityMsg* m) {
  m->set_segment(v.segment);
  m->set_iteration(v.iteration);
  m->set_task_label(v.task_label);
  m->set_what(v.what);
  m->set_reason(v.reason);
  m->set_margin(v.margin);
  m->set_margin_unit(v.margin_unit);
}

void ToMsg(const mission::FuelIteration& v, doc::FuelIterationMsg* m) {
  m->set_iteration(v.iteration);
  m->set_takeoff_fuel_kg(v.takeoff_fuel_kg);
  m->set_fuel_burn_kg(v.fuel_burn_kg);
  m->set_reserve_kg(v.reserve_kg);
  m->set_residual(v.residual);
  m->set_trim_points(v.trim_points);
  m->set_engine_points(v.engine_points);
}

void ToMsg(const mission::ServiceRecord& v, doc::ServiceRecordMsg* m) {
  m->set_service(v.service);
  m->set_instance_id(v.instance_id);
  m->set_requests(v.requests);
  m->set_points(v.points);
}

void ToMsg(const mission::Provenance& v, doc::ProvenanceMsg* m) {
  for (const auto& [k, x] : v.models) (*m->mutable_models())[k] = x;
  for (const auto& [k, x] : v.strings) (*m->mutable_strings())[k] = x;
  for (const auto& [k, x] : v.numbers) (*m->mutable_numbers())[k] = x;
  m->set_schedule(v.schedule);
  m->set_tolerance(v.tolerance);
  m->set_wall_time_s(v.wall_time_s);
  for (const auto& [k, x] : v.stage_wall_time_s) (*m->mutable_stage_wall_time_s())[k] = x;
  ToMsg(v.trim_counters, m->mutable_trim_counters());
  ToMsg(v.engine_counters, m->mutable_engine_counters());
  ToMsg(v.emissions_counters, m->mutable_emissions_counters());
  for (const auto& x : v.services) ToMsg(x, m->add_services());
}

void ToMsg(const mission::FocaComparison& v, doc::FocaComparisonMsg* m) {
  m->set_fuel_burn_kg(v.fuel_burn_kg);
  for (const auto& [k, x] : v.nox_kg) (*m->mutable_nox_kg())[k] = x;
  m->set_foca_fuel_burn_kg(v.foca_fuel_burn_kg);
  m->set_foca_fuel_flow_kg_per_s(v.foca_fuel_flow_kg_per_s);
  m->set_re_fuel_burn_pct(v.re_fuel_burn_pct);
  m->set_re_foca_fuel_burn_pct(v.re_foca_fuel_burn_pct);
  for (const auto& [k, x] : v.re_nox_pct) (*m->mutable_re_nox_pct())[k] = x;
}

void ToMsg(const mission::MissionResult& v, doc::MissionResultMsg* m) {
  m->set_mission(v.mission);
  m->set_status(static_cast<int>(v.status));
  m->set_message(v.message);
  m->set_converged(v.converged);
  m->set_iterations(v.iterations);
  for (const auto& x : v.history) ToMsg(x, m->add_history());
  m->set_time_s(v.time_s);
  m->set_range_km(v.range_km);
  m->set_fuel_burn_kg(v.fuel_burn_kg);
  m->set_co2_kg(v.co2_kg);
  m->set_h2o_kg(v.h2o_kg);
  for (const auto& [k, x] : v.nox_kg) (*m->mutable_nox_kg())[k] = x;
  m->set_takeoff_fuel_kg(v.takeoff_fuel_kg);
  m->set_reserve_kg(v.reserve_kg);
  m->set_reserve_policy(v.reserve_policy);
  m->set_takeoff_mass_kg(v.takeoff_mass_kg);
  m->set_idle_time_s(v.idle_time_s);
  m->set_idle_fuel_kg(v.idle_fuel_kg);
  m->set_idle_sfc_kg_per_j(v.idle_sfc_kg_per_J);
  m->set_engine_count(v.engine_count);
  m->set_p_mean_hp(v.p_mean_hp);
  m->set_wf_mean_kg_per_s(v.wf_mean_kg_per_s);
  m->set_mean_altitude_m(v.mean_altitude_m);
  m->set_mean_mach(v.mean_mach);
  for (const auto& [k, x] : v.ei_nox_mean_g_per_kg) (*m->mutable_ei_nox_mean_g_per_kg())[k] = x;
  ToMsg(v.foca, m->mutable_foca());
  if (v.infeasible) ToMsg(*v.infeasible, m->mutable_infeasible());
  for (const auto& x : v.segments) ToMsg(x, m->add_segments());
  ToMsg(v.provenance, m->mutable_provenance());
}

void FromMsg(const doc::PortCountersMsg& m, mission::PortCounters* v) {
  v->requests = m.requests();
  v->points = m.points();
  v->max_in_flight = m.max_in_flight();
}

void FromMsg(const doc::SegmentRecordMsg& m, mission::SegmentRecord* v) {
  v->index = m.index();
  v->task_index = m.task_index();
  v->task_label = m.task_label();
  v->kind = m.kind();
  v->idle = m.idle();
  v->t_start_s = m.t_start_s();
  v->t_end_s = m.t_end_s();
  v->time_s = m.time_s();
  v->duration_s = m.duration_s();
  v->latitude_deg = m.latitude_deg();
  v->longitude_deg = m.longitude_deg();
  v->altitude_agl_m = m.altitude_agl_m();
  v->altitude_msl_m = m.altitude_msl_m();
  v->airspeed_m_per_s = m.airspeed_m_per_s();
  v->ground_speed_m_per_s = m.ground_speed_m_per_s();
  v->climb_rate_m_per_s = m.climb_rate_m_per_s();
  v->turn_rate_deg_per_s = m.turn_rate_deg_per_s();
  v->heading_deg = m.heading_deg();
  v->distance_m = m.distance_m();
  v->mach = m.mach();
  v->ambient_pressure_Pa = m.ambient_pressure_pa();
  v->ambient_temperature_K = m.ambient_temperature_k();
  v->payload_kg = m.payload_kg();
  v->aum_kg = m.aum_kg();
  v->trim_converged = m.trim_converged();
  v->trim_iterations = m.trim_iterations();
  v->trim_flags = m.trim_flags();
  v->theta0_rad = m.theta0_rad();
  v->theta1s_rad = m.theta1s_rad();
  v->theta1c_rad = m.theta1c_rad();
  v->theta0_tail_rad = m.theta0_tail_rad();
  v->pitch_rad = m.pitch_rad();
  v->roll_rad = m.roll_rad();
  v->total_power_W = m.total_power_w();
  v->main_rotor_power_W = m.main_rotor_power_w();
  v->tail_rotor_power_W = m.tail_rotor_power_w();
  v->engine_power_W = m.engine_power_w();
  v->power_available_W = m.power_available_w();
  v->power_margin_W = m.power_margin_w();
  v->power_margin_total_W = m.power_margin_total_w();
  v->engine_converged = m.engine_converged();
  v->engine_iterations = m.engine_iterations();
  v->engine_flags = m.engine_flags();
  v->fuel_flow_kg_per_s = m.fuel_flow_kg_per_s();
  v->total_fuel_flow_kg_per_s = m.total_fuel_flow_kg_per_s();
  v->sfc_kg_per_J = m.sfc_kg_per_j();
  v->tet_K = m.tet_k();
  v->tot_K = m.tot_k();
  v->opr = m.opr();
  v->p3_Pa = m.p3_pa();
  v->t3_K = m.t3_k();
  v->w3_kg_per_s = m.w3_kg_per_s();
  v->n1_pct = m.n1_pct();
  for (const auto& [k, x] : m.ei_nox_g_per_kg()) v->ei_nox_g_per_kg[k] = x;
  for (const auto& [k, x] : m.nox_rate_kg_per_s()) v->nox_rate_kg_per_s[k] = x;
  for (const auto& [k, x] : m.exit_t_k()) v->exit_T_K[k] = x;
  v->ei_co2_g_per_kg = m.ei_co2_g_per_kg();
  v->ei_h2o_g_per_kg = m.ei_h2o_g_per_kg();
  v->co2_rate_kg_per_s = m.co2_rate_kg_per_s();
  v->h2o_rate_kg_per_s = m.h2o_rate_kg_per_s();
  v->cumulative_fuel_kg = m.cumulative_fuel_kg();
  v->cumulative_co2_kg = m.cumulative_co2_kg();
  v->cumulative_h2o_kg = m.cumulative_h2o_kg();
  for (const auto& [k, x] : m.cumulative_nox_kg()) v->cumulative_nox_kg[k] = x;
}

void FromMsg(const doc::InfeasibilityMsg& m, mission::Infeasibility* v) {
  v->segment = m.segment();
  v->iteration = m.iteration();
  v->task_label = m.task_label();
  v->what = m.what();
  v->reason = m.reason();
  v->margin = m.margin();
  v->margin_unit = m.margin_unit();
}

void FromMsg(const doc::FuelIterationMsg& m, mission::FuelIteration* v) {
  v->iteration = m.iteration();
  v->takeoff_fuel_kg = m.takeoff_fuel_kg();
  v->fuel_burn_kg = m.fuel_burn_kg();
  v->reserve_kg = m.reserve_kg();
  v->residual = m.residual();
  v->trim_points = m.trim_points();
  v->engine_points = m.engine_points();
}

void FromMsg(const doc::ServiceRecordMsg& m, mission::ServiceRecord* v) {
  v->service = m.service();
  v->instance_id = m.instance_id();
  v->requests = m.requests();
  v->points = m.points();
}

void FromMsg(const doc::ProvenanceMsg& m, mission::Provenance* v) {
  for (const auto& [k, x] : m.models()) v->models[k] = x;
  for (const auto& [k, x] : m.strings()) v->strings[k] = x;
  for (const auto& [k, x] : m.numbers()) v->numbers[k] = x;
  v->schedule = m.schedule();
  v->tolerance = m.tolerance();
  v->wall_time_s = m.wall_time_s();
  for (const auto& [k, x] : m.stage_wall_time_s()) v->stage_wall_time_s[k] = x;
  FromMsg(m.trim_counters(), &v->trim_counters);
  FromMsg(m.engine_counters(), &v->engine_counters);
  FromMsg(m.emissions_counters(), &v->emissions_counters);
  for (const auto& x : m.services()) { v->services.emplace_back(); FromMsg(x, &v->services.back()); }
}

void FromMsg(const doc::FocaComparisonMsg& m, mission::FocaComparison* v) {
  v->fuel_burn_kg = m.fuel_burn_kg();
  for (const auto& [k, x] : m.nox_kg()) v->nox_kg[k] = x;
  v->foca_fuel_burn_kg = m.foca_fuel_burn_kg();
  v->foca_fuel_flow_kg_per_s = m.foca_fuel_flow_kg_per_s();
  v->re_fuel_burn_pct = m.re_fuel_burn_pct();
  v->re_foca_fuel_burn_pct = m.re_foca_fuel_burn_pct();
  for (const auto& [k, x] : m.re_nox_pct()) v->re_nox_pct[k] = x;
}

void FromMsg(const doc::MissionResultMsg& m, mission::MissionResult* v) {
  v->mission = m.mission();
  v->status = static_cast<mission::MissionStatus>(m.status());
  v->message = m.message();
  v->converged = m.converged();
  v->iterations = m.iterations();
  for (const auto& x : m.history()) { v->history.emplace_back(); FromMsg(x, &v->history.back()); }
  v->time_s = m.time_s();
  v->range_km = m.range_km();
  v->fuel_burn_kg = m.fuel_burn_kg();
  v->co2_kg = m.co2_kg();
  v->h2o_kg = m.h2o_kg();
  for (const auto& [k, x] : m.nox_kg()) v->nox_kg[k] = x;
  v->takeoff_fuel_kg = m.takeoff_fuel_kg();
  v->reserve_kg = m.reserve_kg();
  v->reserve_policy = m.reserve_policy();
  v->takeoff_mass_kg = m.takeoff_mass_kg();
  v->idle_time_s = m.idle_time_s();
  v->idle_fuel_kg = m.idle_fuel_kg();
  v->idle_sfc_kg_per_J = m.idle_sfc_kg_per_j();
  v->engine_count = m.engine_count();
  v->p_mean_hp = m.p_mean_hp();
  v->wf_mean_kg_per_s = m.wf_mean_kg_per_s();
  v->mean_altitude_m = m.mean_altitude_m();
  v->mean_mach = m.mean_mach();
  for (const auto& [k, x] : m.ei_nox_mean_g_per_kg()) v->ei_nox_mean_g_per_kg[k] = x;
  FromMsg(m.foca(), &v->foca);
  if (m.has_infeasible()) { v->infeasible.emplace(); FromMsg(m.infeasible(), &*v->infeasible); }
  for (const auto& x : m.segments()) { v->segments.emplace_back(); FromMsg(x, &v->segments.back()); }
  FromMsg(m.provenance(), &v->provenance);
}
}  // namespace

void detail::ProvenanceToMsg(const mission::Provenance& v, doc::ProvenanceMsg* m) { ToMsg(v, m); }
void detail::ProvenanceFromMsg(const doc::ProvenanceMsg& m, mission::Provenance* v) { FromMsg(m, v); }

std::string detail::SerializeDeterministic(const google::protobuf::Message& message, const char* what) {
  std::string out;
  {
    google::protobuf::io::StringOutputStream raw(&out);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    // The coded stream flushes into `out` when it goes out of scope.
    if (!message.SerializeToCodedStream(&coded)) {
      throw std::runtime_error(std::string("the ") + what + " does not serialize");
    }
  }
  return out;
}

std::string SerializeResult(const mission::MissionResult& result) {
  doc::MissionResultMsg m;
  ToMsg(result, &m);
  return detail::SerializeDeterministic(m, "mission result");
}

mission::MissionResult ParseResult(const std::string& bytes) {
  doc::MissionResultMsg m;
  if (!m.ParseFromString(bytes)) {
    throw std::runtime_error("the mission result (" + std::to_string(bytes.size()) +
                             " bytes) is not a valid hector.doc.MissionResultMsg");
  }
  mission::MissionResult r;
  FromMsg(m, &r);
  return r;
}

}  // namespace hector::job
