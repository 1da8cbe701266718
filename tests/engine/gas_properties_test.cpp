// Walsh & Fletcher (2004) chapter 3 gas properties (F3.23-F3.28), flow stations and the
// isentropic step.
#include "hector/engine/gas_properties.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "hector/common/errors.hpp"
#include "hector/engine/flow_station.hpp"

namespace hector::engine {
namespace {

// W&F F3.23 for dry air written out term by term, kJ/(kg K) → J/(kg K), independent of the
// Horner evaluation in the core.
double HandCpAir(double t_K) {
  const double z = t_K / 1000.0;
  return 1000.0 *
         (0.992313 + 0.236688 * z - 1.852148 * std::pow(z, 2) + 6.083152 * std::pow(z, 3) -
          8.893933 * std::pow(z, 4) + 7.097112 * std::pow(z, 5) - 3.234725 * std::pow(z, 6) +
          0.794571 * std::pow(z, 7) - 0.081873 * std::pow(z, 8));
}

TEST(GasProperties, CpAirEqualsHandComputedPolynomialAt300_1000_1500K) {
  // Hand-computed from F3.23 (the same arithmetic in another order): agreement to rounding,
  // a few ulps of ~1e3 J/(kg K).
  for (double t : {300.0, 1000.0, 1500.0}) {
    EXPECT_NEAR(Cp_J_per_kg_K(t, 0.0), HandCpAir(t), 1e-9) << t;
  }
  // The same values evaluated by hand (python, 1e-4 precision) as a second anchor.
  EXPECT_NEAR(Cp_J_per_kg_K(300.0, 0.0), 1003.8866, 5e-5);
  EXPECT_NEAR(Cp_J_per_kg_K(1000.0, 0.0), 1141.1570, 5e-5);
  EXPECT_NEAR(Cp_J_per_kg_K(1500.0, 0.0), 1210.9440, 5e-5);
}

TEST(GasProperties, CpMatchesPrintedCheckValues) {
  // Check values of methodology §3.2 printed to 0.1 J/(kg K): tolerance is half the last digit.
  EXPECT_NEAR(Cp_J_per_kg_K(288.15, 0.0), 1003.3, 0.05);
  EXPECT_NEAR(Cp_J_per_kg_K(1000.0, 0.0), 1141.2, 0.05);
  EXPECT_NEAR(Cp_J_per_kg_K(1470.0, 0.02), 1253.7, 0.05);
}

TEST(GasProperties, EnthalpyDerivativeEqualsCp) {
  // Central difference, step 0.01 K: truncation dT^2/6 · max|d2cp/dT2| = 1e-4/6 · 4.4e-4
  // J/(kg K^3) ≈ 7e-9 J/(kg K) (max over 200-2000 K, FAR ≤ 0.05, from the F3.23/F3.24
  // coefficients), round-off ~ 1e6 J/kg · 2e-16 / 0.02 K ≈ 1e-8 J/(kg K); 1e-5 bounds both.
  const double dt = 0.01;
  for (double far : {0.0, 0.02, 0.05}) {
    for (int k = 0; k <= 17; ++k) {
      const double t = 250.0 + 100.0 * k;  // 250-1950 K
      const double fd =
          (Enthalpy_J_per_kg(t + dt, far) - Enthalpy_J_per_kg(t - dt, far)) / (2 * dt);
      EXPECT_NEAR(fd, Cp_J_per_kg_K(t, far), 1e-5) << "T " << t << " FAR " << far;
    }
  }
}

TEST(GasProperties, EntropyFunctionDerivativeEqualsCpOverT) {
  const double dt = 0.01;  // errors as above divided by T >= 250 K (< 1e-10); 1e-7 bounds them
  for (double far : {0.0, 0.03}) {
    for (int k = 0; k <= 17; ++k) {
      const double t = 250.0 + 100.0 * k;  // 250-1950 K
      const double fd =
          (EntropyFunction_J_per_kg_K(t + dt, far) - EntropyFunction_J_per_kg_K(t - dt, far)) /
          (2 * dt);
      EXPECT_NEAR(fd, Cp_J_per_kg_K(t, far) / t, 1e-7) << "T " << t << " FAR " << far;
    }
  }
}

// Composite Simpson rule with n intervals of f on [a, b].
template <typename F>
double Simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

TEST(GasProperties, EnthalpyAndEntropyFunctionAreIntegralsOfCp) {
  // Differences of h and FT against the quadrature of cp and cp/T (2000 Simpson intervals over
  // 288.15-1800 K: the error of a degree-8 polynomial is ~ h^4 · f'''' / 180, below 1e-6 relative).
  const double a = 288.15;
  const double b = 1800.0;
  for (double far : {0.0, 0.025}) {
    const double dh = Simpson([&](double t) { return Cp_J_per_kg_K(t, far); }, a, b, 2000);
    EXPECT_NEAR(Enthalpy_J_per_kg(b, far) - Enthalpy_J_per_kg(a, far), dh, 1e-6 * dh);
    const double dft = Simpson([&](double t) { return Cp_J_per_kg_K(t, far) / t; }, a, b, 2000);
    EXPECT_NEAR(EntropyFunction_J_per_kg_K(b, far) - EntropyFunction_J_per_kg_K(a, far), dft,
                1e-6 * dft);
  }
}

TEST(GasProperties, EnthalpyDatumIsWalshFletcherConstant) {
  // At T → 0 only the integration constants remain: h(200 K) = A9 + ∫0^0.2 cp dTZ. Evaluated
  // term by term for air: A9 = 0.422178 MJ/kg.
  const double z = 0.2;
  const double a[] = {0.992313, 0.236688,  -1.852148, 6.083152, -8.893933,
                      7.097112, -3.234725, 0.794571,  -0.081873};
  double integral = 0.0;
  for (int i = 0; i < 9; ++i) integral += a[i] * std::pow(z, i + 1) / (i + 1);
  EXPECT_NEAR(Enthalpy_J_per_kg(200.0, 0.0), 1e6 * (0.422178 + integral), 1e-6);
}

TEST(GasProperties, OutOfRangeStateThrows) {
  EXPECT_THROW(Cp_J_per_kg_K(199.0, 0.0), ModelError);
  EXPECT_THROW(Cp_J_per_kg_K(2001.0, 0.0), ModelError);
  EXPECT_THROW(Enthalpy_J_per_kg(1000.0, 0.051), ModelError);
  EXPECT_THROW(EntropyFunction_J_per_kg_K(1000.0, -0.001), ModelError);
}

TEST(GasIsentropic, CompressionThenExpansionReturnsToStart) {
  // Tolerances: the Newton stops on a relative step of 1e-12, i.e. ~1e-9 K at 1000 K.
  for (double far : {0.0, 0.02}) {
    const double t1 = far == 0.0 ? 288.15 : 1470.0;
    const double pr = far == 0.0 ? 7.10 : 1.0 / 2.73;
    const IsentropicResult out = IsentropicTemperature(t1, far, pr);
    ASSERT_TRUE(out.converged()) << out.message;
    const IsentropicResult back = IsentropicTemperature(out.t_K, far, 1.0 / pr);
    ASSERT_TRUE(back.converged()) << back.message;
    EXPECT_NEAR(back.t_K, t1, 1e-8);
    // The converged point satisfies FT(T2) - FT(T1) = R ln PR.
    EXPECT_NEAR(EntropyFunction_J_per_kg_K(out.t_K, far) - EntropyFunction_J_per_kg_K(t1, far),
                GasConstant_J_per_kg_K(far) * std::log(pr), 1e-9);
  }
}

TEST(GasIsentropic, CompressionAboveConstantGammaColdEstimateBelowHot) {
  // cp rises with T, so gamma falls: the real-gas temperature rise lies between the
  // constant-gamma estimates at the inlet and at the outlet temperature.
  const double t1 = 288.15;
  const double pr = 7.10;
  const IsentropicResult r = IsentropicTemperature(t1, 0.0, pr);
  ASSERT_TRUE(r.converged());
  const double g1 = Gamma(t1, 0.0);
  const double g2 = Gamma(r.t_K, 0.0);
  EXPECT_LT(r.t_K, t1 * std::pow(pr, (g1 - 1) / g1));
  EXPECT_GT(r.t_K, t1 * std::pow(pr, (g2 - 1) / g2));
}

TEST(GasIsentropic, LeavingTheRangeIsReportedNotThrown) {
  const IsentropicResult r = IsentropicTemperature(1500.0, 0.0, 40.0);
  EXPECT_EQ(r.status, IsentropicResult::Status::kFailure);
  EXPECT_NE(r.message.find("200-2000 K"), std::string::npos) << r.message;
}

TEST(GasIsentropic, IterationCapIsReported) {
  IsentropicOptions options;
  options.max_iterations = 1;
  const IsentropicResult r = IsentropicTemperature(288.15, 0.0, 7.1, options);
  EXPECT_EQ(r.status, IsentropicResult::Status::kNoConvergence);
  EXPECT_EQ(r.iterations, 1);
}

TEST(GasIsentropic, InvalidInputThrows) {
  EXPECT_THROW(IsentropicTemperature(288.15, 0.0, 0.0), ModelError);
  EXPECT_THROW(IsentropicTemperature(288.15, 0.0, -2.0), ModelError);
  IsentropicOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(IsentropicTemperature(288.15, 0.0, 2.0, bad), ModelError);
}

TEST(EngineFlowStation, EnthalpyFlowAndIsentropicHelper) {
  const FlowStation s{1.56, 101325.0, 288.15, 0.0};
  EXPECT_DOUBLE_EQ(s.TotalEnthalpy_J_per_kg(), Enthalpy_J_per_kg(288.15, 0.0));
  EXPECT_DOUBLE_EQ(s.TotalEnthalpyFlow_W(), 1.56 * Enthalpy_J_per_kg(288.15, 0.0));
  EXPECT_DOUBLE_EQ(s.Cp_J_per_kg_K(), Cp_J_per_kg_K(288.15, 0.0));
  const IsentropicResult a = IsentropicTemperature(s, 2.73);
  const IsentropicResult b = IsentropicTemperature(288.15, 0.0, 2.73);
  ASSERT_TRUE(a.converged());
  EXPECT_EQ(a.t_K, b.t_K);
}

}  // namespace
}  // namespace hector::engine
