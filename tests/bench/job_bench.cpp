// The job server's benchmark (issue 15, docs/benchmarks.md): on services this program spawns in a
// namespace of its own (loopback, its domain),
//  1. submit-to-first-progress latency: JobClient::Submit of a short mission until the first
//     progress event of the running job reaches a watcher (median and max of N),
//  2. `status` over 100 stored jobs: JobClient::List and the `hector status --json` command,
//  3. a 12-mission sweep (data/studies/patm-sweep.textproto) with 1 and 2 replicas per service:
//     submit to succeeded, and the speed-up.
// Usage: hector-job-bench [--domain-id D] [--submits N] [--stored 100] [--skip-sweep]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "hector/client/job_client.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/logging.hpp"
#include "hector/dds/common_flags.hpp"
#include "mission_job.hpp"
#include "process.hpp"

namespace hector {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

struct Fleet {
  std::vector<test::ChildProcess> children;
  Fleet(int domain, const std::string& ns, int replicas, const std::string& dir) {
    std::filesystem::create_directories(dir);
    for (const char* role : {"trim", "engine", "emissions"}) {
      for (int i = 0; i < replicas; ++i) {
        test::SpawnOptions o;
        o.stderr_path = dir + "/" + role + std::to_string(i) + ".log";
        children.push_back(test::ChildProcess::Spawn(
            {test::BinPath(std::string("hector-") + role), "--domain-id", std::to_string(domain), "--namespace", ns,
             "--log-level", "warn"},
            o));
      }
    }
    test::SpawnOptions o;
    o.stderr_path = dir + "/orchestrator.log";
    children.push_back(test::ChildProcess::Spawn(
        {test::BinPath("hector-orchestrator"), "--domain-id", std::to_string(domain), "--namespace", ns,
         "--state-dir", dir + "/state", "--log-level", "warn", "--max-queued", "0"},
        o));
  }
};

std::string Bundle(const std::string& path) {
  job::RunSettings s;
  s.run_id = RandomUuid();
  std::string bytes;
  job::BuildAnyBundleFromFile(test::SourcePath(path), s).SerializeToString(&bytes);
  return bytes;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int Main(int argc, char** argv) {
  CLI::App app{"hector job server benchmark"};
  int domain = 93;
  int submits = 20;
  int stored = 100;
  bool skip_sweep = false;
  app.add_option("--domain-id", domain)->capture_default_str();
  app.add_option("--submits", submits)->capture_default_str();
  app.add_option("--stored", stored)->capture_default_str();
  app.add_flag("--skip-sweep", skip_sweep);
  CLI11_PARSE(app, argc, argv);
  SetupLogging("job-bench", "warn");
  const std::string dir = test::MakeTempDir();

  dds::CommonFlags flags;
  flags.domain_id = domain;
  flags.namespace_name = test::UniqueNamespace("job-bench");
  {
    Fleet fleet(domain, flags.namespace_name, 1, dir + "/one");
    dds::Participant participant(dds::ToParticipantOptions(flags, "cli", MakeInstanceId("cli", "")));
    client::JobClient jobs(participant);
    if (jobs.Orchestrators(20s).empty()) {
      std::fprintf(stderr, "no orchestrator within 20 s\n");
      return 1;
    }
    const std::string mission = Bundle("tests/run/data/short.textproto");
    std::vector<double> accepted, first_progress, finished;
    for (int i = 0; i < submits; ++i) {
      const auto t0 = Clock::now();
      const auto s = jobs.Submit(mission);
      const auto t1 = Clock::now();
      std::optional<Clock::time_point> first;
      jobs.Watch(
          s.job,
          [&](const client::JobEvent& e) {
            if (!first && e.status.state == "running" && e.status.points_done > 0) first = Clock::now();
          },
          {}, 120s);
      const auto t2 = Clock::now();
      accepted.push_back(Ms(t1 - t0));
      if (first) first_progress.push_back(Ms(*first - t0));
      finished.push_back(Ms(t2 - t0));
    }
    std::printf("submit accepted            median %8.2f ms  max %8.2f ms  (n=%d)\n", Median(accepted),
                *std::max_element(accepted.begin(), accepted.end()), submits);
    std::printf("submit -> first progress   median %8.2f ms  max %8.2f ms  (n=%zu)\n", Median(first_progress),
                first_progress.empty() ? 0.0 : *std::max_element(first_progress.begin(), first_progress.end()),
                first_progress.size());
    std::printf("submit -> succeeded        median %8.2f ms  (short mission)\n", Median(finished));

    // Fill the store to `stored` jobs (queued together, they run one after the other).
    std::vector<std::string> ids;
    for (int i = submits; i < stored; ++i) ids.push_back(jobs.Submit(mission).job);
    for (const auto& id : ids) jobs.Watch(id, {}, {}, 600s);
    std::vector<double> list_ms;
    std::size_t listed = 0;
    for (int i = 0; i < 10; ++i) {
      const auto t0 = Clock::now();
      listed = jobs.List().size();
      list_ms.push_back(Ms(Clock::now() - t0));
    }
    std::printf("List() over %zu stored jobs median %8.2f ms (client already discovered; includes the 1.5 s "
                "discovery settle only on its first call)\n",
                listed, Median(list_ms));
    std::vector<double> cli_ms;
    for (int i = 0; i < 5; ++i) {
      const auto t0 = Clock::now();
      auto r = test::RunCommand({test::BinPath("hector"), "status", "--json", "--domain-id", std::to_string(domain),
                                 "--namespace", flags.namespace_name},
                                60s);
      cli_ms.push_back(Ms(Clock::now() - t0));
      if (r.exit_code != 0) std::fprintf(stderr, "hector status failed: %s\n", r.err.c_str());
    }
    std::printf("`hector status --json` over %zu jobs median %8.2f ms (a new process: participant, discovery, "
                "list)\n",
                listed, Median(cli_ms));
  }
  if (skip_sweep) return 0;
  double one = 0.0;
  for (int replicas : {1, 2}) {
    flags.namespace_name = test::UniqueNamespace("job-bench-sweep");
    Fleet fleet(domain, flags.namespace_name, replicas, dir + "/sweep" + std::to_string(replicas));
    dds::Participant participant(dds::ToParticipantOptions(flags, "cli", MakeInstanceId("cli", "")));
    client::JobClient jobs(participant);
    jobs.Orchestrators(20s);
    std::this_thread::sleep_for(2s);  // every replica discovered by the orchestrator
    const std::string sweep = Bundle("data/studies/patm-sweep.textproto");
    const auto t0 = Clock::now();
    const auto s = jobs.Submit(sweep);
    const auto end = jobs.Watch(s.job, {}, {}, 900s);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (replicas == 1) one = seconds;
    std::printf("12-mission sweep, %d replica(s) per service: %.2f s (%s)%s\n", replicas, seconds,
                end.state.c_str(),
                replicas == 2 ? (" speed-up " + std::to_string(one / seconds).substr(0, 4)).c_str() : "");
  }
  return 0;
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
