// `hector payload-range` (issue 14 item 3): the payload–range diagram of an aircraft for one of
// its mass models, each point a real mission run by the mission loop with the cruise length
// solved so the mission burns the take-off fuel less the reserve (mission::RunPayloadRange).
// `--study FILE` runs a hector.doc.PayloadRangeStudy document; the flags build the same document
// in memory. The study is bundled with the aircraft and engine documents and runs where missions
// run: submitted to hector-orchestrator (--services auto|private|existing, as `hector run`), or
// with --in-process here on the same code (orchestrator/job/study_job) with no DDS participant.
// Both paths write the table, JSON, CSV, plots and every point's mission document (from the
// result's mission documents) the same way.
#include <google/protobuf/text_format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "result_writers.hpp"
#include "hector/common/build_info.hpp"
#include "hector/common/identity.hpp"
#include "hector/config/document.hpp"
#include "hector/config/mass_model.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/mission/mission_writer.hpp"
#include "hector/mission/payload_range.hpp"
#include "hector/mission/report.hpp"
#include "hector/proto/aircraft.pb.h"
#include "hector/proto/mission.pb.h"
#include "hector/proto/study.pb.h"
#include "hector/results/result_json.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "mission_job.hpp"
#include "study_session.hpp"
#include "study_job.hpp"

namespace hector::cli {

namespace {

namespace fs = std::filesystem;

struct PayloadRangeArgs {
  ResultPaths out;  // --json, --csv, ... and --quiet
  std::string aircraft;
  std::string mass_model = "paper";
  std::string payload_kg;  // comma-separated list
  double payload_step_kg = 0.0;
  double cruise_altitude_m = 200.0;
  double reserve_kg = 0.0;
  double cruise_time_step_s = mission::PayloadRangeRequest{}.cruise_time_step_s;
  std::string study;
  int concurrency = 0;
  bool in_process = false;
  std::string services = "auto";
  int replicas = 1;
  double timeout_s = 600.0;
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

/// The hector.doc.PayloadRangeStudy the flags describe, as document text (validated like a file).
std::string StudyTextFromFlags(const PayloadRangeArgs& args, const std::vector<double>& payloads) {
  doc::PayloadRangeStudy s;
  auto* h = s.mutable_header();
  h->set_kind(job::kPayloadRangeStudyKind);
  h->set_name("command-line");
  h->set_version(1);
  h->add_provenance()->set_source("hector payload-range flags");
  s.set_aircraft(args.aircraft);
  s.set_mass_model(args.mass_model);
  for (double p : payloads) s.add_payloads_kg(p);
  s.set_payload_step_kg(args.payload_step_kg);
  s.set_cruise_altitude_m(args.cruise_altitude_m);
  s.set_reserve_kg(args.reserve_kg);
  s.set_cruise_time_step_s(args.cruise_time_step_s);
  s.set_concurrency(args.concurrency);
  std::string text;
  google::protobuf::TextFormat::PrintToString(s, &text);
  return "# proto-message: hector.doc.PayloadRangeStudy\n" + text;
}

/// The flags' own checks, each naming its flag (exit 2); the aircraft's mass model included.
int CheckFlags(const PayloadRangeArgs& args, std::vector<double>& payloads) {
  std::string error;
  if (args.aircraft.empty()) {
    std::fprintf(stderr, "%s: --aircraft FILE or --study FILE is required\n", kName);
    return kExitUsage;
  }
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
  if (!config::MassModelOperatingMass_kg(*adoc, args.mass_model)) {
    std::fprintf(stderr, "%s: --mass-model '%s' violates: a mass model of %s (%s)\n", kName,
                 args.mass_model.c_str(), args.aircraft.c_str(),
                 config::MassModelNames(*adoc).c_str());
    return kExitUsage;
  }
  return kExitOk;
}

/// A mission document of the result with its `aircraft` field set to `aircraft` (the path from
/// the directory it is written to); the comment lines before the body are kept.
std::string RebaseMissionDocument(const std::string& text, const std::string& aircraft) {
  std::size_t body = 0;
  while (body < text.size() && text[body] == '#') {
    const auto eol = text.find('\n', body);
    if (eol == std::string::npos) break;
    body = eol + 1;
  }
  doc::Mission m;
  if (!google::protobuf::TextFormat::ParseFromString(text.substr(body), &m)) {
    throw std::runtime_error("a mission document of the result does not parse");
  }
  m.set_aircraft(aircraft);
  std::string out;
  google::protobuf::TextFormat::Printer printer;
  printer.PrintToString(m, &out);
  return text.substr(0, body) + out;
}

int OutputPayloadRange(const ResultPaths& out, const job::LoadedStudy& loaded,
           const job::StudyResult& result) {
  const auto& study = *result.payload_range;
  const std::string aircraft_path = loaded.aircraft_ref.name();

  // The missions, as documents `hector run` accepts.
  std::string missions_dir = out.missions_dir;
  if (missions_dir.empty() && !out.json_path.empty()) {
    const fs::path j(out.json_path);
    missions_dir = (j.parent_path() / (j.stem().string() + "-missions")).string();
  }
  std::vector<std::string> mission_files(study.points.size());
  if (!missions_dir.empty()) {
    std::error_code ec;
    fs::create_directories(missions_dir, ec);
    const std::string aircraft_rel =
        fs::relative(fs::absolute(aircraft_path), fs::absolute(missions_dir), ec).string();
    for (std::size_t i = 0; i < study.points.size(); ++i) {
      const auto& p = study.points[i];
      if (i >= result.mission_documents.size() || result.mission_documents[i].empty()) continue;
      const fs::path file = fs::path(missions_dir) / (p.mission.name + ".textproto");
      try {
        mission::WriteTextFile(
            file, RebaseMissionDocument(
                      result.mission_documents[i],
                      aircraft_rel.empty() ? fs::absolute(aircraft_path).string() : aircraft_rel));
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

  std::ostringstream csv;
  csv << "payload_kg,fuel_kg,takeoff_mass_kg,range_km,cruise_speed_kt,fuel_burn_kg,time_s,limited_"
         "by,"
         "corner,converged,secant_iterations,residual,mean_aum_kg,segments\n";
  for (std::size_t i = 0; i < study.points.size(); ++i) {
    const auto& p = study.points[i];
    csv << p.payload_kg << "," << p.fuel_kg << "," << p.takeoff_mass_kg << "," << p.range_km << ","
        << p.cruise_speed_kt << "," << p.fuel_burn_kg << "," << p.time_s << "," << p.limited_by
        << "," << p.corner << "," << (p.converged ? 1 : 0) << "," << p.secant_iterations << ","
        << p.residual << "," << p.mean_aum_kg << "," << p.segments << "\n";
  }
  if (!out.json_path.empty()) {
    const std::string json_dir = fs::path(out.json_path).parent_path().string();
    std::ofstream f(out.json_path);
    if (!(f << results::PayloadRangeResultJson(loaded, result, mission_files, json_dir) << "\n")) {
      std::fprintf(stderr, "%s: cannot write %s\n", kName, out.json_path.c_str());
      return kExitInvalid;
    }
  }
  if (!out.csv_path.empty()) {
    std::ofstream f(out.csv_path);
    if (!(f << csv.str())) {
      std::fprintf(stderr, "%s: cannot write %s\n", kName, out.csv_path.c_str());
      return kExitInvalid;
    }
  }
  if (!out.plots_dir.empty()) {
    try {
      for (const auto& p : mission::WritePayloadRangePlot({study}, out.plots_dir)) {
        std::fprintf(stderr, "%s: wrote %s\n", kName, p.string().c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", kName, e.what());
      return kExitInvalid;
    }
  }
  std::fflush(stdout);
  return study.converged ? kExitOk : kExitInvalid;
}

int Run(const PayloadRangeArgs& args, const dds::CommonFlags& flags) {
  const std::string run_id = RandomUuid();
  doc::MissionBundle bundle;
  try {
    if (!args.study.empty()) {
      bundle = job::BuildStudyBundleFromFile(args.study, run_id);
    } else {
      std::vector<double> payloads;
      if (const int code = CheckFlags(args, payloads); code != kExitOk) return code;
      bundle = job::BuildStudyBundle("<flags>", StudyTextFromFlags(args, payloads), run_id);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return kExitInvalid;
  }
  job::LoadedStudy loaded;
  try {
    loaded = job::LoadStudy(bundle);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return kExitInvalid;
  }
  if (loaded.kind != job::kPayloadRangeStudyKind) {
    std::fprintf(stderr, "%s: %s is a %s document, not a payload-range study\n", kName,
                 args.study.c_str(), loaded.kind.c_str());
    return kExitInvalid;
  }
  job::StudyResult result;
  try {
    result = RunStudyWhereAsked(bundle, loaded,
                                {kName, args.in_process, args.services, args.replicas, args.timeout_s,
                                 args.out.quiet, run_id},
                                flags);
  } catch (const Interrupted&) {
    throw;  // exit 130, the job cancelled
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return kExitInvalid;
  }
  if (!result.payload_range) {
    std::fprintf(stderr, "%s: the result is a %s, not a payload-range study\n", kName,
                 result.kind.c_str());
    return kExitInvalid;
  }
  return OutputPayloadRange(args.out, loaded, result);
}

}  // namespace

int WritePayloadRangeResult(const ResultPaths& paths, const job::LoadedStudy& loaded, const job::StudyResult& result) {
  return OutputPayloadRange(paths, loaded, result);
}

void AddPayloadRangeCommand(CLI::App& app, const dds::CommonFlags& flags,
                            std::function<int()>& run) {
  auto args = std::make_shared<PayloadRangeArgs>();
  auto* cmd = app.add_subcommand(
      "payload-range",
      "payload-range diagram: each point a mission burning the take-off fuel less the reserve");
  auto* study = cmd->add_option("--study", args->study, "a hector.doc.PayloadRangeStudy document");
  std::vector<CLI::Option*> defining;
  defining.push_back(cmd->add_option("--aircraft", args->aircraft,
                                     "aircraft document (its mass block and powerplant.engine)"));
  defining.push_back(
      cmd->add_option("--mass-model", args->mass_model,
                      "mass model of the aircraft's mass block (paper | flight-manual)")
          ->capture_default_str());
  auto* list =
      cmd->add_option("--payload-kg", args->payload_kg,
                      "payloads, kg (comma-separated; default 11 from 0 to the maximum payload)");
  auto* step = cmd->add_option("--payload-step-kg", args->payload_step_kg,
                               "payloads every S kg from 0 below the maximum payload");
  list->excludes(step);
  step->excludes(list);
  defining.push_back(list);
  defining.push_back(step);
  defining.push_back(cmd->add_option("--cruise-altitude-m", args->cruise_altitude_m,
                                     "cruise altitude above the take-off point, m")
                         ->capture_default_str());
  defining.push_back(cmd->add_option("--reserve-kg", args->reserve_kg, "fixed fuel reserve, kg")
                         ->capture_default_str());
  defining.push_back(
      cmd->add_option("--cruise-time-step-s", args->cruise_time_step_s,
                      "segment length of the cruise leg, s (written into each mission)")
          ->capture_default_str());
  defining.push_back(cmd->add_option("--concurrency", args->concurrency,
                                     "payload points in flight together (0 = the study default, 8)")
                         ->check(CLI::Range(0, 256))
                         ->capture_default_str());
  for (auto* o : defining) study->excludes(o);
  cmd->add_option("--json", args->out.json_path,
                  "write the study as JSON (missions beside it unless --missions)");
  cmd->add_option("--csv", args->out.csv_path, "write one row per point as CSV");
  cmd->add_option("--plots", args->out.plots_dir, "write the payload-range diagram (gnuplot SVG) here");
  cmd->add_option("--missions", args->out.missions_dir, "write each point's mission document here");
  AddWhereFlags(cmd, args->in_process, args->services, args->replicas, args->timeout_s, args->out.quiet, "study");
  cmd->callback([&run, &flags, args] { run = [&flags, args] { return Run(*args, flags); }; });
}

}  // namespace hector::cli
