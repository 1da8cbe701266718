// Fuzz target `requests`: the request handlers of hector-trim, hector-engine (power and rating)
// and hector-emissions (reactor chain and equilibrium), fed what a service receives: the input
// (after a first byte that picks the request type) is a CDR payload, decoded by hector's type
// support exactly as the service's DataReader decodes a sample, then solved by the adapter the service and the
// CLI's --in-process share, against the shipped models (loaded once).
//
// Properties: decoding never throws (hector/dds/type_support.hpp; the generated PubSubType alone
// lets Fast CDR's BadParamException escape); every request point gets one reply point; a point reported converged carries only finite numbers (issue 17 item 1).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "emissions_msgsPubSubTypes.h"
#include "emissions_wire.hpp"
#include "engine_msgsPubSubTypes.h"
#include "engine_wire.hpp"
#include "equilibrium_wire.hpp"
#include "fuzz_support.hpp"
#include "hector/dds/type_support.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "trim_msgsPubSubTypes.h"
#include "trim_wire.hpp"

namespace {

using hector::fuzz::SourcePath;
using hector::fuzz::Violated;

// A point costs up to a few ms (an engine off-design Newton, a reactor chain); more points per
// input would only slow the fuzzer down without reaching new code.
constexpr std::size_t kMaxPointsPerInput = 4;
constexpr double kWallTimeCap_s = 0.1;

enum Kind : std::uint8_t { kTrim = 0, kEngine, kRating, kEmissions, kEquilibrium, kKindCount };

struct Models {
  hector::trim::AircraftModel aircraft;
  hector::engine::EngineModel engine;
  hector::emissions::CombustorModel combustor;
  hector::emissions::ThermoDatabase thermo;
};

const Models& TheModels() {
  static const Models models = [] {
    auto aircraft = hector::trim::LoadAircraftModel(SourcePath("data/aircraft/bo105.textproto"));
    auto engine = hector::engine::LoadEngineModel(SourcePath("data/engines/allison-250-c20b.textproto"));
    auto combustor = hector::emissions::LoadCombustor(
        SourcePath("data/combustors/allison-250-c20b.textproto"));
    if (!aircraft.aircraft || !engine.engine || !combustor.model) Violated("a shipped model does not load");
    return Models{*aircraft.aircraft, *engine.engine, *combustor.model,
                  hector::emissions::ThermoDatabase::Load(SourcePath("data/thermo/nasa9_cea_subset.inp"))};
  }();
  return models;
}

/// Decodes `bytes` as a sample of type T exactly as the services' DataReaders do.
template <typename PubSub, typename T>
bool Decode(std::string_view bytes, T* out) {
  return hector::dds::DecodeSample<PubSub>(bytes.data(), bytes.size(), out);
}

template <typename PubSub, typename T>
std::string Encode(T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) Violated("a seed does not serialize");
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

void RequireFinite(bool converged, std::initializer_list<double> values, const char* what) {
  if (!converged) return;
  for (double v : values) {
    if (!std::isfinite(v)) Violated(std::string(what) + ": a converged point carries a non-finite number");
  }
}

template <typename Request, typename Reply>
void RequireOneReplyPerPoint(const Request& request, const Reply& reply, const char* what) {
  if (reply.points().size() != request.points().size()) {
    Violated(std::string(what) + ": " + std::to_string(request.points().size()) + " points answered by " +
             std::to_string(reply.points().size()));
  }
}

template <typename Request>
void CapPoints(Request& request) {
  if (request.points().size() > kMaxPointsPerInput) request.points().resize(kMaxPointsPerInput);
  // A point that cannot converge (a tolerance below double precision) runs to its wall-time cap:
  // 1 s by default for the engine, 5 s for the trim, up to the 60 s a request may ask for. Every
  // cap inside that rule is cut to 0.1 s here so an input stays fast (the replay of the corpus in
  // make test included); caps outside the rule are left as they are, for the adapter to refuse.
  auto& options = request.options();
  if (options.wall_time_cap_s() == 0.0 || (options.wall_time_cap_s() > kWallTimeCap_s && options.wall_time_cap_s() <= 60.0)) {
    options.wall_time_cap_s(kWallTimeCap_s);
  }
  static const bool verbose = std::getenv("HECTOR_FUZZ_VERBOSE") != nullptr;
  if (verbose) {
    std::fprintf(stderr, "%zu point(s), options max_iterations %u tolerance %g wall_time_cap_s %g\n",
                 request.points().size(), request.options().max_iterations(), request.options().tolerance(),
                 request.options().wall_time_cap_s());
  }
}

void CheckEnginePoint(const hector::v1::EnginePointResult& p, const char* what) {
  RequireFinite(p.converged(),
                {p.shaft_power_W(), p.fuel_flow_kg_per_s(), p.inlet_flow_kg_per_s(), p.sfc_kg_per_J(),
                 p.p3_Pa(), p.t3_K(), p.w3_kg_per_s(), p.t4_K(), p.tot_K(), p.opr(), p.n1_rpm(), p.n1_pct()},
                what);
  for (const auto& c : p.components()) {
    // surge_margin is NaN by contract where a component has none (engine_msgs.idl).
    RequireFinite(p.converged(),
                  {c.corrected_speed(), c.corrected_flow_kg_per_s(), c.pressure_ratio(), c.efficiency(), c.beta()},
                  what);
  }
}

void Run(Kind kind, std::string_view cdr) {
  namespace v1 = hector::v1;
  const Models& m = TheModels();
  switch (kind) {
    case kTrim: {
      v1::TrimRequest request;
      if (!Decode<v1::TrimRequestPubSubType>(cdr, &request)) return;
      CapPoints(request);
      v1::TrimReply reply;
      hector::trim::SolveTrimBatch(m.aircraft, request, reply);
      RequireOneReplyPerPoint(request, reply, "trim");
      for (const auto& p : reply.points()) {
        RequireFinite(p.converged(),
                      {p.airspeed_m_per_s(), p.total_power_W(), p.main_rotor_power_W(), p.tail_rotor_power_W(),
                       p.engine_power_W(), p.power_margin_W(), p.theta0_rad(), p.theta1s_rad(), p.theta1c_rad(),
                       p.theta0_tail_rad(), p.pitch_rad(), p.roll_rad(), p.inflow_ratio()},
                      "trim");
      }
      break;
    }
    case kEngine: {
      v1::EngineRequest request;
      if (!Decode<v1::EngineRequestPubSubType>(cdr, &request)) return;
      CapPoints(request);
      v1::EngineReply reply;
      hector::engine::SolveEngineBatch(m.engine, request, reply);
      RequireOneReplyPerPoint(request, reply, "engine");
      for (const auto& p : reply.points()) CheckEnginePoint(p, "engine");
      break;
    }
    case kRating: {
      v1::EngineRatingRequest request;
      if (!Decode<v1::EngineRatingRequestPubSubType>(cdr, &request)) return;
      CapPoints(request);
      v1::EngineRatingReply reply;
      hector::engine::SolveRatingBatch(m.engine, request, reply);
      RequireOneReplyPerPoint(request, reply, "rating");
      for (const auto& p : reply.points()) {
        RequireFinite(p.point().converged(), {p.shaft_power_W()}, "rating");
        CheckEnginePoint(p.point(), "rating");
      }
      break;
    }
    case kEmissions: {
      v1::EmissionsRequest request;
      if (!Decode<v1::EmissionsRequestPubSubType>(cdr, &request)) return;
      CapPoints(request);
      v1::EmissionsReply reply;
      hector::emissions::SolveEmissionsBatch(m.combustor, request, reply);
      RequireOneReplyPerPoint(request, reply, "emissions");
      for (const auto& p : reply.points()) {
        RequireFinite(p.converged(),
                      {p.ei_nox_g_per_kg(), p.ei_co2_g_per_kg(), p.ei_h2o_g_per_kg(), p.exit_T_K()}, "emissions");
        if (p.co_resolved()) RequireFinite(p.converged(), {p.ei_co_g_per_kg()}, "emissions");
        for (const auto& z : p.zones()) {
          RequireFinite(p.converged(), {z.T_K(), z.phi(), z.residence_time_s()}, "emissions zone");
        }
      }
      break;
    }
    case kEquilibrium: {
      v1::EquilibriumRequest request;
      if (!Decode<v1::EquilibriumRequestPubSubType>(cdr, &request)) return;
      CapPoints(request);
      v1::EquilibriumReply reply;
      hector::emissions::SolveEquilibriumBatch(m.thermo, request, reply);
      RequireOneReplyPerPoint(request, reply, "equilibrium");
      for (const auto& p : reply.points()) {
        RequireFinite(p.converged(), {p.T_K(), p.far()}, "equilibrium");
        for (double x : p.X()) RequireFinite(p.converged(), {x}, "equilibrium X");
      }
      break;
    }
    case kKindCount:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Run(static_cast<Kind>(data[0] % kKindCount),
      std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  return 0;
}

// Seeds: valid requests of every kind (one or two points each), serialized by the type support.
extern "C" int HectorFuzzWriteSeeds(const char* dir) {
  namespace v1 = hector::v1;
  int n = 0;
  auto write = [&](Kind kind, const std::string& name, const std::string& cdr) {
    hector::fuzz::WriteFileText(std::string(dir) + "/seed-" + name, std::string(1, static_cast<char>(kind)) + cdr);
    ++n;
  };
  {
    v1::TrimRequest r;
    r.inflow(v1::kInflowSkewed);
    for (double v : {0.0, 30.0}) {  // hover and cruise
      v1::TrimPointRequest p;
      p.airspeed_m_per_s(v);
      p.gross_mass_kg(2200.0);
      p.height_agl_m(-1.0);
      r.points().push_back(p);
    }
    write(kTrim, "trim", Encode<v1::TrimRequestPubSubType>(r));
  }
  {
    v1::EngineRequest r;
    v1::EnginePointRequest p;
    p.shaft_power_W(150e3);
    r.points().push_back(p);
    p.altitude_m(1000.0);
    p.mach(0.15);
    p.isa_dev_K(10.0);
    r.points().push_back(p);
    write(kEngine, "engine", Encode<v1::EngineRequestPubSubType>(r));
  }
  {
    v1::EngineRatingRequest r;
    for (const char* rating : {"take-off", "max-continuous"}) {
      v1::EngineRatingPoint p;
      p.rating(rating);
      r.points().push_back(p);
    }
    write(kRating, "rating", Encode<v1::EngineRatingRequestPubSubType>(r));
  }
  {
    v1::EmissionsRequest r;
    v1::EmissionsPointRequest p;
    p.p3_Pa(5.0e5);
    p.t3_K(500.0);
    p.w3_kg_per_s(1.0);
    p.fuel_flow_kg_per_s(0.02);
    r.points().push_back(p);
    write(kEmissions, "emissions", Encode<v1::EmissionsRequestPubSubType>(r));
  }
  {
    v1::EquilibriumRequest r;
    v1::EquilibriumPointRequest p;
    p.problem(v1::kProblemHP);
    p.fuel("Jet-A(g)");
    p.phi(0.5);
    p.t_in_K(600.0);
    p.p_atm(10.0);
    r.points().push_back(p);
    p.problem(v1::kProblemTP);
    p.t_K(2000.0);
    p.species({"CO2", "H2O", "N2", "O2", "NO", "CO"});
    r.points().push_back(p);
    write(kEquilibrium, "equilibrium", Encode<v1::EquilibriumRequestPubSubType>(r));
  }
  return n;
}
