#include "hector/mission/segmenter.hpp"

#include <cmath>
#include <string>

#include "hector/common/errors.hpp"
#include "hector/common/isa.hpp"

namespace hector::mission {

MissionProfile SegmentFlightPath(const FlightPath& path, double time_step_s,
                                 double isa_deviation_K) {
  if (!(time_step_s > 0.0)) {
    throw ModelError("segmenter", "time_step_s", std::to_string(time_step_s), "time_step_s > 0");
  }
  MissionProfile out;
  for (const auto& piece : path.pieces()) {
    // A task element may set its own segment length (mission.proto TaskElement.time_step_s).
    const double dt = piece.time_step_s > 0.0 ? piece.time_step_s : time_step_s;
    const int n = std::max(1, static_cast<int>(std::ceil(piece.duration_s / dt - 1e-9)));
    for (int i = 0; i < n; ++i) {
      const double t0 = i * dt;
      const double t1 = i + 1 == n ? piece.duration_s : (i + 1) * dt;
      Segment s;
      s.index = static_cast<int>(out.segments.size());
      s.task_index = piece.task_index;
      s.task_label = piece.task_label;
      s.kind = piece.kind;
      s.t_start_s = piece.t_start_s + t0;
      s.t_end_s = i + 1 == n ? piece.t_end_s() : piece.t_start_s + t1;
      const PathState a = piece.At(t0);
      const PathState b = piece.At(t1);
      const PathState m = piece.At(0.5 * (t0 + t1));
      s.start_position = a.position;
      s.end_position = b.position;
      s.position = m.position;
      s.altitude_agl_m = m.altitude_agl_m;
      s.ground_elevation_m = m.ground_elevation_m;
      s.altitude_msl_m = m.altitude_agl_m + m.ground_elevation_m;
      s.airspeed_m_per_s = m.airspeed_m_per_s;
      s.ground_speed_m_per_s = m.ground_speed_m_per_s;
      s.climb_rate_m_per_s = m.climb_rate_m_per_s;
      s.turn_rate_deg_per_s = m.turn_rate_deg_per_s;
      s.bank_deg = CoordinatedBank_deg(m.airspeed_m_per_s, m.turn_rate_deg_per_s);
      s.heading_deg = m.heading_deg;
      const auto amb = isa::AtGeometric(s.altitude_msl_m, isa_deviation_K);
      s.pressure_Pa = amb.pressure_Pa;
      s.temperature_K = amb.temperature_K;
      s.density_kg_per_m3 = amb.density_kg_per_m3;
      s.pressure_altitude_m = isa::PressureAltitude_m(amb.pressure_Pa);
      s.intake_mach = m.airspeed_m_per_s / amb.speed_of_sound_m_per_s;
      s.payload_kg = piece.payload_kg;
      s.in_ground_effect = piece.in_ground_effect;
      s.idle_power_fraction = piece.idle_power_fraction;
      s.distance_m = b.distance_m - a.distance_m;
      out.time_by_kind_s[std::string(SegmentKindName(s.kind))] += s.duration_s();
      out.segments.push_back(std::move(s));
    }
  }
  out.time_s = path.duration_s();
  out.range_m = path.range_m();
  auto idle = out.time_by_kind_s.find("ground_idle");
  out.idle_fraction =
      out.time_s > 0.0 && idle != out.time_by_kind_s.end() ? idle->second / out.time_s : 0.0;
  return out;
}

MissionProfile SegmentMission(const Mission& mission) {
  return SegmentFlightPath(FlightPath::Build(mission), mission.time_step_s,
                           mission.isa_deviation_K);
}

}  // namespace hector::mission
