// `hector node list` judges staleness by this process's receive time (issue 16 item 3): a node
// whose host clock is 60 s behind (or ahead) of ours, heartbeating every 200 ms, is live and
// fresh; the same node once it stops heartbeating turns stale after stale_after (3 s) with its
// participant still in discovery. Two participants in this process on the test's domain:
// a fake "trim" writing NodeStatus with a skewed heartbeat clock, and the lister.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "hector/common/identity.hpp"
#include "hector/dds/node_lister.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/topic_writer.hpp"
#include "node_statusPubSubTypes.h"
#include "process.hpp"

namespace hector::dds {
namespace {

using namespace std::chrono_literals;

ParticipantOptions Options(const std::string& ns, const std::string& role, const std::string& instance) {
  ParticipantOptions o;
  o.domain_id = test::TestDomain();
  o.namespace_name = ns;
  o.role = role;
  o.instance_id = instance;
  return o;
}

/// A node whose wall clock is `skew` away from ours.
class SkewedNode {
 public:
  SkewedNode(const std::string& ns, std::chrono::seconds skew)
      : participant_(Options(ns, "trim", "trim-skewed-" + RandomUuid().substr(0, 8))),
        writer_(participant_, topics::kNodeStatus, kStatusWriterProfile),
        skew_(skew) {
    thread_ = std::thread([this] {
      std::uint64_t seq = 0;
      while (!stop_) {
        if (beating_) {
          v1::NodeStatus s;
          s.instance_id(participant_.options().instance_id);
          s.role("trim");
          s.host(HostName());
          s.pid(getpid());
          s.interface_hash(participant_.options().interface_hash);
          s.namespace_name(participant_.options().namespace_name);
          s.state(v1::kNodeReady);
          s.heartbeat_seq(++seq);
          const auto wall = std::chrono::system_clock::now() + skew_;
          s.heartbeat_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(wall.time_since_epoch()).count());
          writer_.Write(s);
        }
        std::this_thread::sleep_for(200ms);
      }
    });
  }
  ~SkewedNode() {
    stop_ = true;
    thread_.join();
  }
  void StopBeating() { beating_ = false; }
  const std::string& instance() const { return participant_.options().instance_id; }

 private:
  Participant participant_;
  TopicWriter<v1::NodeStatus, v1::NodeStatusPubSubType> writer_;
  std::chrono::seconds skew_;
  std::atomic<bool> stop_{false}, beating_{true};
  std::thread thread_;
};

const NodeEntry* Find(const std::vector<NodeEntry>& nodes, const std::string& instance) {
  for (const auto& n : nodes) {
    if (n.instance_id == instance) return &n;
  }
  return nullptr;
}

TEST(NodeClockSkew, ANodeWhoseClockIsAMinuteOffIsFreshWhileItBeatsAndStaleWhenItStops) {
  const std::string ns = test::UniqueNamespace("skew");
  SkewedNode behind(ns, -60s);
  SkewedNode ahead(ns, 60s);
  Participant cli(Options(ns, "cli", MakeInstanceId("cli", "")));
  NodeListOptions o;
  o.timeout = test::Scaled(3000ms);  // discovery of three participants in this process (TSan: > 3 s)
  auto nodes = ListNodes(cli, o);
  for (const auto* node : {&behind, &ahead}) {
    const auto* e = Find(nodes, node->instance());
    ASSERT_NE(e, nullptr) << node->instance() << " not listed";
    EXPECT_EQ(e->state, "ready");
    EXPECT_FALSE(e->stale) << node->instance() << ": a skewed clock is not a stale heartbeat";
    EXPECT_GE(e->heartbeat_age_s, 0.0);
    EXPECT_LT(e->heartbeat_age_s, 1.0);
  }
  behind.StopBeating();
  std::this_thread::sleep_for(3500ms);  // > stale_after; the participant stays in discovery
  nodes = ListNodes(cli, o);
  const auto* silent = Find(nodes, behind.instance());
  ASSERT_NE(silent, nullptr);
  EXPECT_TRUE(silent->stale) << "no heartbeat for 3.5 s, age " << silent->heartbeat_age_s;
  const auto* live = Find(nodes, ahead.instance());
  ASSERT_NE(live, nullptr);
  EXPECT_FALSE(live->stale);
}

}  // namespace
}  // namespace hector::dds
