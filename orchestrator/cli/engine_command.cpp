// `hector engine`: off-design points of a turboshaft, through the engine service (default) or
// in-process; `hector engine calibrate`: solves the design-point calibration knobs and writes
// them to the engine's calibration file. Both paths of `hector engine` build the same
// v1::EngineRequest from the same resolved model text and run the same SolveEngineBatch, so the
// numbers are identical.
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "service_call.hpp"
#include "engine_msgsPubSubTypes.h"
#include "engine_wire.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/units.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/convert.hpp"
#include "hector/dds/request_client.hpp"
#include "hector/engine/calibration.hpp"
#include "hector/engine/engine_loader.hpp"

namespace hector::cli {

namespace {

using units::kWattsPerHorsepower;
constexpr double kPi = 3.14159265358979323846;

struct EngineArgs {
  std::string engine;
  std::vector<double> powers_hp;
  double altitude_m = 0.0;
  double mach = 0.0;
  double isa_dev_K = 0.0;
  bool json = false;
  bool in_process = false;
  double timeout_s = 30.0;
};

struct EngineCalibrateArgs {
  std::string engine;
  std::string out;
};

nlohmann::ordered_json ComponentJson(const v1::ComponentPoint& c) {
  nlohmann::ordered_json j = {{"name", c.name()},
                              {"corrected_speed", c.corrected_speed()},
                              {"corrected_flow_kg_per_s", c.corrected_flow_kg_per_s()},
                              {"pressure_ratio", c.pressure_ratio()},
                              {"efficiency", c.efficiency()},
                              {"beta", c.beta()}};
  if (std::isfinite(c.surge_margin())) j["surge_margin"] = c.surge_margin();
  return j;
}

// Distance to each limit of the model (positive = inside); limits without a value are omitted.
nlohmann::ordered_json MarginsJson(const engine::EngineModel& m, const v1::EnginePointResult& p) {
  const auto& lim = m.definition.limits;
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (lim.t4_max_K > 0.0) j["t4_K"] = lim.t4_max_K - p.t4_K();
  if (std::isfinite(m.tot_limit_K)) j["tot_K"] = m.tot_limit_K - p.tot_K();
  j["n1_pct"] = lim.n1_max_pct - p.n1_pct();
  if (lim.torque_max_N_m > 0.0) {
    const double omega = 2.0 * kPi * m.definition.output_shaft_rpm / 60.0;
    j["torque_N_m"] = lim.torque_max_N_m - p.shaft_power_W() / omega;
  }
  double sm = INFINITY;
  for (const auto& c : p.components()) {
    if (std::isfinite(c.surge_margin())) sm = std::min(sm, c.surge_margin());
  }
  if (std::isfinite(sm)) j["surge_margin"] = sm - lim.surge_margin_min;
  return j;
}

// Handling-bleed fraction of the first compressor's exit flow, recovered exactly from the wire
// values: liner air W3 = (1 - bypass fraction) (1 - bleed) W2.
double BleedFraction(const engine::EngineModel& m, const v1::EnginePointResult& p) {
  const double fb = m.definition.calibration.bypass_fraction;
  if (!m.definition.handling_bleed.present() || !(p.inlet_flow_kg_per_s() > 0.0)) return 0.0;
  const double b = 1.0 - p.w3_kg_per_s() / ((1.0 - fb) * p.inlet_flow_kg_per_s());
  return std::abs(b) < 1e-12 ? 0.0 : b;
}

nlohmann::ordered_json PointJson(const engine::EngineModel& m, const v1::EnginePointResult& p) {
  nlohmann::ordered_json comps = nlohmann::ordered_json::array();
  for (const auto& c : p.components()) comps.push_back(ComponentJson(c));
  return {{"shaft_power_hp", p.shaft_power_W() / kWattsPerHorsepower},
          {"fuel_flow_kg_per_s", p.fuel_flow_kg_per_s()},
          {"inlet_flow_kg_per_s", p.inlet_flow_kg_per_s()},
          {"sfc_ug_per_J", p.sfc_kg_per_J() * 1e9},
          {"p3_Pa", p.p3_Pa()},
          {"t3_K", p.t3_K()},
          {"w3_kg_per_s", p.w3_kg_per_s()},
          {"t4_K", p.t4_K()},
          {"tot_K", p.tot_K()},
          {"opr", p.opr()},
          {"n1_rpm", p.n1_rpm()},
          {"n1_pct", p.n1_pct()},
          {"bleed_fraction", BleedFraction(m, p)},
          {"components", comps},
          {"margins", MarginsJson(m, p)},
          {"converged", p.converged()},
          {"iterations", p.iterations()},
          {"flags", p.flags()},
          {"message", p.summary().message()}};
}

int Print(const EngineArgs& args, const engine::EngineModel& m, const v1::EngineReply& reply) {
  if (args.json) {
    nlohmann::ordered_json out = {{"points", nlohmann::ordered_json::array()}};
    for (const auto& p : reply.points()) {
      if (p.status().code() == v1::kOk) {
        out["points"].push_back(PointJson(m, p));
      } else {  // a failed point carries its request and its reason, no numbers
        out["points"].push_back({{"shaft_power_hp", p.shaft_power_W() / kWattsPerHorsepower},
                                 {"converged", false},
                                 {"status", std::string(ToString(dds::FromWire(p.status().code())))},
                                 {"message", p.status().message()}});
      }
    }
    std::cout << out.dump(2) << std::endl;
  } else {
    std::printf("%8s %9s %8s %8s %9s %7s %7s %7s %7s %6s %7s %6s %5s %s\n", "P_hp", "Wf_kg/s",
                "W2_kg/s", "SFC_ug/J", "P3_kPa", "T3_K", "W3", "T4_K", "TOT_K", "OPR", "N1_rpm",
                "N1_%", "flags", "converged");
    for (const auto& p : reply.points()) {
      if (p.status().code() != v1::kOk) {  // no numbers for a point that failed: its reason below
        std::printf("%8.1f %9s %8s %8s %9s %7s %7s %7s %7s %6s %7s %6s %5u %s\n",
                    p.shaft_power_W() / kWattsPerHorsepower, "-", "-", "-", "-", "-", "-", "-",
                    "-", "-", "-", "-", p.flags(), "NO");
        continue;
      }
      std::printf("%8.1f %9.5f %8.4f %8.2f %9.1f %7.1f %7.4f %7.1f %7.1f %6.3f %7.0f %6.2f %5u %s\n",
                  p.shaft_power_W() / kWattsPerHorsepower, p.fuel_flow_kg_per_s(),
                  p.inlet_flow_kg_per_s(), p.sfc_kg_per_J() * 1e9, p.p3_Pa() / 1e3, p.t3_K(),
                  p.w3_kg_per_s(), p.t4_K(), p.tot_K(), p.opr(), p.n1_rpm(), p.n1_pct(), p.flags(),
                  p.converged() ? "yes" : "NO");
      for (const auto& c : p.components()) {
        std::printf("    %-24s Nc %6.4f  Wc %7.4f kg/s  PR %6.4f  eff %6.4f  beta %6.4f", c.name().c_str(),
                    c.corrected_speed(), c.corrected_flow_kg_per_s(), c.pressure_ratio(),
                    c.efficiency(), c.beta());
        if (std::isfinite(c.surge_margin())) std::printf("  SM %6.4f", c.surge_margin());
        std::printf("\n");
      }
      const auto margins = MarginsJson(m, p);
      std::printf("    margins:");
      for (const auto& [k, v] : margins.items()) std::printf(" %s %.4g", k.c_str(), v.get<double>());
      std::printf("\n");
      if (m.definition.handling_bleed.present()) {
        std::printf("    handling bleed %.4f of the %s exit flow\n", BleedFraction(m, p),
                    m.definition.compressors.front().name.c_str());
      }
      if (p.flags() != 0) std::printf("    %s\n", p.summary().message().c_str());
    }
  }
  for (std::size_t i = 0; i < reply.points().size(); ++i) {
    const auto& s = reply.points()[i].status();
    if (s.code() != v1::kOk) std::fprintf(stderr, "hector engine: %s\n", s.message().c_str());
  }
  return reply.status().code() == v1::kOk ? kExitOk : kExitInvalid;
}

int Run(const EngineArgs& args, const dds::CommonFlags& flags) {
  if (args.powers_hp.empty()) {
    std::fprintf(stderr, "hector engine: --power-hp LIST is required\n");
    return kExitUsage;
  }
  // The model is the resolved text (document + calibration + maps); in-process parses the same
  // text the service receives.
  auto resolved = engine::ResolveEngineDocument(args.engine);
  for (const auto& d : resolved.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!resolved.ok()) return kExitInvalid;
  auto loaded = engine::ParseEngineModel(args.engine, resolved.text);
  for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!loaded.engine) return kExitInvalid;
  v1::EngineRequest request;
  for (double hp : args.powers_hp) {
    v1::EnginePointRequest p;
    p.shaft_power_W(hp * kWattsPerHorsepower);
    p.altitude_m(args.altitude_m);
    p.mach(args.mach);
    p.isa_dev_K(args.isa_dev_K);
    request.points().push_back(p);
  }
  if (args.in_process) {
    v1::EngineReply reply;
    reply.status(dds::ToWire(engine::SolveEngineBatch(*loaded.engine, request, reply)));
    return Print(args, *loaded.engine, reply);
  }
  const ServiceCall call{"hector engine",           "engine",
                         "hector-engine",           dds::topics::kEngineRequest,
                         dds::topics::kEngineReply, args.timeout_s};
  return CallService<v1::EngineRequest, v1::EngineRequestPubSubType, v1::EngineReply,
                     v1::EngineReplyPubSubType>(
      flags, call, std::move(request),
      [&](dds::ModelHolder& holder, v1::EngineRequest& r) {
        r.engine(holder.Add("engine", resolved.name, resolved.text));
      },
      [&](const v1::EngineReply& reply) { return Print(args, *loaded.engine, reply); });
}

std::string Today() {
  std::time_t t = std::time(nullptr);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
  return buf;
}

int RunEngineCalibrate(const EngineCalibrateArgs& args) {
  auto setup = engine::LoadCalibrationSetup(args.engine);
  for (const auto& d : setup.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!setup.definition) return kExitInvalid;
  engine::CalibrationResult r;
  try {
    r = engine::Calibrate(*setup.definition, setup.targets);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector engine calibrate: %s\n", e.what());
    return kExitInvalid;
  }
  const auto& s = r.model.design;
  std::printf("calibration of %s: %s\n", setup.definition->name.c_str(),
              r.summary.BriefReport().c_str());
  std::printf("  bypass_fraction   %.6f  (bounds 0-0.20, re-entry %s)\n", r.knobs.bypass_fraction,
              engine::ToString(r.knobs.reentry));
  std::printf("  efficiency_scale  %.6f  (bounds 0.92-1.00)\n", r.knobs.efficiency_scale);
  std::printf("  intake_recovery   %.6f  (fixed, bounds 0.98-1.00)\n", r.knobs.intake_recovery);
  if (s.shaft_power_W > 0.0) {
    std::printf("  design point: %.3f hp, SFC %.4f ug/J, fuel %.6f kg/s, TOT (T45) %.1f K, "
                "T41 %.1f K, OPR %.4f\n",
                s.shaft_power_W / kWattsPerHorsepower, s.fuel_flow_kg_per_s / s.shaft_power_W * 1e9,
                s.fuel_flow_kg_per_s, s.tt45_K, s.tt41_K, s.opr);
  }
  if (!r.model.definition.name.empty()) {
    std::printf("  TOT limit used by the limit checks: %.1f K (%s)\n", r.model.tot_limit_K,
                r.model.tot_limit_relative ? "the model's design TOT: it differs from the red "
                                             "line by more than the threshold"
                                           : "the real red line");
  }
  if (r.summary.status != engine::Summary::Status::kConverged || !r.inside_bounds) {
    std::fprintf(stderr, "hector engine calibrate: not written (%s)\n", r.summary.message.c_str());
    return kExitInvalid;
  }
  const std::string out = args.out.empty() ? setup.calibration_path : args.out;
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  if (!f) {
    std::fprintf(stderr, "hector engine calibrate: cannot write %s\n", out.c_str());
    return kExitInvalid;
  }
  f << engine::CalibrationDocumentText(setup.definition->name, r, Today());
  std::printf("  written to %s\n", out.c_str());
  return kExitOk;
}

}  // namespace

void AddEngineCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto args = std::make_shared<EngineArgs>();
  auto* cmd = app.add_subcommand("engine", "turboshaft off-design points (and calibration)");
  cmd->add_option("--engine", args->engine, "engine document");
  cmd->add_option("--power-hp", args->powers_hp, "shaft power per engine, hp (list)")
      ->delimiter(',')->check(FiniteNumber());
  cmd->add_option("--altitude-m", args->altitude_m, "geometric altitude above MSL, m")->check(FiniteNumber());
  cmd->add_option("--mach", args->mach, "flight (intake) Mach number")->check(FiniteNumber());
  cmd->add_option("--isa-dev-K", args->isa_dev_K, "ISA temperature deviation, K")->check(FiniteNumber());
  cmd->add_option("--timeout", args->timeout_s, "reply timeout through the service, s")
      ->capture_default_str()->check(FiniteNumber());
  cmd->add_flag("--json", args->json, "JSON on stdout");
  cmd->add_flag("--in-process", args->in_process, "run the engine core here (no DDS participant)");
  auto cal = std::make_shared<EngineCalibrateArgs>();
  auto* calibrate = cmd->add_subcommand(
      "calibrate", "solve the design-point calibration knobs and write the calibration file");
  calibrate->add_option("--engine", cal->engine, "engine document")->required();
  calibrate->add_option("--out", cal->out,
                        "calibration file to write (default: the document's calibration_file)");
  calibrate->callback([&run, cal] { run = [cal] { return RunEngineCalibrate(*cal); }; });
  cmd->callback([&run, &flags, args, calibrate] {
    if (calibrate->parsed()) return;
    run = [&flags, args] {
      if (args->engine.empty()) {
        std::fprintf(stderr, "hector engine: --engine FILE is required\n");
        return kExitUsage;
      }
      return Run(*args, flags);
    };
  });
}

}  // namespace hector::cli
