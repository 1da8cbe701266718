#pragma once
// Gas properties of dry air and of the products of kerosene combustion, varying with temperature
// and fuel-air ratio, after Walsh & Fletcher, *Gas Turbine Performance*, 2nd ed. (Blackwell,
// 2004), chapter 3, formulae F3.23 (cp of dry air), F3.24 (FAR correction for kerosene
// products) and the enthalpy / entropy-function formulae that follow them (F3.26-F3.29 in the
// numbering of the public transcriptions; hector's methodology §3.2 cites F3.23-F3.28). The book
// itself was not available here: A0-A10 and B0-B9 are those of methodology §3.2, identical digit
// for digit in several independent public implementations citing W&F, and they reproduce the
// check values of methodology §3.2 (cp 1003.3 / 1141.2 / 1253.7 J/(kg K)):
//   TZ = T / 1000 K
//   cp_air   = sum_{i=0..8} A_i TZ^i                                       kJ/(kg K)
//   cp       = cp_air + FAR/(1+FAR) sum_{i=0..7} B_i TZ^i                  kJ/(kg K)
//   h        = A9 + sum_{i=0..8} A_i TZ^(i+1)/(i+1)
//              + FAR/(1+FAR) [B8 + sum_{i=0..7} B_i TZ^(i+1)/(i+1)]        MJ/kg
//   FT (phi) = A10 + A0 ln TZ + sum_{i=1..8} A_i TZ^i / i
//              + FAR/(1+FAR) [B9 + B0 ln TZ + sum_{i=1..7} B_i TZ^i / i]   kJ/(kg K)
// h and FT are the analytic integrals of cp dT and cp/T dT (TZ in kK turns kJ/(kg K) · kK into
// MJ/kg); A9, A10, B8, B9 are W&F's integration constants (their datum only shifts h and FT, so
// every difference at fixed FAR is independent of them). Valid 200-2000 K, FAR 0-0.05.
// Isentropic step between total states at fixed FAR: FT(T2) - FT(T1) = R ln(P2/P1).

#include <string>

namespace hector::engine {

/// Range of validity of the W&F polynomials (chapter 3), K and kg fuel / kg air.
inline constexpr double kGasTMin_K = 200.0;
inline constexpr double kGasTMax_K = 2000.0;
inline constexpr double kGasFarMax = 0.05;

/// Gas constant of dry air used with the W&F polynomials, J/(kg K) (W&F chapter 3). The W&F
/// correction for kerosene products changes R by about 1e-4 J/(kg K) at FAR 0.05 and is not
/// applied (its coefficient differs between the public transcriptions we found).
inline constexpr double kGasConstantAir_J_per_kg_K = 287.05;

/// Specific heat at constant pressure, J/(kg K), W&F F3.23 (air) + F3.24 (FAR correction).
/// Throws hector::ModelError outside 200-2000 K or FAR 0-0.05.
double Cp_J_per_kg_K(double t_K, double far);

/// Specific enthalpy on W&F's datum (constants A9, B8), J/kg: the integral of cp dT.
double Enthalpy_J_per_kg(double t_K, double far);

/// W&F entropy function FT = ∫ cp/T dT (constants A10, B9), J/(kg K).
double EntropyFunction_J_per_kg_K(double t_K, double far);

/// Gas constant, J/(kg K) (kGasConstantAir_J_per_kg_K at every FAR; see above).
double GasConstant_J_per_kg_K(double far);

/// Ratio of specific heats cp / (cp - R).
double Gamma(double t_K, double far);

/// Options of the isentropic-temperature Newton iteration.
struct IsentropicOptions {
  int max_iterations = 50;
  /// Convergence when the Newton step is below this fraction of the temperature.
  double relative_tolerance = 1e-12;
  bool IsValid() const { return max_iterations > 0 && relative_tolerance > 0.0; }
};

/// Result of an isentropic step; non-convergence is a result, not an exception.
struct IsentropicResult {
  enum class Status { kConverged, kNoConvergence, kFailure };
  Status status = Status::kFailure;
  double t_K = 0.0;  // end temperature (last iterate when not converged)
  int iterations = 0;
  double residual_J_per_kg_K = 0.0;  // FT(T) - FT(T_in) - R ln(PR) at the last iterate
  std::string message;
  bool converged() const { return status == Status::kConverged; }
};

/// Temperature reached from `t_in_K` by an isentropic change of total pressure by
/// `pressure_ratio` (= P_out / P_in; > 1 compression, < 1 expansion) at fixed FAR: Newton on
/// FT(T) - FT(T_in) = R ln(PR), with dFT/dT = cp/T. Leaving 200-2000 K is a kFailure result.
/// Throws hector::ModelError on an invalid input (PR <= 0, T_in or FAR out of range, bad options).
IsentropicResult IsentropicTemperature(double t_in_K, double far, double pressure_ratio,
                                       const IsentropicOptions& options = {});

}  // namespace hector::engine
