#include "hector/engine/gas_properties.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "hector/common/errors.hpp"

namespace hector::engine {
namespace {

// Walsh & Fletcher (2004), chapter 3, F3.23: dry air, TZ = T/1000, cp in kJ/(kg K);
// A9 enthalpy constant (MJ/kg), A10 entropy-function constant (kJ/(kg K)).
constexpr std::array<double, 9> kA = {0.992313, 0.236688,  -1.852148, 6.083152, -8.893933,
                                      7.097112, -3.234725, 0.794571,  -0.081873};
constexpr double kA9 = 0.422178;
constexpr double kA10 = 0.001053;
// W&F F3.24: products of kerosene combustion, multiplied by FAR/(1+FAR); B8 enthalpy constant,
// B9 entropy-function constant.
constexpr std::array<double, 8> kB = {-0.718874,  8.747481, -15.863157, 17.254096,
                                      -10.233795, 3.081778, -0.361112,  -0.003919};
constexpr double kB8 = 0.0555930;
constexpr double kB9 = -0.0016079;

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void CheckState(double t_K, double far) {
  if (!(t_K >= kGasTMin_K && t_K <= kGasTMax_K)) {
    throw ModelError("Walsh & Fletcher gas properties", "t_K", Num(t_K),
                     "200 <= T <= 2000 K (range of the W&F chapter 3 polynomials)");
  }
  if (!(far >= 0.0 && far <= kGasFarMax)) {
    throw ModelError("Walsh & Fletcher gas properties", "far", Num(far),
                     "0 <= FAR <= 0.05 (range of the W&F chapter 3 polynomials)");
  }
}

// sum c_i z^i (Horner).
template <std::size_t N>
double Poly(const std::array<double, N>& c, double z) {
  double v = 0.0;
  for (std::size_t i = N; i-- > 0;) v = v * z + c[i];
  return v;
}

// sum c_i z^(i+1)/(i+1): the integral of Poly from 0 to z.
template <std::size_t N>
double PolyIntegral(const std::array<double, N>& c, double z) {
  double v = 0.0;
  for (std::size_t i = N; i-- > 0;) v = v * z + c[i] / static_cast<double>(i + 1);
  return v * z;
}

// c_0 ln z + sum_{i>=1} c_i z^i / i: the integral of Poly(z)/z.
template <std::size_t N>
double PolyOverZIntegral(const std::array<double, N>& c, double z) {
  double v = 0.0;
  for (std::size_t i = N; i-- > 1;) v = v * z + c[i] / static_cast<double>(i);
  return c[0] * std::log(z) + v * z;
}

}  // namespace

double Cp_J_per_kg_K(double t_K, double far) {
  CheckState(t_K, far);
  const double z = t_K / 1000.0;
  const double cp_kJ = Poly(kA, z) + far / (1.0 + far) * Poly(kB, z);
  return 1000.0 * cp_kJ;
}

double Enthalpy_J_per_kg(double t_K, double far) {
  CheckState(t_K, far);
  const double z = t_K / 1000.0;
  const double h_MJ = kA9 + PolyIntegral(kA, z) + far / (1.0 + far) * (kB8 + PolyIntegral(kB, z));
  return 1.0e6 * h_MJ;
}

double EntropyFunction_J_per_kg_K(double t_K, double far) {
  CheckState(t_K, far);
  const double z = t_K / 1000.0;
  const double ft_kJ =
      kA10 + PolyOverZIntegral(kA, z) + far / (1.0 + far) * (kB9 + PolyOverZIntegral(kB, z));
  return 1000.0 * ft_kJ;
}

double GasConstant_J_per_kg_K(double far) {
  if (!(far >= 0.0 && far <= kGasFarMax)) {
    throw ModelError("Walsh & Fletcher gas properties", "far", Num(far), "0 <= FAR <= 0.05");
  }
  return kGasConstantAir_J_per_kg_K;
}

double Gamma(double t_K, double far) {
  const double cp = Cp_J_per_kg_K(t_K, far);
  return cp / (cp - GasConstant_J_per_kg_K(far));
}

IsentropicResult IsentropicTemperature(double t_in_K, double far, double pressure_ratio,
                                       const IsentropicOptions& options) {
  if (!options.IsValid()) {
    throw ModelError("isentropic step", "options", "max_iterations/relative_tolerance",
                     "max_iterations > 0 and relative_tolerance > 0");
  }
  if (!(pressure_ratio > 0.0) || !std::isfinite(pressure_ratio)) {
    throw ModelError("isentropic step", "pressure_ratio", Num(pressure_ratio), "finite and > 0");
  }
  CheckState(t_in_K, far);
  const double target = EntropyFunction_J_per_kg_K(t_in_K, far) +
                        GasConstant_J_per_kg_K(far) * std::log(pressure_ratio);

  IsentropicResult result;
  // Start from the constant-gamma estimate at the inlet temperature.
  const double gamma = Gamma(t_in_K, far);
  double t = t_in_K * std::pow(pressure_ratio, (gamma - 1.0) / gamma);
  if (t < kGasTMin_K || t > kGasTMax_K) t = t < kGasTMin_K ? kGasTMin_K : kGasTMax_K;
  for (int it = 1; it <= options.max_iterations; ++it) {
    result.iterations = it;
    const double f = EntropyFunction_J_per_kg_K(t, far) - target;
    const double dfdt = Cp_J_per_kg_K(t, far) / t;
    const double step = f / dfdt;
    const double t_next = t - step;
    result.residual_J_per_kg_K = f;
    if (!(t_next >= kGasTMin_K && t_next <= kGasTMax_K)) {
      result.status = IsentropicResult::Status::kFailure;
      result.t_K = t;
      result.message = "isentropic temperature leaves the W&F range 200-2000 K (iterate " +
                       Num(t_next) + " K at iteration " + std::to_string(it) + ")";
      return result;
    }
    t = t_next;
    if (std::abs(step) <= options.relative_tolerance * t) {
      result.status = IsentropicResult::Status::kConverged;
      result.t_K = t;
      result.residual_J_per_kg_K = EntropyFunction_J_per_kg_K(t, far) - target;
      result.message = "converged";
      return result;
    }
  }
  result.status = IsentropicResult::Status::kNoConvergence;
  result.t_K = t;
  result.residual_J_per_kg_K = EntropyFunction_J_per_kg_K(t, far) - target;
  result.message = "no convergence in " + std::to_string(options.max_iterations) + " iterations";
  return result;
}

}  // namespace hector::engine
