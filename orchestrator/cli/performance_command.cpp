// `hector performance` (issue 14): performance charts of an aircraft as a study — level-flight
// power, power per engine, fuel flow and specific air range versus true airspeed for every
// (gross mass, altitude), Vbe and Vbr refined by a 1-D search, the maximum level speed and the
// maximum rate of climb at maximum continuous power, the hover fuel flow OGE, and hover ceilings
// OGE and IGE (take-off power, ±5 % hover-power sensitivities) for every (gross mass, ceiling ISA
// deviation). `--study FILE` runs a hector.doc.PerformanceStudy document; the flags build the same
// document in memory. The study is bundled with the aircraft and engine documents and runs where
// missions run: submitted to hector-orchestrator (--services auto|private|existing, as `hector
// run`), or with --in-process here on the same code (orchestrator/job/study_job) with no DDS
// participant. Both paths write the JSON, CSV and plots below from the returned PerformanceStudy.
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "result_writers.hpp"
#include "hector/common/identity.hpp"
#include "hector/mission/performance.hpp"
#include "hector/mission/report.hpp"
#include "hector/proto/study.pb.h"
#include "hector/results/result_json.hpp"
#include "mission_job.hpp"
#include "study_session.hpp"
#include "study_job.hpp"

namespace hector::cli {

namespace {

struct PerformanceArgs {
  ResultPaths out;  // --json, --csv, ... and --quiet
  std::string study;
  std::string aircraft;
  std::vector<double> gross_kg;
  std::vector<double> altitude_m = {0.0};
  double isa_dev_K = 0.0;
  std::string speed_kt = "10:5:130";
  std::vector<double> ceiling_isa_dev_K = {0.0};
  bool in_process = false;
  std::string services = "auto";
  int replicas = 1;
  double timeout_s = 600.0;
};

bool ParseRange(const std::string& s, doc::SpeedGrid& grid, std::string& error) {
  double lo = 0, step = 0, hi = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(s);
  if (!(in >> lo >> c1 >> step >> c2 >> hi) || c1 != ':' || c2 != ':' || !(in >> std::ws).eof()) {
    error = "--speed-kt '" + s + "': MIN:STEP:MAX required";
    return false;
  }
  if (!(lo > 0.0 && step > 0.0 && hi >= lo) || (hi - lo) / step > 1000.0) {
    error = "--speed-kt '" + s + "': 0 < MIN <= MAX, STEP > 0, at most 1000 points";
    return false;
  }
  grid.set_min_kt(lo);
  grid.set_step_kt(step);
  grid.set_max_kt(hi);
  return true;
}

/// The hector.doc.PerformanceStudy the flags describe, as document text (validated like a file).
std::string StudyTextFromFlags(const PerformanceArgs& args, const doc::SpeedGrid& grid) {
  doc::PerformanceStudy s;
  auto* h = s.mutable_header();
  h->set_kind(job::kPerformanceStudyKind);
  h->set_name("command-line");
  h->set_version(1);
  h->add_provenance()->set_source("hector performance flags");
  s.set_aircraft(args.aircraft);
  for (double m : args.gross_kg) s.add_gross_masses_kg(m);
  for (double a : args.altitude_m) s.add_altitudes_m(a);
  s.set_isa_dev_k(args.isa_dev_K);
  *s.mutable_speeds() = grid;
  for (double d : args.ceiling_isa_dev_K) s.add_ceiling_isa_devs_k(d);
  std::string text;
  google::protobuf::TextFormat::PrintToString(s, &text);
  return "# proto-message: hector.doc.PerformanceStudy\n" + text;
}

std::string Cell(bool has, double v, int prec) {
  char text[32];
  if (has) std::snprintf(text, sizeof text, "%.*f", prec, v);
  return has ? text : "-";
}

int OutputPerformance(const ResultPaths& out, const job::LoadedStudy& loaded, const job::StudyResult& result) {
  const auto& study = *result.performance;
  std::ostringstream csv;
  csv.precision(17);
  csv << "gross_kg,altitude_m,isa_dev_K,airspeed_kt,total_power_kW,engine_power_hp,fuel_flow_kg_per_h,"
         "specific_range_km_per_kg,feasible,flags\n";
  std::printf("%8s %8s %8s %9s %8s %9s %8s %-12s %7s %11s %9s\n", "kg", "alt_m", "Vbe_kt", "Wf_min",
              "Vbr_kt", "SR_max", "Vmax_kt", "Vmax_by", "RoC_m/s", "hover_kg/h", "points");
  for (const auto& c : study.curves) {
    int feasible = 0;
    for (const auto& p : c.points) {
      feasible += p.feasible ? 1 : 0;
      csv << c.request.gross_mass_kg << "," << c.request.altitude_m << "," << c.request.isa_dev_K << ","
          << p.airspeed_kt << "," << p.total_power_kW << "," << p.engine_power_hp << ","
          << p.fuel_flow_kg_per_h << "," << p.specific_range_km_per_kg << "," << (p.feasible ? 1 : 0)
          << "," << p.flags << "\n";
    }
    std::printf("%8.0f %8.0f %8s %9s %8s %9s %8s %-12s %7s %11s %4d/%zu\n", c.request.gross_mass_kg,
                c.request.altitude_m, Cell(c.vbe.has_value(), c.vbe ? c.vbe->airspeed_kt : 0.0, 2).c_str(),
                Cell(c.vbe.has_value(), c.vbe ? c.vbe->value : 0.0, 2).c_str(),
                Cell(c.vbr.has_value(), c.vbr ? c.vbr->airspeed_kt : 0.0, 2).c_str(),
                Cell(c.vbr.has_value(), c.vbr ? c.vbr->value : 0.0, 4).c_str(),
                Cell(c.max_speed_kt.has_value(), c.max_speed_kt.value_or(0.0), 1).c_str(),
                c.max_speed_limited_by.empty() ? "-" : c.max_speed_limited_by.c_str(),
                Cell(c.max_rate_of_climb_m_per_s.has_value(), c.max_rate_of_climb_m_per_s.value_or(0.0), 2).c_str(),
                Cell(c.hover_fuel_flow_kg_per_h.has_value(), c.hover_fuel_flow_kg_per_h.value_or(0.0), 2).c_str(),
                feasible, c.points.size());
    if (c.vbe && c.vbe->at_grid_edge) {
      std::fprintf(stderr, "hector performance: %g kg, %g m: Vbe at the edge of the feasible grid\n",
                   c.request.gross_mass_kg, c.request.altitude_m);
    }
    if (c.vbr && c.vbr->at_grid_edge) {
      std::fprintf(stderr, "hector performance: %g kg, %g m: Vbr at the edge of the feasible grid\n",
                   c.request.gross_mass_kg, c.request.altitude_m);
    }
  }
  if (!study.ceilings.empty()) {
    std::printf("\n%8s %8s %10s %10s %-14s %17s\n", "kg", "ISA+K", "OGE_m", "IGE_m", "limited_by",
                "OGE_m at -5/+5 %");
  }
  for (const auto& c : study.ceilings) {
    std::printf("%8.0f %8.0f %10s %10s %-14s %8s/%s\n", c.request.gross_mass_kg, c.request.isa_dev_K,
                Cell(c.oge.altitude_m.has_value(), c.oge.altitude_m.value_or(0.0), 0).c_str(),
                Cell(c.ige.altitude_m.has_value(), c.ige.altitude_m.value_or(0.0), 0).c_str(),
                c.limited_by.empty() ? "-" : c.limited_by.c_str(),
                Cell(c.oge_power_minus5.altitude_m.has_value(), c.oge_power_minus5.altitude_m.value_or(0.0), 0).c_str(),
                Cell(c.oge_power_plus5.altitude_m.has_value(), c.oge_power_plus5.altitude_m.value_or(0.0), 0).c_str());
  }
  if (!out.json_path.empty()) {
    std::ofstream f(out.json_path);
    if (!(f << results::PerformanceResultJson(loaded, result) << "\n")) {
      std::fprintf(stderr, "hector performance: cannot write %s\n", out.json_path.c_str());
      return kExitInvalid;
    }
  }
  if (!out.csv_path.empty()) {
    std::ofstream f(out.csv_path);
    if (!(f << csv.str())) {
      std::fprintf(stderr, "hector performance: cannot write %s\n", out.csv_path.c_str());
      return kExitInvalid;
    }
  }
  if (!out.plots_dir.empty()) {
    try {
      auto images = mission::WritePerformancePlots(study.curves, out.plots_dir);
      if (!study.ceilings.empty()) images.push_back(mission::WriteCeilingPlot(study.ceilings, out.plots_dir));
      for (const auto& path : images) {
        std::fprintf(stderr, "hector performance: wrote %s\n", path.string().c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hector performance: plots: %s\n", e.what());
      return kExitInvalid;
    }
  }
  std::fflush(stdout);
  return kExitOk;
}

int Run(const PerformanceArgs& args, const dds::CommonFlags& flags) {
  const std::string run_id = RandomUuid();
  doc::MissionBundle bundle;
  try {
    if (!args.study.empty()) {
      bundle = job::BuildStudyBundleFromFile(args.study, run_id);
    } else {
      if (args.aircraft.empty()) {
        std::fprintf(stderr, "hector performance: --aircraft FILE or --study FILE is required\n");
        return kExitUsage;
      }
      doc::SpeedGrid grid;
      std::string error;
      if (!ParseRange(args.speed_kt, grid, error)) {
        std::fprintf(stderr, "hector performance: %s\n", error.c_str());
        return kExitUsage;
      }
      bundle = job::BuildStudyBundle("<flags>", StudyTextFromFlags(args, grid), run_id);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector performance: %s\n", e.what());
    return kExitInvalid;
  }
  job::LoadedStudy loaded;
  job::StudyResult result;
  try {
    loaded = job::LoadStudy(bundle);
    result = RunStudyWhereAsked(bundle, loaded,
                                {"hector performance", args.in_process, args.services, args.replicas,
                                 args.timeout_s, args.out.quiet, run_id},
                                flags);
  } catch (const Interrupted&) {
    throw;  // exit 130, the job cancelled
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector performance: %s\n", e.what());
    return kExitInvalid;
  }
  if (!result.performance) {
    std::fprintf(stderr, "hector performance: the result is a %s, not a performance study\n",
                 result.kind.c_str());
    return kExitInvalid;
  }
  return OutputPerformance(args.out, loaded, result);
}

}  // namespace

int WritePerformanceResult(const ResultPaths& paths, const job::LoadedStudy& loaded, const job::StudyResult& result) {
  return OutputPerformance(paths, loaded, result);
}

void AddPerformanceCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto args = std::make_shared<PerformanceArgs>();
  auto* cmd = app.add_subcommand(
      "performance",
      "performance charts: fuel flow, specific range, Vbe, Vbr, maximum speed and climb versus "
      "airspeed; hover ceilings");
  auto* study = cmd->add_option("--study", args->study, "a hector.doc.PerformanceStudy document");
  auto* aircraft =
      cmd->add_option("--aircraft", args->aircraft, "aircraft document (its powerplant.engine is used)");
  std::vector<CLI::Option*> defining = {aircraft};
  defining.push_back(
      cmd->add_option("--gross-kg", args->gross_kg, "gross masses, kg (list; default operating mass)")
          ->delimiter(','));
  defining.push_back(cmd->add_option("--altitude-m", args->altitude_m, "geometric altitudes above MSL, m (list)")
                         ->delimiter(',')
                         ->capture_default_str());
  defining.push_back(
      cmd->add_option("--isa-dev-K", args->isa_dev_K, "ISA temperature deviation of the curves, K")
          ->capture_default_str());
  defining.push_back(cmd->add_option("--speed-kt", args->speed_kt, "true-airspeed grid MIN:STEP:MAX, kt")
                         ->capture_default_str());
  defining.push_back(cmd->add_option("--ceiling-isa-dev-K", args->ceiling_isa_dev_K,
                                     "ISA deviations of the hover ceilings, K (list)")
                         ->delimiter(',')
                         ->capture_default_str());
  for (auto* o : defining) study->excludes(o);
  cmd->add_option("--json", args->out.json_path, "write the curves and ceilings as JSON");
  cmd->add_option("--csv", args->out.csv_path, "write every grid point as CSV");
  cmd->add_option("--plots", args->out.plots_dir,
                  "write fuel-flow, specific-range and hover-ceiling plots (gnuplot SVG) here");
  AddWhereFlags(cmd, args->in_process, args->services, args->replicas, args->timeout_s, args->out.quiet, "study");
  cmd->callback([&run, &flags, args] { run = [&flags, args] { return Run(*args, flags); }; });
}

}  // namespace hector::cli
