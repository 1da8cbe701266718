#include "emissions_wire.hpp"

#include <chrono>
#include <exception>
#include <optional>

#include "hector/common/input_check.hpp"
#include "hector/dds/convert.hpp"
#include "solver_options_wire.hpp"

namespace hector::emissions {

namespace {


void AnswerAll(const v1::EmissionsRequest& request, v1::EmissionsReply& reply, const Status& s) {
  reply.points().resize(request.points().size());
  for (auto& p : reply.points()) p.status(dds::ToWire(s));
}

}  // namespace

Status SolveEmissionsBatch(const CombustorModel& model, const v1::EmissionsRequest& request,
                           v1::EmissionsReply& reply, ComputePool* pool) {
  ChainOptions options;
  std::string why;
  const bool applied = ApplySolverOptions(request.options(), &options.equilibrium, &why);
  if (!applied || !options.IsValid(&why)) {
    Status bad{StatusCode::kBadRequest, applied ? "solver options: " + why : why};
    AnswerAll(request, reply, bad);
    return bad;
  }
  std::optional<ReactorChain> chain;
  try {
    chain.emplace(model);
  } catch (const std::exception& e) {
    Status bad{StatusCode::kBadRequest, std::string("combustor model: ") + e.what()};
    AnswerAll(request, reply, bad);
    return bad;
  }
  reply.points().resize(request.points().size());
  // Points are independent (each carries its warm start; Evaluate is const): any thread may
  // compute any of them.
  std::vector<Status> statuses(request.points().size());
  ForEachPoint(pool, request.points().size(), [&](std::size_t i) {
    const auto& in = request.points()[i];
    auto& out = reply.points()[i];
    const ChainInlet inlet{in.p3_Pa(), in.t3_K(), in.w3_kg_per_s(), in.fuel_flow_kg_per_s()};
    const std::string at = PointPath(i);
    InputCheck check(at);
    if (!inlet.Check(&check)) {
      const Status bad{StatusCode::kBadRequest, check.Joined()};
      out.converged(false);
      out.summary(dds::SummaryToWire(v1::kTerminationFailure, 0, 0.0, 0.0, bad.message));
      out.status(dds::ToWire(bad));
      statuses[i] = bad;
      return;
    }
    const std::vector<double> warm(in.warm_start().begin(), in.warm_start().end());
    const auto t0 = std::chrono::steady_clock::now();
    ChainResult r = chain->Evaluate(inlet, options, warm);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Status status;
    std::string non_finite;
    if (r.summary.converged()) {
      non_finite = NonFiniteOutput(at, {{"ei_nox_g_per_kg", r.ei_nox_g_per_kg},
                                        {"ei_co2_g_per_kg", r.ei_co2_g_per_kg},
                                        {"ei_h2o_g_per_kg", r.ei_h2o_g_per_kg},
                                        {"exit_T_K", r.exit_T_K}});
      if (non_finite.empty() && (r.ei_nox_g_per_kg < 0.0 || r.ei_co2_g_per_kg < 0.0 ||
                                 r.ei_h2o_g_per_kg < 0.0)) {
        non_finite = at + ": a negative emission index (EI NOx " + FormatNumber(r.ei_nox_g_per_kg) +
                     ", CO2 " + FormatNumber(r.ei_co2_g_per_kg) + ", H2O " +
                     FormatNumber(r.ei_h2o_g_per_kg) + " g/kg) is out of physics (model failure)";
      }
    }
    if (!non_finite.empty()) {
      r.summary.termination = Termination::kFailure;
      r.summary.message = non_finite;
      status = {StatusCode::kFailed, non_finite};
    } else if (r.summary.converged()) {
      out.ei_nox_g_per_kg(r.ei_nox_g_per_kg);
      out.ei_co2_g_per_kg(r.ei_co2_g_per_kg);
      out.ei_h2o_g_per_kg(r.ei_h2o_g_per_kg);
      out.co_resolved(r.co_resolved);
      out.ei_co_g_per_kg(0.0);
      out.exit_T_K(r.exit_T_K);
      for (const auto& z : r.zones) {
        v1::ZoneResult w;
        w.name(z.name);
        w.T_K(z.temperature_K);
        w.phi(z.phi);
        w.residence_time_s(z.residence_time_s);
        out.zones().push_back(w);
      }
      out.warm_start().assign(r.warm_start.begin(), r.warm_start.end());
    } else {
      const StatusCode code = r.bad_input    ? StatusCode::kBadRequest
                              : r.infeasible ? StatusCode::kInfeasible
                              : r.summary.termination == Termination::kNoConvergence
                                  ? StatusCode::kNoConvergence
                                  : StatusCode::kFailed;
      status = {code, at + ": " + r.summary.message};
    }
    out.converged(r.summary.converged());
    out.iterations(static_cast<std::uint32_t>(r.summary.iterations));
    out.summary(dds::SummaryToWire(dds::TerminationToWire(r.summary.termination),
                                   r.summary.iterations, r.summary.final_residual, wall,
                                   r.summary.message));
    out.status(dds::ToWire(status));
    statuses[i] = std::move(status);
  });
  BatchStatus batch("not evaluated");
  for (const auto& status : statuses) batch.Add(status);
  return batch.Result(request.points().size());
}

}  // namespace hector::emissions
