// The four services over loopback DDS: discovery through `hector node list --json`, removal of a
// SIGKILLed replica, SIGTERM shutdown, requests answered with a status, incompatible peers, and
// stdout that stays JSON while Fast DDS logs. Isolation: HECTOR_TEST_DOMAIN + unique namespace.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "hector/dds/convert.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/profiles.hpp"
#include "process.hpp"
#include "service_fleet.hpp"
#include "engine_msgsPubSubTypes.h"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
const auto& kRoles = kServiceRoles;
using Fleet = ServiceFleet;

std::set<std::string> ShmEntries() {
  std::set<std::string> s;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm")) {
    s.insert(e.path().filename().string());
  }
  return s;
}

TEST(Services, NodeListShowsAllFourWithinFiveSecondsThenSigtermStopsThemCleanly) {
  auto shm_before = ShmEntries();
  Fleet fleet("nodes");
  auto j = fleet.WaitAllReady(fleet.started + 5s);
  ASSERT_EQ(j["nodes"].size(), kRoles.size()) << j.dump(2);
  for (const auto& n : j["nodes"]) {
    EXPECT_EQ(n["namespace"], fleet.ns);
    EXPECT_EQ(n["state"], "ready") << n.dump();
    EXPECT_EQ(n["pid"].get<long>(), fleet.children.at(n["role"].get<std::string>()).pid());
    EXPECT_EQ(n["interface_hash"].get<std::string>().size(), 64u);
  }
  auto stop_at = Clock::now();
  for (auto& [role, c] : fleet.children) c.Signal(SIGTERM);
  for (auto& [role, c] : fleet.children) {
    auto code = c.WaitFor(std::chrono::duration_cast<std::chrono::milliseconds>(
        5s - (Clock::now() - stop_at) + 100ms));
    ASSERT_TRUE(code.has_value()) << role << " did not stop within 5 s";
    EXPECT_EQ(*code, 0) << role;
  }
  // Every segment and port file a service created is gone (other tests hold the dds lock).
  auto shm_after = ShmEntries();
  std::vector<std::string> left;
  for (const auto& e : shm_after) {
    if (shm_before.count(e) == 0) left.push_back(e);
  }
  EXPECT_TRUE(left.empty()) << "left in /dev/shm: " << nlohmann::json(left).dump();
}

TEST(Services, SigkilledServiceLeavesWithinLeasePlusOneSecond) {
  Fleet fleet("kill");
  dds::ParticipantOptions po;
  po.domain_id = TestDomain();
  po.namespace_name = fleet.ns;
  po.role = "cli";
  po.instance_id = "test-monitor-" + std::to_string(getpid());
  dds::Participant monitor(po);
  auto j = fleet.WaitAllReady(fleet.started + 5s);
  ASSERT_EQ(j["nodes"].size(), kRoles.size()) << j.dump(2);

  auto& victim = fleet.children.at("trim");
  auto victim_pid = std::to_string(victim.pid());
  auto listed = [&] {
    for (const auto& p : monitor.graph().Peers()) {
      if (p.Property("hector.pid") == victim_pid) return true;
    }
    return false;
  };
  ASSERT_TRUE(listed());
  auto killed_at = Clock::now();
  victim.Signal(SIGKILL);
  ASSERT_TRUE(victim.WaitFor(2s).has_value());
  while (listed() && Clock::now() - killed_at < 10s) std::this_thread::sleep_for(20ms);
  auto gone_after = Clock::now() - killed_at;
  EXPECT_FALSE(listed());
  EXPECT_LE(gone_after, 4s) << "lease 3 s + 1 s; took "
                            << std::chrono::duration<double>(gone_after).count() << " s";
  std::printf("[ measured ] SIGKILLed service left discovery after %.2f s\n",
              std::chrono::duration<double>(gone_after).count());

  // A fresh `hector node list` shows the three survivors and never the dead one as live
  // (discovery is eventually consistent: up to three looks on a loaded machine).
  nlohmann::json after;
  std::size_t live = 0;
  for (int run = 0; run < 3 && live != kRoles.size() - 1; ++run) {
    after = fleet.NodeList(2.0);
    ASSERT_FALSE(after.is_discarded()) << "hector node list failed or printed no JSON";
    live = 0;
    for (const auto& n : after["nodes"]) {
      if (n["pid"].get<long>() == std::stol(victim_pid)) {
        EXPECT_TRUE(n["stale"].get<bool>()) << n.dump();
      }
      live += n["stale"] == false ? 1 : 0;
    }
  }
  EXPECT_EQ(live, kRoles.size() - 1) << after.dump(2);
}

TEST(Services, RequestsAreAnsweredWithAStatus) {
  Fleet fleet("req");
  dds::ParticipantOptions po;
  po.domain_id = TestDomain();
  po.namespace_name = fleet.ns;
  po.role = "cli";
  po.instance_id = "test-client-" + std::to_string(getpid());
  dds::Participant client(po);
  namespace fdds = eprosima::fastdds::dds;
  // The engine service: its physics has not landed, so a point is answered kUnavailable.
  auto* req_topic = client.GetTopic(dds::topics::kEngineRequest,
                                    fdds::TypeSupport(new v1::EngineRequestPubSubType()));
  auto* rep_topic = client.GetTopic(dds::topics::kEngineReply,
                                    fdds::TypeSupport(new v1::EngineReplyPubSubType()));
  auto* writer = client.publisher()->create_datawriter_with_profile(req_topic, dds::kRpcWriterProfile);
  auto* reader =
      client.subscriber()->create_datareader_with_profile(rep_topic, dds::kRpcReaderProfile);
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  auto j = fleet.WaitAllReady(fleet.started + 5s);
  std::string engine_instance;
  for (const auto& n : j["nodes"]) {
    if (n["role"] == "engine") engine_instance = n["instance_id"];
  }
  ASSERT_FALSE(engine_instance.empty()) << j.dump(2);
  // Wait until the service's request reader and reply writer matched ours (fastdds-notes #2).
  auto deadline = Clock::now() + 5s;
  fdds::PublicationMatchedStatus pm;
  fdds::SubscriptionMatchedStatus sm;
  while (Clock::now() < deadline) {
    writer->get_publication_matched_status(pm);
    reader->get_subscription_matched_status(sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(pm.current_count, 0);
  ASSERT_GT(sm.current_count, 0);

  auto send = [&](std::uint64_t id, std::string target, int points) {
    v1::EngineRequest req;
    hector::RequestHeader h{"run-1", po.instance_id, id, 0, std::move(target), 2000};
    req.header(dds::ToWire(h));
    req.points().resize(static_cast<std::size_t>(points));
    ASSERT_TRUE(writer->write(&req));
  };
  // id 1: a ping; id 2: addressed to another replica (must be dropped); id 3: one point.
  send(1, engine_instance, 0);
  send(2, "engine-nobody", 1);
  send(3, "", 1);
  std::map<std::uint64_t, v1::EngineReply> replies;
  deadline = Clock::now() + 5s;
  while (Clock::now() < deadline && replies.size() < 2) {
    v1::EngineReply rep;
    fdds::SampleInfo info;
    if (reader->take_next_sample(&rep, &info) == ReturnCode_t::RETCODE_OK && info.valid_data) {
      if (rep.header().request().client_id() == po.instance_id) {
        replies[rep.header().request().request_id()] = rep;
      }
    } else {
      std::this_thread::sleep_for(5ms);
    }
  }
  // Give a wrongly served id 2 a chance to arrive.
  std::this_thread::sleep_for(300ms);
  for (;;) {
    v1::EngineReply rep;
    fdds::SampleInfo info;
    if (reader->take_next_sample(&rep, &info) != ReturnCode_t::RETCODE_OK) break;
    if (info.valid_data) replies[rep.header().request().request_id()] = rep;
  }
  ASSERT_EQ(replies.count(1), 1u);
  EXPECT_EQ(replies[1].status().code(), v1::kOk);
  EXPECT_EQ(replies[1].header().server_instance(), engine_instance);
  EXPECT_EQ(replies.count(2), 0u) << "a request addressed to another replica was answered";
  ASSERT_EQ(replies.count(3), 1u);
  // The engine model has landed (issue 6): a request naming no engine model is a bad request,
  // answered per reply and per point with a reason.
  EXPECT_EQ(replies[3].status().code(), v1::kBadRequest);
  EXPECT_FALSE(replies[3].status().message().empty());
  ASSERT_EQ(replies[3].points().size(), 1u);
  EXPECT_EQ(replies[3].points()[0].status().code(), v1::kBadRequest);
  client.subscriber()->delete_datareader(reader);
  client.publisher()->delete_datawriter(writer);
}

TEST(Services, IncompatiblePeerIsMarked) {
  auto ns = UniqueNamespace("incompat");
  dds::ParticipantOptions po;
  po.domain_id = TestDomain();
  po.namespace_name = ns;
  po.role = "trim";
  po.instance_id = "trim-from-another-build";
  po.interface_hash = std::string(64, 'e');
  dds::Participant peer(po);
  auto r = RunCommand({BinPath("hector"), "node", "list", "--json", "--timeout", "2",
                       "--domain-id", std::to_string(TestDomain()), "--namespace", ns},
                      20s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["nodes"].size(), 1u) << j.dump(2);
  EXPECT_EQ(j["nodes"][0]["instance_id"], "trim-from-another-build");
  EXPECT_EQ(j["nodes"][0]["compatible"], false);
  EXPECT_EQ(j["nodes"][0]["state"], "incompatible");
}

TEST(Services, FastDdsWarningLeavesStdoutValidJson) {
  // A malformed default-profiles file in the environment makes Fast DDS log XMLPARSER errors on
  // purpose; they must go to stderr and leave stdout parseable.
  auto ns = UniqueNamespace("warn");
  auto r = RunCommand({BinPath("hector"), "node", "list", "--json", "--timeout", "0.5",
                       "--domain-id", std::to_string(TestDomain()), "--namespace", ns},
                      20s,
                      {{"FASTRTPS_DEFAULT_PROFILES_FILE",
                        SourcePath("tests/data/profiles/malformed.xml")}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("fastdds XMLPARSER"), std::string::npos) << "no warning provoked:\n" << r.err;
  auto j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << "stdout:\n" << r.out;
  EXPECT_TRUE(j["nodes"].is_array());
}

TEST(Services, ValidateCreatesNoParticipant) {
  // Same provocation: had `validate` touched Fast DDS, its XMLPARSER errors would show on stderr.
  auto r = RunCommand({BinPath("hector"), "validate", SourcePath("tests/data/docs/good_mission.textproto")},
                      20s,
                      {{"FASTRTPS_DEFAULT_PROFILES_FILE",
                        SourcePath("tests/data/profiles/malformed.xml")}});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("fastdds"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("ok (hector.doc.Mission)"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hector::test
