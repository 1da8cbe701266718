// NASA-9 thermo: species functions against values computed here by hand from the coefficients of
// the shipped thermo.inp blocks (NASA TP-2002-211556 eqs.), mixture reactants, and the reader's
// errors on malformed input (file:line:column, field, value, rule).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hector/common/errors.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/emissions/reactants.hpp"

namespace hector::emissions {
namespace {

const std::string kThermo = std::string(HECTOR_SOURCE_DIR) + "/data/thermo/nasa9_cea_subset.inp";

const ThermoDatabase& Db() {
  static const ThermoDatabase db = ThermoDatabase::Load(kThermo);
  return db;
}

struct Block {
  double a[7];
  double b1, b2;
};

// Coefficients typed from data/thermo/nasa9_cea_subset.inp (intervals 200-1000 K and
// 1000-6000 K), so the test does not depend on the reader for the expected values.
struct Expected {
  const char* name;
  Block lo;  // 200 (N2, O2, CO2, H2O) - 1000 K
  Block hi;  // 1000 - 6000 K
};

const Expected kSpecies[] = {
    {"N2",
     {{2.210371497e+04, -3.818461820e+02, 6.082738360e+00, -8.530914410e-03, 1.384646189e-05,
       -9.625793620e-09, 2.519705809e-12},
      7.108460860e+02,
      -1.076003744e+01},
     {{5.877124060e+05, -2.239249073e+03, 6.066949220e+00, -6.139685500e-04, 1.491806679e-07,
       -1.923105485e-11, 1.061954386e-15},
      1.283210415e+04,
      -1.586640027e+01}},
    {"O2",
     {{-3.425563420e+04, 4.847000970e+02, 1.119010961e+00, 4.293889240e-03, -6.836300520e-07,
       -2.023372700e-09, 1.039040018e-12},
      -3.391454870e+03,
      1.849699470e+01},
     {{-1.037939022e+06, 2.344830282e+03, 1.819732036e+00, 1.267847582e-03, -2.188067988e-07,
       2.053719572e-11, -8.193467050e-16},
      -1.689010929e+04,
      1.738716506e+01}},
};

double CpR(const Block& b, double t) {
  return b.a[0] / (t * t) + b.a[1] / t + b.a[2] + b.a[3] * t + b.a[4] * t * t + b.a[5] * t * t * t +
         b.a[6] * t * t * t * t;
}
double HRT(const Block& b, double t) {
  return -b.a[0] / (t * t) + b.a[1] * std::log(t) / t + b.a[2] + b.a[3] * t / 2 +
         b.a[4] * t * t / 3 + b.a[5] * t * t * t / 4 + b.a[6] * t * t * t * t / 5 + b.b1 / t;
}
double SR(const Block& b, double t) {
  return -b.a[0] / (2 * t * t) - b.a[1] / t + b.a[2] * std::log(t) + b.a[3] * t +
         b.a[4] * t * t / 2 + b.a[5] * t * t * t / 3 + b.a[6] * t * t * t * t / 4 + b.b2;
}

void ExpectSpecies(const Expected& e) {
  const Species& s = Db().Get(e.name);
  for (double t : {298.15, 1000.0, 2000.0}) {
    const Block& b = t <= 1000.0 ? e.lo : e.hi;
    EXPECT_NEAR(s.CpOverR(t), CpR(b, t), 1e-12 * std::abs(CpR(b, t))) << e.name << " " << t;
    EXPECT_NEAR(s.HOverRT(t), HRT(b, t), 1e-12 * std::max(1.0, std::abs(HRT(b, t))))
        << e.name << " " << t;
    EXPECT_NEAR(s.SOverR(t), SR(b, t), 1e-12 * std::abs(SR(b, t))) << e.name << " " << t;
  }
}

TEST(ThermoNasa9, NitrogenAndOxygenMatchHandComputedBlocks) {
  for (const auto& e : kSpecies) ExpectSpecies(e);
}

TEST(ThermoNasa9, WaterAndCarbonDioxideMatchHandComputedBlocks) {
  const Expected h2o{"H2O",
                     {{-3.947960830e+04, 5.755731020e+02, 9.317826530e-01, 7.222712860e-03,
                       -7.342557370e-06, 4.955043490e-09, -1.336933246e-12},
                      -3.303974310e+04,
                      1.724205775e+01},
                     {{1.034972096e+06, -2.412698562e+03, 4.646110780e+00, 2.291998307e-03,
                       -6.836830480e-07, 9.426468930e-11, -4.822380530e-15},
                      -1.384286509e+04,
                      -7.978148510e+00}};
  const Expected co2{"CO2",
                     {{4.943650540e+04, -6.264116010e+02, 5.301725240e+00, 2.503813816e-03,
                       -2.127308728e-07, -7.689988780e-10, 2.849677801e-13},
                      -4.528198460e+04,
                      -7.048279440e+00},
                     {{1.176962419e+05, -1.788791477e+03, 8.291523190e+00, -9.223156780e-05,
                       4.863676880e-09, -1.891053312e-12, 6.330036590e-16},
                      -3.908350590e+04,
                      -2.652669281e+01}};
  ExpectSpecies(h2o);
  ExpectSpecies(co2);
}

TEST(ThermoNasa9, ReferenceStateValues) {
  // H(298.15) equals the printed heat of formation (JANAF/Gurvich values in the blocks), and the
  // elements in their reference state have zero formation enthalpy.
  for (const char* n : {"N2", "O2", "H2O", "CO2"}) {
    const Species& s = Db().Get(n);
    EXPECT_NEAR(s.H_J_per_mol(298.15), s.hf298_J_per_mol, 1.0) << n;
  }
  EXPECT_NEAR(Db().Get("CO2").hf298_J_per_mol, -393510.0, 1.0);
  EXPECT_NEAR(Db().Get("H2O").hf298_J_per_mol, -241826.0, 1.0);
  // cp of N2 at 298.15 K: 29.124 J/(mol K) (JANAF).
  EXPECT_NEAR(Db().Get("N2").Cp_J_per_mol_K(298.15), 29.124, 0.005);
}

TEST(ThermoNasa9, DatabaseContents) {
  EXPECT_EQ(Db().GasProductNames().size(), 34u);
  const Species& jet = Db().Get("Jet-A(L)");
  EXPECT_TRUE(jet.reactant_only);
  EXPECT_TRUE(jet.condensed);
  EXPECT_DOUBLE_EQ(jet.Atoms("C"), 12.0);
  EXPECT_DOUBLE_EQ(jet.Atoms("H"), 23.0);
  EXPECT_NEAR(jet.H_J_per_mol(298.15), -303403.0, 5.0);
  EXPECT_NEAR(Db().Get("Jet-A(g)").H_J_per_mol(298.15), -249657.0, 5.0);
  EXPECT_DOUBLE_EQ(Db().Get("Ar").Atoms("Ar"), 1.0);
  // CEA's exact dry-air composition replaces the rounded printed formula of "Air".
  EXPECT_DOUBLE_EQ(Db().Get("Air").Atoms("N"), 1.56168);
  EXPECT_DOUBLE_EQ(Db().Get("Air").Atoms("Ar"), 0.009365);
}

TEST(ThermoMixture, StoichiometricJetAAirMatchesReference) {
  // Methodology §4.2 / SOURCE.md: FAR_st of Jet-A/dry air 0.0681687 (O/F 14.66948).
  auto fa = MakeFuelAir(Db(), "Jet-A(g)", 1.0, 300.0, 300.0);
  EXPECT_NEAR(fa.stoichiometric_far, 0.0681687, 5e-8);
  double y = 0.0;
  for (const auto& c : fa.mixture.components()) y += c.mass_fraction;
  EXPECT_NEAR(y, 1.0, 1e-15);
  EXPECT_THROW(MakeFuelAir(Db(), "Jet-A(L)", 1.0, 600.0, 600.0), ModelError);  // fit 220-550 K
  EXPECT_THROW(MakeFuelAir(Db(), "Kerosene", 1.0, 300.0, 300.0), ConfigError);
}

// ----- reader errors -------------------------------------------------------------------------

const char* kGood =
    "! test\n"
    "thermo\n"
    "    200.00   1000.00   6000.00  20000.   9/8/2021\n"
    "Ar                Ref-Elm. Moore,1971. Gordon,1999.\n"
    " 1 g 3/98 AR  1.00    0.00    0.00    0.00    0.00 0   39.9480000          0.000\n"
    "    200.000   1000.0007 -2.0 -1.0  0.0  1.0  2.0  3.0  4.0  0.0         6197.428\n"
    " 0.000000000D+00 0.000000000D+00 2.500000000D+00 0.000000000D+00 0.000000000D+00\n"
    " 0.000000000D+00 0.000000000D+00                -7.453750000D+02 4.379674910D+00\n"
    "END PRODUCTS\n"
    "END REACTANTS\n";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

std::string ErrorOf(const std::string& text) {
  try {
    ThermoDatabase::Parse(text, "bad.inp");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ThermoReader, ParsesAMinimalFile) {
  auto db = ThermoDatabase::Parse(kGood, "good.inp");
  ASSERT_EQ(db.species().size(), 1u);
  EXPECT_NEAR(db.Get("Ar").CpOverR(500.0), 2.5, 1e-15);
}

TEST(ThermoReader, MalformedNumberNamesFileLineColumnAndField) {
  std::string bad = Replace(kGood, "2.500000000D+00", "2.5000x0000D+00");
  std::string msg = ErrorOf(bad);
  EXPECT_NE(msg.find("bad.inp:7:33"), std::string::npos) << msg;
  EXPECT_NE(msg.find("species Ar.intervals[0].a3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2.5000x0000D+00"), std::string::npos) << msg;
}

TEST(ThermoReader, TruncatedBlock) {
  std::string bad = kGood;
  bad = bad.substr(0, bad.find(" 0.000000000D+00 0.000000000D+00                -7"));
  bad += "END PRODUCTS\nEND REACTANTS\n";
  std::string msg = ErrorOf(bad);
  EXPECT_NE(msg.find("bad.inp:8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("coefficients a6, a7, b1, b2"), std::string::npos) << msg;
}

TEST(ThermoReader, WrongExponentsAndCoefficientCount) {
  std::string msg = ErrorOf(Replace(kGood, "1000.0007 -2.0", "1000.0007 -3.0"));
  EXPECT_NE(msg.find("bad.inp:6:24"), std::string::npos) << msg;
  EXPECT_NE(msg.find("standard exponents"), std::string::npos) << msg;
  msg = ErrorOf(Replace(kGood, "1000.0007 -2.0", "1000.0005 -2.0"));
  EXPECT_NE(msg.find("bad.inp:6:23"), std::string::npos) << msg;
}

TEST(ThermoReader, BadTemperatureRangeAndMolarMass) {
  std::string msg = ErrorOf(Replace(kGood, "    200.000   1000.000", "   1200.000   1000.000"));
  EXPECT_NE(msg.find("bad.inp:6:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t_min < t_max"), std::string::npos) << msg;
  msg = ErrorOf(Replace(kGood, "   39.9480000", "   -1.0000000"));
  EXPECT_NE(msg.find("bad.inp:5:53"), std::string::npos) << msg;
  EXPECT_NE(msg.find("molar mass > 0"), std::string::npos) << msg;
}

TEST(ThermoReader, MissingKeywordAndEnd) {
  std::string msg = ErrorOf(Replace(kGood, "thermo\n", "thermx\n"));
  EXPECT_NE(msg.find("bad.inp:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'thermo'"), std::string::npos) << msg;
  msg = ErrorOf(Replace(kGood, "END REACTANTS\n", ""));
  EXPECT_NE(msg.find("END REACTANTS"), std::string::npos) << msg;
  msg = ErrorOf(Replace(kGood, "\nEND PRODUCTS", kGood + std::string("END PRODUCTS")).substr(0));
  EXPECT_NE(msg, "no error");
}

TEST(ThermoReader, DuplicateSpeciesAndBadFormula) {
  std::string block = std::string(kGood).substr(std::string(kGood).find("Ar "));
  block = block.substr(0, block.find("END PRODUCTS"));
  std::string dup = Replace(kGood, "END PRODUCTS", block + "END PRODUCTS");
  std::string msg = ErrorOf(dup);
  EXPECT_NE(msg.find("bad.inp:9:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("appears once"), std::string::npos) << msg;
  msg = ErrorOf(Replace(kGood, " g 3/98 AR  1.00", " g 3/98 A1  1.00"));
  EXPECT_NE(msg.find("bad.inp:5:11"), std::string::npos) << msg;
}

TEST(ThermoReader, MissingFile) {
  EXPECT_THROW(ThermoDatabase::Load("/nonexistent/thermo.inp"), ConfigError);
}

}  // namespace
}  // namespace hector::emissions
