// Launch documents (issue 16 item 1): validation names the field, the value and the rule; the
// plan starts the discovery server, then the services, then the orchestrators, with every
// process's argv (prefix or ssh applied) and environment.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "hector/config/document.hpp"
#include "hector/config/launch.hpp"

namespace hector::config {
namespace {

const char* kThreeHosts = R"(# proto-message: hector.doc.Launch
header { kind: "launch" name: "three" version: 1 provenance { source: "assumed" } }
profile: "lan"
domain_id: 31
namespace: "ns-three"
discovery_server { host: "h1" port: 11931 id: 2 }
restart { mode: "on-failure" max_restarts: 3 backoff_initial_s: 0.5 backoff_max_s: 4 }
hosts {
  name: "h1" address: "10.200.0.1"
  command_prefix: ["nsenter", "--target", "100", "--net", "--", "{host}-{address}"]
  processes { role: "trim" }
}
hosts {
  name: "h2" address: "10.200.0.2"
  ssh: "ops@h2.example"
  processes { role: "engine" replicas: 2 environment { key: "OMP_NUM_THREADS" value: "1 2" } }
}
hosts {
  name: "h3"
  processes { role: "orchestrator" instance_names: ["orch"] args: ["--max-queued", "8"] }
  processes { role: "emissions" }
}
)";

std::string Dump(const Diagnostics& ds) {
  std::string s;
  for (const auto& d : ds) s += d.ToString() + "\n";
  return s;
}

TEST(LaunchPlan, StagesOrderArgvPrefixAndSsh) {
  auto doc = ParseDocument("three.textproto", kThreeHosts);
  ASSERT_TRUE(doc.ok()) << Dump(doc.diagnostics);
  const auto plan = PlanLaunch(dynamic_cast<const doc::Launch&>(*doc.message), "/docs", "/opt/bin");
  EXPECT_EQ(plan.discovery_server, "2@10.200.0.1:11931");
  EXPECT_EQ(plan.max_restarts, 3);
  EXPECT_DOUBLE_EQ(plan.backoff_initial_s, 0.5);
  ASSERT_EQ(plan.processes.size(), 6u);  // server, trim, 2 engines, emissions, orchestrator
  std::vector<std::string> order;
  for (const auto& p : plan.processes) order.push_back(p.instance);
  EXPECT_EQ(order, (std::vector<std::string>{"discovery-server", "trim-h1", "engine-h2-1",
                                             "engine-h2-2", "emissions-h3", "orch"}));
  // The discovery server runs through h1's prefix, with {host}/{address} expanded.
  const auto& server = plan.processes[0].argv;
  EXPECT_EQ(std::vector<std::string>(server.begin(), server.begin() + 6),
            (std::vector<std::string>{"nsenter", "--target", "100", "--net", "--", "h1-10.200.0.1"}));
  EXPECT_NE(std::find(server.begin(), server.end(), "fast-discovery-server"), server.end());
  // A local service: its executable from the local bin dir, every bus flag, its own name.
  const auto& orch = plan.processes[5];
  EXPECT_EQ(orch.argv[0], "/opt/bin/hector-orchestrator");
  EXPECT_DOUBLE_EQ(orch.grace_period_s, 30.0);
  const std::string joined = [&] {
    std::string s;
    for (const auto& w : orch.argv) s += w + " ";
    return s;
  }();
  EXPECT_NE(joined.find("--domain-id 31 --namespace ns-three"), std::string::npos) << joined;
  EXPECT_NE(joined.find("--instance-name orch --profile lan --discovery-server 2@10.200.0.1:11931 "
                        "--max-queued 8"),
            std::string::npos)
      << joined;
  // Over ssh: one quoted remote command, exec'd, with the environment inline and /usr/bin.
  const auto& engine = plan.processes[2].argv;
  ASSERT_EQ(engine.size(), 6u);
  EXPECT_EQ(engine[3], "ops@h2.example");
  EXPECT_EQ(engine[5].rfind("exec env 'OMP_NUM_THREADS=1 2' /usr/bin/hector-engine ", 0), 0u)
      << engine[5];
  EXPECT_TRUE(plan.processes[2].environment.size() == 1);
}

TEST(LaunchPlan, EveryViolationNamesFieldValueAndRule) {
  const std::string text = R"(# proto-message: hector.doc.Launch
header { kind: "launch" name: "bad" version: 1 provenance { source: "assumed" } }
domain_id: 400
security_dir: "/etc/hector/sec"
discovery_server { host: "h2" }
restart { mode: "sometimes" backoff_initial_s: 5 backoff_max_s: 2 }
hosts { name: "h1" address: "10.0.0.300" ssh: "h1" command_prefix: ["x"]
        processes { role: "trim" } processes { role: "trim" } }
hosts { name: "h1" processes { role: "rotor" } }
hosts { name: "h2" processes { role: "engine" replicas: 2 instance_names: ["e1"] } }
)";
  auto doc = ParseDocument("bad.textproto", text);
  ASSERT_FALSE(doc.ok());
  const std::string all = Dump(doc.diagnostics);
  for (const char* expected : {
           "domain_id: value 400 violates",
           "restart.mode: value \"sometimes\" violates: on-failure | always | never",
           "restart.backoff_max_s: value 2 violates: backoff_max_s >= backoff_initial_s",
           "hosts[0].address: value \"10.0.0.300\" violates: an IPv4 address",
           "hosts[0].ssh: value \"h1\" violates: a host is reached by ssh or by a command prefix",
           "hosts[0].processes[1].instance_names: value \"trim-h1\" violates: instance names",
           "hosts[1].name: value \"h1\" violates: host names are unique",
           "hosts[1].processes[0].role: value \"rotor\" violates",
           "hosts[2].processes[0].instance_names: value 1 names violates: one instance name per replica",
           "discovery_server.host: value \"h2\" violates: the discovery server's host has an address",
           "discovery_server.host: value \"h2\" violates: a discovery server is not combined with "
           "security_dir",
       }) {
    EXPECT_NE(all.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << all;
  }
  // Each diagnostic points into the file.
  for (const auto& d : doc.diagnostics) EXPECT_GT(d.where.line, 0) << d.ToString();
}

TEST(LaunchPlan, ShippedLaunchDocumentsValidate) {
  for (const char* name : {"local.textproto"}) {
    auto doc = LoadDocument(std::string(HECTOR_SOURCE_DIR) + "/data/launch/" + name);
    EXPECT_TRUE(doc.ok()) << name << "\n" << Dump(doc.diagnostics);
  }
}

TEST(LaunchPlan, ShellQuoteRoundTrips) {
  EXPECT_EQ(ShellQuote("plain-1.0"), "plain-1.0");
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote("$HOME"), "'$HOME'");
}

}  // namespace
}  // namespace hector::config
