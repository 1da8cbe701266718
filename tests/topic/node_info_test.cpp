// `hector node info NAME` against a running hector-trim over loopback DDS. Isolation: domain 64
// + a namespace of its own.
#include <gtest/gtest.h>

#include <chrono>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "files.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

/// The instance id `node list` shows for `pid`, polling (at most 10 listings).
std::string InstanceOf(const std::string& ns, long pid) {
  for (int i = 0; i < 10; ++i) {
    auto r = RunCommand(HectorCli(ns, {"node", "list", "--json", "--timeout", "2"}), 30s);
    auto j = nlohmann::json::parse(r.out, nullptr, false);
    if (j.is_discarded()) continue;
    for (const auto& n : j["nodes"]) {
      if (n["pid"] == pid && n["state"] == "ready") return n["instance_id"].get<std::string>();
    }
  }
  return {};
}

TEST(Node, InfoShowsThePidStatusAndTopicsWithQosOfARunningService) {
  const auto ns = UniqueNamespace("nodeinfo");
  const auto before_spawn = std::chrono::steady_clock::now();
  auto trim = SpawnService("hector-trim", ns);
  const auto name = InstanceOf(ns, trim.pid());
  ASSERT_FALSE(name.empty()) << "hector-trim (pid " << trim.pid() << ") never listed ready";

  auto r = RunCommand(HectorCli(ns, {"node", "info", name, "--json", "--timeout", "3"}), 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  EXPECT_EQ(j["instance_id"], name);
  EXPECT_EQ(j["pid"], trim.pid());
  EXPECT_EQ(j["role"], "trim");
  EXPECT_EQ(j["state"], "ready");
  EXPECT_EQ(j["interface_hash"].get<std::string>().size(), 64u);
  EXPECT_EQ(j["requests_served"], 0);
  // Uptime from the start the process announces (same machine, same clock here): between 0 and
  // the time since this test spawned it.
  const double since_spawn_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - before_spawn).count();
  ASSERT_TRUE(j["uptime_s"].is_number()) << j.dump(2);
  EXPECT_GE(j["uptime_s"].get<double>(), 0.0);
  EXPECT_LE(j["uptime_s"].get<double>(), since_spawn_s + 0.5);
  EXPECT_TRUE(j["started_at"].is_string());
  EXPECT_GE(j["heartbeat_seq"].get<int>(), 1);
  auto find = [&](const std::string& kind, const std::string& topic) {
    for (const auto& e : j["endpoints"]) {
      if (e["kind"] == kind && e["topic"] == topic) return e;
    }
    return nlohmann::json();
  };
  auto request = find("reader", "hector/v1/trim/request");
  ASSERT_FALSE(request.is_null()) << j.dump(2);
  EXPECT_EQ(request["type"], "hector::v1::TrimRequest");
  EXPECT_EQ(request["reliability"], "RELIABLE");
  EXPECT_EQ(request["durability"], "VOLATILE");
  EXPECT_EQ(request["partitions"], nlohmann::json::array({ns}));
  auto status = find("writer", "hector/v1/node/status");
  ASSERT_FALSE(status.is_null()) << j.dump(2);
  EXPECT_EQ(status["durability"], "TRANSIENT_LOCAL");
  EXPECT_EQ(status["keyed"], true);
  ASSERT_FALSE(find("writer", "hector/v1/trim/reply").is_null()) << j.dump(2);

  // Text form.
  auto text = RunCommand(HectorCli(ns, {"node", "info", name, "--timeout", "3"}), 30s);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("PID: " + std::to_string(trim.pid()) + "\n"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("reader hector/v1/trim/request [hector::v1::TrimRequest]"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("Requests served: 0"), std::string::npos) << text.out;

  // An unknown name: exit 1, listing the known ones.
  auto unknown = RunCommand(HectorCli(ns, {"node", "info", "no-such-node", "--timeout", "2"}), 30s);
  EXPECT_EQ(unknown.exit_code, 1) << unknown.err;
  EXPECT_NE(unknown.err.find("no-such-node"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("known: " + name), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace hector::test
