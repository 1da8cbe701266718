// `hector payload-range` usage errors (issue 14 item 3): a bad --mass-model names the models the
// aircraft has, a bad payload list names the item, without --in-process the command says the
// services path is not built; every one exits 2 (usage) as the other commands do.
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

TEST(CliPayloadRange, ServicesPathNotBuiltYet) {
  const auto r = PayloadRange({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("only --in-process is built so far"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hector::test
