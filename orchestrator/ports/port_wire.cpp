#include "port_wire.hpp"

#include <string>

namespace hector::ports {

namespace {

template <class Seq>
void CopyWarm(const std::vector<double>& from, Seq& to) {
  const std::size_t n = std::min<std::size_t>(from.size(), v1::kMaxWarmStart);
  to.assign(from.begin(), from.begin() + static_cast<std::ptrdiff_t>(n));
}

template <class Answer>
std::vector<Answer> CheckCount(std::size_t got, std::size_t expected, bool* ok) {
  *ok = got == expected;
  if (*ok) return {};
  return FailedAnswers<Answer>(expected, "reply carries " + std::to_string(got) +
                                             " points for a request of " +
                                             std::to_string(expected));
}

mission::EngineAnswer FromEnginePoint(const v1::EnginePointResult& p) {
  mission::EngineAnswer a;
  a.ok = p.status().code() == v1::kOk || p.status().code() == v1::kNoConvergence ||
         p.status().code() == v1::kInfeasible;
  a.message = p.status().message();
  a.converged = p.converged();
  a.iterations = static_cast<int>(p.iterations());
  a.flags = p.flags();
  a.fuel_flow_kg_per_s = p.fuel_flow_kg_per_s();
  a.sfc_kg_per_J = p.sfc_kg_per_J();
  a.p3_Pa = p.p3_Pa();
  a.t3_K = p.t3_K();
  a.w3_kg_per_s = p.w3_kg_per_s();
  a.t4_K = p.t4_K();
  a.tot_K = p.tot_K();
  a.opr = p.opr();
  a.n1_pct = p.n1_pct();
  a.inlet_flow_kg_per_s = p.inlet_flow_kg_per_s();
  a.warm_start.assign(p.warm_start().begin(), p.warm_start().end());
  return a;
}

}  // namespace

v1::TrimRequest ToTrimRequest(const std::vector<mission::TrimQuery>& queries,
                              const v1::ModelRef& aircraft) {
  v1::TrimRequest r;
  r.aircraft(aircraft);
  r.inflow(v1::kInflowSkewed);
  for (const auto& q : queries) {
    v1::TrimPointRequest p;
    p.airspeed_m_per_s(q.airspeed_m_per_s);
    p.altitude_m(q.altitude_m);
    p.isa_dev_K(q.isa_dev_K);
    p.gross_mass_kg(q.gross_mass_kg);
    p.climb_rate_m_per_s(q.climb_rate_m_per_s);
    p.turn_rate_rad_per_s(q.turn_rate_rad_per_s);
    p.height_agl_m(q.height_agl_m);
    CopyWarm(q.warm_start, p.warm_start());
    r.points().push_back(std::move(p));
  }
  return r;
}

std::vector<mission::TrimAnswer> FromTrimReply(const v1::TrimReply& reply, std::size_t expected,
                                               int engine_count) {
  bool ok = false;
  auto bad = CheckCount<mission::TrimAnswer>(reply.points().size(), expected, &ok);
  if (!ok) return bad;
  std::vector<mission::TrimAnswer> out;
  out.reserve(expected);
  for (const auto& p : reply.points()) {
    mission::TrimAnswer a;
    a.ok = p.status().code() == v1::kOk || p.status().code() == v1::kNoConvergence ||
           p.status().code() == v1::kInfeasible;
    a.message = p.status().message();
    a.converged = p.converged();
    a.iterations = static_cast<int>(p.iterations());
    a.flags = p.flags();
    a.total_power_W = p.total_power_W();
    a.main_rotor_power_W = p.main_rotor_power_W();
    a.tail_rotor_power_W = p.tail_rotor_power_W();
    a.engine_power_W.assign(static_cast<std::size_t>(std::max(engine_count, 1)),
                            p.engine_power_W());
    a.power_margin_W = p.power_margin_W();
    a.power_available_W = p.total_power_W() + p.power_margin_W();
    a.theta0_rad = p.theta0_rad();
    a.theta1s_rad = p.theta1s_rad();
    a.theta1c_rad = p.theta1c_rad();
    a.theta0_tail_rad = p.theta0_tail_rad();
    a.pitch_rad = p.pitch_rad();
    a.roll_rad = p.roll_rad();
    a.warm_start.assign(p.warm_start().begin(), p.warm_start().end());
    out.push_back(std::move(a));
  }
  return out;
}

v1::EngineRequest ToEngineRequest(const std::vector<mission::EngineQuery>& queries,
                                  const v1::ModelRef& engine) {
  v1::EngineRequest r;
  r.engine(engine);
  for (const auto& q : queries) {
    v1::EnginePointRequest p;
    p.shaft_power_W(q.shaft_power_W);
    p.altitude_m(q.altitude_m);
    p.mach(q.mach);
    p.isa_dev_K(q.isa_dev_K);
    CopyWarm(q.warm_start, p.warm_start());
    r.points().push_back(std::move(p));
  }
  return r;
}

std::vector<mission::EngineAnswer> FromEngineReply(const v1::EngineReply& reply,
                                                   std::size_t expected) {
  bool ok = false;
  auto bad = CheckCount<mission::EngineAnswer>(reply.points().size(), expected, &ok);
  if (!ok) return bad;
  std::vector<mission::EngineAnswer> out;
  out.reserve(expected);
  for (const auto& p : reply.points()) out.push_back(FromEnginePoint(p));
  return out;
}

v1::EngineRatingRequest ToRatingRequest(const std::vector<mission::RatingQuery>& queries,
                                        const v1::ModelRef& engine) {
  v1::EngineRatingRequest r;
  r.engine(engine);
  for (const auto& q : queries) {
    v1::EngineRatingPoint p;
    p.rating(q.rating);
    p.altitude_m(q.altitude_m);
    p.mach(q.mach);
    p.isa_dev_K(q.isa_dev_K);
    r.points().push_back(std::move(p));
  }
  return r;
}

std::vector<mission::RatingAnswer> FromRatingReply(const v1::EngineRatingReply& reply,
                                                   std::size_t expected) {
  bool ok = false;
  auto bad = CheckCount<mission::RatingAnswer>(reply.points().size(), expected, &ok);
  if (!ok) return bad;
  std::vector<mission::RatingAnswer> out;
  out.reserve(expected);
  for (const auto& p : reply.points()) {
    mission::RatingAnswer a;
    // Only a converged search is a power available (no limit found is not a number to use).
    a.ok = p.status().code() == v1::kOk;
    a.message = p.status().message();
    a.shaft_power_W = p.shaft_power_W();
    a.limiting = p.limiting();
    a.point = FromEnginePoint(p.point());
    out.push_back(std::move(a));
  }
  return out;
}

v1::EmissionsRequest ToEmissionsRequest(const std::vector<mission::EmissionsQuery>& queries,
                                        const v1::ModelRef& combustor) {
  v1::EmissionsRequest r;
  r.combustor(combustor);
  for (const auto& q : queries) {
    v1::EmissionsPointRequest p;
    p.p3_Pa(q.p3_Pa);
    p.t3_K(q.t3_K);
    p.w3_kg_per_s(q.w3_kg_per_s);
    p.fuel_flow_kg_per_s(q.fuel_flow_kg_per_s);
    CopyWarm(q.warm_start, p.warm_start());
    r.points().push_back(std::move(p));
  }
  return r;
}

std::vector<mission::EmissionsAnswer> FromEmissionsReply(const v1::EmissionsReply& reply,
                                                         std::size_t expected) {
  bool ok = false;
  auto bad = CheckCount<mission::EmissionsAnswer>(reply.points().size(), expected, &ok);
  if (!ok) return bad;
  std::vector<mission::EmissionsAnswer> out;
  out.reserve(expected);
  for (const auto& p : reply.points()) {
    mission::EmissionsAnswer a;
    a.ok = p.status().code() == v1::kOk || p.status().code() == v1::kNoConvergence;
    a.message = p.status().message();
    a.converged = p.converged();
    a.ei_nox_g_per_kg = p.ei_nox_g_per_kg();
    a.ei_co2_g_per_kg = p.ei_co2_g_per_kg();
    a.ei_h2o_g_per_kg = p.ei_h2o_g_per_kg();
    a.exit_T_K = p.exit_T_K();
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace hector::ports
