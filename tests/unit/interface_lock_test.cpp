// The interface hash computed at configure time must equal the committed idl/INTERFACE_LOCK, so
// that an IDL edit (a wire break with Fast DDS 2.9, architecture §1) is always deliberate.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "hector/common/build_info.hpp"

namespace hector {
namespace {

TEST(InterfaceLock, ConfiguredHashEqualsCommittedLock) {
  std::ifstream in(std::string(HECTOR_SOURCE_DIR) + "/idl/INTERFACE_LOCK");
  ASSERT_TRUE(in) << "idl/INTERFACE_LOCK is missing";
  std::string key, hash;
  in >> key >> hash;
  EXPECT_EQ(key, "interface_hash");
  EXPECT_EQ(hash.size(), 64u);
  EXPECT_EQ(hash, InterfaceHash())
      << "The IDL changed. If deliberate: bump the interface version where needed, update "
         "docs/topics.md, then `cmake --build build --target update-interface-lock` and commit.";
}

TEST(InterfaceLock, HashIsHexSha256) {
  auto h = InterfaceHash();
  ASSERT_EQ(h.size(), 64u);
  for (char c : h) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << c;
}

}  // namespace
}  // namespace hector
