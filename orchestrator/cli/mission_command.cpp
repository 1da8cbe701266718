// `hector mission show FILE [--json] [--csv FILE]`: the segmented flight path of a mission and its
// totals, from the flight-path model alone (no service is called, no DDS participant created).
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "hector/mission/mission_loader.hpp"
#include "hector/mission/segmenter.hpp"

namespace hector::cli {

namespace {

nlohmann::json SegmentJson(const mission::Segment& s) {
  return {{"index", s.index},
          {"task_index", s.task_index},
          {"task", s.task_label},
          {"kind", std::string(mission::SegmentKindName(s.kind))},
          {"t_start_s", s.t_start_s},
          {"t_end_s", s.t_end_s},
          {"lat_deg", s.position.latitude_deg},
          {"lon_deg", s.position.longitude_deg},
          {"altitude_agl_m", s.altitude_agl_m},
          {"altitude_msl_m", s.altitude_msl_m},
          {"pressure_altitude_m", s.pressure_altitude_m},
          {"airspeed_m_per_s", s.airspeed_m_per_s},
          {"ground_speed_m_per_s", s.ground_speed_m_per_s},
          {"climb_rate_m_per_s", s.climb_rate_m_per_s},
          {"turn_rate_deg_per_s", s.turn_rate_deg_per_s},
          {"bank_deg", s.bank_deg},
          {"heading_deg", s.heading_deg},
          {"pressure_Pa", s.pressure_Pa},
          {"temperature_K", s.temperature_K},
          {"density_kg_per_m3", s.density_kg_per_m3},
          {"intake_mach", s.intake_mach},
          {"in_ground_effect", s.in_ground_effect},
          {"distance_m", s.distance_m},
          {"payload_kg", s.payload_kg}};
}

void WriteCsv(const std::string& path, const mission::MissionProfile& p) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "index,task_index,task,kind,t_start_s,t_end_s,lat_deg,lon_deg,altitude_agl_m,"
         "altitude_msl_m,pressure_altitude_m,airspeed_m_per_s,ground_speed_m_per_s,"
         "climb_rate_m_per_s,turn_rate_deg_per_s,bank_deg,heading_deg,pressure_Pa,temperature_K,"
         "density_kg_per_m3,intake_mach,in_ground_effect,distance_m,payload_kg\n";
  char buf[512];
  for (const auto& s : p.segments) {
    std::snprintf(buf, sizeof(buf),
                  "%d,%d,\"%s\",%s,%.3f,%.3f,%.7f,%.7f,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,%.3f,%.2f,"
                  "%.2f,%.1f,%.3f,%.5f,%.4f,%d,%.2f,%.1f\n",
                  s.index, s.task_index, s.task_label.c_str(),
                  std::string(mission::SegmentKindName(s.kind)).c_str(), s.t_start_s, s.t_end_s,
                  s.position.latitude_deg, s.position.longitude_deg, s.altitude_agl_m,
                  s.altitude_msl_m, s.pressure_altitude_m, s.airspeed_m_per_s,
                  s.ground_speed_m_per_s, s.climb_rate_m_per_s, s.turn_rate_deg_per_s, s.bank_deg,
                  s.heading_deg, s.pressure_Pa, s.temperature_K, s.density_kg_per_m3,
                  s.intake_mach, s.in_ground_effect ? 1 : 0, s.distance_m, s.payload_kg);
    out << buf;
  }
}

void PrintTable(const std::string& file, const mission::MissionProfile& p) {
  std::printf("mission %s: %zu segments\n", file.c_str(), p.segments.size());
  std::printf("%5s %9s %9s %-16s %11s %11s %8s %7s %7s %6s %7s\n", "#", "t_start_s", "t_end_s",
              "kind", "lat_deg", "lon_deg", "agl_m", "V_m/s", "Vz_m/s", "r_d/s", "pay_kg");
  for (const auto& s : p.segments) {
    std::printf("%5d %9.1f %9.1f %-16s %11.6f %11.6f %8.1f %7.2f %7.2f %6.2f %7.1f\n", s.index,
                s.t_start_s, s.t_end_s, std::string(mission::SegmentKindName(s.kind)).c_str(),
                s.position.latitude_deg, s.position.longitude_deg, s.altitude_agl_m,
                s.airspeed_m_per_s, s.climb_rate_m_per_s, s.turn_rate_deg_per_s, s.payload_kg);
  }
  std::printf("time per kind:\n");
  for (const auto& [kind, t] : p.time_by_kind_s) {
    std::printf("  %-16s %8.1f s  %5.1f %%\n", kind.c_str(), t, 100.0 * t / p.time_s);
  }
  std::printf("time_s %.1f  range_km %.3f  idle_fraction %.4f\n", p.time_s, p.range_m / 1000.0,
              p.idle_fraction);
}

}  // namespace

void AddMissionCommand(CLI::App& app, std::function<int()>& run) {
  struct Args {
    std::string file;
    bool json = false;
    std::string csv;
  };
  auto args = std::make_shared<Args>();
  auto* mission_cmd = app.add_subcommand("mission", "mission definitions (no service is called)");
  mission_cmd->require_subcommand(1);
  auto* show = mission_cmd->add_subcommand(
      "show", "segment table and totals (time, range, time per kind, idle share) of a mission");
  show->add_option("file", args->file, "mission document (text-format protobuf)")->required();
  show->add_flag("--json", args->json, "print the totals and segments as JSON on stdout");
  show->add_option("--csv", args->csv, "also write the segment table as CSV to this file");
  show->callback([&run, args] {
    run = [args] {
      auto loaded = mission::LoadMission(args->file);
      for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
      if (!loaded.mission) return kExitInvalid;
      const auto profile = mission::SegmentMission(*loaded.mission);
      if (!args->csv.empty()) WriteCsv(args->csv, profile);
      if (!args->json) {
        PrintTable(args->file, profile);
        return kExitOk;
      }
      nlohmann::json j;
      j["mission"] = loaded.mission->name;
      j["file"] = args->file;
      j["time_step_s"] = loaded.mission->time_step_s;
      j["time_s"] = profile.time_s;
      j["range_km"] = profile.range_m / 1000.0;
      j["idle_fraction"] = profile.idle_fraction;
      j["time_by_kind_s"] = profile.time_by_kind_s;
      j["segments"] = nlohmann::json::array();
      for (const auto& s : profile.segments) j["segments"].push_back(SegmentJson(s));
      std::printf("%s\n", j.dump(2).c_str());
      return kExitOk;
    };
  });
}

}  // namespace hector::cli
