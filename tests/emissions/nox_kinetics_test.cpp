// NOx kinetics (methodology §4.2, §4.3): the Zeldovich-only kinetics against the closed form
//   d[NO]/dt = 2 R1 (1 - a^2) / (1 + a R1 / (R2 + R3)),  a = [NO]/[NO]eq,
// both as a rate and integrated over the residence time, far from equilibrium and near it
// (a ~ 0.8-0.95); the initial NO formation rate at fixed-T,P equilibrium states against
// 2 k1f [O][N2] from the mole fractions NASA CEA gives (reference file); the N2O route as a
// kinetic species; the prompt-NO switch; and the CVODE wrapper (success and error paths).
// Everything the closed form needs (k1f, K_c, the reverse rates) is computed here from the
// published constants and the NASA-9 blocks, not taken from the kinetics code.
#include "hector/emissions/nox_kinetics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hector/common/errors.hpp"
#include "hector/emissions/cvode_integrator.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/reactants.hpp"

namespace hector::emissions {
namespace {

const ThermoDatabase& Db() {
  static const ThermoDatabase db =
      ThermoDatabase::Load(std::string(HECTOR_SOURCE_DIR) + "/data/thermo/nasa9_cea_subset.inp");
  return db;
}

// g/RT at 1 bar of a species, by hand from its NASA-9 block.
double GOverRT(const std::string& name, double t) {
  const Species& s = Db().Get(name);
  return s.HOverRT(t) - s.SOverR(t);
}

struct ClosedForm {
  double r1, r2, r3, no_eq;  // mol/(cm3 s), mol/cm3
  double Rate(double alpha) const {
    return 2.0 * r1 * (1.0 - alpha * alpha) / (1.0 + alpha * r1 / (r2 + r3));
  }
  // Time for alpha0 -> alpha (the separable ODE d alpha/dt = Rate(alpha)/no_eq).
  double Time(double alpha0, double alpha) const {
    const double k = r1 / (r2 + r3);
    auto f = [k](double a) { return std::atanh(a) - 0.5 * k * std::log(1.0 - a * a); };
    return no_eq / (2.0 * r1) * (f(alpha) - f(alpha0));
  }
  double Alpha(double alpha0, double t) const {  // inverse of Time by bisection
    double lo = alpha0, hi = 1.0 - 1e-15;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (Time(alpha0, mid) < t ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

// The closed form's R1, R2, R3 from the zone gas: k1f as published, k2r = k2f/Kc2 and
// k3r = k3f/Kc3 with Kc from the NASA-9 Gibbs functions (Delta nu = 0: Kc = Kp).
ClosedForm MakeClosedForm(const NoxZoneGas& g) {
  const double t = g.temperature_K;
  const double k1f = 1.8e14 * std::exp(-38370.0 / t);
  const double k2f = 1.8e10 * t * std::exp(-4680.0 / t);
  const double k3f = 7.1e13 * std::exp(-450.0 / t);
  const double kc2 =
      std::exp(-(GOverRT("NO", t) + GOverRT("O", t) - GOverRT("N", t) - GOverRT("O2", t)));
  const double kc3 =
      std::exp(-(GOverRT("NO", t) + GOverRT("H", t) - GOverRT("N", t) - GOverRT("OH", t)));
  ClosedForm c;
  c.no_eq = g.no_equilibrium;
  c.r1 = k1f * g.o * g.n2;
  c.r2 = k2f / kc2 * c.no_eq * g.o;
  c.r3 = k3f / kc3 * c.no_eq * g.h;
  return c;
}

struct Zone {
  EquilibriumSolver solver;
  EquilibriumState state;
};

Zone HpZone(double phi, double t_in_K, double p_atm) {
  Zone z{EquilibriumSolver(Db(), DefaultProducts18()), {}};
  auto fa = MakeFuelAir(Db(), "Jet-A(g)", phi, t_in_K, t_in_K);
  EquilibriumProblem p;
  p.kind = EquilibriumProblemKind::kHP;
  p.pressure_Pa = p_atm * kAtmosphere_Pa;
  p.enthalpy_J_per_kg = fa.mixture.Enthalpy_J_per_kg();
  p.element_mol_per_kg = fa.mixture.ElementVector(z.solver);
  EXPECT_TRUE(z.solver.Solve(p, EquilibriumOptions{}, nullptr, &z.state).converged());
  return z;
}

NoxKineticsOptions ZeldovichOnly() {
  NoxKineticsOptions o;
  o.zeldovich = true;
  o.n2o_route = false;
  o.prompt = false;
  return o;
}

TEST(NoxKinetics, ZeldovichRateMatchesClosedFormFarAndNearEquilibrium) {
  for (double phi : {0.6, 0.9, 1.0}) {
    auto z = HpZone(phi, 700.0, 10.0);
    NoxKinetics kin(Db(), ZeldovichOnly());
    const auto gas = kin.ZoneGas(z.solver, z.state, phi);
    const auto k = kin.RateConstants(gas.temperature_K, gas.third_body);
    const auto cf = MakeClosedForm(gas);
    for (double alpha : {0.0, 0.05, 0.3, 0.6, 0.8, 0.9, 0.95}) {
      const auto r = kin.ConcentrationRates(gas, k, alpha * cf.no_eq, 0.0);
      EXPECT_NEAR(r[0] / cf.Rate(alpha), 1.0, 1e-4)
          << "phi " << phi << " T " << gas.temperature_K << " alpha " << alpha;
      EXPECT_EQ(r[1], 0.0);
    }
  }
}

TEST(NoxKinetics, ZeldovichIntegratedMatchesClosedForm) {
  auto z = HpZone(0.9, 700.0, 10.0);
  NoxKinetics kin(Db(), ZeldovichOnly());
  const auto gas = kin.ZoneGas(z.solver, z.state, 0.9);
  const auto cf = MakeClosedForm(gas);
  const double to_specific = 1.0 / (gas.density_kg_per_m3 * 1e-6);  // mol/cm3 -> mol/kg
  // Far from equilibrium: from zero NO over a time that reaches alpha ~ 0.3.
  {
    const double tau = cf.Time(0.0, 0.3);
    NoxState y;
    auto s = kin.Integrate(gas, tau, y);
    ASSERT_TRUE(s.converged()) << s.BriefReport();
    const double alpha = y.no_mol_per_kg / (cf.no_eq * to_specific);
    EXPECT_NEAR(alpha / cf.Alpha(0.0, tau), 1.0, 1e-4) << "alpha " << alpha;
  }
  // Near equilibrium: 0.8 -> 0.95 over the closed-form time (a long tau).
  {
    const double tau = cf.Time(0.8, 0.95);
    NoxState y{0.8 * cf.no_eq * to_specific, 0.0};
    auto s = kin.Integrate(gas, tau, y);
    ASSERT_TRUE(s.converged()) << s.BriefReport();
    const double alpha = y.no_mol_per_kg / (cf.no_eq * to_specific);
    EXPECT_NEAR(alpha / 0.95, 1.0, 1e-4) << "alpha " << alpha << " tau " << tau;
    EXPECT_NEAR((1.0 - alpha) / 0.05, 1.0, 2e-3) << "distance to equilibrium";
  }
}

// The CEA reference file: columns by name.
std::vector<std::map<std::string, std::string>> ReadCea() {
  std::ifstream in(std::string(HECTOR_SOURCE_DIR) +
                   "/tests/validation/cea_equilibrium/cea_equilibrium_reference.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; std::getline(ss, c, ','); ++i) {
      if (i < head.size()) row[head[i]] = c;
    }
    rows.push_back(row);
  }
  return rows;
}

TEST(NoxKinetics, InitialZeldovichRateAtCeaStatesIsTwoK1fON2) {
  int checked = 0;
  for (const auto& row : ReadCea()) {
    if (row.at("problem") != "tp") continue;
    const double t = std::stod(row.at("T_fixed_K"));
    const double p_pa = std::stod(row.at("P_bar")) * 1e5;
    const double phi = std::stod(row.at("phi"));
    EquilibriumSolver solver(Db(), ReferenceProducts14());
    auto fa = MakeFuelAir(Db(), row.at("fuel"), phi, std::stod(row.at("fuel_T_K")),
                          std::stod(row.at("oxidant_T_K")));
    EquilibriumProblem p;
    p.kind = EquilibriumProblemKind::kTP;
    p.pressure_Pa = p_pa;
    p.temperature_K = t;
    p.element_mol_per_kg = fa.mixture.ElementVector(solver);
    EquilibriumState st;
    ASSERT_TRUE(solver.Solve(p, EquilibriumOptions{}, nullptr, &st).converged());
    NoxKinetics kin(Db(), ZeldovichOnly());
    const auto gas = kin.ZoneGas(solver, st, phi);
    const auto k = kin.RateConstants(t, gas.third_body);
    const double rate = kin.ConcentrationRates(gas, k, 0.0, 0.0)[0];
    // From CEA's mole fractions: [X] = X P / (R T), mol/cm3.
    const double c = p_pa / (kGasConstant_J_per_mol_K * t) * 1e-6;
    const double expected = 2.0 * 1.8e14 * std::exp(-38370.0 / t) * std::stod(row.at("X_O")) * c *
                            std::stod(row.at("X_N2")) * c;
    EXPECT_NEAR(rate / expected, 1.0, 1e-3) << row.at("case_id");
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(NoxKinetics, ReverseRatesComeFromEquilibriumConstants) {
  NoxKinetics kin(Db(), NoxKineticsOptions{});
  for (double t : {1200.0, 1800.0, 2400.0}) {
    const auto k = kin.RateConstants(t, 1e-5);
    for (std::size_t r = 0; r < 8; ++r) {
      EXPECT_NEAR(k.kf[r] / k.kr[r] / k.kc[r], 1.0, 1e-12) << "R" << r + 1;
    }
    // R4 N2O <=> N2 + O has Delta nu = +1: Kc = Kp * (P0 / R T) in mol/cm3.
    const double kp4 = std::exp(-(GOverRT("N2", t) + GOverRT("O", t) - GOverRT("N2O", t)));
    const double c0 = 1e5 / (kGasConstant_J_per_mol_K * t) * 1e-6;
    EXPECT_NEAR(k.kc[3] / (kp4 * c0), 1.0, 1e-12);
    // R1 equilibrium constant from the same data.
    const double kc1 =
        std::exp(-(GOverRT("NO", t) + GOverRT("N", t) - GOverRT("N2", t) - GOverRT("O", t)));
    EXPECT_NEAR(k.kc[0] / kc1, 1.0, 1e-12);
  }
}

TEST(NoxKinetics, Lindemann) {
  NoxKinetics kin(Db(), NoxKineticsOptions{});
  const double t = 2000.0;
  const double r_cal = 1.98720425864083;
  const double kinf = 7.91e10 * std::exp(-56020.0 / (r_cal * t));
  const double k0 = 6.37e14 * std::exp(-56640.0 / (r_cal * t));
  for (double m : {1e-7, 1e-5, 1e-3, 1.0}) {
    const double pr = k0 * m / kinf;
    EXPECT_NEAR(kin.RateConstants(t, m).kf[3] / (kinf * pr / (1.0 + pr)), 1.0, 1e-12);
  }
  // Low-pressure limit k0 [M], high-pressure limit k_inf.
  EXPECT_NEAR(kin.RateConstants(t, 1e-12).kf[3] / (k0 * 1e-12), 1.0, 1e-6);
  EXPECT_NEAR(kin.RateConstants(t, 1e12).kf[3] / kinf, 1.0, 1e-6);
}

TEST(NoxKinetics, N2ORouteIsKineticAndAddsNO) {
  auto z = HpZone(0.6, 700.0, 10.0);  // lean, ~1900 K: the N2O route matters most
  NoxKineticsOptions with;
  NoxKinetics kin_with(Db(), with);
  NoxKinetics kin_zel(Db(), ZeldovichOnly());
  const auto gas = kin_with.ZoneGas(z.solver, z.state, 0.6);
  NoxState a, b;
  const double tau = 2e-3;
  ASSERT_TRUE(kin_with.Integrate(gas, tau, a).converged());
  ASSERT_TRUE(kin_zel.Integrate(gas, tau, b).converged());
  EXPECT_GT(a.n2o_mol_per_kg, 0.0) << "N2O forms from N2 + O (+M), starting from zero";
  EXPECT_EQ(b.n2o_mol_per_kg, 0.0);
  EXPECT_GT(a.no_mol_per_kg, b.no_mol_per_kg) << "the N2O route adds NO (R6)";
  // N2O starts at zero: it is not taken from the equilibrium.
  const auto k = kin_with.RateConstants(gas.temperature_K, gas.third_body);
  const auto r0 = kin_with.ConcentrationRates(gas, k, 0.0, 0.0);
  EXPECT_GT(r0[1], 0.0);
}

TEST(NoxKinetics, PromptNoIsOffUnlessFuelConcentrationDefined) {
  auto z = HpZone(0.9, 700.0, 10.0);
  NoxKineticsOptions base = ZeldovichOnly();
  NoxKineticsOptions prompt_undefined = base;
  prompt_undefined.prompt = true;  // no [FUEL]: no effect
  NoxKineticsOptions prompt_defined = prompt_undefined;
  prompt_defined.prompt_fuel_mole_fraction = 1e-3;
  NoxKinetics a(Db(), base), b(Db(), prompt_undefined), c(Db(), prompt_defined);
  const auto gas = a.ZoneGas(z.solver, z.state, 0.9);
  const auto k = a.RateConstants(gas.temperature_K, gas.third_body);
  const double ra = a.ConcentrationRates(gas, k, 0.0, 0.0)[0];
  const double rb = b.ConcentrationRates(gas, k, 0.0, 0.0)[0];
  const double rc = c.ConcentrationRates(gas, k, 0.0, 0.0)[0];
  EXPECT_EQ(ra, rb);
  EXPECT_GT(rc, ra);
  // The De Soete term by hand: X_O2 > 0.03 at this state? then a = 0.
  const double t = gas.temperature_K;
  const double x_o2 = gas.o2 / gas.total_mol_per_cm3;
  double order = 0.0;
  if (x_o2 <= 4.1e-3) {
    order = 1.0;
  } else if (x_o2 <= 1.11e-2) {
    order = -3.95 - 0.9 * std::log(x_o2);
  } else if (x_o2 < 0.03) {
    order = -0.35 - 0.1 * std::log(x_o2);
  }
  const double f = 4.75 + 0.0819 * 12 - 23.2 * 0.9 + 32 * 0.81 - 12.2 * 0.729;
  const double rt_p = kGasConstant_J_per_mol_K * t / gas.pressure_Pa;
  const double si = f * 6.4e6 * std::pow(rt_p, order + 1.0) * std::pow(gas.o2 * 1e6, order) *
                    gas.n2 * 1e6 * 1e-3 * gas.total_mol_per_cm3 * 1e6 *
                    std::exp(-303474.125 / (kGasConstant_J_per_mol_K * t));
  EXPECT_NEAR((rc - ra) / (si * 1e-6), 1.0, 1e-9);
}

TEST(NoxKinetics, KineticsOffGivesNoNO) {
  auto z = HpZone(0.9, 700.0, 10.0);
  NoxKineticsOptions off;
  off.zeldovich = false;
  off.n2o_route = false;
  NoxKinetics kin(Db(), off);
  NoxState y;
  auto s = kin.Integrate(kin.ZoneGas(z.solver, z.state, 0.9), 5e-3, y);
  EXPECT_TRUE(s.converged());
  EXPECT_EQ(y.no_mol_per_kg, 0.0);
  EXPECT_EQ(y.n2o_mol_per_kg, 0.0);
}

TEST(CvodeIntegrator, IntegratesALinearDecay) {
  CvodeIntegrator in(1, [](double, const double* y, double* d) { d[0] = -y[0]; });
  std::vector<double> y = {1.0};
  auto s = in.Integrate(0.0, 1.0, y);
  ASSERT_TRUE(s.converged()) << s.BriefReport();
  EXPECT_NEAR(y[0], std::exp(-1.0), 1e-7);
  EXPECT_DOUBLE_EQ(s.final_residual, 1.0);
  // The same integrator re-initialises for a second run.
  y = {2.0};
  ASSERT_TRUE(in.Integrate(0.0, 2.0, y).converged());
  EXPECT_NEAR(y[0], 2.0 * std::exp(-2.0), 1e-7);
}

TEST(CvodeIntegrator, AnExceptionInTheRhsBecomesAMessage) {
  CvodeIntegrator in(1, [](double t, const double*, double* d) {
    if (t > 0.1) throw std::runtime_error("boom in the model");
    d[0] = 1.0;
  });
  std::vector<double> y = {0.0};
  CvodeSummary s;
  EXPECT_NO_THROW(s = in.Integrate(0.0, 1.0, y));
  EXPECT_EQ(s.termination, Termination::kFailure);
  EXPECT_NE(s.message.find("boom in the model"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("CV_"), std::string::npos) << s.message;
  EXPECT_LT(s.final_residual, 1.0);
}

TEST(CvodeIntegrator, NonFiniteDerivativeAndStepLimitAreReported) {
  {
    CvodeIntegrator in(1, [](double, const double*, double* d) { d[0] = std::nan(""); });
    std::vector<double> y = {1.0};
    auto s = in.Integrate(0.0, 1.0, y);
    EXPECT_EQ(s.termination, Termination::kFailure);
    EXPECT_NE(s.message.find("non-finite"), std::string::npos) << s.message;
  }
  {
    CvodeOptions o;
    o.max_steps = 5;
    // A fast oscillation: many steps needed.
    CvodeIntegrator in(
        2,
        [](double, const double* y, double* d) {
          d[0] = 1000.0 * y[1];
          d[1] = -1000.0 * y[0];
        },
        o);
    std::vector<double> y = {1.0, 0.0};
    auto s = in.Integrate(0.0, 10.0, y);
    EXPECT_EQ(s.termination, Termination::kNoConvergence);
    EXPECT_NE(s.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << s.message;
  }
  {
    CvodeIntegrator in(1, [](double, const double*, double* d) { d[0] = 0.0; });
    std::vector<double> y = {1.0, 2.0};
    auto s = in.Integrate(0.0, 1.0, y);
    EXPECT_EQ(s.termination, Termination::kFailure);
    EXPECT_NE(s.message.find("components"), std::string::npos);
  }
  EXPECT_THROW(CvodeIntegrator(0, [](double, const double*, double*) {}), ModelError);
}

}  // namespace
}  // namespace hector::emissions
