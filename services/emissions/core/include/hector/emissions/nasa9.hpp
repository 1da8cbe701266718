#pragma once
// NASA 9-coefficient thermodynamic data in the CEA `thermo.inp` format and the ideal-gas
// functions cp/R, H/(RT), S/R of a species.
// Format: McBride, Zehe & Gordon, NASA TP-2002-211556 (2002), and Gordon & McBride, NASA RP-1311
// Part I (1994), appendix C. Functions (per interval, a1..a7, b1, b2):
//   cp/R = a1 T^-2 + a2 T^-1 + a3 + a4 T + a5 T^2 + a6 T^3 + a7 T^4
//   H/RT = -a1 T^-2 + a2 ln(T)/T + a3 + a4 T/2 + a5 T^2/3 + a6 T^3/4 + a7 T^4/5 + b1/T
//   S/R  = -a1 T^-2/2 - a2/T + a3 ln(T) + a4 T + a5 T^2/2 + a6 T^3/3 + a7 T^4/4 + b2
// Standard state 1 bar; H includes the heat of formation at 298.15 K.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hector::emissions {

/// Universal gas constant as used by NASA CEA and its coefficient fits, J/(mol K).
inline constexpr double kGasConstant_J_per_mol_K = 8.314510;
/// NASA-9 standard-state pressure (1 bar), Pa.
inline constexpr double kStandardPressure_Pa = 1.0e5;
/// One standard atmosphere, Pa.
inline constexpr double kAtmosphere_Pa = 101325.0;

/// One temperature interval of a NASA-9 fit.
struct Nasa9Interval {
  double t_min_K = 0.0;
  double t_max_K = 0.0;
  std::array<double, 7> a{};  // cp/R coefficients of T^-2 .. T^4
  double b1 = 0.0;            // enthalpy integration constant, K
  double b2 = 0.0;            // entropy integration constant, -
};

/// One species block of thermo.inp.
struct Species {
  std::string name;       // e.g. "N2", "Jet-A(L)"
  std::string comment;    // the rest of the name line (sources)
  std::string reference;  // six-character reference-date code
  /// Formula: element symbol (capitalised as "Ar", "N") → atoms per molecule.
  std::vector<std::pair<std::string, double>> elements;
  bool condensed = false;      // phase code != 0
  bool reactant_only = false;  // listed after END PRODUCTS
  double molar_mass_kg_per_mol = 0.0;
  double hf298_J_per_mol = 0.0;  // heat of formation at 298.15 K as printed
  /// For blocks without intervals (assigned-enthalpy reactants): the temperature of hf298.
  double assigned_T_K = 0.0;
  std::vector<Nasa9Interval> intervals;  // ascending in temperature
  int source_line = 0;                   // 1-based line of the name line

  /// Lowest and highest temperatures covered by the fit, K (both 0 without intervals).
  double t_min_K() const;
  double t_max_K() const;
  /// The interval used at T: the one containing T; below (above) the fit, the lowest (highest)
  /// interval is extrapolated, as NASA CEA does for gaseous products.
  const Nasa9Interval& IntervalAt(double t_K) const;
  /// Dimensionless functions at T (NASA TP-2002-211556 eqs. 1-3, 9-coefficient form).
  double CpOverR(double t_K) const;
  double HOverRT(double t_K) const;
  double SOverR(double t_K) const;
  /// Dimensional values: cp J/(mol K), h J/mol (absolute, with formation), s° J/(mol K) at 1 bar.
  double Cp_J_per_mol_K(double t_K) const { return kGasConstant_J_per_mol_K * CpOverR(t_K); }
  double H_J_per_mol(double t_K) const { return kGasConstant_J_per_mol_K * t_K * HOverRT(t_K); }
  double S_J_per_mol_K(double t_K) const { return kGasConstant_J_per_mol_K * SOverR(t_K); }
  /// Atoms of `element` per molecule (0 if absent).
  double Atoms(std::string_view element) const;
};

/// A parsed thermo.inp file: products first (in file order), then reactant-only blocks.
class ThermoDatabase {
 public:
  /// Parses thermo.inp text. `file` names the source in error messages. Throws
  /// hector::ConfigError with file:line:column, field, value and rule on malformed input.
  static ThermoDatabase Parse(std::string_view text, const std::string& file);
  /// Reads and parses a file (ConfigError if it cannot be read).
  static ThermoDatabase Load(const std::filesystem::path& path);

  const std::vector<Species>& species() const { return species_; }
  /// nullptr if absent.
  const Species* Find(std::string_view name) const;
  /// Throws hector::ConfigError naming the database if absent.
  const Species& Get(std::string_view name) const;
  /// Names of the gaseous product species, in file order.
  std::vector<std::string> GasProductNames() const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<Species> species_;
  std::map<std::string, std::size_t, std::less<>> index_;
};

/// Capitalises an element symbol as printed in thermo.inp ("AR" → "Ar", "N" → "N").
std::string NormalizeElementSymbol(std::string_view symbol);

}  // namespace hector::emissions
