#include "trim_wire.hpp"

#include <chrono>

#include "hector/dds/convert.hpp"
#include "hector/trim/trim.hpp"
#include "hector/trim/trim_point.hpp"

namespace hector::trim {

namespace {

// The core's reasons, one per line, as one "; "-separated line for a status message.
std::string OneLine(const std::string& lines) {
  std::string out;
  std::size_t start = 0;
  while (start < lines.size()) {
    auto end = lines.find('\n', start);
    if (end == std::string::npos) end = lines.size();
    if (end > start) out += (out.empty() ? "" : "; ") + lines.substr(start, end - start);
    start = end + 1;
  }
  return out;
}

}  // namespace

Status SolveTrimBatch(const AircraftModel& aircraft, const v1::TrimRequest& request,
                      v1::TrimReply& reply, ComputePool* pool) {
  Options options;
  switch (request.inflow()) {
    case v1::kInflowUniform: options.rotor.inflow = InflowModel::kUniform; break;
    case v1::kInflowSkewed: options.rotor.inflow = InflowModel::kSkewed; break;
    default: {
      Status bad{StatusCode::kBadRequest, "inflow model not implemented (uniform|skewed)"};
      reply.points().resize(request.points().size());
      for (auto& p : reply.points()) p.status(dds::ToWire(bad));
      return bad;
    }
  }
  // Solver caps travel in the request (0 = the core's default).
  dds::ApplySolverCaps(request.options(), &options);
  std::string why;
  if (!options.IsValid(&why)) {
    Status bad{StatusCode::kBadRequest, "solver options: " + why};
    reply.points().resize(request.points().size());
    for (auto& p : reply.points()) p.status(dds::ToWire(bad));
    return bad;
  }

  reply.points().resize(request.points().size());
  // Points are independent (each carries its warm start): any thread may compute any of them.
  std::vector<Status> statuses(request.points().size());
  ForEachPoint(pool, request.points().size(), [&](std::size_t i) {
    std::string why;
    const auto& in = request.points()[i];
    auto& out = reply.points()[i];
    out.airspeed_m_per_s(in.airspeed_m_per_s());
    TrimPoint point{in.airspeed_m_per_s(), in.altitude_m(),         in.isa_dev_K(),
                    in.gross_mass_kg(),    in.climb_rate_m_per_s(), in.turn_rate_rad_per_s(),
                    in.height_agl_m()};
    FlightCondition condition;
    Status status;
    const std::string at = PointPath(i);
    InputCheck check(at);
    if (!ValidateTrimPoint(point, &check) || !MakeFlightCondition(point, &condition, &why)) {
      status = {StatusCode::kBadRequest, check.ok() ? at + ": " + why : check.Joined()};
    } else {
      std::optional<Controls> warm;
      if (!in.warm_start().empty()) {
        if (in.warm_start().size() != 6) {
          status = {StatusCode::kBadRequest,
                    FormatRuleViolation(at + ".warm_start",
                                        std::to_string(in.warm_start().size()) + " values",
                                        "empty (cold start) or the 6 controls of a trim result")};
        } else {
          std::array<double, 6> x{};
          for (std::size_t k = 0; k < 6; ++k) x[k] = in.warm_start()[k];
          warm = Controls::FromArray(x);
        }
      }
      if (status.ok()) {
        auto t0 = std::chrono::steady_clock::now();
        auto r = Trim(aircraft, condition, options, warm);
        double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto& c = r.controls;
        out.total_power_W(r.power.total_W);
        out.main_rotor_power_W(r.power.main_rotor_W);
        out.tail_rotor_power_W(r.power.tail_rotor_W);
        out.engine_power_W(r.power.per_engine_W);
        out.power_margin_W(r.power.margin_W);
        out.theta0_rad(c.theta0_rad);
        out.theta1s_rad(c.theta1s_rad);
        out.theta1c_rad(c.theta1c_rad);
        out.theta0_tail_rad(c.theta0_tail_rad);
        out.pitch_rad(c.pitch_rad);
        out.roll_rad(c.roll_rad);
        out.inflow_ratio(r.evaluation.inflow_ratio);
        out.converged(r.converged());
        out.iterations(static_cast<std::uint32_t>(r.summary.iterations));
        out.flags(r.flags);
        out.summary(dds::SummaryToWire(dds::TerminationToWire(r.summary.status),
                                        r.summary.iterations, r.summary.final_residual, wall,
                                        r.summary.message));
        // A converged point outside the envelope (above MTOW, VNE, power available) keeps the
        // flag reasons in its summary message: the numbers are right, the point is not flyable.
        if (r.converged() && r.flags != 0 && !r.reasons.empty()) {
          out.summary().message(OneLine(r.reasons));
        }
        auto x = c.AsArray();
        out.warm_start().assign(x.begin(), x.end());
        // Nothing non-finite leaves the model: such a point failed, whatever the solver said.
        const std::string non_finite = NonFiniteOutput(
            at, {{"total_power_W", r.power.total_W},     {"main_rotor_power_W", r.power.main_rotor_W},
                 {"tail_rotor_power_W", r.power.tail_rotor_W}, {"engine_power_W", r.power.per_engine_W},
                 {"power_margin_W", r.power.margin_W},  {"theta0_rad", c.theta0_rad},
                 {"theta1s_rad", c.theta1s_rad},        {"theta1c_rad", c.theta1c_rad},
                 {"theta0_tail_rad", c.theta0_tail_rad}, {"pitch_rad", c.pitch_rad},
                 {"roll_rad", c.roll_rad},              {"inflow_ratio", r.evaluation.inflow_ratio}});
        if (!non_finite.empty()) {
          out.converged(false);
          status = {StatusCode::kFailed, non_finite};
        } else if (!r.converged()) {
          status = {r.summary.status == Summary::Status::kNoConvergence ? StatusCode::kNoConvergence
                                                                        : StatusCode::kFailed,
                    at + ": " + r.summary.message +
                        (r.reasons.empty() ? "" : " (" + OneLine(r.reasons) + ")")};
        }
      }
    }
    out.status(dds::ToWire(status));
    statuses[i] = std::move(status);
  });
  BatchStatus batch("not trimmed");
  for (const auto& status : statuses) batch.Add(status);
  return batch.Result(request.points().size());
}

}  // namespace hector::trim
