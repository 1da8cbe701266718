// Study documents (hector.doc.PerformanceStudy): the shipped study loads with its defaults
// applied; every semantic violation of a bad one is reported at its place as
// file:line:column: field: value X violates: rule (all of them, not the first); `hector validate`
// knows the type, and `hector performance --study` stops on the same errors before any model runs.
#include <gtest/gtest.h>

#include <fstream>

#include "hector/mission/study_loader.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string Aircraft() { return SourcePath("data/aircraft/bo105.textproto"); }

TEST(StudyDocument, TheShippedStudyLoadsWithItsGrid) {
  const auto loaded = mission::LoadPerformanceStudy(SourcePath("data/studies/bo105-performance.textproto"));
  ASSERT_TRUE(loaded.study.has_value());
  const auto& s = *loaded.study;
  EXPECT_EQ(s.name, "bo105-performance");
  EXPECT_EQ(s.aircraft_path, SourcePath("data/aircraft/bo105.textproto"));
  EXPECT_EQ(s.gross_masses_kg, (std::vector<double>{1500, 1800, 2100, 2300, 2500}));
  ASSERT_EQ(s.speeds_kt.size(), 29u);
  EXPECT_EQ(s.speeds_kt.front(), 6.0);
  EXPECT_EQ(s.speeds_kt.back(), 132.0);
  EXPECT_EQ(s.ceiling_isa_devs_K, (std::vector<double>{0, 20}));
  EXPECT_EQ(s.concurrency, 8);
}

TEST(StudyDocument, DefaultsAndTheGridExpansion) {
  const auto dir = MakeTempDir();
  const auto path = Write(dir, "min.textproto",
                          "# proto-message: hector.doc.PerformanceStudy\n"
                          "header { kind: \"performance-study\" name: \"min\" version: 1 }\n"
                          "aircraft: \"" + Aircraft() + "\"\n"
                          "speeds { min_kt: 10 step_kt: 0.1 max_kt: 10.3 }\n");
  const auto loaded = mission::LoadPerformanceStudy(path);
  ASSERT_TRUE(loaded.study.has_value()) << (loaded.diagnostics.empty() ? "" : loaded.diagnostics[0].ToString());
  EXPECT_EQ(loaded.study->altitudes_m, std::vector<double>{0.0});
  EXPECT_TRUE(loaded.study->gross_masses_kg.empty());     // the job uses the operating mass
  EXPECT_TRUE(loaded.study->ceiling_isa_devs_K.empty());  // no ceilings
  EXPECT_EQ(loaded.study->concurrency, 8);
  // min + i step, the end included despite 0.1 not being exact in binary.
  EXPECT_EQ(loaded.study->speeds_kt, (std::vector<double>{10.0, 10.0 + 0.1, 10.0 + 2 * 0.1, 10.0 + 3 * 0.1}));
  EXPECT_TRUE(mission::ExpandSpeedGrid(10, 0, 20).empty());
}

const char* kBad =
    "# proto-message: hector.doc.PerformanceStudy\n"                        // 1
    "header { kind: \"mission\" name: \"bad\" version: 1 }\n"               // 2
    "aircraft: \"%AIRCRAFT%\"\n"                                            // 3
    "gross_masses_kg: 2000\n"                                               // 4
    "gross_masses_kg: -5\n"                                                 // 5
    "altitudes_m: [0, 12000]\n"                                             // 6
    "isa_dev_K: 80\n"                                                       // 7
    "speeds {\n"                                                            // 8
    "  min_kt: 0\n"                                                         // 9
    "  step_kt: 5\n"                                                        // 10
    "  max_kt: 300\n"                                                       // 11
    "}\n"                                                                   // 12
    "ceiling_isa_devs_K: [0, 90]\n"                                         // 13
    "concurrency: 1000\n";                                                  // 14

std::string BadStudy(const std::string& dir, const std::string& aircraft) {
  std::string text = kBad;
  text.replace(text.find("%AIRCRAFT%"), 10, aircraft);
  return Write(dir, "bad.textproto", text);
}

TEST(StudyDocument, EveryViolationIsLocated) {
  const auto dir = MakeTempDir();
  const auto path = BadStudy(dir, Aircraft());
  const auto loaded = mission::LoadPerformanceStudy(path);
  EXPECT_FALSE(loaded.study.has_value());
  std::vector<std::string> got;
  for (const auto& d : loaded.diagnostics) got.push_back(d.ToString());
  const std::vector<std::string> want = {
      path + ":2:10: header.kind: value \"mission\" violates: kind must be \"performance-study\" for this document type",
      path + ":5:1: gross_masses_kg[1]: value -5 violates: 0 < gross_masses_kg <= 100000",
      path + ":6:1: altitudes_m[1]: value 12000 violates: -500 <= altitudes_m <= 9000",
      path + ":7:1: isa_dev_K: value 80 violates: -60 <= isa_dev_K <= 60",
      path + ":9:3: speeds.min_kt: value 0 violates: min_kt > 0",
      path + ":11:3: speeds.max_kt: value 300 violates: max_kt <= 250",
      path + ":13:1: ceiling_isa_devs_K[1]: value 90 violates: -60 <= ceiling_isa_devs_K <= 60",
      path + ":14:1: concurrency: value 1000 violates: 0 <= concurrency <= 256",
  };
  for (const auto& w : want) {
    EXPECT_NE(std::find(got.begin(), got.end(), w), got.end()) << "missing: " << w << "\ngot:\n"
                                                               << ::testing::PrintToString(got);
  }
  EXPECT_EQ(got.size(), want.size()) << ::testing::PrintToString(got);
}

TEST(StudyDocument, AMissingAircraftAndAMissingGridAreLocated) {
  const auto dir = MakeTempDir();
  const auto path = Write(dir, "noac.textproto",
                          "# proto-message: hector.doc.PerformanceStudy\n"
                          "header { kind: \"performance-study\" name: \"noac\" version: 1 }\n"
                          "aircraft: \"nowhere.textproto\"\n");
  const auto loaded = mission::LoadPerformanceStudy(path);
  EXPECT_FALSE(loaded.study.has_value());
  ASSERT_EQ(loaded.diagnostics.size(), 2u);
  EXPECT_EQ(loaded.diagnostics[0].ToString().rfind(path + ":3:1: aircraft: value \"nowhere.textproto\" violates: an aircraft document", 0), 0u)
      << loaded.diagnostics[0].ToString();
  EXPECT_EQ(loaded.diagnostics[1].ToString(),
            path + ":1:1: speeds: violates: a performance study needs its airspeed grid `speeds { min_kt step_kt max_kt }`");
}

TEST(StudyDocument, ValidateAndPerformanceReportTheSameErrors) {
  const auto dir = MakeTempDir();
  const auto path = BadStudy(dir, Aircraft());
  auto r = RunCommand({BinPath("hector"), "validate", path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(path + ":14:1: concurrency: value 1000 violates"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("8 error(s)"), std::string::npos) << r.out;
  r = RunCommand({BinPath("hector"), "validate", SourcePath("data/studies/bo105-performance.textproto")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ok (hector.doc.PerformanceStudy)"), std::string::npos) << r.out;
  r = RunCommand({BinPath("hector"), "performance", "--study", path, "--in-process"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(path + ":9:3: speeds.min_kt: value 0 violates: min_kt > 0"), std::string::npos) << r.err;
  // --study and the flags that define a study exclude each other.
  r = RunCommand({BinPath("hector"), "performance", "--study", path, "--gross-kg", "2000", "--in-process"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

}  // namespace
}  // namespace hector::test
