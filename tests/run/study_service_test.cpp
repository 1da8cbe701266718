// `hector performance --study` through spawned services against `--in-process` (architecture §4
// isolation: the test domain, a namespace unique to the test, children in their own process
// groups recorded for the clean-up fixture):
//  - a private set with two replicas of each service equals in-process to 1e-9 relative in every
//    number of the curves and ceilings, both trim replicas served, and the progress line shows
//    tasks done / total;
//  - two replicas of each service, one trim or one engine replica SIGKILLed mid-study
//    (--test-crash-after): nothing changes, the victim
//    served before it died and the client resent;
//  - every process is stopped afterwards.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "files.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

std::string Study() { return SourcePath("tests/run/data/small_study.textproto"); }

json RunInProcess(const std::string& dir) {
  auto r = RunCommand({BinPath("hector"), "performance", "--study", Study(), "--in-process", "--quiet",
                       "--json", dir + "/in.json"},
                      120s);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return ReadJson(dir + "/in.json");
}

/// Every key and value of `a` and `b` the same, numbers to 1e-9 relative.
void ExpectSameValues(const json& a, const json& b, const std::string& where) {
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_object()) {
    std::set<std::string> ka, kb;
    for (const auto& [k, v] : a.items()) ka.insert(k);
    for (const auto& [k, v] : b.items()) kb.insert(k);
    ASSERT_EQ(ka, kb) << where;
    for (const auto& k : ka) ExpectSameValues(a[k], b[k], where + "." + k);
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i) ExpectSameValues(a[i], b[i], where + "[" + std::to_string(i) + "]");
  } else if (a.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_NEAR(x, y, 1e-9 * std::max(1.0, std::abs(x))) << where;
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

void ExpectSameStudy(const json& in, const json& svc) {
  ASSERT_EQ(in["curves"].size(), 2u);
  ASSERT_EQ(in["ceilings"].size(), 2u);
  for (const char* k : {"vbe_kt", "vbr_kt", "max_speed_kt", "max_rate_of_climb_m_per_s"}) {
    EXPECT_TRUE(in["curves"][0].contains(k)) << k << ": " << in["curves"][0].dump().substr(0, 800);
  }
  EXPECT_TRUE(in["ceilings"][0].contains("hover_ceiling_oge_m")) << in["ceilings"][0].dump();
  ExpectSameValues(in["curves"], svc["curves"], "curves");
  ExpectSameValues(in["ceilings"], svc["ceilings"], "ceilings");
}

TEST(StudyService, PrivateServicesWithTwoReplicasEqualInProcess) {
  auto dir = MakeTempDir();
  auto in = RunInProcess(dir);
  auto r = RunCommand({BinPath("hector"), "performance", "--study", Study(), "--services", "private",
                       "--replicas", "2", "--domain-id", std::to_string(TestDomain()), "--json",
                       dir + "/svc.json"},
                      120s);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  auto svc = ReadJson(dir + "/svc.json");
  ExpectSameStudy(in, svc);
  EXPECT_EQ(svc["provenance"]["services"], "dds");
  std::set<std::string> trims;
  for (const auto& s : svc["provenance"]["service_records"]) {
    EXPECT_NE(s["instance_id"].get<std::string>(), "in-process");
    if (s["service"] == "trim" && s["requests"].get<double>() > 0) trims.insert(s["instance_id"]);
  }
  EXPECT_EQ(trims.size(), 2u) << "both trim replicas served: " << svc["provenance"].dump();
  EXPECT_NE(r.err.find(" tasks "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/4 points "), std::string::npos) << r.err;
}

/// Two replicas of each service, the first of `victim_role` SIGKILLed after 20 requests.
void KillOneReplicaMidStudy(const std::string& victim_role) {
  auto dir = MakeTempDir();
  auto in = RunInProcess(dir);
  auto ns = UniqueNamespace("study");
  const std::string domain = std::to_string(TestDomain());
  std::vector<ChildProcess> children;
  const std::string victim = victim_role + "-0-" + ns;
  std::size_t victim_child = 0;
  for (const std::string role : {"trim", "engine"}) {
    for (int i = 0; i < 2; ++i) {
      SpawnOptions so;
      so.stderr_path = dir + "/" + role + std::to_string(i) + ".log";
      std::vector<std::string> argv = {BinPath("hector-" + role), "--domain-id", domain, "--namespace",
                                       ns, "--instance-name", role + "-" + std::to_string(i) + "-" + ns};
      if (role == victim_role && i == 0) {
        // The study's requests carry one point each: SIGKILL after 20, well inside the study.
        argv.push_back("--test-crash-after");
        argv.push_back("20");
        victim_child = children.size();
      }
      children.push_back(ChildProcess::Spawn(argv, so));
    }
  }
  SpawnOptions so;
  so.stderr_path = dir + "/orchestrator.log";
  children.push_back(ChildProcess::Spawn(
      {BinPath("hector-orchestrator"), "--domain-id", domain, "--namespace", ns,
       "--state-dir", dir + "/state"}, so));
  auto r = RunCommand({BinPath("hector"), "performance", "--study", Study(), "--services", "existing",
                       "--quiet", "--domain-id", domain, "--namespace", ns, "--json", dir + "/svc.json"},
                      120s);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  auto svc = ReadJson(dir + "/svc.json");
  ExpectSameStudy(in, svc);
  double victim_requests = 0;
  for (const auto& s : svc["provenance"]["service_records"]) {
    if (s["instance_id"] == victim) victim_requests = s["requests"].get<double>();
  }
  EXPECT_GE(victim_requests, 1.0) << "the victim served before it died";
  EXPECT_GE(svc["provenance"]["resent_requests"].get<double>(), 1.0);
  auto code = children[victim_child].WaitFor(1s);
  ASSERT_TRUE(code.has_value()) << "the victim is still running";
  EXPECT_EQ(*code, 128 + SIGKILL);
  for (std::size_t i = 0; i < children.size(); ++i) {
    if (i == victim_child) continue;
    children[i].Signal(SIGTERM);
    auto c = children[i].WaitFor(5s);
    ASSERT_TRUE(c.has_value()) << "child " << i << " did not stop";
    EXPECT_EQ(*c, 0);
  }
}

TEST(StudyService, ATrimReplicaKilledMidStudyChangesNothing) { KillOneReplicaMidStudy("trim"); }

// The engine replica serves both the operating points and the ratings (power available).
TEST(StudyService, AnEngineReplicaKilledMidStudyChangesNothing) { KillOneReplicaMidStudy("engine"); }

}  // namespace
}  // namespace hector::test
