#include "equilibrium_wire.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hector/common/errors.hpp"
#include "hector/common/input_check.hpp"
#include "hector/dds/convert.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "solver_options_wire.hpp"
#include "hector/emissions/reactants.hpp"

namespace hector::emissions {

namespace {


// The input rules of one point, recorded in `check`.
void CheckPoint(const v1::EquilibriumPointRequest& p, InputCheck* check) {
  check->Check(p.problem() == v1::kProblemHP || p.problem() == v1::kProblemTP, "problem",
               std::to_string(static_cast<int>(p.problem())), "kProblemHP or kProblemTP");
  check->Check(!p.fuel().empty(), "fuel", "\"\"", "names a fuel species of the thermo data");
  check->PositiveUpTo("phi", p.phi(), 20.0);
  check->InRange("t_in_K", p.t_in_K(), 200.0, 6000.0);
  check->PositiveUpTo("p_atm", p.p_atm(), 1000.0);
  if (p.problem() == v1::kProblemTP) {
    check->InRange("t_K", p.t_K(), 200.0, 6000.0);
  } else if (p.problem() == v1::kProblemHP) {
    check->Check(p.t_K() == 0.0, "t_K", p.t_K(), "t_K = 0 for an HP problem (t_K is a TP input)");
  }
}

}  // namespace

Status SolveEquilibriumBatch(const ThermoDatabase& db, const v1::EquilibriumRequest& request,
                             v1::EquilibriumReply& reply) {
  EquilibriumOptions options;
  reply.points().resize(request.points().size());
  std::string why;
  const bool applied = ApplySolverOptions(request.options(), &options, &why);
  if (!applied || !options.IsValid(&why)) {
    Status bad{StatusCode::kBadRequest, applied ? "solver options: " + why : why};
    for (auto& p : reply.points()) p.status(dds::ToWire(bad));
    return bad;
  }
  // One solver per distinct species set of the batch.
  std::map<std::vector<std::string>, std::unique_ptr<EquilibriumSolver>> solvers;
  BatchStatus batch("not solved");
  for (std::size_t i = 0; i < request.points().size(); ++i) {
    const auto& in = request.points()[i];
    auto& out = reply.points()[i];
    const std::string path = PointPath(i);
    const std::string at = path + ": ";
    Status status;
    InputCheck check(path);
    CheckPoint(in, &check);
    if (!check.ok()) {
      status = {StatusCode::kBadRequest, check.Joined()};
    } else try {
      std::vector<std::string> species(in.species().begin(), in.species().end());
      if (species.empty()) species = DefaultProducts18();
      auto& solver = solvers[species];
      if (!solver) solver = std::make_unique<EquilibriumSolver>(db, species);
      const auto fa = MakeFuelAir(db, in.fuel(), in.phi(), in.t_in_K(), in.t_in_K());
      EquilibriumProblem p;
      p.kind =
          in.problem() == v1::kProblemTP ? EquilibriumProblemKind::kTP : EquilibriumProblemKind::kHP;
      p.pressure_Pa = in.p_atm() * kAtmosphere_Pa;
      p.temperature_K = p.kind == EquilibriumProblemKind::kTP ? in.t_K() : 0.0;
      p.enthalpy_J_per_kg = fa.mixture.Enthalpy_J_per_kg();
      p.element_mol_per_kg = fa.mixture.ElementVector(*solver);

      const std::size_t stride = 2 + solver->elements().size();
      std::string note;
      EquilibriumState warm;
      const EquilibriumState* start = nullptr;
      if (!in.warm_start().empty()) {
        if (in.warm_start().size() == stride) {
          warm = StateFromPotentials(*solver, in.warm_start().data(), p.pressure_Pa);
          start = &warm;
        } else {
          note = "warm start ignored (" + std::to_string(in.warm_start().size()) +
                 " values, expected " + std::to_string(stride) + ")";
        }
      }
      const auto t0 = std::chrono::steady_clock::now();
      EquilibriumState st;
      auto summary = solver->Solve(p, options, start, &st);
      if (!summary.converged() && start != nullptr) {
        const int warm_iterations = summary.iterations;
        summary = solver->Solve(p, options, nullptr, &st);
        note = "warm start did not converge in " + std::to_string(warm_iterations) +
               " iterations; solved cold";
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out.T_K(st.temperature_K);
      out.far(fa.far);
      out.species().assign(solver->species().begin(), solver->species().end());
      const auto x = st.MoleFractions();
      out.X().assign(x.begin(), x.end());
      const std::string non_finite =
          summary.converged() ? NonFiniteOutput(path, {{"T_K", st.temperature_K}, {"far", fa.far}})
                              : "";
      bool x_finite = true;
      for (double v : x) x_finite = x_finite && std::isfinite(v) && v >= 0.0;
      if (summary.converged() && (!non_finite.empty() || !x_finite)) {
        summary.termination = Termination::kFailure;
        summary.message =
            non_finite.empty() ? path + ".X: a mole fraction is negative or not finite (model failure)"
                               : non_finite;
      }
      out.converged(summary.converged());
      out.iterations(static_cast<std::uint32_t>(summary.iterations));
      out.summary(dds::SummaryToWire(
          dds::TerminationToWire(summary.termination), summary.iterations,
          summary.final_residual, wall,
          note.empty() ? summary.message
                       : (summary.message.empty() ? note : summary.message + "; " + note)));
      if (summary.converged()) {
        const auto packed = PackWarmStart(st);
        out.warm_start().assign(packed.begin(), packed.end());
      } else {
        status = {summary.termination == Termination::kNoConvergence ? StatusCode::kNoConvergence
                                                                      : StatusCode::kFailed,
                  summary.message.rfind(path, 0) == 0 ? summary.message : at + summary.message};
      }
    } catch (const ConfigError& e) {
      status = {StatusCode::kBadRequest, at + e.what()};
    } catch (const ModelError& e) {
      status = {StatusCode::kBadRequest, at + e.what()};
    } catch (const std::exception& e) {
      status = {StatusCode::kFailed, at + e.what()};
    }
    out.status(dds::ToWire(status));
    batch.Add(status);
  }
  return batch.Result(request.points().size());
}

}  // namespace hector::emissions
