// hector-soak (issue 17 item 5, `make soak`): jobs through the durable job server while replicas
// and the orchestrator are SIGKILLed and restarted.
//
// On loopback, in DDS domain 95 and a namespace of its own (soak-<pid>-<random>), it spawns
// `--replicas` (2) replicas of each service and one orchestrator whose job store lives in a temp
// directory; it submits `--jobs` (200) jobs — missions (PATM, LEM, short; both schedules), sweeps
// (a 4-point PATM sweep written to the temp directory, both schedules) and charts (performance and
// payload-range studies) — keeping `--in-flight` (4) of them submitted at once, while the main
// thread SIGKILLs, at seeded random intervals, a service replica or (a share of the time) the
// orchestrator, and restarts it after a short delay (the orchestrator on the same --state-dir).
// Every job must end succeeded with a result equal, bit for bit once the provenance (job id,
// instances, wall times, request counters) is cleared, to the in-process result of the same
// bundle (what `hector run|sweep|performance|payload-range --in-process` computes). At the end
// every process gets SIGTERM and must exit 0; then no process of the namespace, no new /dev/shm
// entry and no temp directory may be left. Prints jobs, kills, restarts, retries, p50/p99 job time.
//
// Exit 0 when every check passed, 1 when one failed (each named on stderr), 2 on a usage error,
// 3 when the wall bound (--seconds) cut the run short, 130/143 on SIGINT/SIGTERM.
#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hector/client/job_client.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/logging.hpp"
#include "hector/dds/common_flags.hpp"
#include "hector/dds/replica_set.hpp"
#include "hector/mission/mission_runner.hpp"
#include "hector/results/result_json.hpp"
#include "mission_job.hpp"
#include "process.hpp"
#include "study_job.hpp"

namespace hector::soak {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// ---------------------------------------------------------------------------------------------
// Stop requests: SIGINT/SIGTERM (a sigwait thread), the wall bound (the watchdog), a fatal error.

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_wall_bound_hit{false};

// Process groups alive, for the watchdog's last resort.
std::mutex g_groups_mutex;
std::set<pid_t> g_groups;

void KillAllGroups() {
  std::lock_guard lock(g_groups_mutex);
  for (pid_t g : g_groups) kill(-g, SIGKILL);
}

// ---------------------------------------------------------------------------------------------
// Options and the documents.

struct Options {
  int jobs = 200;
  double seconds = 1500.0;
  std::uint64_t seed = 0;  // 0: a random seed, printed
  int domain = 95;
  int replicas = 2;
  int in_flight = 4;
  int concurrent_jobs = 2;
  double kill_min_s = 2.0;
  double kill_max_s = 8.0;
  double restart_min_s = 0.2;
  double restart_max_s = 2.5;
  double orchestrator_share = 0.15;
  double job_limit_s = 600.0;
  bool chaos = true;
  bool keep = false;
  bool fresh_names = false;       // a restarted replica gets a new --instance-name (<name>-r<n>)
  std::vector<std::string> only;  // document names to submit (empty: the whole mix)
};

/// One distinct document with its run options: what a job submits, and its in-process reference.
struct Document {
  std::string name;   // "patm/sequential"
  std::string group;  // mission | sweep | chart
  std::string path;
  std::string schedule = "sequential";
  int weight = 1;      // share of the jobs
  std::string bundle;  // serialized hector.doc.MissionBundle
  doc::MissionBundle bundle_msg;
  std::string reference;     // canonical result bytes (provenance cleared)
  double reference_s = 0.0;  // in-process wall time
};

/// A 4-point sweep of PATM (2 payloads x 2 ISA deviations) for the soak's temp directory.
std::string SweepText(const std::string& mission_path) {
  return "# proto-message: hector.doc.SweepStudy\n"
         "# The soak's sweep (tests/soak/soak.cpp): PATM at 2 payloads x 2 ISA deviations.\n"
         "header {\n"
         "  kind: \"sweep-study\"\n"
         "  name: \"soak-patm-sweep\"\n"
         "  version: 1\n"
         "  provenance { source: \"assumed\" notes: \"a reduced patm-sweep for the soak\" }\n"
         "}\n"
         "mission: \"" +
         mission_path +
         "\"\n"
         "axes { name: \"payload_kg\" values: [0, 80] }\n"
         "axes { name: \"isa_dev_K\" values: [-10, 20] }\n"
         "concurrency: 4\n";
}

std::vector<Document> Documents(const std::string& dir) {
  const std::string sweep = dir + "/soak-sweep.textproto";
  std::ofstream(sweep) << SweepText(test::SourcePath("data/missions/patm.textproto"));
  auto d = [](std::string name, std::string group, std::string path, std::string schedule,
              int weight) {
    Document x;
    x.name = std::move(name);
    x.group = std::move(group);
    x.path = std::move(path);
    x.schedule = std::move(schedule);
    x.weight = weight;
    return x;
  };
  const auto src = [](const char* p) { return test::SourcePath(p); };
  return {
      d("patm/sequential", "mission", src("data/missions/patm.textproto"), "sequential", 2),
      d("patm/parallel", "mission", src("data/missions/patm.textproto"), "parallel", 2),
      d("lem/sequential", "mission", src("data/missions/lem.textproto"), "sequential", 1),
      d("lem/parallel", "mission", src("data/missions/lem.textproto"), "parallel", 1),
      d("short/sequential", "mission", src("tests/run/data/short.textproto"), "sequential", 4),
      d("sweep4/sequential", "sweep", sweep, "sequential", 1),
      d("sweep4/parallel", "sweep", sweep, "parallel", 1),
      d("performance/small", "chart", src("tests/run/data/small_study.textproto"), "sequential", 3),
      d("performance/bo105", "chart", src("data/studies/bo105-performance.textproto"), "sequential",
        1),
      d("payload-range/small", "chart", src("tests/run/data/small_payload_range.textproto"),
        "sequential", 2),
      d("payload-range/flight-manual", "chart",
        src("data/studies/bo105-payload-range-flight-manual.textproto"), "sequential", 1),
  };
}

/// The weighted documents as a deck shuffled by the seed: job i runs deck[i % size].
std::vector<Document*> MakeDeck(std::vector<Document>& docs, std::uint64_t seed) {
  std::vector<Document*> deck;
  for (auto& d : docs) {
    for (int w = 0; w < d.weight; ++w) deck.push_back(&d);
  }
  std::mt19937_64 rng(seed ^ 0x5eedu);
  std::shuffle(deck.begin(), deck.end(), rng);
  return deck;
}

/// The result bytes with the provenance (job, instances, request counters, wall times) and the
/// payload-range wall times cleared, through one decode/encode (deterministic serialization): what
/// two runs of the same bundle must agree on bit for bit.
std::string Canonical(const doc::MissionBundle& bundle, const std::string& bytes) {
  if (job::IsStudyBundle(bundle)) {
    auto r = job::ParseStudyResult(bytes);
    r.provenance = {};
    if (r.payload_range) {
      r.payload_range->wall_time_s = 0.0;
      for (auto& p : r.payload_range->points) p.wall_time_s = 0.0;
    }
    return job::SerializeStudyResult(r);
  }
  auto r = job::ParseResult(bytes);
  r.provenance = {};
  return job::SerializeResult(r);
}

/// The in-process result of the bundle (the code `--in-process` runs), serialized.
std::string InProcessResult(const doc::MissionBundle& bundle) {
  if (job::IsStudyBundle(bundle)) {
    const auto study = job::LoadStudy(bundle);
    auto trim = job::MakeInProcessTrimPort(study.aircraft, study.aircraft_ref);
    auto engine = job::MakeInProcessEnginePort(study.engine, study.engine_ref);
    std::unique_ptr<ports::InProcessEmissionsPort> emissions;
    if (study.needs_emissions)
      emissions = job::MakeInProcessEmissionsPort(study.combustors, study.combustor_refs);
    return job::SerializeStudyResult(
        job::RunStudy(study, {trim.get(), engine.get(), emissions.get()}));
  }
  auto j = job::LoadJob(bundle);
  auto ports = job::MakeInProcessPorts(j);
  auto result = mission::RunMission(j.mission.name, j.profile, ports.ports(), j.options);
  job::FillModelProvenance(j, result);
  return job::SerializeResult(result);
}

/// Up to `limit` JSON paths where `a` and `b` differ (provenance skipped).
void Differences(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                 std::vector<std::string>& out, std::size_t limit) {
  if (out.size() >= limit) return;
  if (a.type() != b.type()) {
    out.push_back(path + ": " + a.dump().substr(0, 60) + " vs " + b.dump().substr(0, 60));
    return;
  }
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (it.key() == "provenance") continue;
      if (!b.contains(it.key())) {
        out.push_back(path + "/" + it.key() + ": missing in the job's result");
      } else {
        Differences(*it, b[it.key()], path + "/" + it.key(), out, limit);
      }
      if (out.size() >= limit) return;
    }
  } else if (a.is_array()) {
    if (a.size() != b.size()) {
      out.push_back(path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
                    " elements");
      return;
    }
    for (std::size_t i = 0; i < a.size() && out.size() < limit; ++i) {
      Differences(a[i], b[i], path + "/" + std::to_string(i), out, limit);
    }
  } else if (a != b) {
    out.push_back(path + ": " + a.dump() + " (in-process) vs " + b.dump() + " (job)");
  }
}

std::string DescribeMismatch(const Document& d, const std::string& job_bytes) {
  try {
    const auto a = nlohmann::json::parse(results::JobResultJson(d.bundle_msg, d.reference));
    const auto b = nlohmann::json::parse(results::JobResultJson(d.bundle_msg, job_bytes));
    std::vector<std::string> diffs;
    Differences(a, b, "", diffs, 5);
    if (diffs.empty())
      return "the result bytes differ outside the JSON document (no JSON difference)";
    std::string s;
    for (const auto& x : diffs) s += (s.empty() ? "" : "; ") + x;
    return s;
  } catch (const std::exception& e) {
    return std::string("the result bytes differ (JSON comparison failed: ") + e.what() + ")";
  }
}

// The timeline of the run (kills, restarts, job ends) in <temp dir>/events.log.
std::mutex g_events_mutex;
std::ofstream g_events;

void Event(const std::string& what) {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  std::lock_guard lock(g_events_mutex);
  if (g_events) g_events << IsoUtc(ms) << " " << what << "\n" << std::flush;
}

// ---------------------------------------------------------------------------------------------
// The processes.

struct Managed {
  std::string name;  // trim-0 ... orchestrator
  std::string role;
  std::vector<std::string> argv;
  test::ChildProcess child;
  int starts = 0;
  bool down = false;  // killed by the chaos, waiting for its restart
  std::string log;    // the current incarnation's log
};

class Fleet {
 public:
  Fleet(const Options& o, std::string ns, std::string dir)
      : ns_(std::move(ns)), dir_(std::move(dir)), fresh_names_(o.fresh_names) {
    fs::create_directories(dir_ + "/logs");
    fs::create_directories(dir_ + "/work");
    const std::string domain = std::to_string(o.domain);
    for (const char* role : {"trim", "engine", "emissions"}) {
      for (int i = 0; i < o.replicas; ++i) {
        Managed m;
        m.role = role;
        m.name = std::string(role) + "-" + std::to_string(i);
        m.argv = {test::BinPath(std::string("hector-") + role),
                  "--domain-id",
                  domain,
                  "--namespace",
                  ns_,
                  "--instance-name",
                  "soak-" + m.name,
                  "--log-level",
                  "warn"};
        procs_.push_back(std::move(m));
      }
    }
    Managed orch;
    orch.role = orch.name = "orchestrator";
    orch.argv = {test::BinPath("hector-orchestrator"),
                 "--domain-id",
                 domain,
                 "--namespace",
                 ns_,
                 "--instance-name",
                 "soak-orchestrator",
                 "--state-dir",
                 dir_ + "/state",
                 "--log-level",
                 "info",
                 "--max-queued",
                 "0",
                 "--max-concurrent-jobs",
                 std::to_string(o.concurrent_jobs)};
    procs_.push_back(std::move(orch));
    for (auto& m : procs_) Start(m);
  }

  void Start(Managed& m) {
    if (fresh_names_ && m.role != "orchestrator" && m.starts > 0) {
      const auto it = std::find(m.argv.begin(), m.argv.end(), "--instance-name");
      *(it + 1) = "soak-" + m.name + "-r" + std::to_string(m.starts);
    }
    test::SpawnOptions so;
    m.log = dir_ + "/logs/" + m.name + "-" + std::to_string(m.starts) + ".log";
    so.stderr_path = m.log;
    so.working_dir = dir_ + "/work";
    m.child = test::ChildProcess::Spawn(m.argv, so);
    ++m.starts;
    m.down = false;
    Event("start " + m.name + " pid " + std::to_string(m.child.pid()) + " (start " +
          std::to_string(m.starts) + ")");
    std::lock_guard lock(g_groups_mutex);
    g_groups.insert(m.child.pid());
  }

  /// SIGKILL of the whole group, reaped.
  void Kill(Managed& m) {
    const pid_t pid = m.child.pid();
    kill(-pid, SIGKILL);
    m.child.WaitFor(10s);
    m.down = true;
    Event("SIGKILL " + m.name + " pid " + std::to_string(pid));
    std::lock_guard lock(g_groups_mutex);
    g_groups.erase(pid);
  }

  std::vector<Managed>& procs() { return procs_; }
  Managed& orchestrator() { return procs_.back(); }
  const std::string& ns() const { return ns_; }

  /// Every log of `role` (every incarnation).
  std::vector<std::string> Logs(const std::string& name) const {
    std::vector<std::string> out;
    for (const auto& m : procs_) {
      if (m.name != name) continue;
      for (int i = 0; i < m.starts; ++i)
        out.push_back(dir_ + "/logs/" + m.name + "-" + std::to_string(i) + ".log");
    }
    return out;
  }

 private:
  std::string ns_;
  std::string dir_;
  bool fresh_names_ = false;
  std::vector<Managed> procs_;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t CountOccurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

/// The last `lines` lines of a file ("" for an empty or missing one).
std::string Tail(const std::string& path, std::size_t lines) {
  std::vector<std::string> last;
  std::istringstream in(ReadText(path));
  for (std::string line; std::getline(in, line);) {
    last.push_back(std::move(line));
    if (last.size() > lines) last.erase(last.begin());
  }
  std::string out;
  for (const auto& l : last) out += "    " + l + "\n";
  return out;
}

/// Pids of live processes whose command line names the namespace (the soak's children).
std::vector<pid_t> ProcessesOf(const std::string& ns) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const auto name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    const pid_t pid = std::stoi(name);
    if (pid == getpid()) continue;
    std::string cmdline = ReadText(e.path().string() + "/cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(ns) != std::string::npos) out.push_back(pid);
  }
  return out;
}

std::set<std::string> ShmEntries() {
  std::set<std::string> s;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec))
    s.insert(e.path().filename().string());
  return s;
}

// ---------------------------------------------------------------------------------------------
// The jobs.

struct JobRecord {
  int index = 0;
  const Document* doc = nullptr;
  std::string job;
  std::string outcome = "not run";  // succeeded | failed | mismatched | unfinished
  std::string reason;
  double seconds = 0.0;      // submit -> terminal state seen
  double run_seconds = 0.0;  // the orchestrator's started -> finished (its last run)
  int submit_retries = 0, watch_retries = 0, fetch_retries = 0;
  double resent_requests = 0.0;  // the orchestrator's service requests re-sent (final run)
};

class Jobs {
 public:
  Jobs(dds::Participant& participant, const Options& o, std::vector<Document>& docs)
      : options_(o), deck_(MakeDeck(docs, o.seed)) {
    records_.resize(static_cast<std::size_t>(o.jobs));
    for (int i = 0; i < o.in_flight; ++i)
      clients_.push_back(std::make_unique<client::JobClient>(participant));
  }
  ~Jobs() { Join(); }

  void Start() {
    for (auto& c : clients_) {
      workers_.emplace_back([this, client = c.get()] { Work(*client); });
    }
  }
  void Join() {
    for (auto& w : workers_) {
      if (w.joinable()) w.join();
    }
  }
  bool done() const { return finished_ == options_.jobs; }
  int finished() const { return finished_; }
  int started() const { return std::min(next_.load(), options_.jobs); }
  std::vector<JobRecord>& records() { return records_; }

 private:
  void Work(client::JobClient& client) {
    for (;;) {
      if (g_stop) return;
      const int i = next_++;
      if (i >= options_.jobs) return;
      auto& r = records_[static_cast<std::size_t>(i)];
      r.index = i;
      r.doc = deck_[static_cast<std::size_t>(i) % deck_.size()];
      try {
        Run(client, r);
      } catch (const std::exception& e) {
        r.outcome = "failed";
        r.reason = std::string("the soak's client: ") + e.what();
      }
      if (r.outcome == "unfinished" && r.reason.empty()) {
        r.reason = g_wall_bound_hit ? "the wall bound stopped the soak before the job ended"
                                    : "a signal stopped the soak before the job ended";
      }
      Event("job " + std::to_string(i) + " " + r.doc->name + " " + r.job + " " + r.outcome +
            " after " + std::to_string(r.seconds) + " s" +
            (r.reason.empty() ? "" : ": " + r.reason));
      if (r.outcome != "succeeded") {
        std::fprintf(stderr, "hector-soak: job %d (%s) %s: %s %s\n", i, r.doc->name.c_str(),
                     r.job.c_str(), r.outcome.c_str(), r.reason.c_str());
      }
      ++finished_;
    }
  }

  void Pause() {
    for (int i = 0; i < 5 && !g_stop; ++i) std::this_thread::sleep_for(100ms);
  }

  void Run(client::JobClient& client, JobRecord& r) {
    const auto t0 = Clock::now();
    const auto deadline =
        t0 + std::chrono::milliseconds(static_cast<long>(options_.job_limit_s * 1000));
    const std::string submission = RandomUuid();
    r.outcome = "unfinished";
    // Submit: a lost reply (the orchestrator killed after it stored the job) is answered "already
    // submitted" on the retry, the same submission id.
    for (;;) {
      if (g_stop) return;
      try {
        r.job = client.Submit(r.doc->bundle, 0, submission).job;
        Event("job " + std::to_string(r.index) + " " + r.doc->name + " submitted: " + r.job);
        break;
      } catch (const client::JobError& e) {
        if (e.code() == "kBadRequest") {
          r.outcome = "failed";
          r.reason = std::string("submit refused: ") + e.what();
          return;
        }
        if (Clock::now() >= deadline) {
          r.reason = std::string("no submit accepted within the job limit: ") + e.what();
          return;
        }
        ++r.submit_retries;
        Pause();
      }
    }
    client::JobStatus end;
    for (;;) {
      if (g_stop) return;
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) {
        r.reason = "not finished within the job limit (" +
                   std::to_string(static_cast<int>(options_.job_limit_s)) + " s)";
        return;
      }
      try {
        end = client.Watch(
            r.job, {}, [] { return g_stop.load(); }, left);
        if (end.terminal()) break;
      } catch (const client::JobError& e) {
        const std::string what = e.what();
        if (what.find("no job '") != std::string::npos) {
          r.outcome = "failed";
          r.reason = "the job was lost: " + what;
          return;
        }
        ++r.watch_retries;
        Pause();
      }
    }
    r.seconds = Seconds(Clock::now() - t0);
    if (end.started_at_ms && end.finished_at_ms) {
      r.run_seconds = static_cast<double>(*end.finished_at_ms - *end.started_at_ms) / 1000.0;
    }
    if (end.state != "succeeded") {
      r.outcome = "failed";
      r.reason = "ended " + end.state + (end.failure.empty() ? "" : " (" + end.failure + ")") +
                 ": " + end.message;
      return;
    }
    std::string bytes;
    for (;;) {
      if (g_stop) return;
      try {
        bytes = client.Result(r.job);
        break;
      } catch (const client::JobError& e) {
        if (Clock::now() >= deadline || e.code() == "kBadRequest") {
          r.outcome = "failed";
          r.reason = std::string("its result could not be fetched: ") + e.what();
          return;
        }
        ++r.fetch_retries;
        Pause();
      }
    }
    std::string canonical;
    try {
      if (job::IsStudyBundle(r.doc->bundle_msg)) {
        r.resent_requests = job::ParseStudyResult(bytes).provenance.numbers["resent_requests"];
      } else {
        r.resent_requests = job::ParseResult(bytes).provenance.numbers["resent_requests"];
      }
      canonical = Canonical(r.doc->bundle_msg, bytes);
    } catch (const std::exception& e) {
      r.outcome = "mismatched";
      r.reason = std::string("its result does not decode: ") + e.what();
      return;
    }
    if (canonical != r.doc->reference) {
      r.outcome = "mismatched";
      r.reason = "differs from --in-process: " + DescribeMismatch(*r.doc, canonical);
      return;
    }
    r.outcome = "succeeded";
  }

  const Options& options_;
  std::vector<Document*> deck_;
  std::vector<JobRecord> records_;
  std::vector<std::unique_ptr<client::JobClient>> clients_;
  std::vector<std::thread> workers_;
  std::atomic<int> next_{0};
  std::atomic<int> finished_{0};
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  // Nearest rank.
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

std::string Duration(double s) {
  char b[64];
  if (s >= 60.0) {
    std::snprintf(b, sizeof b, "%d min %02d s", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  } else {
    std::snprintf(b, sizeof b, "%.1f s", s);
  }
  return b;
}

// ---------------------------------------------------------------------------------------------

struct Chaos {
  std::mt19937_64 rng;
  Clock::time_point next_kill;
  Managed* victim = nullptr;  // down, waiting for its restart
  Clock::time_point restart_at;
  std::map<std::string, int> kills;  // by role
  int restarts = 0;

  double Uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
};

int Main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "hector soak: jobs through the job server while replicas and the orchestrator are killed "
      "(issue 17 item 5)"};
  app.add_option("--jobs", o.jobs, "jobs to submit")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--seconds", o.seconds,
                 "wall bound of the whole run (s); past it the run stops and fails")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", o.seed, "chaos and job-mix seed (0: a random one, printed)")
      ->capture_default_str();
  app.add_option("--domain-id", o.domain, "DDS domain")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  app.add_option("--replicas", o.replicas, "replicas of each service")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  app.add_option("--in-flight", o.in_flight, "jobs submitted and not finished at once")
      ->check(CLI::Range(1, 32))
      ->capture_default_str();
  app.add_option("--max-concurrent-jobs", o.concurrent_jobs,
                 "the orchestrator's --max-concurrent-jobs")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  app.add_option("--kill-min-s", o.kill_min_s, "shortest interval between kills (s)")
      ->capture_default_str();
  app.add_option("--kill-max-s", o.kill_max_s, "longest interval between kills (s)")
      ->capture_default_str();
  app.add_option("--restart-min-s", o.restart_min_s, "shortest delay before a restart (s)")
      ->capture_default_str();
  app.add_option("--restart-max-s", o.restart_max_s, "longest delay before a restart (s)")
      ->capture_default_str();
  app.add_option("--orchestrator-share", o.orchestrator_share,
                 "share of the kills that hit the orchestrator")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--job-limit-s", o.job_limit_s, "one job's bound, submit to result (s)")
      ->capture_default_str();
  bool no_chaos = false;
  app.add_flag("--no-chaos", no_chaos, "kill nothing (a baseline)");
  app.add_flag("--keep", o.keep,
               "keep the temp directory (logs, store) even when every check passed");
  app.add_flag("--fresh-names", o.fresh_names,
               "restart a killed replica under a new --instance-name (default: its own name, as "
               "systemd does)");
  app.add_option("--only", o.only,
                 "submit only these documents (e.g. lem/sequential; default: the whole mix)")
      ->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  o.chaos = !no_chaos;
  if (o.kill_min_s <= 0 || o.kill_max_s < o.kill_min_s || o.restart_min_s < 0 ||
      o.restart_max_s < o.restart_min_s) {
    std::fprintf(
        stderr,
        "hector-soak: --kill-min-s/--kill-max-s and --restart-min-s/--restart-max-s must be "
        "0 < min <= max (restart delays may be 0)\n");
    return 2;
  }
  if (o.seed == 0) o.seed = std::random_device{}() | 1u;

  // SIGINT/SIGTERM blocked in every thread (DDS threads included), taken by one sigwait thread.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::thread([stop_signals] {
    int sig = 0;
    if (sigwait(&stop_signals, &sig) == 0) {
      g_signal = sig;
      g_stop = true;
      std::fprintf(stderr, "hector-soak: %s: stopping\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
    }
  }).detach();

  const auto t_start = Clock::now();
  // The watchdog: at the wall bound the run stops; 90 s later, if the stop hangs, every group is
  // killed and the process exits 3.
  std::mutex done_mutex;
  std::condition_variable done_cv;
  bool all_done = false;
  std::thread watchdog([&] {
    std::unique_lock lock(done_mutex);
    const auto bound = t_start + std::chrono::milliseconds(static_cast<long>(o.seconds * 1000));
    if (done_cv.wait_until(lock, bound, [&] { return all_done; })) return;
    g_wall_bound_hit = true;
    g_stop = true;
    std::fprintf(stderr, "hector-soak: the wall bound of %.0f s is reached: stopping\n", o.seconds);
    if (done_cv.wait_for(lock, 90s, [&] { return all_done; })) return;
    std::fprintf(stderr,
                 "hector-soak: the stop hangs 90 s after the wall bound: SIGKILL of every child\n");
    KillAllGroups();
    std::_Exit(3);
  });
  struct Finish {
    std::mutex& m;
    std::condition_variable& cv;
    bool& done;
    std::thread& t;
    ~Finish() {
      {
        std::lock_guard lock(m);
        done = true;
      }
      cv.notify_all();
      t.join();
    }
  } finish{done_mutex, done_cv, all_done, watchdog};

  SetupLogging("soak", "warn");
  const auto shm_before = ShmEntries();
  const std::string dir = test::MakeTempDir();
  std::random_device rd;
  const std::string ns = "soak-" + std::to_string(getpid()) + "-" + std::to_string(rd() % 1000000);
  std::printf(
      "hector-soak: seed %llu, domain %d, namespace %s, %d replica(s) per service, %d job(s), %d "
      "in "
      "flight, orchestrator --max-concurrent-jobs %d, chaos %s, wall bound %.0f s\n",
      static_cast<unsigned long long>(o.seed), o.domain, ns.c_str(), o.replicas, o.jobs,
      o.in_flight, o.concurrent_jobs, o.chaos ? "on" : "off", o.seconds);
  std::printf("hector-soak: temp directory %s (events.log: the timeline)\n", dir.c_str());
  g_events.open(dir + "/events.log");
  std::fflush(stdout);

  std::vector<std::string> failures;  // every failed check, one line each
  // The references: each document used, in process.
  auto docs = Documents(dir);
  if (!o.only.empty()) {
    for (const auto& name : o.only) {
      if (std::none_of(docs.begin(), docs.end(),
                       [&](const Document& d) { return d.name == name; })) {
        std::string names;
        for (const auto& d : docs) names += " " + d.name;
        std::fprintf(stderr, "hector-soak: --only %s: no such document (one of:%s)\n", name.c_str(),
                     names.c_str());
        std::filesystem::remove_all(dir);
        return 2;
      }
    }
    for (auto& d : docs) {
      if (std::find(o.only.begin(), o.only.end(), d.name) == o.only.end()) d.weight = 0;
    }
  }
  {
    std::set<const Document*> used;  // the references of the documents the jobs submit
    const auto deck = MakeDeck(docs, o.seed);
    for (int i = 0; i < o.jobs && i < static_cast<int>(deck.size()); ++i)
      used.insert(deck[static_cast<std::size_t>(i)]);
    for (auto& d : docs) {
      if (!used.count(&d)) continue;
      job::RunSettings s;
      s.schedule = d.schedule;
      s.run_id = "soak-" + d.name;
      d.bundle_msg = job::BuildAnyBundleFromFile(d.path, s);
      d.bundle_msg.SerializeToString(&d.bundle);
      if (g_stop) break;
      const auto t0 = Clock::now();
      d.reference = Canonical(d.bundle_msg, InProcessResult(d.bundle_msg));
      d.reference_s = Seconds(Clock::now() - t0);
      std::printf("reference %-28s in process %6.2f s\n", d.name.c_str(), d.reference_s);
      std::fflush(stdout);
    }
  }

  Chaos chaos{std::mt19937_64(o.seed), {}, nullptr, {}, {}, 0};
  std::vector<std::string> unexpected;  // processes that died without a kill of ours
  std::vector<JobRecord> records;
  std::map<std::string, int> stop_codes;  // name -> exit code at the final SIGTERM
  int recovered = 0;
  double wall_s = 0.0;
  {
    Fleet fleet(o, ns, dir);
    dds::CommonFlags flags;
    flags.domain_id = o.domain;
    flags.namespace_name = ns;
    dds::Participant participant(
        dds::ToParticipantOptions(flags, "cli", MakeInstanceId("soak", "")));
    {
      // Every replica and the orchestrator ready before the first job.
      std::vector<std::unique_ptr<dds::ReplicaSet>> sets;
      for (const char* role : {"trim", "engine", "emissions"}) {
        sets.push_back(std::make_unique<dds::ReplicaSet>(participant, role));
      }
      const auto until = Clock::now() + 60s;
      bool ready = false;
      while (!g_stop && Clock::now() < until) {
        ready = true;
        for (auto& s : sets)
          ready = ready && s->Poll().size() == static_cast<std::size_t>(o.replicas);
        if (ready) break;
        std::this_thread::sleep_for(100ms);
      }
      if (!ready && !g_stop)
        failures.push_back("the service replicas were not all ready within 60 s");
    }
    std::unique_ptr<Jobs> jobs;
    if (failures.empty() && !g_stop) {
      jobs = std::make_unique<Jobs>(participant, o, docs);
      client::JobClient probe(participant);
      if (probe.Orchestrators(30s).empty())
        failures.push_back("the orchestrator was not ready within 30 s");
    }
    if (failures.empty() && !g_stop) {
      const auto t_jobs = Clock::now();
      jobs->Start();
      chaos.next_kill = Clock::now() + std::chrono::milliseconds(static_cast<long>(
                                           1000 * chaos.Uniform(o.kill_min_s, o.kill_max_s)));
      auto last_report = Clock::now();
      // The main thread: the chaos, the restarts, and unexpected deaths (it spawns every child, so
      // their parent-death signal follows this thread, which lives until the end).
      while (!jobs->done() && !g_stop) {
        std::this_thread::sleep_for(50ms);
        const auto now = Clock::now();
        for (auto& m : fleet.procs()) {
          if (m.down || m.child.running()) continue;
          const auto code = m.child.WaitFor(0ms).value_or(-1);
          unexpected.push_back(m.name + " (pid " + std::to_string(m.child.pid()) + ") exited " +
                               std::to_string(code) + " without a kill; log " + m.log + ":\n" +
                               Tail(m.log, 10));
          std::fprintf(stderr, "hector-soak: %s\n", unexpected.back().c_str());
          {
            std::lock_guard lock(g_groups_mutex);
            g_groups.erase(m.child.pid());
          }
          fleet.Start(m);
        }
        if (!o.chaos) continue;
        if (chaos.victim != nullptr) {
          if (now >= chaos.restart_at) {
            fleet.Start(*chaos.victim);
            ++chaos.restarts;
            chaos.victim = nullptr;
            chaos.next_kill = now + std::chrono::milliseconds(static_cast<long>(
                                        1000 * chaos.Uniform(o.kill_min_s, o.kill_max_s)));
          }
        } else if (now >= chaos.next_kill) {
          Managed* v = nullptr;
          if (chaos.Uniform(0.0, 1.0) < o.orchestrator_share) {
            v = &fleet.orchestrator();
          } else {
            const auto n = fleet.procs().size() - 1;
            v = &fleet.procs()[std::uniform_int_distribution<std::size_t>(0, n - 1)(chaos.rng)];
          }
          fleet.Kill(*v);
          ++chaos.kills[v->role];
          chaos.victim = v;
          chaos.restart_at = now + std::chrono::milliseconds(static_cast<long>(
                                       1000 * chaos.Uniform(o.restart_min_s, o.restart_max_s)));
        }
        if (now - last_report > 30s) {
          last_report = now;
          int kills = 0;
          for (const auto& [r, n] : chaos.kills) kills += n;
          std::printf("hector-soak: %5.0f s: %d/%d job(s) finished, %d kill(s)\n",
                      Seconds(now - t_jobs), jobs->finished(), o.jobs, kills);
          std::fflush(stdout);
        }
      }
      // The last victim back, so every process is stopped as a user would stop it.
      if (chaos.victim != nullptr) {
        fleet.Start(*chaos.victim);
        ++chaos.restarts;
        chaos.victim = nullptr;
      }
      jobs->Join();
      wall_s = Seconds(Clock::now() - t_jobs);
      records = jobs->records();
    }
    jobs.reset();
    // Stop: the orchestrator first (its grace period: no job runs by now), then the services; each
    // must exit 0 on SIGTERM.
    auto stop = [&](Managed& m, std::chrono::seconds limit) {
      if (m.down) return;
      m.child.Signal(SIGTERM);
      const auto code = m.child.WaitFor(limit);
      stop_codes[m.name] = code.value_or(-1);
      if (!code) {
        kill(-m.child.pid(), SIGKILL);
        m.child.WaitFor(10s);
        failures.push_back(m.name + " did not exit within " + std::to_string(limit.count()) +
                           " s of SIGTERM (killed); log " + m.log + ":\n" + Tail(m.log, 10));
      } else if (*code != 0) {
        failures.push_back(m.name + " exited " + std::to_string(*code) + " on SIGTERM; log " +
                           m.log + ":\n" + Tail(m.log, 10));
      }
      std::lock_guard lock(g_groups_mutex);
      g_groups.erase(m.child.pid());
    };
    stop(fleet.orchestrator(), 40s);
    for (auto& m : fleet.procs()) {
      if (m.role != "orchestrator") stop(m, 15s);
    }
    for (const auto& log : fleet.Logs("orchestrator")) {
      recovered += static_cast<int>(CountOccurrences(ReadText(log), "recovered, queued again"));
    }
  }  // the participant and every ChildProcess go here

  // Nothing may be left: processes of the namespace, shared memory, the temp directory.
  std::vector<std::string> cleanliness;
  const auto left = ProcessesOf(ns);
  for (pid_t p : left) {
    failures.push_back("process " + std::to_string(p) + " of namespace " + ns +
                       " is still running (killed now)");
    kill(p, SIGKILL);
  }
  std::set<std::string> shm_new;
  for (const auto& e : ShmEntries()) {
    if (!shm_before.count(e)) shm_new.insert(e);
  }
  std::size_t shm_cleaned = 0;
  if (!shm_new.empty()) {
    // Zombie segments of killed processes: `fastdds shm clean` removes them; a segment it keeps
    // belongs to a live process, which must not be one of ours.
    if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
      std::fprintf(stderr, "hector-soak: `fastdds shm clean` failed\n");
    }
    std::set<std::string> still;
    for (const auto& e : ShmEntries()) {
      if (shm_new.count(e)) still.insert(e);
    }
    shm_cleaned = shm_new.size() - still.size();
    for (const auto& e : still)
      failures.push_back("/dev/shm/" + e + " appeared during the soak and is still there");
  }
  const bool failed_jobs = std::any_of(records.begin(), records.end(),
                                       [](const JobRecord& r) { return r.outcome != "succeeded"; });
  {
    std::lock_guard lock(g_events_mutex);
    g_events.close();
  }
  const bool keep = o.keep || failed_jobs || !failures.empty() || !unexpected.empty();
  if (!keep) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    if (fs::exists(dir)) failures.push_back("the temp directory " + dir + " could not be removed");
  }

  // The summary.
  std::map<std::string, int> outcome_count, group_count;
  std::vector<double> times, run_times;
  int submit_retries = 0, watch_retries = 0, fetch_retries = 0;
  double resent = 0;
  std::map<std::string, std::vector<double>> by_doc;
  std::map<std::string, double> resent_by_doc;
  for (const auto& r : records) {
    if (r.doc == nullptr) continue;
    ++outcome_count[r.outcome];
    ++group_count[r.doc->group];
    submit_retries += r.submit_retries;
    watch_retries += r.watch_retries;
    fetch_retries += r.fetch_retries;
    resent += r.resent_requests;
    resent_by_doc[r.doc->name] += r.resent_requests;
    if (r.outcome == "succeeded") {
      times.push_back(r.seconds);
      run_times.push_back(r.run_seconds);
      by_doc[r.doc->name].push_back(r.seconds);
    }
  }
  int submitted = 0;
  for (const auto& r : records) submitted += r.job.empty() ? 0 : 1;
  const int replica_kills = chaos.kills["trim"] + chaos.kills["engine"] + chaos.kills["emissions"];
  std::printf("\n== hector soak summary (seed %llu) ==\n", static_cast<unsigned long long>(o.seed));
  std::printf(
      "jobs       %d submitted of %d: %d succeeded, %d failed, %d mismatched, %d unfinished  "
      "(missions %d, sweeps %d, charts %d)\n",
      submitted, o.jobs, outcome_count["succeeded"], outcome_count["failed"],
      outcome_count["mismatched"], outcome_count["unfinished"] + outcome_count["not run"],
      group_count["mission"], group_count["sweep"], group_count["chart"]);
  std::printf(
      "kills      %d: replicas %d (trim %d, engine %d, emissions %d), orchestrator %d; restarts "
      "%d; "
      "unexpected exits %zu\n",
      replica_kills + chaos.kills["orchestrator"], replica_kills, chaos.kills["trim"],
      chaos.kills["engine"], chaos.kills["emissions"], chaos.kills["orchestrator"], chaos.restarts,
      unexpected.size());
  std::printf(
      "retries    jobs re-run after an orchestrator kill %d; service requests re-sent by the "
      "orchestrator "
      "%.0f (final runs); client: submit %d, watch %d, fetch %d\n",
      recovered, resent, submit_retries, watch_retries, fetch_retries);
  std::printf("job time   p50 %.2f s, p99 %.2f s, max %.2f s (submit -> succeeded, n=%zu)\n",
              Percentile(times, 50), Percentile(times, 99),
              times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()), times.size());
  std::printf(
      "run time   p50 %.2f s, p99 %.2f s (the orchestrator's started -> finished of the last "
      "run)\n",
      Percentile(run_times, 50), Percentile(run_times, 99));
  for (const auto& d : docs) {
    auto it = by_doc.find(d.name);
    if (it == by_doc.end()) continue;
    std::printf("  %-28s n=%3zu  p50 %6.2f s  max %6.2f s  re-sent %5.0f  (in process %.2f s)\n",
                d.name.c_str(), it->second.size(), Percentile(it->second, 50),
                *std::max_element(it->second.begin(), it->second.end()), resent_by_doc[d.name],
                d.reference_s);
  }
  std::string codes;
  for (const auto& [n, c] : stop_codes) codes += " " + n + "=" + std::to_string(c);
  std::printf("stop       SIGTERM exit codes:%s\n", codes.c_str());
  std::printf(
      "clean      processes of the namespace left: %zu; new /dev/shm entries: %zu (%zu removed by "
      "fastdds "
      "shm clean); temp directory %s\n",
      left.size(), shm_new.size(), shm_cleaned, keep ? ("kept: " + dir).c_str() : "removed");
  std::printf("wall       %s for the jobs, %s in all\n", Duration(wall_s).c_str(),
              Duration(Seconds(Clock::now() - t_start)).c_str());

  for (const auto& r : records) {
    if (r.doc != nullptr && r.outcome != "succeeded") {
      failures.push_back("job " + std::to_string(r.index) + " (" + r.doc->name + ") " +
                         (r.job.empty() ? "never accepted" : r.job) + ": " + r.outcome + ": " +
                         r.reason);
    }
  }
  for (const auto& u : unexpected) failures.push_back(u);
  if (g_wall_bound_hit)
    failures.push_back("the wall bound of " + std::to_string(static_cast<int>(o.seconds)) +
                       " s cut the run short");
  if (!failures.empty()) {
    std::fprintf(stderr, "\nhector-soak: %zu check(s) failed:\n", failures.size());
    for (const auto& f : failures) std::fprintf(stderr, "  - %s\n", f.c_str());
  }
  std::fflush(stdout);
  if (g_signal != 0) return 128 + g_signal;
  if (g_wall_bound_hit) return 3;
  return failures.empty() ? 0 : 1;
}

}  // namespace
}  // namespace hector::soak

int main(int argc, char** argv) {
  try {
    return hector::soak::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector-soak: %s\n", e.what());
    hector::soak::KillAllGroups();
    return 1;
  }
}
