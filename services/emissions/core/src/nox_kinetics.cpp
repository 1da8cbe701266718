#include "hector/emissions/nox_kinetics.hpp"

#include <cmath>
#include <cstdio>

#include "hector/common/errors.hpp"

namespace hector::emissions {

namespace {

// GRI-Mech 3.0 activation energies are in cal/mol; its gas constant.
constexpr double kR_cal_per_mol_K = 1.98720425864083;
// mol/m3 -> mol/cm3
constexpr double kPerCm3 = 1e-6;

enum Sp { kN2, kO2, kO, kN, kNO, kOH, kH, kN2O, kHO2 };
constexpr const char* kSpeciesNames[9] = {"N2", "O2", "O", "N", "NO", "OH", "H", "N2O", "HO2"};

// Stoichiometry of R1..R8 (products +, reactants -) over the species above, and sum(nu).
struct Reaction {
  std::array<int, 9> nu;
};
constexpr std::array<Reaction, 8> kReactions = {{
    // N2 O2 O  N  NO OH H  N2O HO2
    {{-1, 0, -1, 1, 1, 0, 0, 0, 0}},  // R1 N2 + O <=> NO + N
    {{0, -1, 1, -1, 1, 0, 0, 0, 0}},  // R2 N + O2 <=> NO + O
    {{0, 0, 0, -1, 1, -1, 1, 0, 0}},  // R3 N + OH <=> NO + H
    {{1, 0, 1, 0, 0, 0, 0, -1, 0}},   // R4 N2O (+M) <=> N2 + O (+M)
    {{1, 1, -1, 0, 0, 0, 0, -1, 0}},  // R5 N2O + O <=> N2 + O2
    {{0, 0, -1, 0, 2, 0, 0, -1, 0}},  // R6 N2O + O <=> 2 NO
    {{1, 0, 0, 0, 0, 1, -1, -1, 0}},  // R7 N2O + H <=> N2 + OH
    {{1, 0, 0, 0, 0, -1, 0, -1, 1}},  // R8 N2O + OH <=> N2 + HO2
}};

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

double Arrhenius_cal(double a, double ea_cal, double t) {
  return a * std::exp(-ea_cal / (kR_cal_per_mol_K * t));
}

}  // namespace

bool NoxKineticsOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(prompt_fuel_mole_fraction >= 0.0 && prompt_fuel_mole_fraction < 1.0)) {
    return fail("0 <= prompt_fuel_mole_fraction < 1");
  }
  if (!(prompt_fuel_carbon_atoms > 0.0)) return fail("prompt_fuel_carbon_atoms > 0");
  if (!(k1f_multiplier > 0.0) || !std::isfinite(k1f_multiplier)) return fail("k1f_multiplier > 0");
  std::string c;
  if (!cvode.IsValid(&c)) return fail("cvode: " + c);
  return true;
}

NoxKinetics::NoxKinetics(const ThermoDatabase& db, const NoxKineticsOptions& options)
    : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw ModelError("nox_kinetics", "options", "", why);
  for (std::size_t i = 0; i < sp_.size(); ++i) {
    sp_[i] = &db.Get(kSpeciesNames[i]);
    if (sp_[i]->intervals.empty() || sp_[i]->condensed) {
      throw ConfigError(SourceLocation{db.file(), sp_[i]->source_line, 0}, "species",
                        kSpeciesNames[i], "a gaseous species with NASA-9 intervals");
    }
  }
}

std::array<double, 8> NoxKinetics::EquilibriumConstants(double t) const {
  std::array<double, 9> g{};  // g/RT at 1 bar
  for (std::size_t i = 0; i < 9; ++i) g[i] = sp_[i]->HOverRT(t) - sp_[i]->SOverR(t);
  // Standard concentration P°/(R T) in mol/cm3.
  const double c0 = kStandardPressure_Pa / (kGasConstant_J_per_mol_K * t) * kPerCm3;
  std::array<double, 8> kc{};
  for (std::size_t r = 0; r < 8; ++r) {
    double dg = 0.0;
    int dnu = 0;
    for (std::size_t i = 0; i < 9; ++i) {
      dg += kReactions[r].nu[i] * g[i];
      dnu += kReactions[r].nu[i];
    }
    kc[r] = std::exp(-dg) * std::pow(c0, dnu);
  }
  return kc;
}

NoxRateConstants NoxKinetics::RateConstants(double t, double m) const {
  NoxRateConstants k;
  // Hanson & Salimian (1984), cm3/(mol s), T in K.
  k.kf[0] = options_.k1f_multiplier * 1.8e14 * std::exp(-38370.0 / t);
  k.kf[1] = 1.8e10 * t * std::exp(-4680.0 / t);
  k.kf[2] = 7.1e13 * std::exp(-450.0 / t);
  // GRI-Mech 3.0. R4 Lindemann fall-off: k = k_inf Pr / (1 + Pr), Pr = k0 [M] / k_inf.
  const double k_inf = Arrhenius_cal(7.91e10, 56020.0, t);
  const double k_0 = Arrhenius_cal(6.37e14, 56640.0, t);
  const double pr = k_0 * m / k_inf;
  k.kf[3] = k_inf * pr / (1.0 + pr);
  k.kf[4] = Arrhenius_cal(1.4e12, 10810.0, t);
  k.kf[5] = Arrhenius_cal(2.9e13, 23150.0, t);
  k.kf[6] = Arrhenius_cal(3.87e14, 18880.0, t);
  k.kf[7] = Arrhenius_cal(2.0e12, 21060.0, t);
  k.kc = EquilibriumConstants(t);
  for (std::size_t r = 0; r < 8; ++r) k.kr[r] = k.kf[r] / k.kc[r];
  return k;
}

NoxZoneGas NoxKinetics::ZoneGas(const EquilibriumSolver& solver, const EquilibriumState& state,
                                double phi) const {
  if (state.empty() || !(state.temperature_K > 0.0) || !(state.pressure_Pa > 0.0)) {
    throw ModelError("nox_kinetics", "state", "", "a solved equilibrium state (T > 0, P > 0)");
  }
  NoxZoneGas gas;
  gas.temperature_K = state.temperature_K;
  gas.pressure_Pa = state.pressure_Pa;
  gas.phi = phi;
  double sum_n = 0.0;
  for (double n : state.species_mol_per_kg) sum_n += n;
  gas.density_kg_per_m3 =
      state.pressure_Pa / (kGasConstant_J_per_mol_K * state.temperature_K * sum_n);
  gas.total_mol_per_cm3 =
      state.pressure_Pa / (kGasConstant_J_per_mol_K * state.temperature_K) * kPerCm3;
  auto conc = [&](const char* name) {
    const int j = solver.SpeciesIndex(name);
    if (j < 0) return 0.0;
    return state.species_mol_per_kg[static_cast<std::size_t>(j)] * gas.density_kg_per_m3 * kPerCm3;
  };
  gas.n2 = conc("N2");
  gas.o2 = conc("O2");
  gas.o = conc("O");
  gas.oh = conc("OH");
  gas.h = conc("H");
  gas.ho2 = conc("HO2");
  gas.no_equilibrium = conc("NO");
  // [M] for R4: every species counts once, with the GRI-Mech 3.0 enhanced efficiencies.
  double m = gas.total_mol_per_cm3;
  m += (6.0 - 1.0) * conc("H2O") + (2.0 - 1.0) * conc("CO2") + (1.5 - 1.0) * conc("CO") +
       (2.0 - 1.0) * conc("H2") + (0.625 - 1.0) * conc("Ar");
  gas.third_body = m;
  return gas;
}

double NoxKinetics::NitrogenQuasiSteady(const NoxZoneGas& g, const NoxRateConstants& k,
                                        double no) const {
  // d[N]/dt = 0: production by R1f, R2r, R3r; consumption by R1r, R2f, R3f.
  const double prod = k.kf[0] * g.n2 * g.o + k.kr[1] * no * g.o + k.kr[2] * no * g.h;
  const double loss = k.kr[0] * no + k.kf[1] * g.o2 + k.kf[2] * g.oh;
  return loss > 0.0 ? prod / loss : 0.0;
}

std::array<double, 2> NoxKinetics::ConcentrationRates(const NoxZoneGas& g,
                                                      const NoxRateConstants& k, double no,
                                                      double n2o) const {
  double dno = 0.0;
  double dn2o = 0.0;
  if (options_.zeldovich) {
    const double n = NitrogenQuasiSteady(g, k, no);
    const double r1 = k.kf[0] * g.n2 * g.o - k.kr[0] * no * n;
    const double r2 = k.kf[1] * n * g.o2 - k.kr[1] * no * g.o;
    const double r3 = k.kf[2] * n * g.oh - k.kr[2] * no * g.h;
    dno += r1 + r2 + r3;
  }
  if (options_.n2o_route) {
    const double r4 = k.kf[3] * n2o - k.kr[3] * g.n2 * g.o;
    const double r5 = k.kf[4] * n2o * g.o - k.kr[4] * g.n2 * g.o2;
    const double r6 = k.kf[5] * n2o * g.o - k.kr[5] * no * no;
    const double r7 = k.kf[6] * n2o * g.h - k.kr[6] * g.n2 * g.oh;
    const double r8 = k.kf[7] * n2o * g.oh - k.kr[7] * g.n2 * g.ho2;
    dn2o -= r4 + r5 + r6 + r7 + r8;
    dno += 2.0 * r6;
  }
  if (options_.prompt && options_.prompt_fuel_mole_fraction > 0.0) {
    // De Soete global prompt NO in SI (concentrations mol/m3), as in the ANSYS Fluent theory guide.
    const double t = g.temperature_K;
    const double x_o2 = g.o2 / g.total_mol_per_cm3;
    double a = 0.0;
    if (x_o2 <= 4.1e-3) {
      a = 1.0;
    } else if (x_o2 <= 1.11e-2) {
      a = -3.95 - 0.9 * std::log(x_o2);
    } else if (x_o2 < 0.03) {
      a = -0.35 - 0.1 * std::log(x_o2);
    }
    const double phi = g.phi;
    const double f = 4.75 + 0.0819 * options_.prompt_fuel_carbon_atoms - 23.2 * phi +
                     32.0 * phi * phi - 12.2 * phi * phi * phi;
    const double rt_over_p = kGasConstant_J_per_mol_K * t / g.pressure_Pa;  // m3/mol
    const double kpr = 6.4e6 * std::pow(rt_over_p, a + 1.0);
    const double o2 = g.o2 / kPerCm3, n2 = g.n2 / kPerCm3;
    const double fuel = options_.prompt_fuel_mole_fraction * g.total_mol_per_cm3 / kPerCm3;
    const double rate_si = f * kpr * std::pow(o2, a) * n2 * fuel *
                           std::exp(-303474.125 / (kGasConstant_J_per_mol_K * t));
    dno += rate_si * kPerCm3;
  }
  return {dno, dn2o};
}

std::array<double, 2> NoxKinetics::Derivatives(const NoxZoneGas& g, const NoxRateConstants& k,
                                               const NoxState& y) const {
  const double to_conc = g.density_kg_per_m3 * kPerCm3;  // (mol/kg) -> (mol/cm3)
  auto r = ConcentrationRates(g, k, y.no_mol_per_kg * to_conc, y.n2o_mol_per_kg * to_conc);
  return {r[0] / to_conc, r[1] / to_conc};
}

CvodeSummary NoxKinetics::Integrate(const NoxZoneGas& gas, double tau, NoxState& y) const {
  CvodeSummary s;
  if (!(tau >= 0.0) || !std::isfinite(tau)) {
    s.message = "residence time " + Num(tau) + " s must be finite and >= 0";
    return s;
  }
  if (!(gas.density_kg_per_m3 > 0.0) || !(gas.temperature_K > 0.0)) {
    s.message = "zone gas not set (density " + Num(gas.density_kg_per_m3) + " kg/m3)";
    return s;
  }
  if (!options_.zeldovich && !options_.n2o_route &&
      !(options_.prompt && options_.prompt_fuel_mole_fraction > 0.0)) {
    s.termination = Termination::kConverged;
    s.final_residual = tau;
    s.message = "kinetics switched off";
    return s;
  }
  const NoxRateConstants k = RateConstants(gas.temperature_K, gas.third_body);
  CvodeIntegrator integrator(
      2,
      [this, &gas, &k](double, const double* yy, double* dd) {
        auto d = Derivatives(gas, k, NoxState{yy[0], yy[1]});
        dd[0] = d[0];
        dd[1] = d[1];
      },
      options_.cvode);
  std::vector<double> v = {y.no_mol_per_kg, y.n2o_mol_per_kg};
  s = integrator.Integrate(0.0, tau, v);
  y.no_mol_per_kg = v[0];
  y.n2o_mol_per_kg = v[1];
  return s;
}

double NO2MolarMass_g_per_mol(const ThermoDatabase& db) {
  return db.Get("NO2").molar_mass_kg_per_mol * 1e3;
}

}  // namespace hector::emissions
