// `hector validate`: exit codes and the `file:line:column: field: message` lines on stderr.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "process.hpp"

namespace hector::test {
namespace {

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(CliValidate, GoodDocumentExitsZero) {
  auto r = RunCommand({BinPath("hector"), "validate", SourcePath("tests/data/docs/good_mission.textproto")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ok (hector.doc.Mission)"), std::string::npos);
}

TEST(CliValidate, EveryViolationIsOneLocatedLine) {
  auto bad = SourcePath("tests/data/docs/semantic_errors.textproto");
  auto r = RunCommand({BinPath("hector"), "validate", bad});
  EXPECT_EQ(r.exit_code, 1);
  auto lines = Lines(r.err);
  ASSERT_EQ(lines.size(), 10u) << r.err;
  const std::regex kLine("^(.+):([0-9]+):([0-9]+): ([a-z_A-Z0-9\\[\\].]+): (.+)$");
  for (const auto& l : lines) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, kLine)) << l;
    EXPECT_EQ(m[1].str(), bad);
  }
  EXPECT_NE(r.out.find("10 error(s)"), std::string::npos) << r.out;
}

TEST(CliValidate, SeveralFilesAndGlobalFlagsAfterTheSubcommand) {
  auto r = RunCommand({BinPath("hector"), "validate",
                       SourcePath("tests/data/docs/good_mission.textproto"),
                       SourcePath("tests/data/docs/syntax_error.textproto"), "--log-level", "warn"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("syntax_error.textproto:9:10: "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("good_mission.textproto: ok"), std::string::npos) << r.out;
}

TEST(CliValidate, TypeFlagAndUsageErrors) {
  auto typed = RunCommand({BinPath("hector"), "validate", "--type", "Mission",
                           SourcePath("tests/data/docs/no_type_line.textproto")});
  EXPECT_EQ(typed.exit_code, 1);
  EXPECT_NE(typed.err.find(": aircraft: "), std::string::npos) << typed.err;
  auto usage = RunCommand({BinPath("hector"), "validate"});
  EXPECT_EQ(usage.exit_code, 2) << usage.err;
  auto unknown = RunCommand({BinPath("hector"), "frobnicate"});
  EXPECT_EQ(unknown.exit_code, 2);
  auto level = RunCommand({BinPath("hector"), "--log-level", "loud", "validate",
                           SourcePath("tests/data/docs/good_mission.textproto")});
  EXPECT_EQ(level.exit_code, 2);
  EXPECT_NE(level.err.find("log-level"), std::string::npos) << level.err;
}

}  // namespace
}  // namespace hector::test

namespace hector::test {
namespace {

TEST(CliFoca, JsonReproducesTheWorkedTakeOffCheck) {
  auto r = RunCommand({BinPath("hector"), "foca", "--shp", "327.6", "--max-shp", "420", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 0.03077 kg/s and EI NOx 5.66 g/kg (methodology §5); parse the two values from the JSON.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"("fuel_flow_kg_per_s": ([0-9.e-]+))")));
  EXPECT_NEAR(std::stod(m[1]), 0.03077, 0.5e-5);
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"("ei_nox_g_per_kg": ([0-9.e-]+))")));
  EXPECT_NEAR(std::stod(m[1]), 5.66, 0.005);
  auto bad = RunCommand({BinPath("hector"), "foca", "--shp", "500", "--max-shp", "420"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("shp <= max-shp"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace hector::test
