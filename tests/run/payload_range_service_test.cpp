// `hector payload-range --study` through spawned services against `--in-process` (architecture
// §4 isolation: the test domain, a namespace unique to the test, children in their own process
// groups recorded for the clean-up fixture):
//  - a private set with two replicas of each service equals in-process to 1e-9 relative in every
//    value of the JSON but the wall times and the provenance, both trim replicas served, the
//    progress line shows points done / total, and the mission documents written from the result
//    are the same bytes as in-process;
//  - two trim replicas, one SIGKILLed mid-study (--test-crash-after): nothing changes;
//  - every process is stopped afterwards.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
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
namespace fs = std::filesystem;

std::string Study() { return SourcePath("tests/run/data/small_payload_range.textproto"); }

json RunInProcess(const std::string& dir) {
  auto r = RunCommand({BinPath("hector"), "payload-range", "--study", Study(), "--in-process",
                       "--quiet", "--json", dir + "/in.json", "--missions", dir + "/in-missions"},
                      240s);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return ReadJson(dir + "/in.json");
}

/// Every key and value of `a` and `b` the same, numbers to 1e-9 relative; wall times (measured,
/// not computed) and mission_file (the path differs) skipped.
void ExpectSameValues(const json& a, const json& b, const std::string& where) {
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_object()) {
    std::set<std::string> ka, kb;
    for (const auto& [k, v] : a.items()) ka.insert(k);
    for (const auto& [k, v] : b.items()) kb.insert(k);
    ASSERT_EQ(ka, kb) << where;
    for (const auto& k : ka) {
      if (k == "wall_time_s" || k == "mission_file") continue;
      ExpectSameValues(a[k], b[k], where + "." + k);
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i)
      ExpectSameValues(a[i], b[i], where + "[" + std::to_string(i) + "]");
  } else if (a.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_NEAR(x, y, 1e-9 * std::max(1.0, std::abs(x))) << where;
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

void ExpectSameStudy(const json& in, const json& svc) {
  // 0, 150, 300 kg and the corners (the zero payload coincides with 0 kg): 5 points.
  ASSERT_EQ(in["points"].size(), 5u) << in.dump().substr(0, 2000);
  EXPECT_TRUE(in["converged"].get<bool>()) << in["message"];
  EXPECT_GT(in["max_range_km"].get<double>(), 100.0);
  for (const auto& p : in["points"]) EXPECT_TRUE(p.contains("mission_file"));
  json a = in, b = svc;
  a.erase("provenance");
  b.erase("provenance");
  ExpectSameValues(a, b, "");
  EXPECT_EQ(in["provenance"]["missions"], svc["provenance"]["missions"]);
  EXPECT_EQ(in["provenance"]["trim_points"], svc["provenance"]["trim_points"]);
}

/// The mission documents of two runs: the same files, the same bytes.
void ExpectSameMissions(const std::string& a, const std::string& b) {
  std::set<std::string> fa, fb;
  for (const auto& e : fs::directory_iterator(a)) fa.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(b)) fb.insert(e.path().filename().string());
  ASSERT_EQ(fa, fb);
  EXPECT_EQ(fa.size(), 5u);
  for (const auto& f : fa) EXPECT_EQ(ReadText(a + "/" + f), ReadText(b + "/" + f)) << f;
}

TEST(PayloadRangeService, PrivateServicesWithTwoReplicasEqualInProcess) {
  auto dir = MakeTempDir();
  auto in = RunInProcess(dir);
  auto r = RunCommand({BinPath("hector"), "payload-range", "--study", Study(), "--services",
                       "private", "--replicas", "2", "--domain-id", std::to_string(TestDomain()),
                       "--json", dir + "/svc.json", "--missions", dir + "/svc-missions"},
                      240s);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  auto svc = ReadJson(dir + "/svc.json");
  ExpectSameStudy(in, svc);
  ExpectSameMissions(dir + "/in-missions", dir + "/svc-missions");
  EXPECT_EQ(svc["provenance"]["services"], "dds");
  EXPECT_EQ(in["provenance"]["services"], "in-process");
  std::set<std::string> trims;
  for (const auto& s : svc["provenance"]["service_records"]) {
    EXPECT_NE(s["instance_id"].get<std::string>(), "in-process");
    if (s["service"] == "trim" && s["requests"].get<double>() > 0) trims.insert(s["instance_id"]);
  }
  EXPECT_EQ(trims.size(), 2u) << "both trim replicas served: " << svc["provenance"].dump();
  EXPECT_NE(r.err.find("payload-range-study small-payload-range tasks "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("tasks 5/5 "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" ETA "), std::string::npos) << r.err;
  // The same table on stdout.
  auto rin = RunCommand(
      {BinPath("hector"), "payload-range", "--study", Study(), "--in-process", "--quiet"}, 240s);
  ASSERT_EQ(rin.exit_code, 0) << rin.err;
  EXPECT_EQ(rin.out.substr(0, rin.out.rfind("max payload")),
            r.out.substr(0, r.out.rfind("max payload")));
}

TEST(PayloadRangeService, ATrimReplicaKilledMidStudyChangesNothing) {
  auto dir = MakeTempDir();
  auto in = RunInProcess(dir);
  auto ns = UniqueNamespace("prstudy");
  const std::string domain = std::to_string(TestDomain());
  std::vector<ChildProcess> children;
  const std::string victim = "trim-0-" + ns;
  for (const std::string role : {"trim", "engine"}) {
    for (int i = 0; i < 2; ++i) {
      SpawnOptions so;
      so.stderr_path = dir + "/" + role + std::to_string(i) + ".log";
      std::vector<std::string> argv = {BinPath("hector-" + role),
                                       "--domain-id",
                                       domain,
                                       "--namespace",
                                       ns,
                                       "--instance-name",
                                       role + "-" + std::to_string(i) + "-" + ns};
      if (role == "trim" && i == 0) {
        // SIGKILL after 200 requests: inside the maximum-payload search or the first points.
        argv.push_back("--test-crash-after");
        argv.push_back("200");
      }
      children.push_back(ChildProcess::Spawn(argv, so));
    }
  }
  SpawnOptions so;
  so.stderr_path = dir + "/orchestrator.log";
  children.push_back(ChildProcess::Spawn(
      {BinPath("hector-orchestrator"), "--domain-id", domain, "--namespace", ns,
       "--state-dir", dir + "/state"}, so));
  auto r = RunCommand({BinPath("hector"), "payload-range", "--study", Study(), "--services",
                       "existing", "--quiet", "--domain-id", domain, "--namespace", ns, "--json",
                       dir + "/svc.json", "--missions", dir + "/svc-missions"},
                      240s);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  auto svc = ReadJson(dir + "/svc.json");
  ExpectSameStudy(in, svc);
  ExpectSameMissions(dir + "/in-missions", dir + "/svc-missions");
  double victim_requests = 0;
  for (const auto& s : svc["provenance"]["service_records"]) {
    if (s["instance_id"] == victim) victim_requests = s["requests"].get<double>();
  }
  EXPECT_GE(victim_requests, 1.0) << "the victim served before it died";
  EXPECT_GE(svc["provenance"]["resent_requests"].get<double>(), 1.0);
  auto code = children[0].WaitFor(1s);
  ASSERT_TRUE(code.has_value()) << "the victim is still running";
  EXPECT_EQ(*code, 128 + SIGKILL);
  for (std::size_t i = 1; i < children.size(); ++i) {
    children[i].Signal(SIGTERM);
    auto c = children[i].WaitFor(5s);
    ASSERT_TRUE(c.has_value()) << "child " << i << " did not stop";
    EXPECT_EQ(*c, 0);
  }
}

}  // namespace
}  // namespace hector::test
