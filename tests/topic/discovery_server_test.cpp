// Monitors behind a discovery server (issue 16 item 3): with deploy/profiles/discovery-server.xml
// every service is a CLIENT of `fast-discovery-server` (multicast unused), and `hector topic list`
// and `hector node list`, which pick the profile's SUPER_CLIENT participant automatically, still
// see every topic and node of the namespace (a CLIENT would see only what matches its own
// endpoints: nothing of the services').
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "files.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

TEST(DiscoveryServer, MonitorsSeeTheServicesBehindTheServer) {
  const std::string dir = MakeTempDir();
  const std::string domain = std::to_string(TestDomain());
  const std::string port = std::to_string(11800 + TestDomain());  // one per test domain
  // The shipped profile with this test's server port.
  const std::string profile = dir + "/discovery-server.xml";
  std::ofstream(profile) << std::regex_replace(ReadText(SourcePath("deploy/profiles/discovery-server.xml")),
                                               std::regex("<port>11811</port>"), "<port>" + port + "</port>");
  SpawnOptions so;
  so.stderr_path = dir + "/server.log";
  so.stdout_path = dir + "/server.out";
  auto server = ChildProcess::Spawn({"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", port}, so);
  const std::string ns = UniqueNamespace("ds");
  std::vector<ChildProcess> services;
  for (const char* role : {"trim", "engine"}) {
    SpawnOptions o;
    o.stderr_path = dir + "/" + role + ".log";
    services.push_back(ChildProcess::Spawn({BinPath(std::string("hector-") + role), "--domain-id", domain,
                                            "--namespace", ns, "--profile", profile},
                                           o));
  }
  auto cli = [&](std::vector<std::string> args) {
    std::vector<std::string> v = {BinPath("hector")};
    v.insert(v.end(), args.begin(), args.end());
    v.insert(v.end(), {"--domain-id", domain, "--namespace", ns, "--profile", profile});
    return RunCommand(v, 30s);
  };
  std::set<std::string> roles;
  std::map<std::string, json> topics;
  for (int i = 0; i < 10 && (roles.size() < 2 || topics.count("hector/v1/engine/request") == 0); ++i) {
    auto nodes = json::parse(cli({"node", "list", "--json", "--timeout", "2"}).out, nullptr, false);
    roles.clear();
    if (!nodes.is_discarded()) {
      for (const auto& n : nodes["nodes"]) {
        if (n["state"] == "ready") roles.insert(n["role"].get<std::string>());
      }
    }
    auto list = json::parse(cli({"topic", "list", "-t", "--json", "--timeout", "2"}).out, nullptr, false);
    topics.clear();
    if (!list.is_discarded()) {
      for (const auto& t : list["topics"]) topics[t["name"].get<std::string>()] = t;
    }
  }
  EXPECT_EQ(roles, (std::set<std::string>{"trim", "engine"})) << ReadText(dir + "/trim.log");
  for (const char* t : {"hector/v1/trim/request", "hector/v1/trim/reply", "hector/v1/engine/request"}) {
    ASSERT_EQ(topics.count(t), 1u) << t << " not listed behind the discovery server";
    EXPECT_GE(topics[t]["readers"].get<int>() + topics[t]["writers"].get<int>(), 1) << topics[t].dump();
  }
}

}  // namespace
}  // namespace hector::test
