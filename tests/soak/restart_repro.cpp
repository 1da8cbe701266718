// A replica SIGKILLed and restarted under the same instance name, seen from a RequestClient
// (what the soak found): two echo replicas, a client keeping 8 requests in flight, replica A
// killed at 3 s and restarted after `--restart-ms` under its name (or, with --new-name, under
// another), requests until 15 s. Prints every request slower than 1 s or not kOk, the client's
// counters and the latency maximum.
// Usage: hector-restart-repro [--domain-id 96] [--restart-ms 500] [--new-name] [--delay-ms 50]
#include <signal.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <deque>
#include <future>
#include <thread>

#include "hector/dds/request_client.hpp"
#include "process.hpp"
#include "trim_msgsPubSubTypes.h"

namespace hector {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using EchoClient = dds::RequestClient<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                                      v1::TrimReplyPubSubType>;

int Main(int argc, char** argv) {
  CLI::App app{"same-name restart repro"};
  int domain = 96;
  int restart_ms = 500;
  int delay_ms = 50;
  int b_delay_ms = -1;  // replica B's delay (default: --delay-ms)
  bool new_name = false;
  app.add_option("--domain-id", domain);
  app.add_option("--restart-ms", restart_ms);
  app.add_option("--delay-ms", delay_ms);
  app.add_option("--b-delay-ms", b_delay_ms);
  app.add_flag("--new-name", new_name);
  CLI11_PARSE(app, argc, argv);
  const std::string ns = test::UniqueNamespace("repro");
  const std::string dir = test::MakeTempDir();
  if (b_delay_ms < 0) b_delay_ms = delay_ms;
  auto start = [&](const std::string& name) {
    test::SpawnOptions o;
    o.stderr_path = dir + "/" + name + ".log";
    o.working_dir = dir;
    return test::ChildProcess::Spawn(
        {test::BinPath("hector-test-echo"), "--domain-id", std::to_string(domain), "--namespace",
         ns, "--instance-name", name, "--test-delay-ms",
         std::to_string(name == "echo-b" ? b_delay_ms : delay_ms), "--log-level", "warn"},
        o);
  };
  auto a = start("echo-a");
  auto b = start("echo-b");
  dds::ParticipantOptions po;
  po.domain_id = domain;
  po.namespace_name = ns;
  po.role = "cli";
  po.instance_id = "repro-" + std::to_string(getpid());
  dds::Participant participant(po);
  dds::ClientOptions co;
  co.role = "echo";
  co.request_topic = "hector/v1/test/echo/request";
  co.reply_topic = "hector/v1/test/echo/reply";
  co.timeout = 10s;
  co.window = 8;
  EchoClient client(participant, co);
  if (!client.WaitForReplicas(2, 20s)) {
    std::fprintf(stderr, "replicas not ready\n");
    return 1;
  }
  struct Sent {
    Clock::time_point at;
    std::future<EchoClient::Result> f;
  };
  std::deque<Sent> inflight;
  const auto t0 = Clock::now();
  bool killed = false, restarted = false;
  Clock::time_point killed_at;
  int n = 0, bad = 0, slow = 0;
  double max_s = 0;
  auto ms = [&](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(t - t0).count();
  };
  while (Clock::now() - t0 < 15s || !inflight.empty()) {
    while (inflight.size() < 8 && Clock::now() - t0 < 15s) {
      v1::TrimRequest r;
      r.points().resize(1);
      r.points()[0].airspeed_m_per_s(1.0);
      inflight.push_back({Clock::now(), client.Submit(std::move(r))});
    }
    auto& s = inflight.front();
    if (s.f.wait_for(5ms) == std::future_status::ready) {
      auto r = s.f.get();
      const double took = std::chrono::duration<double>(Clock::now() - s.at).count();
      max_s = std::max(max_s, took);
      ++n;
      if (!r.status.ok() || took > 1.0) {
        (r.status.ok() ? slow : bad) += 1;
        std::printf(
            "t=%7.0f ms request %llu: %s after %.2f s, %u attempt(s), answered by '%s': %s\n",
            ms(s.at), static_cast<unsigned long long>(r.request_id),
            std::string(ToString(r.status.code)).c_str(), took, r.attempts,
            r.server_instance.c_str(), r.status.message.c_str());
      }
      inflight.pop_front();
    }
    const auto now = Clock::now();
    if (!killed && now - t0 > 3s) {
      kill(-a.pid(), SIGKILL);
      a.WaitFor(5s);
      killed = true;
      killed_at = now;
      std::printf("t=%7.0f ms SIGKILL echo-a (pings so far %llu)\n", ms(now),
                  static_cast<unsigned long long>(client.counters().pings));
    }
    if (killed && !restarted && now - killed_at > std::chrono::milliseconds(restart_ms)) {
      a = start(new_name ? "echo-a2" : "echo-a");
      restarted = true;
      std::printf("t=%7.0f ms restarted as %s\n", ms(now), new_name ? "echo-a2" : "echo-a");
    }
  }
  const auto c = client.counters();
  std::printf(
      "requests %d: not ok %d, ok but > 1 s %d, max %.2f s; client: sent %llu, resent %llu, timed "
      "out %llu, "
      "failed %llu, pings %llu; answered by",
      n, bad, slow, max_s, static_cast<unsigned long long>(c.sent),
      static_cast<unsigned long long>(c.resent), static_cast<unsigned long long>(c.timed_out),
      static_cast<unsigned long long>(c.failed), static_cast<unsigned long long>(c.pings));
  for (const auto& [k, v] : c.answered_per_replica)
    std::printf(" %s=%llu", k.c_str(), static_cast<unsigned long long>(v));
  std::printf("\n");
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
