// `hector trim calibrate`: the single airframe calibration of methodology §2.1 — the drag-area
// increment Δf tuned on measured fuel flow (the flight manual's level-flight line) through the
// whole chain exactly as the mission loop couples it: trim at the flight state and gross mass,
// power per engine, one engine at the flight Mach and ambient state (mission::EvaluateFlightPoints),
// intake momentum drag as the aircraft document sets it. Least squares on the relative fuel-flow
// error, a coarse scan of the bracket and a golden-section refinement around its minimum. Runs
// in-process (no DDS participant). Prints the per-point table and the drag_area_calibration block;
// --out writes the block to a file, or replaces it in place when --out is the aircraft document.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "hector/common/sha256.hpp"
#include "hector/common/units.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/mission/level_flight.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "mission_job.hpp"
#include "trim_calibrate.hpp"

namespace hector::cli {

using units::kMetresPerSecondPerKnot;
using units::kWattsPerHorsepower;

std::string ReplaceTopLevelBlock(const std::string& text, const std::string& block_name,
                                 const std::string& block_text, std::string& error) {
  // Finds "block_name {" at the start of a line (top level), matches its braces outside strings
  // and comments, and replaces the block together with the comment lines directly above it.
  std::size_t pos = 0;
  while (true) {
    pos = text.find(block_name, pos);
    if (pos == std::string::npos) {
      // Not present: append.
      return text + (text.empty() || text.back() == '\n' ? "" : "\n") + block_text;
    }
    const bool line_start = pos == 0 || text[pos - 1] == '\n';
    std::size_t after = pos + block_name.size();
    while (after < text.size() && (text[after] == ' ' || text[after] == '\t')) ++after;
    if (line_start && after < text.size() && text[after] == '{') break;
    pos += block_name.size();
  }
  int depth = 0;
  bool in_string = false, in_comment = false;
  char quote = 0;
  std::size_t end = std::string::npos;
  for (std::size_t i = pos; i < text.size(); ++i) {
    const char c = text[i];
    if (in_comment) {
      if (c == '\n') in_comment = false;
      continue;
    }
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == quote) {
        in_string = false;
      }
      continue;
    }
    if (c == '#') in_comment = true;
    if (c == '"' || c == '\'') in_string = true, quote = c;
    if (c == '{') ++depth;
    if (c == '}' && --depth == 0) {
      end = i + 1;
      break;
    }
  }
  if (end == std::string::npos) {
    error = block_name + ": unbalanced braces";
    return text;
  }
  if (end < text.size() && text[end] == '\n') ++end;
  // The comment lines directly above the block describe it: the new block brings its own.
  std::size_t start = pos;  // a line start; the line above ends at text[start - 1] == '\n'
  while (start > 0) {
    const std::size_t nl = start >= 2 ? text.rfind('\n', start - 2) : std::string::npos;
    const std::size_t line_begin = nl == std::string::npos ? 0 : nl + 1;
    if (text[line_begin] != '#') break;
    start = line_begin;
  }
  return text.substr(0, start) + block_text + text.substr(end);
}

namespace {

struct TrimCalibrateArgs {
  std::string aircraft;
  std::string engine;
  std::string reference;
  double speed_kt_min = 70.0;
  double speed_kt_max = 117.5;
  double gross_kg = 2300.0;
  double altitude_m = 0.0;
  double isa_dev_K = 0.0;
  double bracket_lo_m2 = 0.0;
  double bracket_hi_m2 = 3.0;
  std::string out;
};

/// The chain at one Δf, in-process: a trim port on a copy of the aircraft with that Δf and the
/// engine port, exactly as `hector run --in-process` builds them.
class Chain {
 public:
  Chain(trim::AircraftModel aircraft, engine::EngineModel engine)
      : aircraft_(std::move(aircraft)),
        engine_(std::make_shared<const engine::EngineModel>(std::move(engine))) {}

  std::vector<mission::FlightPointAnswer> Evaluate(double delta_f_m2,
                                                   const std::vector<mission::FlightPointQuery>& q) {
    auto a = std::make_shared<trim::AircraftModel>(aircraft_);
    a->delta_drag_area_m2 = delta_f_m2;
    v1::ModelRef ref;
    ref.kind("aircraft");
    ref.name("calibration");
    auto trim = job::MakeInProcessTrimPort(a, ref);
    v1::ModelRef eref;
    eref.kind("engine");
    eref.name(engine_->definition.name);
    auto eng = job::MakeInProcessEnginePort(engine_, eref);
    ++evaluations_;
    return mission::EvaluateFlightPoints(*trim, *eng, a->power.engine_count, q);
  }
  int evaluations() const { return evaluations_; }

 private:
  trim::AircraftModel aircraft_;
  std::shared_ptr<const engine::EngineModel> engine_;
  int evaluations_ = 0;
};

struct Fit {
  double cost = std::numeric_limits<double>::infinity();  // sum of squared relative errors
  std::vector<mission::FlightPointAnswer> answers;
  std::string failure;  // a point that did not evaluate
};

int RunTrimCalibrate(const TrimCalibrateArgs& args) {
  auto loaded = trim::LoadAircraftModel(args.aircraft);
  for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!loaded.aircraft) return kExitInvalid;
  auto engine = engine::LoadEngineModel(args.engine);
  for (const auto& d : engine.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!engine.engine) return kExitInvalid;
  std::string error;
  const auto reference = mission::ReadFuelFlowReference(args.reference, error);
  if (!reference) {
    std::fprintf(stderr, "hector trim calibrate: %s\n", error.c_str());
    return kExitInvalid;
  }
  if (!(args.speed_kt_min <= args.speed_kt_max)) {
    std::fprintf(stderr, "hector trim calibrate: --speed-kt-min %g must not exceed --speed-kt-max %g\n",
                 args.speed_kt_min, args.speed_kt_max);
    return kExitUsage;
  }
  if (!(args.gross_kg > 0.0)) {
    std::fprintf(stderr, "hector trim calibrate: --gross-kg %g must be > 0\n", args.gross_kg);
    return kExitUsage;
  }
  if (!(args.bracket_lo_m2 >= 0.0 && args.bracket_hi_m2 > args.bracket_lo_m2)) {
    std::fprintf(stderr, "hector trim calibrate: --bracket-m2 needs 0 <= low < high (got %g:%g)\n",
                 args.bracket_lo_m2, args.bracket_hi_m2);
    return kExitUsage;
  }
  std::vector<mission::FlightPointQuery> all;
  std::vector<bool> fitted;
  for (const auto& p : *reference) {
    mission::FlightPointQuery q;
    q.airspeed_m_per_s = p.airspeed_kt * kMetresPerSecondPerKnot;
    q.altitude_m = args.altitude_m;
    q.isa_dev_K = args.isa_dev_K;
    q.gross_mass_kg = args.gross_kg;
    all.push_back(q);
    fitted.push_back(p.airspeed_kt >= args.speed_kt_min - 1e-9 &&
                     p.airspeed_kt <= args.speed_kt_max + 1e-9);
  }
  std::vector<mission::FlightPointQuery> fit_q;
  std::vector<double> fit_ref;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (fitted[i]) fit_q.push_back(all[i]), fit_ref.push_back((*reference)[i].fuel_flow_kg_per_h);
  }
  if (fit_q.empty()) {
    std::fprintf(stderr, "hector trim calibrate: %s has no point in %g-%g kt\n", args.reference.c_str(),
                 args.speed_kt_min, args.speed_kt_max);
    return kExitInvalid;
  }
  Chain chain(*loaded.aircraft, *engine.engine);
  auto fit = [&](double df) {
    Fit f;
    f.answers = chain.Evaluate(df, fit_q);
    double s = 0.0;
    for (std::size_t i = 0; i < f.answers.size(); ++i) {
      const auto& a = f.answers[i];
      if (!a.ok) {
        char text[200];
        std::snprintf(text, sizeof text, "delta f %.4f m2, %.1f kt: ", df,
                      fit_q[i].airspeed_m_per_s / kMetresPerSecondPerKnot);
        f.failure = text + a.message;
        return f;
      }
      s += std::pow(a.fuel_flow_kg_per_s * 3600.0 / fit_ref[i] - 1.0, 2);
    }
    f.cost = s;
    return f;
  };
  // Coarse scan (the cost is smooth and, with fuel flow rising monotonically with Δf, unimodal),
  // then golden section on the cell around the smallest cost.
  constexpr int kScan = 12;
  std::vector<double> xs, js;
  for (int i = 0; i <= kScan; ++i) {
    const double x = args.bracket_lo_m2 + (args.bracket_hi_m2 - args.bracket_lo_m2) * i / kScan;
    const auto f = fit(x);
    if (!f.failure.empty()) std::fprintf(stderr, "hector trim calibrate: not evaluated at %s\n", f.failure.c_str());
    xs.push_back(x);
    js.push_back(f.cost);
  }
  const auto best = static_cast<std::size_t>(std::min_element(js.begin(), js.end()) - js.begin());
  if (!std::isfinite(js[best])) {
    std::fprintf(stderr, "hector trim calibrate: no delta f in %g-%g m2 evaluates every point\n",
                 args.bracket_lo_m2, args.bracket_hi_m2);
    return kExitInvalid;
  }
  if (best == 0 && args.bracket_lo_m2 > 0.0) {
    std::fprintf(stderr, "hector trim calibrate: the minimum is at the bracket's low end %g m2: widen --bracket-m2\n",
                 xs[0]);
    return kExitInvalid;
  }
  if (best + 1 == xs.size()) {
    std::fprintf(stderr, "hector trim calibrate: the minimum is at the bracket's high end %g m2: widen --bracket-m2\n",
                 xs.back());
    return kExitInvalid;
  }
  double lo = xs[best == 0 ? 0 : best - 1], hi = xs[best + 1];
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double j1 = fit(x1).cost, j2 = fit(x2).cost;
  int iterations = 0;
  while (hi - lo > 1e-5 && iterations < 60) {
    ++iterations;
    if (j1 <= j2) {
      hi = x2, x2 = x1, j2 = j1;
      x1 = hi - g * (hi - lo);
      j1 = fit(x1).cost;
    } else {
      lo = x1, x1 = x2, j1 = j2;
      x2 = lo + g * (hi - lo);
      j2 = fit(x2).cost;
    }
  }
  // Rounded to 0.0001 m2 (the document's precision); the table is evaluated at the rounded value.
  const double df = std::round(0.5 * (lo + hi) * 1e4) / 1e4;
  if (df <= args.bracket_lo_m2 + 1e-4 && args.bracket_lo_m2 == 0.0 && best == 0) {
    std::fprintf(stderr, "hector trim calibrate: the least-squares delta f is at 0 m2 (no increment needed); "
                         "the table shows delta f = 0\n");
  }
  const auto final_all = chain.Evaluate(df, all);

  std::printf("hector trim calibrate: %s, engine %s, reference %s\n", args.aircraft.c_str(),
              args.engine.c_str(), args.reference.c_str());
  std::printf("  %g kg, %g m ISA%+g K, fit over %g-%g kt (%zu points), delta f %.4f m2 "
              "(scan %g-%g m2, %d golden-section steps, %d chain evaluations)\n",
              args.gross_kg, args.altitude_m, args.isa_dev_K, args.speed_kt_min, args.speed_kt_max,
              fit_q.size(), df, args.bracket_lo_m2, args.bracket_hi_m2, iterations, chain.evaluations());
  std::printf("  %7s %9s %9s %8s %9s %9s %6s %s\n", "V_kt", "ref_kg/h", "model", "diff_%", "P_tot_kW",
              "P_eng_hp", "fitted", "status");
  double ss = 0.0, ss_all = 0.0, worst_all = 0.0;
  int n_all = 0;
  std::vector<FuelFlowResidual> residuals;
  for (std::size_t i = 0; i < final_all.size(); ++i) {
    const auto& a = final_all[i];
    const auto& r = (*reference)[i];
    if (!a.ok) {
      std::printf("  %7.1f %9.1f %9s %8s %9s %9s %6s %s\n", r.airspeed_kt, r.fuel_flow_kg_per_h, "-", "-",
                  "-", "-", fitted[i] ? "yes" : "no", a.message.c_str());
      if (fitted[i]) {
        std::fprintf(stderr, "hector trim calibrate: the fitted point %.1f kt does not evaluate at %.4f m2: %s\n",
                     r.airspeed_kt, df, a.message.c_str());
        return kExitInvalid;
      }
      continue;
    }
    const double model = a.fuel_flow_kg_per_s * 3600.0;
    const double e = model / r.fuel_flow_kg_per_h - 1.0;
    ss_all += e * e, ++n_all, worst_all = std::max(worst_all, std::abs(e));
    if (fitted[i]) {
      ss += e * e;
      residuals.push_back({r.airspeed_kt, r.fuel_flow_kg_per_h, model, e});
    }
    std::printf("  %7.1f %9.1f %9.1f %+8.2f %9.1f %9.1f %6s %s\n", r.airspeed_kt, r.fuel_flow_kg_per_h,
                model, e * 100.0, a.trim.total_power_W / 1e3, a.per_engine_power_W / kWattsPerHorsepower,
                fitted[i] ? "yes" : "no", a.trim.flags ? ("flags " + std::to_string(a.trim.flags)).c_str() : "ok");
  }
  const double rms = std::sqrt(ss / static_cast<double>(residuals.size()));
  std::printf("  RMS relative error: fitted points %.2f %%, all %d points %.2f %% (worst %.2f %%)\n",
              rms * 100.0, n_all, std::sqrt(ss_all / std::max(1, n_all)) * 100.0, worst_all * 100.0);

  std::ifstream ref_in(args.reference, std::ios::binary);
  std::stringstream ref_text;
  ref_text << ref_in.rdbuf();
  std::ifstream eng_in(args.engine, std::ios::binary);
  std::stringstream eng_text;
  eng_text << eng_in.rdbuf();
  DragAreaCalibrationBlock block;
  block.delta_drag_area_m2 = df;
  block.reference_file = std::filesystem::path(args.reference).filename().string();
  block.reference_sha256 = Sha256Hex(ref_text.str());
  block.engine = engine.engine->definition.name + " " + Sha256Hex(engine.resolved_text);
  block.speed_min_kt = args.speed_kt_min;
  block.speed_max_kt = args.speed_kt_max;
  block.gross_mass_kg = args.gross_kg;
  block.altitude_m = args.altitude_m;
  block.isa_dev_K = args.isa_dev_K;
  block.rms_relative_error = rms;
  block.residuals = residuals;
  const std::string text = DragAreaCalibrationText(block);
  if (args.out.empty()) {
    std::printf("\n%s", text.c_str());
    return kExitOk;
  }
  std::error_code ec;
  const bool in_place = std::filesystem::equivalent(args.out, args.aircraft, ec);
  std::string content = text;
  if (in_place) {
    std::ifstream in(args.aircraft, std::ios::binary);
    std::stringstream doc;
    doc << in.rdbuf();
    std::string err;
    content = ReplaceTopLevelBlock(doc.str(), "drag_area_calibration", text, err);
    if (!err.empty()) {
      std::fprintf(stderr, "hector trim calibrate: %s: %s; not written\n", args.aircraft.c_str(), err.c_str());
      return kExitInvalid;
    }
    // The document must still load before it is replaced.
    auto check = trim::ParseAircraftModel(args.aircraft, content);
    if (!check.aircraft) {
      for (const auto& d : check.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
      std::fprintf(stderr, "hector trim calibrate: the updated document does not load; not written\n");
      return kExitInvalid;
    }
  }
  std::ofstream f(args.out, std::ios::binary | std::ios::trunc);
  if (!f || !(f << content)) {
    std::fprintf(stderr, "hector trim calibrate: cannot write %s\n", args.out.c_str());
    return kExitInvalid;
  }
  std::printf("  %s %s\n", in_place ? "drag_area_calibration replaced in" : "written to", args.out.c_str());
  return kExitOk;
}

}  // namespace

std::string DragAreaCalibrationText(const DragAreaCalibrationBlock& b) {
  std::ostringstream o;
  char num[64];
  auto f = [&](double v) {
    std::snprintf(num, sizeof num, "%.10g", v);
    return std::string(num);
  };
  o << "# The single airframe calibration (methodology §2.1), written by `hector trim calibrate`:\n"
       "# least squares on the relative fuel-flow error (both engines) against the reference through\n"
       "# the trim -> engine chain as the mission loop couples it. Residuals per fitted point below.\n";
  o << "drag_area_calibration {\n";
  o << "  delta_drag_area_m2: " << f(b.delta_drag_area_m2) << "\n";
  o << "  tuned_on: \"fuel_flow_kg_per_h of " << b.reference_file << " (both engines, ISA"
    << (b.isa_dev_K >= 0 ? "+" : "") << f(b.isa_dev_K) << " K, " << f(b.altitude_m) << " m, "
    << f(b.gross_mass_kg) << " kg)\"\n";
  o << "  speed_min_kt: " << f(b.speed_min_kt) << "\n";
  o << "  speed_max_kt: " << f(b.speed_max_kt) << "\n";
  o << "  procedure: \"hector trim calibrate: coarse scan and golden section on sum (Wf_model/Wf_ref - 1)^2 "
       "over the reference points in the speed range; trim -> power per engine -> engine at the "
       "flight Mach and ambient state, intake momentum drag as this document sets it\"\n";
  o << "  reference_file: \"" << b.reference_file << "\"\n";
  o << "  reference_sha256: \"" << b.reference_sha256 << "\"\n";
  o << "  gross_mass_kg: " << f(b.gross_mass_kg) << "\n";
  o << "  altitude_m: " << f(b.altitude_m) << "\n";
  o << "  isa_dev_K: " << f(b.isa_dev_K) << "\n";
  o << "  engine: \"" << b.engine << "\"\n";
  std::snprintf(num, sizeof num, "%.6f", b.rms_relative_error);
  o << "  rms_relative_error: " << num << "\n";
  for (const auto& r : b.residuals) {
    char model[32], error[32];
    std::snprintf(model, sizeof model, "%.2f", r.model_kg_per_h);
    std::snprintf(error, sizeof error, "%.5f", r.relative_error);
    o << "  residuals { airspeed_kt: " << f(r.airspeed_kt) << " reference_kg_per_h: "
      << f(r.reference_kg_per_h) << " model_kg_per_h: " << model << " relative_error: " << error
      << " }\n";
  }
  o << "}\n";
  return o.str();
}

void AddTrimCalibrateCommand(CLI::App& trim, std::function<int()>& run) {
  auto args = std::make_shared<TrimCalibrateArgs>();
  auto* cmd = trim.add_subcommand(
      "calibrate", "tune the drag-area increment on measured fuel flow (trim -> engine chain)");
  cmd->add_option("--aircraft", args->aircraft, "aircraft document")->required();
  cmd->add_option("--engine", args->engine, "engine document")->required();
  cmd->add_option("--fuel-flow-reference", args->reference,
                  "CSV with airspeed_kt and fuel_flow_kg_per_h (both engines)")
      ->required();
  cmd->add_option("--speed-kt-min", args->speed_kt_min, "lowest airspeed fitted, kt")->capture_default_str();
  cmd->add_option("--speed-kt-max", args->speed_kt_max, "highest airspeed fitted, kt")->capture_default_str();
  cmd->add_option("--gross-kg", args->gross_kg, "gross mass of the reference, kg")->capture_default_str();
  cmd->add_option("--altitude-m", args->altitude_m, "geometric altitude of the reference, m")
      ->capture_default_str();
  cmd->add_option("--isa-dev-K", args->isa_dev_K, "ISA deviation of the reference, K")->capture_default_str();
  cmd->add_option_function<std::string>(
         "--bracket-m2",
         [args](const std::string& s) {
           const auto colon = s.find(':');
           if (colon == std::string::npos) throw CLI::ValidationError("--bracket-m2", "LOW:HIGH required");
           args->bracket_lo_m2 = std::stod(s.substr(0, colon));
           args->bracket_hi_m2 = std::stod(s.substr(colon + 1));
         },
         "delta f search bracket LOW:HIGH, m2 (default 0:3)");
  cmd->add_option("--out", args->out,
                  "write the drag_area_calibration block here (the aircraft document itself: replace "
                  "the block in place)");
  cmd->callback([&run, args] { run = [args] { return RunTrimCalibrate(*args); }; });
}

}  // namespace hector::cli
