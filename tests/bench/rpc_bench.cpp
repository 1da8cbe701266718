// hector-rpc-bench: request/reply round trips between this process (RequestClient) and a
// hector-test-echo server in a separate process. Prints, per configuration, the median and p99
// latency (send → reply, per request) and requests and points per second over N round trips
// after a warm-up. Usage: hector-rpc-bench [--profile FILE] [--domain-id D] [--round-trips N]
// Not a test: run it by hand, record the output in docs/benchmarks.md.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>

#include "hector/common/logging.hpp"
#include "hector/dds/request_client.hpp"
#include "process.hpp"
#include "trim_msgsPubSubTypes.h"

namespace hector {
namespace {

using Clock = std::chrono::steady_clock;
using EchoClient = dds::RequestClient<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                                      v1::TrimReplyPubSubType>;

struct Row {
  std::size_t in_flight, batch, n;
  double p50_us, p99_us, req_per_s, points_per_s;
};

Row Measure(EchoClient& client, std::size_t in_flight, std::size_t batch, std::size_t n,
            std::size_t warmup) {
  v1::TrimRequest req;
  req.points().resize(batch);
  for (std::size_t i = 0; i < batch; ++i) req.points()[i].airspeed_m_per_s(static_cast<double>(i));
  struct Item {
    Clock::time_point t0;
    std::future<EchoClient::Result> f;
  };
  std::vector<double> lat_us;
  lat_us.reserve(n);
  std::deque<Item> window;
  std::size_t submitted = 0, done = 0, failures = 0;
  Clock::time_point start;
  while (done < warmup + n) {
    while (window.size() < in_flight && submitted < warmup + n) {
      if (submitted == warmup) start = Clock::now();
      window.push_back({Clock::now(), client.Submit(req)});
      ++submitted;
    }
    auto item = std::move(window.front());
    window.pop_front();
    auto r = item.f.get();
    if (r.status.code != StatusCode::kOk) ++failures;
    if (done >= warmup) {
      lat_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - item.t0).count());
    }
    ++done;
  }
  double secs = std::chrono::duration<double>(Clock::now() - start).count();
  std::sort(lat_us.begin(), lat_us.end());
  if (failures > 0) std::fprintf(stderr, "warning: %zu requests did not return kOk\n", failures);
  return {in_flight, batch, n, lat_us[lat_us.size() / 2], lat_us[lat_us.size() * 99 / 100],
          static_cast<double>(n) / secs, static_cast<double>(n * batch) / secs};
}

int Main(int argc, char** argv) {
  CLI::App app{"hector request/reply benchmark", "hector-rpc-bench"};
  std::string profile;
  int domain = 31;
  std::size_t n = 10000;
  app.add_option("--profile", profile, "Fast DDS profile (default: localhost.xml)");
  app.add_option("--domain-id", domain, "DDS domain")->capture_default_str();
  app.add_option("--round-trips", n, "round trips per configuration")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  SetupLogging("bench", "warn");
  std::string ns = test::UniqueNamespace("bench");
  std::vector<std::string> server = {test::BinPath("hector-test-echo"), "--domain-id",
                                     std::to_string(domain), "--namespace", ns,
                                     "--instance-name", "echo-bench", "--log-level", "warn"};
  if (!profile.empty()) server.insert(server.end(), {"--profile", profile});
  test::SpawnOptions so;
  so.stderr_path = "/dev/stderr";
  auto child = test::ChildProcess::Spawn(server, so);

  dds::ParticipantOptions po;
  po.domain_id = domain;
  po.namespace_name = ns;
  po.profile = profile;
  po.role = "cli";
  po.instance_id = "bench-client";
  int rc = 0;
  {
    dds::Participant participant(po);
    dds::ClientOptions o;
    o.role = "echo";
    o.request_topic = "hector/v1/test/echo/request";
    o.reply_topic = "hector/v1/test/echo/reply";
    o.window = 64;
    o.timeout = std::chrono::seconds(10);
    EchoClient client(participant, o);
    if (!client.WaitForReplicas(1, std::chrono::seconds(10))) {
      std::fprintf(stderr, "echo server not ready\n");
      return 1;
    }
    std::printf("profile: %s, %zu round trips per row after 1000 warm-up\n",
                profile.empty() ? "localhost.xml (default)" : profile.c_str(), n);
    std::printf("| in flight | batch | median latency (us) | p99 latency (us) | requests/s | points/s |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (std::size_t inflight : {1, 64}) {
      for (std::size_t batch : {1, 64}) {
        auto r = Measure(client, inflight, batch, n, 1000);
        std::printf("| %zu | %zu | %.0f | %.0f | %.0f | %.0f |\n", r.in_flight, r.batch, r.p50_us,
                    r.p99_us, r.req_per_s, r.points_per_s);
        std::fflush(stdout);
      }
    }
    auto c = client.counters();
    if (c.resent + c.timed_out + c.failed > 0) {
      std::printf("resent %llu, timed out %llu, failed %llu\n",
                  static_cast<unsigned long long>(c.resent),
                  static_cast<unsigned long long>(c.timed_out),
                  static_cast<unsigned long long>(c.failed));
      rc = 1;
    }
  }
  child.Signal(SIGTERM);
  child.WaitFor(std::chrono::seconds(5));
  return rc;
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
