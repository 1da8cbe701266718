// The durable job server through real processes (issue 15; architecture §4 isolation: the test's
// domain, a namespace per test, children in their own process groups, stores in temp dirs):
//  - two orchestrators on one bus: submit, status, watch, results and cancel reach the one that
//    accepted each job; `status` lists the jobs of both;
//  - a full queue answers busy and `submit` falls over to the other orchestrator;
//  - SIGKILL of the orchestrator mid-job, a restart on the same store: the job completes and its
//    result equals `hector run --in-process` bit for bit;
//  - cancel of a running mission ends `cancelled` through the real mission loop, no result served;
//  - a 12-mission sweep with two replicas per service equals the 12 missions run one by one.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "files.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

/// Services and orchestrators of one test in a namespace of its own.
struct Bus {
  std::string ns = UniqueNamespace("jobs");
  std::string dir = MakeTempDir();
  std::string domain = std::to_string(TestDomain());
  std::vector<ChildProcess> services;
  std::map<std::string, ChildProcess> orchestrators;

  explicit Bus(int replicas) {
    for (const char* role : {"trim", "engine", "emissions"}) {
      for (int i = 0; i < replicas; ++i) {
        SpawnOptions o;
        o.stderr_path = dir + "/" + role + std::to_string(i) + ".log";
        services.push_back(ChildProcess::Spawn(
            {BinPath(std::string("hector-") + role), "--domain-id", domain, "--namespace", ns}, o));
      }
    }
  }
  /// Starts (or restarts) orchestrator `name` on the store <dir>/<name>.
  void StartOrchestrator(const std::string& name, std::vector<std::string> extra = {}) {
    SpawnOptions o;
    o.stderr_path = dir + "/" + name + "-" + std::to_string(orchestrators.count(name)) + ".log";
    std::vector<std::string> argv = {BinPath("hector-orchestrator"), "--domain-id", domain, "--namespace", ns,
                                     "--instance-name", name, "--state-dir", dir + "/" + name};
    argv.insert(argv.end(), extra.begin(), extra.end());
    orchestrators.erase(name);
    orchestrators.emplace(name, ChildProcess::Spawn(argv, o));
  }
  std::vector<std::string> Cli(std::vector<std::string> args) const {
    std::vector<std::string> v = {BinPath("hector")};
    v.insert(v.end(), args.begin(), args.end());
    v.insert(v.end(), {"--domain-id", domain, "--namespace", ns});
    return v;
  }
  CommandResult Run(std::vector<std::string> args, std::chrono::seconds limit = 120s) const {
    return RunCommand(Cli(std::move(args)), limit);
  }
  /// `hector submit FILE --json`: the job id ("" on failure, with the reason in the test log).
  std::string Submit(const std::string& file, std::vector<std::string> extra = {}, CommandResult* out = nullptr) const {
    std::vector<std::string> a = {"submit", file, "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    auto r = Run(a);
    if (out != nullptr) *out = r;
    EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
    auto j = json::parse(r.out, nullptr, false);
    if (j.is_discarded() || !j.contains("job")) return "";
    EXPECT_EQ(j["state"], "queued") << r.out;
    return j["job"].get<std::string>();
  }
  json Status(const std::string& job) const {
    auto r = Run({"status", job, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out, nullptr, false);
  }
  /// Waits until the job runs and has done at least `points` points.
  bool WaitRunning(const std::string& job, std::uint64_t points, std::chrono::seconds limit = 60s) const {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      auto s = Status(job);
      if (!s.is_discarded() && s["state"] == "running" && s["points_done"].get<std::uint64_t>() >= points) return true;
      std::this_thread::sleep_for(100ms);
    }
    return false;
  }
  /// `hector node list` shows a ready node of every role of `roles`.
  bool RolesReady(const std::set<std::string>& roles, std::chrono::seconds limit = 30s) const {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      auto j = json::parse(Run({"node", "list", "--json", "--timeout", "1"}, 20s).out, nullptr, false);
      std::set<std::string> ready;
      if (!j.is_discarded() && j.contains("nodes")) {
        for (const auto& n : j["nodes"]) {
          if (n["state"] == "ready" && n["stale"] == false) ready.insert(n["role"].get<std::string>());
        }
      }
      if (std::includes(ready.begin(), ready.end(), roles.begin(), roles.end())) return true;
    }
    return false;
  }
  /// `hector node list` shows every orchestrator of `names` ready.
  bool OrchestratorsReady(const std::set<std::string>& names, std::chrono::seconds limit = 30s) const {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      auto r = Run({"node", "list", "--json", "--timeout", "1"}, 20s);
      auto j = json::parse(r.out, nullptr, false);
      std::set<std::string> ready;
      if (!j.is_discarded() && j.contains("nodes")) {
        for (const auto& n : j["nodes"]) {
          if (n["state"] == "ready" && n["stale"] == false) ready.insert(n["instance_id"].get<std::string>());
        }
      }
      bool all = true;
      for (const auto& n : names) all = all && ready.count(n) != 0;
      if (all) return true;
    }
    return false;
  }
};

std::string ShortMission() { return SourcePath("tests/run/data/short.textproto"); }

/// A sweep that keeps one orchestrator busy for tens of seconds (63 PATM missions; the 12 of
/// patm-sweep.textproto take ~6 s through one replica, too short to still run when a test's later
/// steps count on it): written to `dir`, its path.
std::string LongSweep(const std::string& dir) {
  const std::string path = dir + "/long-sweep.textproto";
  std::ofstream(path) << "# proto-message: hector.doc.SweepStudy\n"
                         "header { kind: \"sweep-study\" name: \"long-sweep\" version: 1 "
                         "provenance { source: \"assumed\" notes: \"job_service_test\" } }\n"
                         "mission: \"" << SourcePath("data/missions/patm.textproto") << "\"\n"
                         "axes { name: \"payload_kg\" grid { min: 0 step: 10 max: 80 } }\n"
                         "axes { name: \"isa_dev_K\" grid { min: -10 step: 5 max: 20 } }\n"
                         "concurrency: 8\n";
  return path;
}

/// The mission totals `hector run` and `hector results` write, compared bit for bit.
void ExpectSameTotals(const json& a, const json& b, const std::string& what) {
  for (const char* key : {"fuel_burn_kg", "co2_kg", "h2o_kg", "takeoff_fuel_kg", "p_mean_hp",
                          "wf_mean_kg_per_s", "time_s", "range_km"}) {
    ASSERT_TRUE(a.contains(key) && b.contains(key)) << what << " " << key;
    EXPECT_EQ(a[key].get<double>(), b[key].get<double>()) << what << " " << key;
  }
  EXPECT_EQ(a["nox_kg"], b["nox_kg"]) << what;
}

json InProcess(const std::string& mission, const std::string& dir, const std::string& tag) {
  const std::string out = dir + "/inproc-" + tag + ".json";
  auto r = RunCommand({BinPath("hector"), "run", mission, "--in-process", "--quiet", "--json", out}, 240s);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return ReadJson(out);
}

TEST(JobService, TwoOrchestratorsEachServeTheJobsTheyAccepted) {
  Bus bus(1);
  bus.StartOrchestrator("orch-a");
  bus.StartOrchestrator("orch-b");
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a", "orch-b"}));
  // Submits spread over the orchestrators (each first tries the one --orchestrator names).
  const std::string a = bus.Submit(ShortMission(), {"--orchestrator", "orch-a"});
  const std::string b = bus.Submit(ShortMission(), {"--orchestrator", "orch-b"});
  ASSERT_EQ(a.rfind("orch-a/", 0), 0u) << "'" << a << "'";
  ASSERT_EQ(b.rfind("orch-b/", 0), 0u) << "'" << b << "'";
  for (const auto& job : {a, b}) {
    auto w = bus.Run({"watch", job}, 120s);
    EXPECT_EQ(w.exit_code, 0) << w.err << w.out;
    EXPECT_NE(w.out.find(job + " succeeded"), std::string::npos) << w.out;
    auto s = bus.Status(job);
    EXPECT_EQ(s["state"], "succeeded");
    EXPECT_EQ(s["orchestrator"], job.substr(0, 6));
    EXPECT_EQ(s["kind"], "mission");
    EXPECT_TRUE(s["finished_at"].is_string()) << s.dump();
    auto c = bus.Run({"cancel", job, "--json"});  // reaches the owner: a finished job stays finished
    EXPECT_EQ(c.exit_code, 0) << c.err;
    EXPECT_EQ(json::parse(c.out, nullptr, false)["state"], "succeeded") << c.out;
  }
  const auto in = InProcess(ShortMission(), bus.dir, "short");
  for (const auto& job : {a, b}) {
    const std::string out = bus.dir + "/" + job.substr(0, 6) + ".json";
    auto r = bus.Run({"results", job, "--json", out, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameTotals(in, ReadJson(out), job);
  }
  auto all = bus.Run({"status", "--json"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  auto j = json::parse(all.out, nullptr, false);
  std::set<std::string> listed;
  for (const auto& x : j["jobs"]) {
    listed.insert(x["job"].get<std::string>());
    for (const char* key : {"job", "orchestrator", "kind", "name", "state", "points_done", "points_total",
                            "submitted_at", "finished_at", "message"}) {
      EXPECT_TRUE(x.contains(key)) << key << " " << x.dump();
    }
  }
  EXPECT_EQ(listed, (std::set<std::string>{a, b}));
  // An unknown job of a live orchestrator is named in the error.
  auto unknown = bus.Run({"status", "orch-a/999"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("no job 'orch-a/999' on orchestrator orch-a"), std::string::npos) << unknown.err;
}

// A job whose first wait for replicas ends without one role (the trim service is not started yet)
// creates its endpoints again and waits once more: a trim service started meanwhile serves it.
TEST(JobService, AJobWithoutAReplicaWaitsASecondTimeOnNewEndpoints) {
  Bus bus(0);
  for (const char* role : {"engine", "emissions"}) {
    SpawnOptions o;
    o.stderr_path = bus.dir + "/" + role + ".log";
    bus.services.push_back(ChildProcess::Spawn(
        {BinPath(std::string("hector-") + role), "--domain-id", bus.domain, "--namespace", bus.ns}, o));
  }
  bus.StartOrchestrator("orch-a", {"--replica-wait", "4"});
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a"}));
  const std::string job = bus.Submit(ShortMission());
  ASSERT_FALSE(job.empty());
  const std::string log = bus.dir + "/orch-a-0.log";
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (ReadText(log).find("creating the job's endpoints again") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_NE(ReadText(log).find("no ready replica of: trim"), std::string::npos) << ReadText(log);
  SpawnOptions o;
  o.stderr_path = bus.dir + "/trim.log";
  bus.services.push_back(ChildProcess::Spawn(
      {BinPath("hector-trim"), "--domain-id", bus.domain, "--namespace", bus.ns}, o));
  auto w = bus.Run({"watch", job}, 120s);
  EXPECT_EQ(w.exit_code, 0) << w.out << w.err << ReadText(log);
  EXPECT_EQ(bus.Status(job)["state"], "succeeded") << ReadText(log);
}

TEST(JobService, AFullQueueAnswersBusyAndSubmitFallsOverToTheOtherOrchestrator) {
  Bus bus(1);
  bus.StartOrchestrator("orch-a", {"--max-queued", "1"});
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a"}));
  const std::string sweep = bus.Submit(LongSweep(bus.dir));  // runs a while
  ASSERT_TRUE(bus.WaitRunning(sweep, 0));
  const std::string queued = bus.Submit(ShortMission());  // orch-a's queue is now full
  ASSERT_EQ(queued.rfind("orch-a/", 0), 0u) << queued;
  CommandResult alone;
  auto r = bus.Run({"submit", ShortMission(), "--json"});
  EXPECT_EQ(r.exit_code, 1) << "the only orchestrator is full: " << r.out;
  EXPECT_NE(r.err.find("queue is full"), std::string::npos) << r.err;

  bus.StartOrchestrator("orch-b");
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a", "orch-b"}));
  CommandResult over;
  const std::string moved = bus.Submit(ShortMission(), {"--orchestrator", "orch-a"}, &over);
  EXPECT_EQ(moved.rfind("orch-b/", 0), 0u) << moved << over.err;
  EXPECT_NE(over.err.find("refused by orch-a"), std::string::npos) << over.err;
  EXPECT_EQ(bus.Run({"watch", moved}, 120s).exit_code, 0);
  EXPECT_EQ(bus.Run({"cancel", sweep}).exit_code, 0);
  EXPECT_EQ(bus.Run({"watch", queued}, 300s).exit_code, 0);
}

TEST(JobService, AKilledOrchestratorRestartedOnItsStoreFinishesTheJobBitForBit) {
  Bus bus(1);
  bus.StartOrchestrator("orch-a");
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a"}));
  const std::string mission = SourcePath("data/missions/lem.textproto");
  const std::string job = bus.Submit(mission);
  ASSERT_FALSE(job.empty());
  ASSERT_TRUE(bus.WaitRunning(job, 50)) << bus.Status(job).dump();
  bus.orchestrators.at("orch-a").Signal(SIGKILL);
  bus.orchestrators.at("orch-a").WaitFor(10s);
  bus.StartOrchestrator("orch-a");  // the same store: the same identity, the job runs again
  auto w = bus.Run({"watch", job, "--timeout", "300"}, 320s);
  EXPECT_EQ(w.exit_code, 0) << w.err << w.out;
  auto s = bus.Status(job);
  EXPECT_EQ(s["state"], "succeeded") << s.dump();
  const std::string out = bus.dir + "/after-restart.json";
  ASSERT_EQ(bus.Run({"results", job, "--json", out, "--quiet"}).exit_code, 0);
  auto svc = ReadJson(out);
  auto in = InProcess(mission, bus.dir, "lem");
  ExpectSameTotals(in, svc, "LEM after a SIGKILL and a restart");
  EXPECT_EQ(in["iterations"], svc["iterations"]);
  EXPECT_EQ(in["segments"].size(), svc["segments"].size());
  EXPECT_NE(ReadText(bus.dir + "/orch-a-1.log").find("recovered, queued again"), std::string::npos);
}

TEST(JobService, SigtermPutsTheRunningSweepBackAndTheRestartCompletesIt) {
  Bus bus(1);
  bus.StartOrchestrator("orch-a", {"--grace-period", "1"});
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a"}));
  const std::string job = bus.Submit(SourcePath("data/studies/patm-sweep.textproto"));
  ASSERT_TRUE(bus.WaitRunning(job, 0));
  std::this_thread::sleep_for(1s);
  auto& orch = bus.orchestrators.at("orch-a");
  orch.Signal(SIGTERM);
  const auto code = orch.WaitFor(30s);
  ASSERT_TRUE(code.has_value()) << "the orchestrator exits within its grace period and a point boundary";
  EXPECT_EQ(*code, 0);
  const std::string log = ReadText(bus.dir + "/orch-a-0.log");
  EXPECT_TRUE(log.find("interrupting it (queued again)") != std::string::npos ||
              log.find(": succeeded") != std::string::npos)
      << log;
  bus.StartOrchestrator("orch-a", {"--grace-period", "1"});
  auto w = bus.Run({"watch", job, "--timeout", "600"}, 620s);
  EXPECT_EQ(w.exit_code, 0) << w.err << w.out;
  const std::string out = bus.dir + "/sweep.json";
  const auto results = bus.Run({"results", job, "--json", out, "--quiet"});
  ASSERT_EQ(results.exit_code, 0) << results.err << results.out << ReadText(bus.dir + "/orch-a-1.log");
  auto sweep = ReadJson(out);
  ASSERT_EQ(sweep["points"].size(), 12u);
  for (const auto& p : sweep["points"]) EXPECT_EQ(p["status"], "converged") << p.dump();
}

TEST(JobService, CtrlCOnHectorRunCancelsItsJob) {
  Bus bus(1);
  bus.StartOrchestrator("orch-a");
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a"}));
  SpawnOptions o;
  o.stdout_path = bus.dir + "/run.out";
  o.stderr_path = bus.dir + "/run.err";
  // --services existing needs every role ready at once (it waits 2 s).
  ASSERT_TRUE(bus.RolesReady({"trim", "engine", "emissions", "orchestrator"}));
  auto run = ChildProcess::Spawn(bus.Cli({"run", SourcePath("data/missions/lem.textproto"), "--services", "existing"}), o);
  std::string job;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (job.empty() && std::chrono::steady_clock::now() < deadline) {
    auto list = json::parse(bus.Run({"status", "--json"}).out, nullptr, false);
    if (!list.is_discarded()) {
      for (const auto& j : list["jobs"]) {
        if (j["state"] == "running" && j["points_done"].get<int>() > 10) job = j["job"].get<std::string>();
      }
    }
  }
  ASSERT_FALSE(job.empty()) << ReadText(bus.dir + "/run.err");
  run.Signal(SIGINT);
  const auto code = run.WaitFor(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 130) << ReadText(bus.dir + "/run.err");
  EXPECT_NE(ReadText(bus.dir + "/run.err").find("interrupted: job " + job + " cancelled"), std::string::npos)
      << ReadText(bus.dir + "/run.err");
  auto w = bus.Run({"watch", job}, 60s);
  EXPECT_EQ(w.exit_code, 4) << w.out;
  EXPECT_EQ(bus.Status(job)["state"], "cancelled");
}

TEST(JobService, CancelOfARunningMissionEndsCancelledWithoutAResult) {
  Bus bus(1);
  bus.StartOrchestrator("orch-a");
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a"}));
  const std::string job = bus.Submit(SourcePath("data/missions/lem.textproto"));
  ASSERT_TRUE(bus.WaitRunning(job, 20));
  auto c = bus.Run({"cancel", job});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  auto w = bus.Run({"watch", job}, 60s);
  EXPECT_EQ(w.exit_code, 4) << "watch exits 4 for a cancelled job: " << w.out << w.err;
  auto s = bus.Status(job);
  EXPECT_EQ(s["state"], "cancelled");
  EXPECT_NE(s["message"].get<std::string>().find("partial result is discarded"), std::string::npos) << s.dump();
  auto r = bus.Run({"results", job, "--json", bus.dir + "/none.json"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_FALSE(std::ifstream(bus.dir + "/none.json").good()) << "no partial result is written";
}

TEST(JobService, ATwelveMissionSweepWithTwoReplicasEqualsTheMissionsRunOneByOne) {
  Bus bus(2);
  bus.StartOrchestrator("orch-a");
  ASSERT_TRUE(bus.OrchestratorsReady({"orch-a"}));
  const std::string job = bus.Submit(SourcePath("data/studies/patm-sweep.textproto"));
  auto w = bus.Run({"watch", job, "--json", "--timeout", "600"}, 620s);
  ASSERT_EQ(w.exit_code, 0) << w.err;
  std::set<std::uint64_t> point_events;
  std::istringstream lines(w.out);
  for (std::string line; std::getline(lines, line);) {
    auto e = json::parse(line, nullptr, false);
    if (!e.is_discarded() && e["event"] == "point") point_events.insert(e["point"]["index"].get<std::uint64_t>());
  }
  EXPECT_EQ(point_events.size(), 12u) << "one point event per mission";
  const std::string out = bus.dir + "/sweep.json";
  ASSERT_EQ(bus.Run({"results", job, "--json", out, "--quiet"}).exit_code, 0);
  auto sweep = ReadJson(out);
  ASSERT_EQ(sweep["points"].size(), 12u);

  // Each point's mission written out and run alone, in process.
  const std::string base = ReadText(SourcePath("data/missions/patm.textproto"));
  for (const auto& p : sweep["points"]) {
    const auto index = p["index"].get<int>();
    char payload[64], isa[64];
    std::snprintf(payload, sizeof payload, "initial_payload_kg: %.17g", p["values"]["payload_kg"].get<double>());
    std::snprintf(isa, sizeof isa, "isa_deviation_K: %.17g", p["values"]["isa_dev_K"].get<double>());
    std::string text = std::regex_replace(base, std::regex("initial_payload_kg: 0"), payload);
    text = std::regex_replace(text, std::regex("isa_deviation_K: 0"), isa);
    text = std::regex_replace(text, std::regex("\"\\.\\./aircraft/bo105\\.textproto\""),
                              "\"" + SourcePath("data/aircraft/bo105.textproto") + "\"");
    const std::string file = bus.dir + "/point-" + std::to_string(index) + ".textproto";
    std::ofstream(file) << text;
    auto alone = InProcess(file, bus.dir, std::to_string(index));
    ExpectSameTotals(alone, p, "point " + std::to_string(index));
    if (index == 5) {
      // The full result of a point, as `hector run` writes it.
      const std::string full = bus.dir + "/point-5-full.json";
      ASSERT_EQ(bus.Run({"results", job, "--point", "5", "--json", full, "--quiet"}).exit_code, 0);
      auto f = ReadJson(full);
      ExpectSameTotals(alone, f, "point 5 full result");
      EXPECT_EQ(alone["segments"].size(), f["segments"].size());
    }
  }
}

}  // namespace
}  // namespace hector::test
