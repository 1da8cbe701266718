// The dependency rule (architecture §2): no core folder includes Fast DDS, Fast CDR, protobuf or
// generated IDL headers. The checker is proven on a fixture holding each forbidden include.
#include <gtest/gtest.h>

#include <filesystem>

#include "include_checker.hpp"

namespace hector::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> IdlBasenames() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(HECTOR_SOURCE_DIR) / "idl" / "hector")) {
    if (e.path().extension() == ".idl") out.push_back(e.path().stem().string());
  }
  return out;
}

TEST(DependencyRule, CheckerCatchesEachForbiddenInclude) {
  auto fixture = fs::path(HECTOR_SOURCE_DIR) / "tests" / "data" / "core_fixture";
  std::vector<fs::path> roots = {fixture / "core"};
  auto v = CheckIncludes(roots, ForbiddenIncludePatterns(IdlBasenames()));
  std::vector<std::string> includes;
  for (const auto& x : v) includes.push_back(x.include);
  const std::vector<std::string> expected = {
      "fastdds/dds/domain/DomainParticipant.hpp", "fastrtps/types/TypesBase.h", "fastcdr/Cdr.h",
      "google/protobuf/message.h", "hector/proto/mission.pb.h", "trim_msgs.h",
      "node_statusPubSubTypes.h"};
  EXPECT_EQ(includes, expected);
  ASSERT_EQ(v.size(), expected.size());
  EXPECT_EQ(v[0].line, 3);  // line numbers point at the include
  EXPECT_EQ(v[6].line, 9);
}

TEST(DependencyRule, NoCoreFolderBreaksTheRule) {
  auto roots = CoreFolders(HECTOR_SOURCE_DIR);
  ASSERT_FALSE(roots.empty());
  auto v = CheckIncludes(roots, ForbiddenIncludePatterns(IdlBasenames()));
  for (const auto& x : v) ADD_FAILURE() << x.file << ":" << x.line << ": " << x.rule;
}

}  // namespace
}  // namespace hector::test
