// `hector topic list|info|echo|hz` against the four real services over loopback DDS.
// Isolation: HECTOR_TEST_DOMAIN (21 for this executable) + a namespace unique to the run.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "files.hpp"
#include "process.hpp"
#include "service_fleet.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Fleet = ServiceFleet;

TEST(Topic, EchoOnceJsonIsTheNodeStatusOfASpawnedService) {
  Fleet fleet("echo");
  auto r = RunCommand(
      fleet.Cli({"topic", "echo", "hector/v1/node/status", "--once", "--json", "--timeout", "15"}),
      30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto lines = NonEmptyLines(r.out);
  ASSERT_EQ(lines.size(), 1u) << "one JSON document for --once:\n" << r.out;
  auto j = nlohmann::json::parse(lines[0], nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << "stdout is not JSON:\n" << r.out;
  for (const char* key : {"instance_id", "role", "host", "pid", "version", "interface_hash",
                          "namespace_name", "state", "heartbeat_seq", "heartbeat_unix_ns", "load",
                          "per_point_cost_s", "requests_served", "queued_requests",
                          "queue_capacity"}) {
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
  }
  ASSERT_TRUE(j["pid"].is_number_integer()) << j.dump();
  auto pid = j["pid"].get<long>();
  EXPECT_EQ(fleet.Pids().count(pid), 1u) << "pid " << pid << " is not a spawned service";
  ASSERT_TRUE(j["role"].is_string());
  EXPECT_EQ(fleet.children.at(j["role"].get<std::string>()).pid(), pid) << j.dump();
  EXPECT_EQ(j["namespace_name"], fleet.ns);
  EXPECT_EQ(j["interface_hash"].get<std::string>().size(), 64u);
  // The enum prints by name.
  EXPECT_TRUE(j["state"] == "kNodeStarting" || j["state"] == "kNodeReady") << j.dump();
}

TEST(Topic, EchoFieldPrintsJustThatField) {
  Fleet fleet("field");
  auto r = RunCommand(fleet.Cli({"topic", "echo", "hector/v1/node/status", "--once", "--field",
                                 "instance_id", "--timeout", "15"}),
                      30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto lines = NonEmptyLines(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[1], "---");
  // instance_id = <role>-<host>-<pid>-<start base 36> of one of the spawned services.
  std::smatch m;
  ASSERT_TRUE(std::regex_match(lines[0], m, std::regex(R"(([a-z]+)-.+-([0-9]+)-[0-9a-z]+)")))
      << lines[0];
  ASSERT_EQ(fleet.children.count(m[1].str()), 1u) << lines[0];
  EXPECT_EQ(fleet.children.at(m[1].str()).pid(), std::stol(m[2].str())) << lines[0];

  // A field the type does not have is a usage error naming it.
  auto bad = RunCommand(fleet.Cli({"topic", "echo", "hector/v1/node/status", "--once", "--field",
                                   "instance", "--timeout", "15"}),
                        30s);
  EXPECT_EQ(bad.exit_code, 2) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("no field 'instance'"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
}

TEST(Topic, HzOfFourHeartbeatsIsAboutFourHertz) {
  Fleet fleet("hz");
  ASSERT_TRUE(fleet.AllReadyWithin(15s));
  auto r = RunCommand(
      fleet.Cli({"topic", "hz", "hector/v1/node/status", "--timeout", "8", "--json"}), 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto lines = NonEmptyLines(r.out);
  ASSERT_FALSE(lines.empty()) << r.err;
  auto last = nlohmann::json::parse(lines.back(), nullptr, false);
  ASSERT_FALSE(last.is_discarded()) << lines.back();
  EXPECT_EQ(last["topic"], "hector/v1/node/status");
  // Four services, each heartbeating every 1 s (source timestamps): ~4 Hz. The band is wide: the
  // estimate is (n - 1) / span over a few seconds of nearly in-phase heartbeats.
  double rate = last["rate_hz"].get<double>();
  EXPECT_GE(rate, 2.5) << last.dump();
  EXPECT_LE(rate, 6.0) << last.dump();
  EXPECT_GE(last["window"].get<int>(), 16) << last.dump();  // ≥ 4 writers × ~5 s of heartbeats
  EXPECT_LE(last["period_min_s"].get<double>(), last["period_mean_s"].get<double>());
  EXPECT_GE(last["period_max_s"].get<double>(), last["period_mean_s"].get<double>());
  EXPECT_LE(last["period_max_s"].get<double>(), 1.5) << last.dump();  // no heartbeat missed
  std::printf("[ measured ] topic hz: %.3f Hz over %d periods\n", rate, last["window"].get<int>());
}

TEST(Topic, ListShowsTheTopicsOfTheServicesWithTheirTypes) {
  Fleet fleet("list");
  ASSERT_TRUE(fleet.AllReadyWithin(15s));
  const std::map<std::string, std::string> expected = {
      {"hector/v1/node/status", "hector::v1::NodeStatus"},
      {"hector/v1/trim/request", "hector::v1::TrimRequest"},
      {"hector/v1/trim/reply", "hector::v1::TrimReply"},
      {"hector/v1/engine/request", "hector::v1::EngineRequest"},
      {"hector/v1/engine/reply", "hector::v1::EngineReply"},
      {"hector/v1/emissions/request", "hector::v1::EmissionsRequest"},
      {"hector/v1/emissions/reply", "hector::v1::EmissionsReply"},
      {"hector/v1/equilibrium/request", "hector::v1::EquilibriumRequest"},
      {"hector/v1/equilibrium/reply", "hector::v1::EquilibriumReply"},
      {"hector/v2/job/command", "hector::v2::JobCommand"},
      {"hector/v2/job/command_reply", "hector::v2::JobCommandReply"},
  };
  // Discovery is eventually consistent: a fresh CLI participant reports what it discovered
  // within its wait, so a loaded machine may need a second look (at most three runs).
  nlohmann::json j;
  std::map<std::string, nlohmann::json> topics;
  for (int run = 0; run < 3; ++run) {
    auto r = RunCommand(fleet.Cli({"topic", "list", "-t", "--json", "--timeout", "5"}), 30s);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "stdout is not JSON:\n" << r.out;
    topics.clear();
    for (const auto& t : j["topics"]) topics[t["name"].get<std::string>()] = t;
    bool complete = topics.count("hector/v1/node/status") != 0 &&
                    topics["hector/v1/node/status"]["writers"] == 4;
    for (const auto& [name, type] : expected) complete = complete && topics.count(name) != 0;
    if (complete) break;
    std::printf("[ note ] topic list run %d saw %zu topics; looking again\n", run + 1,
                topics.size());
  }
  EXPECT_EQ(j["namespace"], fleet.ns);
  for (const auto& [name, type] : expected) {
    ASSERT_EQ(topics.count(name), 1u) << name << " not listed:\n" << j.dump(2);
    EXPECT_EQ(topics[name]["type"], type) << name;
    EXPECT_EQ(topics[name]["partitions"], nlohmann::json::array({fleet.ns})) << name;
  }
  for (const auto& [name, t] : topics) {
    // v1 service topics; the orchestrator's job protocol is v2 (issue 15).
    EXPECT_TRUE(name.rfind("hector/v1/", 0) == 0 || name.rfind("hector/v2/job/", 0) == 0) << name;
  }
  EXPECT_EQ(topics["hector/v1/node/status"]["writers"], 4) << j.dump(2);
  EXPECT_GE(topics["hector/v1/trim/request"]["readers"], 1) << j.dump(2);

  // Text form: one topic per line, -t adds the type in brackets.
  auto text = RunCommand(fleet.Cli({"topic", "list", "-t", "--timeout", "5"}), 30s);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  auto lines = NonEmptyLines(text.out);
  EXPECT_NE(std::find(lines.begin(), lines.end(), "hector/v1/node/status [hector::v1::NodeStatus]"),
            lines.end())
      << text.out;
}

TEST(Topic, InfoVerboseShowsTheTrimServiceAsTheReliableReader) {
  Fleet fleet("info");
  ASSERT_TRUE(fleet.AllReadyWithin(15s));
  auto trim_pid = std::to_string(fleet.children.at("trim").pid());
  auto r = RunCommand(
      fleet.Cli({"topic", "info", "hector/v1/trim/request", "-v", "--timeout", "5"}), 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto lines = NonEmptyLines(r.out);
  auto has = [&](const std::string& l) {
    return std::find(lines.begin(), lines.end(), l) != lines.end();
  };
  EXPECT_TRUE(has("Topic: hector/v1/trim/request")) << r.out;
  EXPECT_TRUE(has("Type: hector::v1::TrimRequest")) << r.out;
  EXPECT_TRUE(has("Reader count: 1")) << r.out;
  EXPECT_TRUE(has("Reader")) << r.out;
  EXPECT_TRUE(has("  Reliability: RELIABLE")) << r.out;
  EXPECT_TRUE(has("  Durability: VOLATILE")) << r.out;
  EXPECT_TRUE(has("  Partitions: " + fleet.ns)) << r.out;
  EXPECT_NE(r.out.find("(role trim, pid " + trim_pid), std::string::npos) << r.out;

  // The same in JSON: the one reader belongs to the trim service's participant.
  auto js = RunCommand(
      fleet.Cli({"topic", "info", "hector/v1/trim/request", "-v", "--json", "--timeout", "5"}),
      30s);
  ASSERT_EQ(js.exit_code, 0) << js.err;
  auto j = nlohmann::json::parse(js.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << js.out;
  EXPECT_EQ(j["readers"], 1);
  std::vector<nlohmann::json> readers;
  for (const auto& e : j["endpoints"]) {
    if (e["kind"] == "reader") readers.push_back(e);
  }
  ASSERT_EQ(readers.size(), 1u) << j.dump(2);
  EXPECT_EQ(readers[0]["participant"]["role"], "trim");
  EXPECT_EQ(readers[0]["participant"]["pid"], std::stol(trim_pid));
  EXPECT_EQ(readers[0]["reliability"], "RELIABLE");
}

TEST(Topic, EchoOnATopicNobodyWritesExitsThreeWithinTheTimeout) {
  Fleet fleet("nowriter");
  ASSERT_TRUE(fleet.AllReadyWithin(15s));  // trim's request reader exists: a reader is not a writer
  auto started = Clock::now();
  auto r =
      RunCommand(fleet.Cli({"topic", "echo", "hector/v1/trim/request", "--timeout", "2"}), 30s);
  auto took = Clock::now() - started;
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  // The 2 s of --timeout plus the process's own start and stop (scaled: an instrumented build
  // creates and deletes its participant several times slower).
  EXPECT_LE(took, 2s + Scaled(2s)) << std::chrono::duration<double>(took).count() << " s";
  EXPECT_NE(r.err.find("hector/v1/trim/request"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace hector::test
