#include "hector/emissions/reactor_chain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "hector/common/errors.hpp"
#include "hector/emissions/reactants.hpp"

namespace hector::emissions {

namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

bool Fail(std::string* why, const std::string& m) {
  if (why != nullptr) *why = m;
  return false;
}

/// Element amounts (mol/s, in solver order) and enthalpy flow (W) of a stream.
struct Stream {
  double mass_kg_per_s = 0.0;
  std::vector<double> elements_mol_per_s;
  double enthalpy_W = 0.0;
  void Add(const Stream& o) {
    if (elements_mol_per_s.empty()) elements_mol_per_s.assign(o.elements_mol_per_s.size(), 0.0);
    mass_kg_per_s += o.mass_kg_per_s;
    for (std::size_t i = 0; i < o.elements_mol_per_s.size(); ++i) {
      elements_mol_per_s[i] += o.elements_mol_per_s[i];
    }
    enthalpy_W += o.enthalpy_W;
  }
};

Stream MakeStream(const ReactantMixture& per_kg, const EquilibriumSolver& solver, double mdot) {
  Stream s;
  s.mass_kg_per_s = mdot;
  s.elements_mol_per_s = per_kg.ElementVector(solver);
  for (double& b : s.elements_mol_per_s) b *= mdot;
  s.enthalpy_W = per_kg.Enthalpy_J_per_kg() * mdot;
  return s;
}


}  // namespace

const std::array<std::string, kZoneCount>& ZoneNames() {
  static const std::array<std::string, kZoneCount> kNames = {"flame_front", "primary",
                                                             "intermediate", "dilution"};
  return kNames;
}

bool CombustorGeometry::IsValid(std::string* why) const {
  for (std::size_t k = 0; k < kZoneCount; ++k) {
    if (!(relative_volume[k] > 0.0) || !std::isfinite(relative_volume[k])) {
      return Fail(why, "relative_volume of " + ZoneNames()[k] + " > 0");
    }
  }
  if (!(reference_volume_m3 > 0.0) || !std::isfinite(reference_volume_m3)) {
    return Fail(why, "reference_volume_m3 > 0");
  }
  if (!(flame_front_fuel_fraction > 0.0 && flame_front_fuel_fraction <= 1.0)) {
    return Fail(why, "0 < flame_front_fuel_fraction <= 1");
  }
  if (!(flame_front_phi > 0.0 && flame_front_phi <= 3.0))
    return Fail(why, "0 < flame_front_phi <= 3");
  if (!(primary_air_fraction >= 0.0 && primary_air_fraction < 1.0)) {
    return Fail(why, "0 <= primary_air_fraction < 1");
  }
  if (!(intermediate_air_fraction >= 0.0 && intermediate_air_fraction < 1.0)) {
    return Fail(why, "0 <= intermediate_air_fraction < 1");
  }
  if (!(primary_air_fraction + intermediate_air_fraction < 1.0)) {
    return Fail(why, "primary_air_fraction + intermediate_air_fraction < 1");
  }
  if (!(liner_pressure_drop_fraction >= 0.0 && liner_pressure_drop_fraction < 0.2)) {
    return Fail(why, "0 <= liner_pressure_drop_fraction < 0.2");
  }
  if (!(fuel_temperature_K > 0.0)) return Fail(why, "fuel_temperature_K > 0");
  if (fuel_species.empty()) return Fail(why, "fuel_species named");
  if (product_species.empty()) return Fail(why, "product_species listed");
  return true;
}

bool ChainInlet::Check(InputCheck* check) const {
  // A combustor inlet of a gas turbine: 0.1 bar (idle at altitude) to 100 bar.
  check->InRange("p3_Pa", p3_Pa, 1.0e4, 1.0e7);
  check->InRange("t3_K", t3_K, 200.0, 1200.0);
  check->PositiveUpTo("w3_kg_per_s", w3_kg_per_s, 1000.0);
  check->PositiveUpTo("fuel_flow_kg_per_s", fuel_kg_per_s, 100.0);
  return check->ok();
}

bool ChainInlet::IsValid(std::string* why) const {
  InputCheck check;
  if (Check(&check)) return true;
  return Fail(why, check.Joined());
}

bool ChainOptions::IsValid(std::string* why) const {
  std::string w;
  if (!equilibrium.IsValid(&w)) return Fail(why, "equilibrium: " + w);
  if (!kinetics.IsValid(&w)) return Fail(why, "kinetics: " + w);
  if (!(volume_scale_override >= 0.0) || !std::isfinite(volume_scale_override)) {
    return Fail(why, "volume_scale_override >= 0");
  }
  return true;
}

std::string ChainSummary::BriefReport() const {
  char buf[96];
  std::snprintf(buf, sizeof(buf), " after %d equilibrium iterations (final residual %.3g)",
                iterations, final_residual);
  return std::string(TerminationName(termination)) + buf + (message.empty() ? "" : ": " + message);
}

ReactorChain::ReactorChain(CombustorModel model)
    : model_(std::move(model)),
      solver_(model_.thermo ? EquilibriumSolver(*model_.thermo, model_.geometry.product_species)
                            : throw ModelError("reactor_chain", "thermo", "null",
                                               "the model carries its thermo data")) {
  std::string why;
  if (!model_.geometry.IsValid(&why)) throw ModelError("reactor_chain", "geometry", "", why);
  if (!(model_.volume_scale > 0.0) || !std::isfinite(model_.volume_scale)) {
    throw ModelError("reactor_chain", "volume_scale", Num(model_.volume_scale), "> 0");
  }
  const ThermoDatabase& db = *model_.thermo;
  fuel_ = &db.Get(model_.geometry.fuel_species);
  // FAR_st with the valence rule of RP-1311 (the same as MakeFuelAir).
  far_st_ =
      MakeFuelAir(db, model_.geometry.fuel_species, 1.0, model_.geometry.fuel_temperature_K, 298.15)
          .stoichiometric_far;
  const double m_fuel = fuel_->molar_mass_kg_per_mol;
  ei_co2_ = 1000.0 * fuel_->Atoms("C") * db.Get("CO2").molar_mass_kg_per_mol / m_fuel;
  ei_h2o_ = 1000.0 * 0.5 * fuel_->Atoms("H") * db.Get("H2O").molar_mass_kg_per_mol / m_fuel;
  m_no2_g_per_mol_ = NO2MolarMass_g_per_mol(db);
  if (solver_.SpeciesIndex("NO") < 0 || solver_.SpeciesIndex("O") < 0 ||
      solver_.SpeciesIndex("N2") < 0 || solver_.SpeciesIndex("O2") < 0) {
    throw ConfigError(SourceLocation{db.file(), 0, 0}, "product_species", "",
                      "the product set carries at least N2, O2, O and NO (the NOx kinetics)");
  }
}

ChainResult ReactorChain::Evaluate(const ChainInlet& inlet, const ChainOptions& options,
                                   const std::vector<double>& warm_start) const {
  ChainResult r;
  r.far_st = far_st_;
  r.ei_co2_g_per_kg = ei_co2_;
  r.ei_h2o_g_per_kg = ei_h2o_;
  r.co_resolved = false;
  std::string why;
  if (!inlet.IsValid(&why)) {
    r.summary.message = "inlet state: " + why;
    r.bad_input = true;
    return r;
  }
  if (!options.IsValid(&why)) {
    r.summary.message = "options: " + why;
    r.bad_input = true;
    return r;
  }
  const CombustorGeometry& g = model_.geometry;
  const double scale =
      options.volume_scale_override > 0.0 ? options.volume_scale_override : model_.volume_scale;
  const double wf = inlet.fuel_kg_per_s;
  const double w3 = inlet.w3_kg_per_s;
  // Zone air and fuel (methodology §4.1).
  const double fuel_ff = g.flame_front_fuel_fraction * wf;
  const double air_ff = fuel_ff / (g.flame_front_phi * far_st_);
  const std::array<double, kZoneCount> fuel_in = {fuel_ff, wf - fuel_ff, 0.0, 0.0};
  std::array<double, kZoneCount> air_in = {air_ff, g.primary_air_fraction * w3,
                                           g.intermediate_air_fraction * w3, 0.0};
  air_in[3] = w3 - air_in[0] - air_in[1] - air_in[2];
  if (air_in[3] < 0.0) {
    r.summary.message = "zone air exceeds the liner air: flame front " + Num(air_ff / w3) +
                        " (fuel-scheduled) + "
                        "primary " +
                        Num(g.primary_air_fraction) + " + intermediate " +
                        Num(g.intermediate_air_fraction) + " = " + Num((w3 - air_in[3]) / w3) +
                        " of W3 > 1 (fuel/air ratio " + Num(wf / w3) +
                        " too high for this geometry)";
    r.infeasible = true;
    return r;
  }
  const bool use_warm = warm_start.size() == kZoneCount * warm_start_stride();
  std::string note;
  if (!warm_start.empty() && !use_warm) {
    note = "warm start ignored (" + std::to_string(warm_start.size()) + " values, expected " +
           std::to_string(kZoneCount * warm_start_stride()) + ")";
  }
  try {
    const ThermoDatabase& db = *model_.thermo;
    ReactantMixture air;
    double air_molar_mass = 0.0;
    for (const auto& [name, x] : DryAirMoleFractions())
      air_molar_mass += x * db.Get(name).molar_mass_kg_per_mol;
    for (const auto& [name, x] : DryAirMoleFractions()) {
      const Species& s = db.Get(name);
      air.Add(s, x * s.molar_mass_kg_per_mol / air_molar_mass, inlet.t3_K);
    }
    ReactantMixture fuel;
    fuel.Add(*fuel_, 1.0, g.fuel_temperature_K);
    const NoxKinetics kinetics(db, options.kinetics);
    const double p_zone = inlet.p3_Pa * (1.0 - g.liner_pressure_drop_fraction);
    double vol_sum = 0.0;
    for (double v : g.relative_volume) vol_sum += v;

    Stream flow;  // everything that entered so far
    NoxState nox;
    double fuel_total = 0.0, air_total = 0.0;
    const int j_no = solver_.SpeciesIndex("NO");
    r.summary.termination = Termination::kConverged;
    for (std::size_t k = 0; k < kZoneCount; ++k) {
      ZoneResult z;
      z.name = ZoneNames()[k];
      z.air_in_kg_per_s = air_in[k];
      z.fuel_in_kg_per_s = fuel_in[k];
      const double m_before = flow.mass_kg_per_s;
      if (air_in[k] > 0.0) flow.Add(MakeStream(air, solver_, air_in[k]));
      if (fuel_in[k] > 0.0) flow.Add(MakeStream(fuel, solver_, fuel_in[k]));
      fuel_total += fuel_in[k];
      air_total += air_in[k];
      const double mdot = flow.mass_kg_per_s;
      z.mass_flow_kg_per_s = mdot;
      z.phi = fuel_total / air_total / far_st_;
      // Mixing conserves the amounts: specific NO and N2O dilute with the new inflow.
      if (mdot > 0.0) {
        nox.no_mol_per_kg *= m_before / mdot;
        nox.n2o_mol_per_kg *= m_before / mdot;
      }
      EquilibriumProblem p;
      p.kind = EquilibriumProblemKind::kHP;
      p.pressure_Pa = p_zone;
      p.enthalpy_J_per_kg = flow.enthalpy_W / mdot;
      p.element_mol_per_kg = flow.elements_mol_per_s;
      for (double& b : p.element_mol_per_kg) b /= mdot;
      EquilibriumState st;
      EquilibriumState warm;
      const EquilibriumState* start = nullptr;
      if (use_warm) {
        warm = StateFromPotentials(solver_, warm_start.data() + k * warm_start_stride(), p_zone);
        start = &warm;
      }
      auto es = solver_.Solve(p, options.equilibrium, start, &st);
      if (!es.converged() && start != nullptr) {
        // A poor warm start must not fail the point: retry cold.
        es = solver_.Solve(p, options.equilibrium, nullptr, &st);
      }
      r.summary.iterations += es.iterations;
      r.summary.final_residual = std::max(r.summary.final_residual, es.final_residual);
      z.equilibrium_iterations = es.iterations;
      if (!es.converged()) {
        r.summary.termination = es.termination == Termination::kNoConvergence
                                    ? Termination::kNoConvergence
                                    : Termination::kFailure;
        r.summary.message = z.name + " zone equilibrium: " + es.BriefReport();
        r.zones.push_back(z);
        return r;
      }
      z.temperature_K = st.temperature_K;
      z.pressure_Pa = p_zone;
      const NoxZoneGas gas = kinetics.ZoneGas(solver_, st, z.phi);
      z.density_kg_per_m3 = gas.density_kg_per_m3;
      z.volume_m3 = scale * g.reference_volume_m3 * g.relative_volume[k] / vol_sum;
      z.residence_time_s = gas.density_kg_per_m3 * z.volume_m3 / mdot;
      z.no_equilibrium_mol_per_kg = st.species_mol_per_kg[static_cast<std::size_t>(j_no)];
      const auto ks = kinetics.Integrate(gas, z.residence_time_s, nox);
      z.cvode_steps = ks.iterations;
      if (!ks.converged()) {
        r.summary.termination = ks.termination;
        r.summary.message = z.name + " zone NOx kinetics: " + ks.BriefReport();
        r.zones.push_back(z);
        return r;
      }
      z.no_mol_per_kg = nox.no_mol_per_kg;
      z.n2o_mol_per_kg = nox.n2o_mol_per_kg;
      r.zones.push_back(z);
      // Warm start of the next evaluation: {T, ln n, pi}.
      const auto packed = PackWarmStart(st);
      r.warm_start.insert(r.warm_start.end(), packed.begin(), packed.end());
    }
    r.exit_T_K = r.zones.back().temperature_K;
    // NOx = NO (+ NO2, not kinetic here) as NO2-equivalent mass per kg of fuel.
    const double n_nox_mol_per_s = nox.no_mol_per_kg * flow.mass_kg_per_s;
    r.ei_nox_g_per_kg = m_no2_g_per_mol_ * n_nox_mol_per_s / wf;
    if (r.warm_start.size() > 32) r.warm_start.clear();
    r.summary.message = note;
  } catch (const std::exception& e) {
    r.summary.termination = Termination::kFailure;
    r.summary.message = std::string("reactor chain: ") + e.what();
  }
  return r;
}

CalibrationResult CalibrateVolumeScale(const ReactorChain& chain, const ChainInlet& inlet,
                                       double target, const ChainOptions& options,
                                       double tolerance) {
  CalibrationResult c;
  if (!(target > 0.0) || !std::isfinite(target)) {
    c.summary.message = "target EI " + Num(target) + " g/kg must be > 0";
    return c;
  }
  ChainOptions o = options;
  auto eval = [&](double scale, double* ei) -> bool {
    o.volume_scale_override = scale;
    auto r = chain.Evaluate(inlet, o);
    ++c.evaluations;
    c.summary.iterations += r.summary.iterations;
    if (!r.summary.converged()) {
      c.summary.termination = r.summary.termination;
      c.summary.message = "chain at volume scale " + Num(scale) + ": " + r.summary.message;
      return false;
    }
    *ei = r.ei_nox_g_per_kg;
    return true;
  };
  // Secant on ln EI(ln s); EI ~ s^0.9 while NO << NO_eq gives the first step.
  double s0 = 1.0, e0 = 0.0;
  if (!eval(s0, &e0)) return c;
  if (!(e0 > 0.0)) {
    c.summary.termination = Termination::kFailure;
    c.summary.message = "EI NOx is zero at volume scale 1 (kinetics off?)";
    return c;
  }
  double s1 = s0 * std::pow(target / e0, 1.0 / 0.9), e1 = 0.0;
  if (!eval(s1, &e1)) return c;
  for (int it = 0; it < 60; ++it) {
    c.volume_scale = s1;
    c.ei_nox_g_per_kg = e1;
    c.summary.final_residual = std::abs(e1 / target - 1.0);
    if (c.summary.final_residual <= tolerance) {
      c.summary.termination = Termination::kConverged;
      c.summary.message.clear();
      return c;
    }
    const double slope = (std::log(e1) - std::log(e0)) / (std::log(s1) - std::log(s0));
    if (!(slope > 1e-3) || !std::isfinite(slope)) {
      c.summary.termination = Termination::kFailure;
      c.summary.message =
          "EI NOx no longer rises with the volume (d ln EI / d ln V = " + Num(slope) +
          " at scale " + Num(s1) + ", EI " + Num(e1) +
          " g/kg): the target lies beyond the equilibrium NO of the chain";
      return c;
    }
    double step = (std::log(target) - std::log(e1)) / slope;
    step = std::clamp(step, -3.0, 3.0);
    s0 = s1;
    e0 = e1;
    s1 = s1 * std::exp(step);
    if (!eval(s1, &e1)) return c;
  }
  c.summary.termination = Termination::kNoConvergence;
  c.summary.message =
      "no convergence in 60 secant steps (EI " + Num(e1) + " g/kg at scale " + Num(s1) + ")";
  return c;
}

}  // namespace hector::emissions
