// `hector payload-range` (issue 14 item 3): the payload–range diagram of an aircraft for one of
// its mass models, each point a real mission run by the mission loop with the cruise length
// solved so the mission burns the take-off fuel less the reserve (mission::RunPayloadRange).
// Runs the models in this process (`--in-process`, no DDS participant); the study through the
// orchestrator and the services is not wired yet. Writes every point's mission as a mission
// document `hector run` accepts.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "hector/common/build_info.hpp"
#include "hector/config/document.hpp"
#include "hector/config/mass_model.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/mission/mission_writer.hpp"
#include "hector/mission/payload_range.hpp"
#include "hector/mission/report.hpp"
#include "hector/proto/aircraft.pb.h"
#include "hector/trim/aircraft_loader.hpp"
#include "mission_job.hpp"

namespace hector::cli {

namespace {

namespace fs = std::filesystem;

struct PayloadRangeArgs {
  std::string aircraft;
  std::string mass_model = "paper";
  std::string payload_kg;  // comma-separated list
  double payload_step_kg = 0.0;
  double cruise_altitude_m = 200.0;
  double reserve_kg = 0.0;
  double cruise_time_step_s = mission::PayloadRangeRequest{}.cruise_time_step_s;
  std::string json_path;
  std::string csv_path;
  std::string plots_dir;
  std::string missions_dir;
  bool in_process = false;
};

constexpr const char* kName = "hector payload-range";

/// "0,100,250.5" -> payloads; a located message for a bad item.
bool ParsePayloads(const std::string& text, std::vector<double>& out, std::string& error) {
  std::stringstream in(text);
  std::string item;
  int index = 0;
  while (std::getline(in, item, ',')) {
    ++index;
    std::size_t used = 0;
    double v = 0.0;
    bool ok = !item.empty();
    try {
      v = ok ? std::stod(item, &used) : 0.0;
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok || used != item.size() || !std::isfinite(v)) {
      error = "--payload-kg '" + text + "': item " + std::to_string(index) + " '" + item +
              "' is not a number (a comma-separated list of payloads in kg)";
      return false;
    }
    if (v < 0.0) {
      error = "--payload-kg '" + text + "': item " + std::to_string(index) + " '" + item +
              "' violates: payload >= 0 kg";
      return false;
    }
    out.push_back(v);
  }
  if (out.empty() || (!text.empty() && text.back() == ',')) {
    error = "--payload-kg '" + text + "': a comma-separated list of payloads in kg, none empty";
    return false;
  }
  return true;
}

std::string Fixed(double v, int precision) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", precision, v);
  return text;
}

int Run(const PayloadRangeArgs& args) {
  if (!args.in_process) {
    std::fprintf(stderr,
                 "%s: only --in-process is built so far (the study through the orchestrator and "
                 "the services is issue 14's next part)\n",
                 kName);
    return kExitUsage;
  }
  std::vector<double> payloads;
  std::string error;
  if (!args.payload_kg.empty() && !ParsePayloads(args.payload_kg, payloads, error)) {
    std::fprintf(stderr, "%s: %s\n", kName, error.c_str());
    return kExitUsage;
  }
  if (!(args.payload_step_kg >= 0.0)) {
    std::fprintf(stderr, "%s: --payload-step-kg %g violates: step > 0 kg\n", kName,
                 args.payload_step_kg);
    return kExitUsage;
  }
  if (!(args.reserve_kg >= 0.0)) {
    std::fprintf(stderr, "%s: --reserve-kg %g violates: reserve >= 0 kg\n", kName, args.reserve_kg);
    return kExitUsage;
  }
  const mission::PayloadRangeRequest defaults;
  if (!(args.cruise_altitude_m > defaults.hover_height_agl_m)) {
    std::fprintf(stderr, "%s: --cruise-altitude-m %g violates: above the %g m hover height\n",
                 kName, args.cruise_altitude_m, defaults.hover_height_agl_m);
    return kExitUsage;
  }
  if (!(args.cruise_time_step_s > 0.0 && args.cruise_time_step_s <= 600.0)) {
    std::fprintf(stderr, "%s: --cruise-time-step-s %g violates: 0 < step <= 600 s\n", kName,
                 args.cruise_time_step_s);
    return kExitUsage;
  }

  // The aircraft document: its mass block and powerplant.
  auto adoc_loaded = config::LoadDocument(args.aircraft);
  for (const auto& d : adoc_loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  const auto* adoc = dynamic_cast<const doc::Aircraft*>(adoc_loaded.message.get());
  if (!adoc_loaded.ok() || adoc == nullptr) {
    if (adoc_loaded.ok()) {
      std::fprintf(stderr,
                   "%s:1:1: proto-message: a payload-range study needs an aircraft document\n",
                   args.aircraft.c_str());
    }
    return kExitInvalid;
  }
  if (!adoc->has_mass()) {
    std::fprintf(stderr,
                 "%s: field mass violates: a payload-range study needs the aircraft's mass block "
                 "(aircraft.proto MassData)\n",
                 args.aircraft.c_str());
    return kExitInvalid;
  }
  const auto ow = config::MassModelOperatingMass_kg(*adoc, args.mass_model);
  if (!ow) {
    std::fprintf(stderr, "%s: --mass-model '%s' violates: a mass model of %s (%s)\n", kName,
                 args.mass_model.c_str(), args.aircraft.c_str(),
                 config::MassModelNames(*adoc).c_str());
    return kExitUsage;
  }
  auto loaded = trim::LoadAircraftModel(args.aircraft);
  for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!loaded.aircraft) return kExitInvalid;
  if (adoc->powerplant().engine().empty()) {
    std::fprintf(
        stderr,
        "%s: field powerplant.engine violates: a payload-range study needs the engine document\n",
        args.aircraft.c_str());
    return kExitInvalid;
  }
  const std::string engine_path =
      (fs::path(args.aircraft).parent_path() / adoc->powerplant().engine())
          .lexically_normal()
          .string();
  auto engine = engine::LoadEngineModel(engine_path);
  for (const auto& d : engine.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!engine.engine) return kExitInvalid;

  const auto aircraft = std::make_shared<const trim::AircraftModel>(*loaded.aircraft);
  v1::ModelRef aref;
  aref.kind("aircraft");
  aref.name(args.aircraft);
  auto trim_port = job::MakeInProcessTrimPort(aircraft, aref);
  v1::ModelRef eref;
  eref.kind("engine");
  eref.name(engine.engine->definition.name);
  auto engine_port = job::MakeInProcessEnginePort(
      std::make_shared<const engine::EngineModel>(*engine.engine), eref);

  mission::PayloadRangeRequest rq;
  rq.mass_model = args.mass_model;
  rq.aircraft_path = args.aircraft;
  auto& lim = rq.aircraft;  // as LoadJob fills them for a mission (mission_job.cpp)
  lim.operating_mass_kg = *ow;
  lim.max_takeoff_mass_kg = aircraft->max_takeoff_mass_kg;
  lim.usable_fuel_kg = adoc->usable_fuel_capacity_kg();
  lim.engine_count = aircraft->power.engine_count;
  lim.power_available_per_engine_W = aircraft->power.power_available_per_engine_W;
  lim.design_power_per_engine_W = engine.engine->references.shaft_power_W;
  lim.foca_max_power_per_engine_W = engine.engine->references.shaft_power_W;
  rq.payloads_kg = payloads;
  rq.payload_step_kg = args.payload_step_kg;
  rq.cruise_altitude_agl_m = args.cruise_altitude_m;
  rq.reserve_kg = args.reserve_kg;
  rq.cruise_time_step_s = args.cruise_time_step_s;
  std::string why;
  if (!rq.IsValid(&why)) {
    std::fprintf(stderr, "%s: %s\n", kName, why.c_str());
    return kExitUsage;
  }

  const mission::MissionPorts ports{trim_port.get(), engine_port.get(), nullptr};
  const auto study =
      mission::RunPayloadRange(ports, rq, [](const mission::PayloadRangeProgress& p) {
        if (p.point_done) {
          std::fprintf(stderr, "%s: point %d/%d done (payload %g kg)\n", kName, p.point,
                       p.point_count, p.payload_kg);
        }
      });

  // The missions, as documents `hector run` accepts.
  std::string missions_dir = args.missions_dir;
  if (missions_dir.empty() && !args.json_path.empty()) {
    const fs::path j(args.json_path);
    missions_dir = (j.parent_path() / (j.stem().string() + "-missions")).string();
  }
  std::vector<std::string> mission_files(study.points.size());
  if (!missions_dir.empty()) {
    std::error_code ec;
    fs::create_directories(missions_dir, ec);
    const std::string aircraft_rel =
        fs::relative(fs::absolute(args.aircraft), fs::absolute(missions_dir), ec).string();
    for (std::size_t i = 0; i < study.points.size(); ++i) {
      const auto& p = study.points[i];
      if (p.mission.tasks.empty()) continue;
      mission::MissionDocumentInfo info;
      info.aircraft = aircraft_rel.empty() ? fs::absolute(args.aircraft).string() : aircraft_rel;
      info.description = "payload-range point: payload " + Fixed(p.payload_kg, 3) +
                         " kg, take-off fuel " + Fixed(p.fuel_kg, 3) + " kg (" + p.limited_by +
                         "), mass model " + args.mass_model;
      info.provenance = {
          {"hector payload-range", "built by the study (issue 14 item 3); " +
                                       std::string(p.converged ? "converged" : "NOT converged: ") +
                                       (p.converged ? "" : p.reason)}};
      info.comments = {
          "Written by `hector payload-range` (" + std::string(Version()) + "): one point of the",
          "payload-range study, a mission like any other (`hector run FILE --in-process`).",
          "Climb at Vbe " + Fixed(p.climb_speed_kt, 3) + " kt, cruise at Vbr " +
              Fixed(p.cruise_speed_kt, 3) + " kt of the mean AUM " + Fixed(p.mean_aum_kg, 3) +
              " kg; range " + Fixed(p.range_km, 4) + " km, burn " + Fixed(p.fuel_burn_kg, 4) +
              " kg."};
      const fs::path file = fs::path(missions_dir) / (p.mission.name + ".textproto");
      try {
        mission::WriteTextFile(file, mission::FormatMissionDocument(p.mission, info));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", kName, e.what());
        return kExitInvalid;
      }
      mission_files[i] = file.string();
    }
  }

  // Table.
  std::printf(
      "payload-range, mass model %s: OW %.1f kg, MTOW %.1f kg, usable fuel %.1f kg, reserve %.1f "
      "kg\n",
      study.mass_model.c_str(), study.operating_mass_kg, study.max_takeoff_mass_kg,
      study.usable_fuel_kg, study.reserve_kg);
  std::printf("%10s %9s %9s %9s %8s %9s %8s %-13s %-13s %4s %s\n", "payload_kg", "fuel_kg",
              "TOM_kg", "range_km", "Vbr_kt", "burn_kg", "time_s", "limited_by", "corner", "its",
              "converged");
  for (const auto& p : study.points) {
    std::printf("%10.2f %9.2f %9.2f %9.2f %8.2f %9.3f %8.0f %-13s %-13s %4d %s\n", p.payload_kg,
                p.fuel_kg, p.takeoff_mass_kg, p.range_km, p.cruise_speed_kt, p.fuel_burn_kg,
                p.time_s, p.limited_by.c_str(), p.corner.empty() ? "-" : p.corner.c_str(),
                p.secant_iterations, p.converged ? "yes" : ("no: " + p.reason).c_str());
  }
  std::printf(
      "max payload %.2f kg, max range %.2f km; %s; %d missions, %d trim and %d engine points, %.2f "
      "s\n",
      study.max_payload_kg, study.max_range_km, study.message.c_str(), study.missions,
      study.trim_points, study.engine_points, study.wall_time_s);

  nlohmann::ordered_json out;
  out["mass_model"] = study.mass_model;
  out["operating_mass_kg"] = study.operating_mass_kg;
  out["max_takeoff_mass_kg"] = study.max_takeoff_mass_kg;
  out["usable_fuel_kg"] = study.usable_fuel_kg;
  out["reserve_kg"] = study.reserve_kg;
  out["cruise_altitude_m"] = rq.cruise_altitude_agl_m;
  out["points"] = nlohmann::ordered_json::array();
  std::ostringstream csv;
  csv << "payload_kg,fuel_kg,takeoff_mass_kg,range_km,cruise_speed_kt,fuel_burn_kg,time_s,limited_"
         "by,"
         "corner,converged,secant_iterations,residual,mean_aum_kg,segments\n";
  const fs::path json_dir =
      args.json_path.empty() ? fs::path(".") : fs::path(args.json_path).parent_path();
  for (std::size_t i = 0; i < study.points.size(); ++i) {
    const auto& p = study.points[i];
    nlohmann::ordered_json q = {{"payload_kg", p.payload_kg},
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
                                {"wall_time_s", p.wall_time_s}};
    if (!mission_files[i].empty()) {
      std::error_code ec;
      const auto rel = fs::relative(fs::absolute(mission_files[i]), fs::absolute(json_dir), ec);
      q["mission_file"] = rel.empty() ? mission_files[i] : rel.string();
    }
    out["points"].push_back(q);
    csv << p.payload_kg << "," << p.fuel_kg << "," << p.takeoff_mass_kg << "," << p.range_km << ","
        << p.cruise_speed_kt << "," << p.fuel_burn_kg << "," << p.time_s << "," << p.limited_by
        << "," << p.corner << "," << (p.converged ? 1 : 0) << "," << p.secant_iterations << ","
        << p.residual << "," << p.mean_aum_kg << "," << p.segments << "\n";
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
  out["provenance"] = {{"hector_version", std::string(Version())},
                       {"aircraft", args.aircraft},
                       {"engine", engine_path},
                       {"services", "in-process"},
                       {"time_step_s", rq.time_step_s},
                       {"cruise_time_step_s", rq.cruise_time_step_s},
                       {"tolerance", rq.tolerance},
                       {"missions", study.missions},
                       {"trim_points", study.trim_points},
                       {"engine_points", study.engine_points},
                       {"wall_time_s", study.wall_time_s}};
  if (!args.json_path.empty()) {
    std::ofstream f(args.json_path);
    if (!(f << out.dump(2) << "\n")) {
      std::fprintf(stderr, "%s: cannot write %s\n", kName, args.json_path.c_str());
      return kExitInvalid;
    }
  }
  if (!args.csv_path.empty()) {
    std::ofstream f(args.csv_path);
    if (!(f << csv.str())) {
      std::fprintf(stderr, "%s: cannot write %s\n", kName, args.csv_path.c_str());
      return kExitInvalid;
    }
  }
  if (!args.plots_dir.empty()) {
    try {
      for (const auto& p : mission::WritePayloadRangePlot({study}, args.plots_dir)) {
        std::fprintf(stderr, "%s: wrote %s\n", kName, p.string().c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", kName, e.what());
      return kExitInvalid;
    }
  }
  return study.converged ? kExitOk : kExitInvalid;
}

}  // namespace

void AddPayloadRangeCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<PayloadRangeArgs>();
  auto* cmd = app.add_subcommand(
      "payload-range",
      "payload-range diagram: each point a mission burning the take-off fuel less the reserve");
  cmd->add_option("--aircraft", args->aircraft,
                  "aircraft document (its mass block and powerplant.engine)")
      ->required();
  cmd->add_option("--mass-model", args->mass_model,
                  "mass model of the aircraft's mass block (paper | flight-manual)")
      ->capture_default_str();
  auto* list =
      cmd->add_option("--payload-kg", args->payload_kg,
                      "payloads, kg (comma-separated; default 11 from 0 to the maximum payload)");
  auto* step = cmd->add_option("--payload-step-kg", args->payload_step_kg,
                               "payloads every S kg from 0 below the maximum payload");
  list->excludes(step);
  step->excludes(list);
  cmd->add_option("--cruise-altitude-m", args->cruise_altitude_m,
                  "cruise altitude above the take-off point, m")
      ->capture_default_str();
  cmd->add_option("--reserve-kg", args->reserve_kg, "fixed fuel reserve, kg")
      ->capture_default_str();
  cmd->add_option("--cruise-time-step-s", args->cruise_time_step_s,
                  "segment length of the cruise leg, s (written into each mission)")
      ->capture_default_str();
  cmd->add_option("--json", args->json_path,
                  "write the study as JSON (missions beside it unless --missions)");
  cmd->add_option("--csv", args->csv_path, "write one row per point as CSV");
  cmd->add_option("--plots", args->plots_dir, "write the payload-range diagram (gnuplot SVG) here");
  cmd->add_option("--missions", args->missions_dir, "write each point's mission document here");
  cmd->add_flag("--in-process", args->in_process, "run the models here (no DDS participant)");
  cmd->callback([&run, args] { run = [args] { return Run(*args); }; });
}

}  // namespace hector::cli
