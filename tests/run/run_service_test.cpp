// `hector run` through spawned services against `--in-process` (architecture §4 isolation: a
// test domain, a namespace unique to the run, children in their own process groups):
//  - a private service set equals in-process to 1e-9 relative, and provenance lists the spawned
//    instance ids with request counts > 0;
//  - two replicas of each service, one of each killed mid-mission by --test-crash-after: the
//    totals still equal in-process, the victim served at least one point, the client resent;
//  - every process is stopped afterwards.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "files.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

std::string Mission() { return SourcePath("tests/run/data/short.textproto"); }

json RunInProcess(const std::string& dir) {
  auto r = RunCommand({BinPath("hector"), "run", Mission(), "--in-process", "--quiet", "--json",
                       dir + "/in.json"},
                      240s);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return ReadJson(dir + "/in.json");
}

void ExpectSameTotals(const json& a, const json& b) {
  for (const char* key : {"fuel_burn_kg", "co2_kg", "h2o_kg", "takeoff_fuel_kg", "p_mean_hp",
                          "wf_mean_kg_per_s", "time_s", "range_km"}) {
    const double x = a[key].get<double>();
    const double y = b[key].get<double>();
    EXPECT_NEAR(x, y, 1e-9 * std::max(1.0, std::abs(x))) << key;
  }
  for (const auto& [cal, v] : a["nox_kg"].items()) {
    EXPECT_NEAR(v.get<double>(), b["nox_kg"][cal].get<double>(), 1e-9 * std::abs(v.get<double>()))
        << "nox_kg." << cal;
  }
  EXPECT_EQ(a["iterations"], b["iterations"]);
  EXPECT_EQ(a["segments"].size(), b["segments"].size());
}

TEST(RunService, PrivateServicesEqualInProcess) {
  auto dir = MakeTempDir();
  auto in = RunInProcess(dir);
  ASSERT_EQ(in["converged"], true) << in.dump().substr(0, 2000);
  auto r = RunCommand({BinPath("hector"), "run", Mission(), "--services", "private", "--quiet",
                       "--domain-id", std::to_string(TestDomain()), "--json", dir + "/svc.json"},
                      240s);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  auto svc = ReadJson(dir + "/svc.json");
  ExpectSameTotals(in, svc);
  std::set<std::string> served;
  for (const auto& s : svc["provenance"]["services"]) {
    EXPECT_NE(s["instance_id"].get<std::string>(), "in-process");
    EXPECT_GT(s["requests"].get<double>(), 0) << s.dump();
    served.insert(s["service"].get<std::string>());
  }
  EXPECT_EQ(served, (std::set<std::string>{"trim", "engine", "emissions"}));
  EXPECT_NE(r.out.find("fuel"), std::string::npos) << "the summary is printed: " << r.out;
}

TEST(RunService, KilledReplicasMidMissionChangeNothing) {
  auto dir = MakeTempDir();
  auto in = RunInProcess(dir);
  auto ns = UniqueNamespace("run");
  const std::string domain = std::to_string(TestDomain());
  std::vector<ChildProcess> children;
  std::vector<std::string> victims;
  for (const std::string role : {"trim", "engine", "emissions"}) {
    for (int i = 0; i < 2; ++i) {
      SpawnOptions so;
      so.stderr_path = dir + "/" + role + std::to_string(i) + ".log";
      std::vector<std::string> argv = {BinPath("hector-" + role), "--domain-id", domain,
                                       "--namespace", ns, "--instance-name",
                                       role + "-" + std::to_string(i) + "-" + ns};
      if (i == 0) {
        // Crash after a few points: sequential trim/engine requests carry one point each, the
        // emissions batch 16: the victim serves >= 1 and dies mid-mission. Two, not more: a
        // sequential client sends every request to the cheaper replica once their published
        // per-point costs differ by 25 % (RequestClientCore::Choose), so on a loaded machine a
        // victim may get only the first few requests of the mission.
        argv.push_back("--test-crash-after");
        argv.push_back(role == "emissions" ? "16" : "2");
        victims.push_back(role + "-0-" + ns);
      }
      children.push_back(ChildProcess::Spawn(argv, so));
    }
  }
  SpawnOptions so;
  so.stderr_path = dir + "/orchestrator.log";
  children.push_back(ChildProcess::Spawn({BinPath("hector-orchestrator"), "--domain-id", domain,
                                          "--namespace", ns, "--state-dir", dir + "/state"},
                                         so));
  auto r = RunCommand({BinPath("hector"), "run", Mission(), "--services", "existing", "--quiet",
                       "--domain-id", domain, "--namespace", ns, "--json", dir + "/svc.json"},
                      240s);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  auto svc = ReadJson(dir + "/svc.json");
  ExpectSameTotals(in, svc);
  std::map<std::string, double> requests;
  for (const auto& s : svc["provenance"]["services"]) {
    requests[s["instance_id"].get<std::string>()] = s["requests"].get<double>();
  }
  for (const auto& v : victims) EXPECT_GE(requests[v], 1.0) << v << " served before it died";
  EXPECT_GE(svc["provenance"]["resent_requests"].get<double>(), 1.0);
  // Every victim is dead (SIGKILL), every other process stops cleanly on SIGTERM.
  for (std::size_t i = 0; i < children.size(); ++i) {
    if (i % 2 == 0 && i < 6) {
      auto code = children[i].WaitFor(1s);
      ASSERT_TRUE(code.has_value()) << "victim " << i << " still running; requests per replica: "
                                    << svc["provenance"]["services"].dump();
      EXPECT_EQ(*code, 128 + SIGKILL);
      continue;
    }
    children[i].Signal(SIGTERM);
    auto code = children[i].WaitFor(5s);
    ASSERT_TRUE(code.has_value()) << "child " << i << " did not stop";
    EXPECT_EQ(*code, 0);
  }
}

// Issue 18 item 2: a replica set started with --threads 1 and one started with --threads 2 give
// the same mission to the last bit (the parallel schedule, whose emissions requests carry a batch
// of points that the two threads share).
TEST(RunService, OneAndTwoComputeThreadsGiveTheSameMissionBitForBit) {
  auto dir = MakeTempDir();
  const std::string domain = std::to_string(TestDomain());
  std::map<std::string, json> results;
  for (const std::string threads : {"1", "2"}) {
    auto ns = UniqueNamespace("threads" + threads);
    std::vector<ChildProcess> children;
    for (const std::string role : {"trim", "engine", "emissions"}) {
      SpawnOptions so;
      so.stderr_path = dir + "/" + role + "-" + threads + ".log";
      children.push_back(ChildProcess::Spawn({BinPath("hector-" + role), "--domain-id", domain,
                                              "--namespace", ns, "--threads", threads},
                                             so));
    }
    SpawnOptions so;
    so.stderr_path = dir + "/orchestrator-" + threads + ".log";
    children.push_back(ChildProcess::Spawn({BinPath("hector-orchestrator"), "--domain-id", domain,
                                            "--namespace", ns, "--threads", threads,
                                            "--state-dir", dir + "/state-" + threads},
                                           so));
    const std::string out = dir + "/threads-" + threads + ".json";
    auto r = RunCommand({BinPath("hector"), "run", Mission(), "--services", "existing",
                         "--schedule", "parallel", "--quiet", "--domain-id", domain,
                         "--namespace", ns, "--json", out},
                        240s);
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    results[threads] = ReadJson(out);
    for (auto& c : children) {
      c.Signal(SIGTERM);
      auto code = c.WaitFor(5s);
      ASSERT_TRUE(code.has_value());
      EXPECT_EQ(*code, 0);
    }
    std::ifstream log(dir + "/emissions-" + threads + ".log");
    std::stringstream text;
    text << log.rdbuf();
    EXPECT_NE(text.str().find(threads + " compute thread(s)"), std::string::npos) << text.str();
  }
  auto& one = results["1"];
  auto& two = results["2"];
  ASSERT_EQ(one["converged"], true);
  // Provenance names the instances and wall times: everything else is the physics.
  one.erase("provenance");
  two.erase("provenance");
  for (auto* r : {&one, &two}) {
    for (const char* key : {"wall_time_s", "run_id"}) r->erase(key);
  }
  EXPECT_EQ(one.dump(), two.dump());
}

}  // namespace
}  // namespace hector::test
