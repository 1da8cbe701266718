#include "engine_wire.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include "hector/common/errors.hpp"
#include "hector/common/input_check.hpp"
#include "hector/dds/convert.hpp"
#include "hector/engine/off_design.hpp"

namespace hector::engine {

namespace {

v1::ComponentPoint ToWire(const ComponentOperatingPoint& c) {
  v1::ComponentPoint w;
  w.name(c.name);
  w.corrected_speed(c.corrected_speed);
  w.corrected_flow_kg_per_s(c.corrected_flow_kg_per_s);
  w.pressure_ratio(c.pressure_ratio);
  w.efficiency(c.efficiency);
  w.beta(c.beta);
  w.surge_margin(c.surge_margin);
  return w;
}

/// Every field of a point result from an engine result.
void FillPoint(const EngineModel& engine, const EngineResult& r, double wall_s,
               v1::EnginePointResult& out) {
  const auto& s = r.state;
  out.shaft_power_W(s.shaft_power_W);
  out.fuel_flow_kg_per_s(s.fuel_flow_kg_per_s);
  out.inlet_flow_kg_per_s(s.w2_kg_per_s);
  out.sfc_kg_per_J(r.sfc_kg_per_J);
  out.p3_Pa(s.pt3_Pa);
  out.t3_K(s.tt3_K);
  out.w3_kg_per_s(s.w_liner_kg_per_s);
  out.t4_K(s.tt4_K);
  out.tot_K(s.tt45_K);
  out.opr(s.opr);
  out.n1_rpm(s.n1_rpm);
  out.n1_pct(100.0 * s.n1_rpm / engine.definition.n1_design_rpm);
  out.components().clear();
  for (const auto& c : s.components) out.components().push_back(ToWire(c));
  out.converged(r.converged());
  out.iterations(static_cast<std::uint32_t>(r.summary.iterations));
  out.flags(r.flags);
  out.summary(dds::SummaryToWire(dds::TerminationToWire(r.summary.status), r.summary.iterations,
                                  r.summary.final_residual, wall_s,
                                  r.reasons.empty() ? r.summary.message
                                                    : r.summary.message + "; flags: " + r.reasons));
  out.warm_start().assign(r.unknowns.begin(), r.unknowns.end());
}

/// The ambient rules both batches apply, recorded in `check`.
void CheckAmbient(double altitude_m, double mach, double isa_dev_K, InputCheck* check) {
  check->InRange("altitude_m", altitude_m, -500.0, 11000.0);
  check->InRange("mach", mach, 0.0, 0.6);
  check->InRange("isa_dev_K", isa_dev_K, -60.0, 60.0);
}

/// The engine result's outputs that must be finite for a converged point.
std::string NonFiniteEngineOutput(const std::string& at, const EngineResult& r) {
  const auto& s = r.state;
  return NonFiniteOutput(at, {{"shaft_power_W", s.shaft_power_W},
                              {"fuel_flow_kg_per_s", s.fuel_flow_kg_per_s},
                              {"inlet_flow_kg_per_s", s.w2_kg_per_s},
                              {"sfc_kg_per_J", r.sfc_kg_per_J},
                              {"p3_Pa", s.pt3_Pa},
                              {"t3_K", s.tt3_K},
                              {"w3_kg_per_s", s.w_liner_kg_per_s},
                              {"t4_K", s.tt4_K},
                              {"tot_K", s.tt45_K},
                              {"n1_rpm", s.n1_rpm}});
}

/// A warm start is empty (cold) or has one value per unknown of this engine.
void CheckWarmStart(std::size_t size, const EngineModel& engine, InputCheck* check) {
  const auto n = static_cast<std::size_t>(engine.unknown_count());
  check->Check(size == 0 || size == n, "warm_start", std::to_string(size) + " values",
               "empty (cold start) or the " + std::to_string(n) +
                   " unknowns of this engine (a previous result's warm_start)");
}

/// The largest shaft power a point may ask of one engine (100 MW: above any turboshaft).
constexpr double kMaxShaftPower_W = 1.0e8;

/// The solver options a request carries (its caps; 0 = the core's default) and one answer slot
/// per point; invalid options answer every point kBadRequest.
template <class Request, class Reply>
std::optional<Status> PrepareBatch(const Request& request, Reply& reply, Options* options) {
  dds::ApplySolverCaps(request.options(), options);
  std::string why;
  reply.points().resize(request.points().size());
  if (options->IsValid(&why)) return std::nullopt;
  Status bad{StatusCode::kBadRequest, "solver options: " + why};
  for (auto& p : reply.points()) p.status(dds::ToWire(bad));
  return bad;
}

}  // namespace

Status SolveRatingBatch(const EngineModel& engine, const v1::EngineRatingRequest& request,
                        v1::EngineRatingReply& reply, ComputePool* pool) {
  Options options;
  if (auto bad = PrepareBatch(request, reply, &options)) return *bad;
  // Points are independent (each carries its warm start): any thread may compute any of them.
  std::vector<Status> statuses(request.points().size());
  ForEachPoint(pool, request.points().size(), [&](std::size_t i) {
    std::string why;
    const auto& in = request.points()[i];
    auto& out = reply.points()[i];
    const std::string at = PointPath(i);
    const std::string where = at + ": ";
    Status status;
    const auto limits = LimitsForRating(engine, in.rating(), &why);
    InputCheck check(at);
    CheckAmbient(in.altitude_m(), in.mach(), in.isa_dev_K(), &check);
    if (!limits) check.Check(false, "rating", "\"" + in.rating() + "\"", why);
    CheckWarmStart(in.warm_start().size(), engine, &check);
    if (!check.ok()) status = {StatusCode::kBadRequest, check.Joined()};
    if (status.ok()) {
      const auto t0 = std::chrono::steady_clock::now();
      PowerAvailable pa;
      try {
        std::optional<std::vector<double>> warm;
        if (!in.warm_start().empty()) {
          warm = std::vector<double>(in.warm_start().begin(), in.warm_start().end());
        }
        pa = SolvePowerAvailable(engine, {in.altitude_m(), in.mach(), in.isa_dev_K()}, *limits,
                                 options, warm);
      } catch (const ModelError& err) {
        pa.summary.status = Summary::Status::kFailure;
        pa.summary.message = err.what();
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out.shaft_power_W(pa.shaft_power_W);
      out.limiting(pa.limiting);
      FillPoint(engine, pa.point, wall, out.point());
      std::string non_finite = pa.converged() ? NonFiniteEngineOutput(at, pa.point) : "";
      if (non_finite.empty() && pa.converged() && !std::isfinite(pa.shaft_power_W)) {
        non_finite = at + ".shaft_power_W = " + FormatNumber(pa.shaft_power_W) +
                     " is not finite (model failure)";
      }
      if (!non_finite.empty()) {
        out.point().converged(false);
        status = {StatusCode::kFailed, non_finite};
      } else if (!pa.converged()) {
        status = {pa.summary.status == Summary::Status::kNoConvergence ? StatusCode::kNoConvergence
                                                                       : StatusCode::kFailed,
                  where + in.rating() + " power available: " + pa.summary.message};
      }
    }
    out.status(dds::ToWire(status));
    statuses[i] = std::move(status);
  });
  BatchStatus batch("not solved");
  for (const auto& status : statuses) batch.Add(status);
  return batch.Result(request.points().size());
}

Status SolveEngineBatch(const EngineModel& engine, const v1::EngineRequest& request,
                        v1::EngineReply& reply, ComputePool* pool) {
  Options options;
  if (auto bad = PrepareBatch(request, reply, &options)) return *bad;
  std::vector<Status> statuses(request.points().size());
  ForEachPoint(pool, request.points().size(), [&](std::size_t i) {
    const auto& in = request.points()[i];
    auto& out = reply.points()[i];
    Status status;
    const std::string at = PointPath(i);
    const std::string where = at + ": ";
    InputCheck check(at);
    check.PositiveUpTo("shaft_power_W", in.shaft_power_W(), kMaxShaftPower_W);
    CheckAmbient(in.altitude_m(), in.mach(), in.isa_dev_K(), &check);
    CheckWarmStart(in.warm_start().size(), engine, &check);
    if (!check.ok()) status = {StatusCode::kBadRequest, check.Joined()};
    out.shaft_power_W(in.shaft_power_W());
    if (status.ok()) {
      std::optional<std::vector<double>> warm;
      if (!in.warm_start().empty()) {
        warm = std::vector<double>(in.warm_start().begin(), in.warm_start().end());
      }
      const auto t0 = std::chrono::steady_clock::now();
      EngineResult r;
      try {
        r = SolveOffDesign(engine, {in.altitude_m(), in.mach(), in.isa_dev_K()},
                           in.shaft_power_W(), options, warm);
      } catch (const ModelError& err) {
        r.summary.status = Summary::Status::kFailure;
        r.summary.message = err.what();
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      FillPoint(engine, r, wall, out);
      const std::string non_finite = r.converged() ? NonFiniteEngineOutput(at, r) : "";
      if (!non_finite.empty()) {
        out.converged(false);
        status = {StatusCode::kFailed, non_finite};
      } else if (!r.converged()) {
        status = {r.summary.status == Summary::Status::kNoConvergence ? StatusCode::kNoConvergence
                                                                      : StatusCode::kFailed,
                  where + r.summary.message};
      }
    }
    out.status(dds::ToWire(status));
    statuses[i] = std::move(status);
  });
  BatchStatus batch("not solved");
  for (const auto& status : statuses) batch.Add(status);
  return batch.Result(request.points().size());
}

}  // namespace hector::engine
