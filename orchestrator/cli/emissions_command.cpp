// `hector emissions --combustor FILE [--calibration FILE] --p3-Pa P --t3-K T --w3-kg-per-s W
// --fuel-kg-per-s F [--json] [--in-process]`: the combustor's emission indices at one inlet state,
// through the emissions service (default) or in-process. Both paths build the same
// v1::EmissionsRequest and the service runs the same SolveEmissionsBatch, so the numbers are
// identical. The model travels as ONE resolved text (combustor + calibration + thermo data) whose
// SHA-256 is its identity.
//
// `hector emissions calibrate --combustor FILE --data-set NAME --target-ei X [--target-source S]
// --p3-Pa P --t3-K T --w3-kg-per-s W --fuel-kg-per-s F [--inlet-source S] --out FILE`: finds the
// one common volume scale at which EI NOx at the inlet state equals the target and writes the
// calibration document (in-process: an authoring step, no service).
#include <cmath>
#include <limits>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "service_call.hpp"
#include "emissions_msgsPubSubTypes.h"
#include "emissions_wire.hpp"
#include "hector/common/identity.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "hector/emissions/combustor_loader.hpp"

namespace hector::cli {

namespace {

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

struct EmissionsArgs {
  std::string combustor;
  std::string calibration;
  double p3_Pa = kUnset;  // NaN until given (a given value is judged by the request rules)
  double t3_K = kUnset;
  double w3_kg_per_s = kUnset;
  double fuel_kg_per_s = kUnset;
  bool json = false;
  bool in_process = false;
  double timeout_s = 30.0;
};

struct EmissionsCalibrateArgs {
  std::string combustor;
  std::string data_set;
  double target_ei = 0.0;
  std::string target_source;
  double p3_Pa = 0.0;
  double t3_K = 0.0;
  double w3_kg_per_s = 0.0;
  double fuel_kg_per_s = 0.0;
  std::string inlet_source;
  std::string out;
};

int Print(const EmissionsArgs& args, const v1::EmissionsReply& reply) {
  for (std::size_t i = 0; i < reply.points().size(); ++i) {
    const auto& s = reply.points()[i].status();
    if (s.code() != v1::kOk) std::fprintf(stderr, "hector emissions: %s\n", s.message().c_str());
  }
  if (reply.points().empty()) {
    std::fprintf(stderr, "hector emissions: %s\n", reply.status().message().c_str());
    return kExitInvalid;
  }
  const auto& p = reply.points()[0];
  if (args.json) {
    nlohmann::ordered_json out;
    if (p.converged()) {
      out["ei_nox_g_per_kg"] = p.ei_nox_g_per_kg();
      out["ei_co2_g_per_kg"] = p.ei_co2_g_per_kg();
      out["ei_h2o_g_per_kg"] = p.ei_h2o_g_per_kg();
      if (p.co_resolved()) out["ei_co_g_per_kg"] = p.ei_co_g_per_kg();
      out["exit_T_K"] = p.exit_T_K();
      out["zones"] = nlohmann::ordered_json::array();
      for (const auto& z : p.zones()) {
        out["zones"].push_back({{"name", z.name()},
                                {"T_K", z.T_K()},
                                {"phi", z.phi()},
                                {"residence_time_s", z.residence_time_s()}});
      }
    }
    out["converged"] = p.converged();
    std::cout << out.dump(2) << std::endl;
  } else if (p.converged()) {
    std::printf(
        "EI NOx %.4f g NO2/kg fuel (dry air)   EI CO2 %.1f   EI H2O %.1f g/kg "
        "(complete combustion of the fuel formula)\n",
        p.ei_nox_g_per_kg(), p.ei_co2_g_per_kg(), p.ei_h2o_g_per_kg());
    std::printf("EI CO: %s\n", p.co_resolved() ? std::to_string(p.ei_co_g_per_kg()).c_str()
                                               : "not resolved (no CO oxidation kinetics)");
    std::printf("chain-exit T %.2f K\n", p.exit_T_K());
    std::printf("%-13s %9s %7s %10s\n", "zone", "T_K", "phi", "tau_ms");
    for (const auto& z : p.zones()) {
      std::printf("%-13s %9.2f %7.4f %10.4f\n", z.name().c_str(), z.T_K(), z.phi(),
                  z.residence_time_s() * 1e3);
    }
    std::printf("%s\n",
                p.summary().message().empty() ? "converged" : p.summary().message().c_str());
  }
  return reply.status().code() == v1::kOk ? kExitOk : kExitInvalid;
}

int Run(const EmissionsArgs& args, const dds::CommonFlags& flags) {
  auto loaded = emissions::LoadCombustor(args.combustor, args.calibration);
  for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!loaded.ok()) return kExitInvalid;
  v1::EmissionsRequest request;
  v1::EmissionsPointRequest point;
  point.p3_Pa(args.p3_Pa);
  point.t3_K(args.t3_K);
  point.w3_kg_per_s(args.w3_kg_per_s);
  point.fuel_flow_kg_per_s(args.fuel_kg_per_s);
  request.points().push_back(point);
  if (args.in_process) {
    v1::EmissionsReply reply;
    reply.status(dds::ToWire(emissions::SolveEmissionsBatch(*loaded.model, request, reply)));
    return Print(args, reply);
  }
  // Through the service: this process holds the resolved model; the service fetches it by hash.
  const ServiceCall call{"hector emissions",           "emissions",
                         "hector-emissions",           dds::topics::kEmissionsRequest,
                         dds::topics::kEmissionsReply, args.timeout_s};
  return CallService<v1::EmissionsRequest, v1::EmissionsRequestPubSubType, v1::EmissionsReply,
                     v1::EmissionsReplyPubSubType>(
      flags, call, std::move(request),
      [&](dds::ModelHolder& holder, v1::EmissionsRequest& r) {
        r.combustor(holder.Add("combustor", loaded.model->geometry.name, loaded.resolved_text));
        if (!loaded.data_set.empty()) {
          v1::ModelRef cal;
          cal.kind("calibration");
          cal.name(loaded.data_set);
          cal.sha256(loaded.sha256);  // the calibration is part of the resolved combustor model
          r.calibration(cal);
        }
      },
      [&](const v1::EmissionsReply& reply) { return Print(args, reply); });
}

int RunEmissionsCalibrate(const EmissionsCalibrateArgs& args) {
  auto loaded = emissions::LoadCombustor(args.combustor);
  for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!loaded.ok()) return kExitInvalid;
  const emissions::ChainInlet inlet{args.p3_Pa, args.t3_K, args.w3_kg_per_s, args.fuel_kg_per_s};
  std::string why;
  if (!inlet.IsValid(&why)) {
    std::fprintf(stderr, "hector emissions calibrate: inlet state: %s\n", why.c_str());
    return kExitUsage;
  }
  emissions::ReactorChain chain(*loaded.model);
  const auto c =
      emissions::CalibrateVolumeScale(chain, inlet, args.target_ei, emissions::ChainOptions{});
  if (!c.summary.converged()) {
    std::fprintf(stderr, "hector emissions calibrate: %s\n", c.summary.BriefReport().c_str());
    return kExitInvalid;
  }
  // The achieved EI with the scale as it will be read back (text round trip is exact).
  emissions::ChainOptions check;
  check.volume_scale_override = c.volume_scale;
  const auto r = chain.Evaluate(inlet, check);
  const std::string text = emissions::CalibrationDocumentText(
      args.combustor, args.out, loaded.model->geometry.name, args.data_set, c.volume_scale,
      args.target_ei, args.target_source, {inlet, args.inlet_source}, r.ei_nox_g_per_kg);
  std::ofstream out(args.out, std::ios::binary);
  out << text;
  if (!out) {
    std::fprintf(stderr, "hector emissions calibrate: cannot write %s\n", args.out.c_str());
    return kExitInvalid;
  }
  double tau = 0.0;
  for (const auto& z : r.zones) tau += z.residence_time_s;
  std::printf(
      "%s: volume scale %.9g (EI NOx %.6f g/kg, target %.6f; %d chain evaluations; "
      "total residence time %.3f ms; exit T %.2f K)\n",
      args.out.c_str(), c.volume_scale, r.ei_nox_g_per_kg, args.target_ei, c.evaluations, tau * 1e3,
      r.exit_T_K);
  return kExitOk;
}

void AddInletOptions(CLI::App* cmd, double* p3, double* t3, double* w3, double* wf) {
  cmd->add_option("--p3-Pa", *p3, "combustor inlet total pressure P3, Pa")
      ->check(FiniteNumber());
  cmd->add_option("--t3-K", *t3, "combustor inlet total temperature T3, K")
      ->check(FiniteNumber());
  cmd->add_option("--w3-kg-per-s", *w3, "liner air flow W3 (after bypass/cooling split), kg/s")
      ->check(FiniteNumber());
  cmd->add_option("--fuel-kg-per-s", *wf, "fuel flow, kg/s")->check(FiniteNumber());
}

}  // namespace

void AddEmissionsCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto args = std::make_shared<EmissionsArgs>();
  auto* cmd = app.add_subcommand(
      "emissions",
      "combustor emission indices (four-zone stirred-reactor chain) at an inlet state");
  auto* combustor = cmd->add_option("--combustor", args->combustor, "combustor document");
  cmd->add_option("--calibration", args->calibration,
                  "calibration document (default: uncalibrated, volume scale 1)");
  AddInletOptions(cmd, &args->p3_Pa, &args->t3_K, &args->w3_kg_per_s, &args->fuel_kg_per_s);
  cmd->add_option("--timeout", args->timeout_s, "reply timeout through the service, s")
      ->capture_default_str()->check(FiniteNumber());
  cmd->add_flag("--json", args->json, "JSON on stdout");
  cmd->add_flag("--in-process", args->in_process,
                "run the emissions core here (no DDS participant)");

  auto cal = std::make_shared<EmissionsCalibrateArgs>();
  auto* calibrate = cmd->add_subcommand(
      "calibrate",
      "find the common zone-volume scale that matches a target EI NOx and write the "
      "calibration document");
  calibrate->add_option("--combustor", cal->combustor, "combustor document")->required();
  calibrate->add_option("--data-set", cal->data_set, "data set name (foca-approx, ...)")
      ->required();
  calibrate->add_option("--target-ei", cal->target_ei, "target EI NOx, g NO2 per kg fuel")
      ->required()
      ->check(CLI::PositiveNumber);
  calibrate->add_option("--target-source", cal->target_source, "where the target comes from")
      ->capture_default_str();
  AddInletOptions(calibrate, &cal->p3_Pa, &cal->t3_K, &cal->w3_kg_per_s, &cal->fuel_kg_per_s);
  calibrate->add_option("--inlet-source", cal->inlet_source,
                        "where the inlet state comes from (engine model run, design point)");
  calibrate->add_option("--out", cal->out, "calibration document to write")->required();
  calibrate->callback([&run, cal] {
    run = [cal]() -> int {
      if (cal->p3_Pa <= 0.0 || cal->t3_K <= 0.0 || cal->w3_kg_per_s <= 0.0 ||
          cal->fuel_kg_per_s <= 0.0) {
        std::fprintf(stderr,
                     "hector emissions calibrate: needs --p3-Pa, --t3-K, --w3-kg-per-s "
                     "and --fuel-kg-per-s\n");
        return kExitUsage;
      }
      if (cal->target_source.empty()) cal->target_source = "given on the command line";
      return RunEmissionsCalibrate(*cal);
    };
  });
  cmd->callback([&run, &flags, args, calibrate, combustor] {
    if (calibrate->parsed()) return;
    run = [&flags, args, combustor]() -> int {
      if (combustor->count() == 0 || std::isnan(args->p3_Pa) || std::isnan(args->t3_K) ||
          std::isnan(args->w3_kg_per_s) || std::isnan(args->fuel_kg_per_s)) {
        std::fprintf(stderr,
                     "hector emissions: needs --combustor, --p3-Pa, --t3-K, "
                     "--w3-kg-per-s and --fuel-kg-per-s\n");
        return kExitUsage;
      }
      return Run(*args, flags);
    };
  });
}

}  // namespace hector::cli
