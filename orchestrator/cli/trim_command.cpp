// `hector trim`: trim points of an aircraft, through the trim service (default) or in-process.
// Both paths build the same v1::TrimRequest and the service runs the same SolveTrimBatch, so the
// numbers are identical.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "service_call.hpp"
#include "trim_calibrate.hpp"
#include "hector/common/identity.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/convert.hpp"
#include "hector/dds/request_client.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "trim_msgsPubSubTypes.h"
#include "trim_wire.hpp"
#include "hector/common/units.hpp"

namespace hector::cli {

namespace {

using units::kDegPerRad;
using units::kMetresPerSecondPerKnot;
using units::kWattsPerHorsepower;

struct TrimArgs {
  std::string aircraft;
  std::vector<double> speeds_kt;
  double altitude_m = 0.0;
  double isa_dev_K = 0.0;
  std::optional<double> gross_kg;  // unset: the aircraft's operating mass
  double climb_m_per_s = 0.0;
  double turn_deg_per_s = 0.0;
  double height_agl_m = -1.0;  // < 0: out of ground effect
  std::string inflow = "skewed";
  bool json = false;
  bool in_process = false;
  double timeout_s = 30.0;
};

nlohmann::ordered_json PointJson(const v1::TrimPointResult& p) {
  return {{"airspeed_kt", p.airspeed_m_per_s() / kMetresPerSecondPerKnot},
          {"total_power_kW", p.total_power_W() / 1e3},
          {"main_rotor_power_kW", p.main_rotor_power_W() / 1e3},
          {"tail_rotor_power_kW", p.tail_rotor_power_W() / 1e3},
          {"engine_power_hp", p.engine_power_W() / kWattsPerHorsepower},
          {"power_margin_kW", p.power_margin_W() / 1e3},
          {"theta0_deg", p.theta0_rad() * kDegPerRad},
          {"theta1s_deg", p.theta1s_rad() * kDegPerRad},
          {"theta1c_deg", p.theta1c_rad() * kDegPerRad},
          {"theta0_tail_deg", p.theta0_tail_rad() * kDegPerRad},
          {"pitch_deg", p.pitch_rad() * kDegPerRad},
          {"roll_deg", p.roll_rad() * kDegPerRad},
          {"converged", p.converged()},
          {"iterations", p.iterations()},
          {"flags", p.flags()}};
}

int Print(const TrimArgs& args, const v1::TrimReply& reply) {
  if (args.json) {
    nlohmann::ordered_json out = {{"points", nlohmann::ordered_json::array()}};
    for (const auto& p : reply.points()) {
      if (p.status().code() == v1::kOk) {
        out["points"].push_back(PointJson(p));
      } else {  // a failed point carries its request and its reason, no numbers
        out["points"].push_back({{"airspeed_kt", p.airspeed_m_per_s() / kMetresPerSecondPerKnot},
                                 {"converged", false},
                                 {"status", std::string(ToString(dds::FromWire(p.status().code())))},
                                 {"message", p.status().message()}});
      }
    }
    std::cout << out.dump(2) << std::endl;
  } else {
    std::printf("%7s %9s %9s %9s %7s %7s %7s %7s %7s %7s %8s %9s %s\n", "V_kt", "P_tot_kW",
                "P_mr_kW", "P_eng_hp", "th0", "th1s", "th1c", "th0T", "pitch", "roll", "lambda",
                "margin_kW", "converged");
    for (const auto& p : reply.points()) {
      if (p.status().code() != v1::kOk) {  // no numbers for a point that failed: its reason below
        std::printf("%7.1f %9s %9s %9s %7s %7s %7s %7s %7s %7s %8s %9s %s\n",
                    p.airspeed_m_per_s() / kMetresPerSecondPerKnot, "-", "-", "-", "-", "-", "-",
                    "-", "-", "-", "-", "-", "NO");
        continue;
      }
      std::printf("%7.1f %9.1f %9.1f %9.1f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %8.4f %9.1f %s\n",
                  p.airspeed_m_per_s() / kMetresPerSecondPerKnot, p.total_power_W() / 1e3,
                  p.main_rotor_power_W() / 1e3, p.engine_power_W() / kWattsPerHorsepower,
                  p.theta0_rad() * kDegPerRad, p.theta1s_rad() * kDegPerRad,
                  p.theta1c_rad() * kDegPerRad, p.theta0_tail_rad() * kDegPerRad,
                  p.pitch_rad() * kDegPerRad, p.roll_rad() * kDegPerRad, p.inflow_ratio(),
                  p.power_margin_W() / 1e3, p.converged() ? "yes" : "NO");
    }
  }
  for (std::size_t i = 0; i < reply.points().size(); ++i) {
    const auto& s = reply.points()[i].status();
    if (s.code() != v1::kOk) {
      std::fprintf(stderr, "hector trim: %s\n", s.message().c_str());
    } else if (reply.points()[i].flags() != 0) {
      std::fprintf(stderr, "hector trim: point %zu flagged (flags %u): %s\n", i,
                   reply.points()[i].flags(), reply.points()[i].summary().message().c_str());
    }
  }
  return reply.status().code() == v1::kOk ? kExitOk : kExitInvalid;
}

int Run(const TrimArgs& args, const dds::CommonFlags& flags) {
  auto loaded = trim::LoadAircraftModel(args.aircraft);
  for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
  if (!loaded.aircraft) return kExitInvalid;
  v1::TrimRequest request;
  request.inflow(args.inflow == "uniform"  ? v1::kInflowUniform
                 : args.inflow == "skewed" ? v1::kInflowSkewed
                                           : v1::kInflowPetersHe);
  // A given mass goes into the request as given: the request's rules judge it (0 < m <= 1e5).
  const double mass = args.gross_kg ? *args.gross_kg : loaded.aircraft->operating_mass_kg;
  for (double kt : args.speeds_kt) {
    v1::TrimPointRequest p;
    p.airspeed_m_per_s(kt * kMetresPerSecondPerKnot);
    p.altitude_m(args.altitude_m);
    p.isa_dev_K(args.isa_dev_K);
    p.gross_mass_kg(mass);
    p.climb_rate_m_per_s(args.climb_m_per_s);
    p.turn_rate_rad_per_s(args.turn_deg_per_s / kDegPerRad);
    p.height_agl_m(args.height_agl_m);
    request.points().push_back(p);
  }
  if (args.in_process) {
    v1::TrimReply reply;
    reply.status(dds::ToWire(trim::SolveTrimBatch(*loaded.aircraft, request, reply)));
    return Print(args, reply);
  }
  // Through the service: this process holds the aircraft document; the service fetches it by
  // hash (models travel as data).
  std::ifstream in(args.aircraft, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const ServiceCall call{"hector trim",           "trim",
                         "hector-trim",           dds::topics::kTrimRequest,
                         dds::topics::kTrimReply, args.timeout_s};
  return CallService<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                     v1::TrimReplyPubSubType>(
      flags, call, std::move(request),
      [&](dds::ModelHolder& holder, v1::TrimRequest& r) {
        r.aircraft(holder.Add("aircraft", args.aircraft, text.str()));
      },
      [&](const v1::TrimReply& reply) { return Print(args, reply); });
}

}  // namespace

void AddTrimCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto args = std::make_shared<TrimArgs>();
  auto* cmd = app.add_subcommand("trim", "trim the helicopter at one or more airspeeds");
  cmd->add_option("--aircraft", args->aircraft, "aircraft document");
  cmd->add_option("--speed-kt", args->speeds_kt, "true airspeeds, kt (list)")->delimiter(',')->check(FiniteNumber());
  cmd->add_option("--altitude-m", args->altitude_m, "geometric altitude above MSL, m")->check(FiniteNumber());
  cmd->add_option("--isa-dev-K", args->isa_dev_K, "ISA temperature deviation, K")->check(FiniteNumber());
  cmd->add_option("--gross-kg", args->gross_kg, "gross mass, kg (default: operating mass)")->check(FiniteNumber());
  cmd->add_option("--climb-m-per-s", args->climb_m_per_s, "rate of climb, m/s")->check(FiniteNumber());
  cmd->add_option("--turn-deg-per-s", args->turn_deg_per_s, "turn rate, deg/s (right positive)")->check(FiniteNumber());
  cmd->add_option("--height-agl-m", args->height_agl_m,
                  "rotor height above ground for ground effect, m (default: out of ground effect)")->check(FiniteNumber());
  cmd->add_option("--inflow", args->inflow, "uniform | skewed | peters-he")
      ->check(CLI::IsMember({"uniform", "skewed", "peters-he"}))
      ->capture_default_str();
  cmd->add_option("--timeout", args->timeout_s, "reply timeout through the service, s")
      ->capture_default_str()->check(FiniteNumber());
  cmd->add_flag("--json", args->json, "JSON on stdout");
  cmd->add_flag("--in-process", args->in_process, "run the trim core here (no DDS participant)");
  AddTrimCalibrateCommand(*cmd, run);
  auto* calibrate = cmd->get_subcommand("calibrate");
  cmd->callback([&run, &flags, args, calibrate] {
    if (calibrate->parsed()) return;
    run = [&flags, args] {
      if (args->aircraft.empty() || args->speeds_kt.empty()) {
        std::fprintf(stderr, "hector trim: --aircraft FILE and --speed-kt LIST are required\n");
        return kExitUsage;
      }
      return Run(*args, flags);
    };
  });
}

}  // namespace hector::cli
