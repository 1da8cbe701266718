// `hector payload-range` usage errors (issue 14 item 3): a bad --mass-model names the models the
// aircraft has, a bad payload list names the item, bad service flags name the flag; every one
// exits 2 (usage) as the other commands do (a study document of another kind: 1).
#include <gtest/gtest.h>

#include "process.hpp"

namespace hector::test {
namespace {

CommandResult PayloadRange(std::vector<std::string> extra) {
  std::vector<std::string> argv = {BinPath("hector"), "payload-range", "--aircraft",
                                   SourcePath("data/aircraft/bo105.textproto")};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return RunCommand(argv);
}

TEST(CliPayloadRange, BadMassModelNamesTheModels) {
  const auto r = PayloadRange({"--mass-model", "brochure", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--mass-model 'brochure' violates"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("paper | flight-manual"), std::string::npos) << r.err;
}

TEST(CliPayloadRange, BadPayloadListNamesTheItem) {
  auto r = PayloadRange({"--payload-kg", "0,100,abc", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("item 3 'abc' is not a number"), std::string::npos) << r.err;
  r = PayloadRange({"--payload-kg", "0,-5", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("item 2 '-5' violates: payload >= 0 kg"), std::string::npos) << r.err;
  r = PayloadRange({"--payload-kg", "10", "--payload-step-kg", "5", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
}

TEST(CliPayloadRange, BadStudySettingsNameTheFlag) {
  auto r = PayloadRange({"--cruise-altitude-m", "2", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--cruise-altitude-m 2 violates: above the 3 m hover height"),
            std::string::npos)
      << r.err;
  r = PayloadRange({"--reserve-kg", "-1", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--reserve-kg -1 violates: reserve >= 0 kg"), std::string::npos) << r.err;
}

TEST(CliPayloadRange, ServiceFlagsAndStudyKindAreChecked) {
  auto r = PayloadRange({"--services", "somewhere"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--services"), std::string::npos) << r.err;
  r = PayloadRange({"--replicas", "0", "--services", "private"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--replicas"), std::string::npos) << r.err;
  // A study document of another kind is named as such.
  r = RunCommand({BinPath("hector"), "payload-range", "--study",
                  SourcePath("data/studies/bo105-performance.textproto"), "--in-process"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is a performance-study document, not a payload-range study"), std::string::npos)
      << r.err;
  // Neither a study nor an aircraft.
  r = RunCommand({BinPath("hector"), "payload-range", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--aircraft FILE or --study FILE is required"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hector::test
