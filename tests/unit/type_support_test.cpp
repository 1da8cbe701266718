// CheckedPubSubType (hector/dds/type_support.hpp): the generated getKey works in one key buffer and
// one MD5 state per type object, shared by every writer and reader of the type in a participant;
// keys computed from two threads at once must still give each sample its own instance handle.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

#include "hector/dds/type_support.hpp"
#include "node_statusPubSubTypes.h"

namespace hector::dds {
namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;

TEST(TypeSupport, ConcurrentGetKeyGivesEachSampleItsOwnHandle) {
  CheckedPubSubType<v1::NodeStatusPubSubType> type;
  std::array<v1::NodeStatus, 2> samples;
  samples[0].instance_id("orchestrator-host-a-1234-mxyccvb0-heartbeat-writer");
  samples[1].instance_id("trim-host-b-5678-mxyd2uht-status-reader-of-the-same-type");
  std::array<InstanceHandle_t, 2> expected;
  for (std::size_t i = 0; i < samples.size(); ++i) ASSERT_TRUE(type.getKey(&samples[i], &expected[i], false));
  ASSERT_FALSE(expected[0] == expected[1]);
  std::atomic<int> wrong{0};
  auto keys = [&](std::size_t i) {
    for (int k = 0; k < 20000; ++k) {
      InstanceHandle_t h;
      type.getKey(&samples[i], &h, false);
      if (!(h == expected[i])) ++wrong;
    }
  };
  std::thread a(keys, 0);
  std::thread b(keys, 1);
  a.join();
  b.join();
  EXPECT_EQ(wrong.load(), 0) << "instance handles computed from the other thread's key";
}

}  // namespace
}  // namespace hector::dds
