// The request/reply runtime over replicas (issue 3): correlation with many requests in flight to
// two replicas replying out of order, a dropped request timing out, a replica SIGKILLed mid-run,
// SIGTERM with requests in flight, and model fetch by hash. Uses the test-only echo service.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <deque>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "process.hpp"
#include "trim_msgsPubSubTypes.h"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using EchoClient = dds::RequestClient<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                                      v1::TrimReplyPubSubType>;

struct Bus {
  std::string ns = UniqueNamespace("rpc");
  std::string dir = MakeTempDir();
  std::deque<ChildProcess> replicas;  // deque: references stay valid on push_back
  std::vector<std::string> logs;

  ChildProcess& Start(const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {BinPath("hector-test-echo"), "--domain-id",
                                     std::to_string(TestDomain()), "--namespace", ns,
                                     "--instance-name", name};
    argv.insert(argv.end(), extra.begin(), extra.end());
    SpawnOptions o;
    o.stderr_path = dir + "/" + name + ".log";
    o.working_dir = dir;
    logs.push_back(o.stderr_path);
    replicas.push_back(ChildProcess::Spawn(argv, o));
    return replicas.back();
  }
  dds::ParticipantOptions Options(const std::string& who) const {
    dds::ParticipantOptions po;
    po.domain_id = TestDomain();
    po.namespace_name = ns;
    po.role = "cli";
    po.instance_id = who + "-" + std::to_string(getpid());
    return po;
  }
};

dds::ClientOptions EchoOptions() {
  dds::ClientOptions o;
  o.role = "echo";
  o.request_topic = "hector/v1/test/echo/request";
  o.reply_topic = "hector/v1/test/echo/reply";
  return o;
}

v1::TrimRequest MakeRequest(std::size_t k, std::size_t points) {
  v1::TrimRequest r;
  r.points().resize(points);
  for (std::size_t i = 0; i < points; ++i) {
    r.points()[i].airspeed_m_per_s(0.5 * static_cast<double>(k) + static_cast<double>(i));
  }
  return r;
}

/// The echo function: point i of request id n answers 2 * airspeed + n.
void ExpectEcho(const v1::TrimRequest& sent, const EchoClient::Result& r) {
  ASSERT_EQ(r.status.code, StatusCode::kOk) << r.status.message;
  ASSERT_TRUE(r.reply.has_value());
  EXPECT_EQ(r.reply->header().request().request_id(), r.request_id);
  ASSERT_EQ(r.reply->points().size(), sent.points().size());
  for (std::size_t i = 0; i < sent.points().size(); ++i) {
    const auto& p = r.reply->points()[i];
    EXPECT_EQ(p.total_power_W(), 2.0 * sent.points()[i].airspeed_m_per_s() +
                                     static_cast<double>(r.request_id));
    EXPECT_EQ(p.iterations(), i);
  }
}

/// `n` one-point requests submitted at once (kept in `sent`); their futures in order.
std::vector<std::future<EchoClient::Result>> SubmitBurst(EchoClient& client, std::size_t n,
                                                         std::vector<v1::TrimRequest>* sent) {
  std::vector<std::future<EchoClient::Result>> futures;
  for (std::size_t k = 0; k < n; ++k) {
    sent->push_back(MakeRequest(k, 1));
    futures.push_back(client.Submit(sent->back()));
  }
  return futures;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Rpc, ManyInFlightToTwoReplicasOutOfOrderEachReplyMatchesItsRequest) {
  Bus bus;
  bus.Start("echo-a", {"--test-delay-max-ms", "4"});
  bus.Start("echo-b", {"--test-delay-max-ms", "4"});
  dds::Participant participant(bus.Options("client"));
  auto o = EchoOptions();
  o.window = 64;
  EchoClient client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(2, 10s));
  std::vector<v1::TrimRequest> sent;
  std::vector<std::future<EchoClient::Result>> futures;
  for (std::size_t k = 0; k < 400; ++k) {
    sent.push_back(MakeRequest(k, 1 + k % 4));
    futures.push_back(client.Submit(sent.back()));
  }
  for (std::size_t k = 0; k < futures.size(); ++k) {
    auto r = futures[k].get();
    EXPECT_EQ(r.request_id, k + 1);
    ExpectEcho(sent[k], r);
  }
  auto c = client.counters();
  EXPECT_EQ(c.answered, 400u);
  EXPECT_GT(c.answered_per_replica["echo-a"], 0u);
  EXPECT_GT(c.answered_per_replica["echo-b"], 0u);
  EXPECT_EQ(c.timed_out + c.failed, 0u);
  std::printf("[ measured ] answered echo-a %llu, echo-b %llu, resent %llu\n",
              static_cast<unsigned long long>(c.answered_per_replica["echo-a"]),
              static_cast<unsigned long long>(c.answered_per_replica["echo-b"]),
              static_cast<unsigned long long>(c.resent));
}

// Issue 17: a client destroyed while replies arrive. Each round submits requests to a replica
// that answers within 0–1 ms and destroys the client at once, so replies land before, during
// and after the destructor: every future is fulfilled exactly once (answered, or kFailed "client
// stopped"), nothing throws std::future_error in the reply listener, and no round hangs.
// HECTOR_TEST_DESTROY_ROUNDS overrides the round count (250: ~30 s; 1000 for the tsan run).
TEST(Rpc, ClientDestroyedWhileRepliesArriveCompletesEveryRequestOnce) {
  Bus bus;
  bus.Start("echo-fast", {"--test-delay-max-ms", "1"});
  dds::Participant participant(bus.Options("client"));
  const char* env = std::getenv("HECTOR_TEST_DESTROY_ROUNDS");
  const int rounds = env != nullptr ? std::atoi(env) : 250;
  int answered = 0, stopped = 0;
  const auto start = Clock::now();
  for (int round = 0; round < rounds; ++round) {
    std::vector<std::future<EchoClient::Result>> futures;
    {
      EchoClient client(participant, EchoOptions());
      // Every round waits for the replica (its endpoints are new), so the requests go out.
      ASSERT_TRUE(client.WaitForReplicas(1, 10s)) << "round " << round;
      for (std::size_t k = 0; k < 4; ++k) futures.push_back(client.Submit(MakeRequest(k, 1)));
      if (round % 2 == 1) std::this_thread::sleep_for(std::chrono::microseconds(300 * (round % 7)));
    }  // destroyed here, replies still arriving
    for (auto& f : futures) {
      ASSERT_EQ(f.wait_for(0s), std::future_status::ready) << "round " << round;
      auto r = f.get();
      if (r.status.ok()) {
        ++answered;
      } else {
        ASSERT_EQ(r.status.code, StatusCode::kFailed) << r.status.message;
        EXPECT_NE(r.status.message.find("client stopped"), std::string::npos) << r.status.message;
        ++stopped;
      }
    }
  }
  std::printf("[ measured ] %d rounds in %.1f s: %d answered, %d completed by the destructor\n",
              rounds, std::chrono::duration<double>(Clock::now() - start).count(), answered,
              stopped);
  EXPECT_EQ(answered + stopped, 4 * rounds);
}

// Issue 17: one lost request (its first attempt dropped by the replica) is recovered from the
// round trip measured on this client, not after the whole timeout divided by the attempts: the
// resend leaves within 2 x the measured round trip and the request completes within ~3 x.
TEST(Rpc, ALostRequestIsResentAfterTwiceTheMeasuredRoundTripNotTheTimeout) {
  Bus bus;
  bus.Start("echo-slow", {"--test-delay-ms", "150", "--test-drop-first-attempt", "11"});
  dds::Participant participant(bus.Options("client"));
  auto o = EchoOptions();
  o.timeout = 30s;  // before issue 17: the lost request waited 30 s / 3 attempts = 10 s
  EchoClient client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));
  for (std::size_t k = 0; k < 10; ++k) ExpectEcho(MakeRequest(k, 1), client.Submit(MakeRequest(k, 1)).get());
  const double rtt_ms = client.smoothed_round_trip_ms();
  const auto attempt_timeout = client.current_attempt_timeout();
  EXPECT_GE(rtt_ms, 145.0);
  EXPECT_LE(attempt_timeout.count(), 2.0 * rtt_ms) << "srtt " << rtt_ms << " ms";
  const auto t0 = Clock::now();
  auto r = client.Submit(MakeRequest(10, 1)).get();  // request id 11: its first attempt is lost
  const double took_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  ASSERT_EQ(r.request_id, 11u);
  ExpectEcho(MakeRequest(10, 1), r);
  EXPECT_EQ(r.attempts, 2u);
  EXPECT_LE(took_ms, 3.0 * rtt_ms + 50.0) << "srtt " << rtt_ms << " ms";
  EXPECT_EQ(client.counters().resent, 1u);
  std::printf("[ measured ] srtt %.1f ms, attempt timeout %lld ms, lost request answered after %.1f ms\n",
              rtt_ms, static_cast<long long>(attempt_timeout.count()), took_ms);
}

// Issue 17: a replica whose bounded work queue is full answers kBusy at once, without computing,
// and the client sends the request on to the other replica at once: it is not an attempt (no
// retry is used up, nothing times out), and the request is served by the free replica, not
// after the full replica's backlog. echo-full computes one request at a time for 300 ms and lets
// one wait; twelve requests at once send about half its way.
TEST(Rpc, AFullWorkQueueAnswersBusyAndTheNextReplicaServes) {
  Bus bus;
  auto& full = bus.Start("echo-full", {"--queue-depth", "1", "--test-delay-ms", "300"});
  bus.Start("echo-free");
  dds::Participant participant(bus.Options("client"));
  auto o = EchoOptions();
  o.timeout = 20s;
  // Fixed attempt timeouts: the adaptive one, learnt from echo-free's ~1 ms answers, would resend
  // echo-full's 300 ms requests elsewhere, which is not what this test is about.
  o.attempt_timeout = 5s;
  EchoClient client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(2, 10s));
  std::vector<v1::TrimRequest> sent;
  auto futures = SubmitBurst(client, 12, &sent);
  std::map<std::string, int> by_server;
  for (std::size_t k = 0; k < futures.size(); ++k) {
    auto r = futures[k].get();
    ExpectEcho(sent[k], r);
    ++by_server[r.server_instance];
    EXPECT_LE(r.attempts, 1u) << "a kBusy answer used up an attempt";
  }
  auto c = client.counters();
  EXPECT_GE(c.busy, 1u);
  EXPECT_EQ(c.resent + c.timed_out + c.failed, 0u);
  // echo-full computed at most the one it was computing and the one it let wait (and, after its
  // 300 ms, perhaps one more); everything else went to echo-free.
  EXPECT_LE(by_server["echo-full"], 3);
  EXPECT_EQ(by_server["echo-full"] + by_server["echo-free"], 12);
  full.Signal(SIGTERM);
  ASSERT_TRUE(full.WaitFor(5000ms).has_value());
  auto log = ReadFile(bus.logs[0]);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(\((\d+) kShuttingDown, (\d+) kBusy\))"))) << log;
  EXPECT_EQ(static_cast<std::uint64_t>(std::stoi(m[2])), c.busy) << log;
  std::printf("[ measured ] kBusy answers %llu; served by echo-full %d, echo-free %d\n",
              static_cast<unsigned long long>(c.busy), by_server["echo-full"], by_server["echo-free"]);
}

// Issue 17: with no other replica, a kBusy request waits for the full one to free up (it is
// held off about a round trip after each kBusy) and is served within its deadline.
TEST(Rpc, ABusyReplicaWithNoOtherIsTriedAgainUntilItServes) {
  Bus bus;
  bus.Start("echo-only", {"--queue-depth", "1", "--test-delay-ms", "50"});
  dds::Participant participant(bus.Options("client"));
  auto o = EchoOptions();
  o.timeout = 20s;
  EchoClient client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));
  std::vector<v1::TrimRequest> sent;
  auto futures = SubmitBurst(client, 8, &sent);
  for (std::size_t k = 0; k < futures.size(); ++k) ExpectEcho(sent[k], futures[k].get());
  auto c = client.counters();
  EXPECT_GE(c.busy, 1u);
  EXPECT_EQ(c.answered, 8u);
  EXPECT_EQ(c.timed_out + c.failed, 0u);
  std::printf("[ measured ] 8 requests to one replica with a queue of 1: %llu kBusy answers\n",
              static_cast<unsigned long long>(c.busy));
}

// Issue 17: replica choice weighted by the load the replicas publish. Both answer a sequential
// stream at first (no cost known: round-robin); once their NodeStatus carries a per-point cost
// (echo-slow 40 ms, echo-fast ~0), a sequential stream goes to echo-fast, but for the probes that
// keep echo-slow's cost measured (one first attempt after 16 choices without it: 1 or 2 of 30).
TEST(Rpc, ReplicaChoiceFollowsThePublishedPerPointCost) {
  Bus bus;
  bus.Start("echo-slow", {"--test-delay-ms", "40"});
  bus.Start("echo-fast");
  dds::Participant participant(bus.Options("client"));
  EchoClient client(participant, EchoOptions());
  ASSERT_TRUE(client.WaitForReplicas(2, 10s));
  for (std::size_t k = 0; k < 10; ++k) ExpectEcho(MakeRequest(k, 1), client.Submit(MakeRequest(k, 1)).get());
  auto before = client.counters();
  EXPECT_GT(before.answered_per_replica["echo-slow"], 0u);
  EXPECT_GT(before.answered_per_replica["echo-fast"], 0u);
  std::this_thread::sleep_for(2500ms);  // two NodeStatus periods: both publish their cost
  for (std::size_t k = 10; k < 40; ++k) ExpectEcho(MakeRequest(k, 1), client.Submit(MakeRequest(k, 1)).get());
  auto after = client.counters();
  const auto slow = after.answered_per_replica["echo-slow"] - before.answered_per_replica["echo-slow"];
  EXPECT_GE(slow, 1u);
  EXPECT_LE(slow, 2u);
  EXPECT_EQ(after.answered_per_replica["echo-fast"] - before.answered_per_replica["echo-fast"], 30u - slow);
  std::printf("[ measured ] after the costs were published: echo-fast %llu of 30, echo-slow %llu\n",
              static_cast<unsigned long long>(after.answered_per_replica["echo-fast"] -
                                              before.answered_per_replica["echo-fast"]),
              static_cast<unsigned long long>(after.answered_per_replica["echo-slow"] -
                                              before.answered_per_replica["echo-slow"]));
}

// Issue 17: a request reaches only the replica it is addressed to. 100 requests pinned to echo-a:
// echo-b's reader (a ContentFilteredTopic on the target instance, filtered on the writer's side)
// receives none of them — only its own readiness pings — and drops nothing as "for other
// replicas"; echo-a receives all 100 and its pings.
TEST(Rpc, ARequestReachesOnlyTheReplicaItIsAddressedTo) {
  Bus bus;
  auto& a = bus.Start("echo-a");
  auto& b = bus.Start("echo-b");
  dds::Participant participant(bus.Options("client"));
  EchoClient client(participant, EchoOptions());
  ASSERT_TRUE(client.WaitForReplicas(2, 10s));
  std::vector<std::future<EchoClient::Result>> futures;
  for (std::size_t k = 0; k < 100; ++k) futures.push_back(client.Submit(MakeRequest(k, 1), "echo-a"));
  for (auto& f : futures) EXPECT_EQ(f.get().server_instance, "echo-a");
  const auto pings = client.counters().pings;
  a.Signal(SIGTERM);
  b.Signal(SIGTERM);
  ASSERT_TRUE(a.WaitFor(5000ms).has_value());
  ASSERT_TRUE(b.WaitFor(5000ms).has_value());
  const std::regex served(R"(received (\d+) \((\d+) for other replicas)");
  std::smatch m;
  auto log_a = ReadFile(bus.logs[0]);
  ASSERT_TRUE(std::regex_search(log_a, m, served)) << log_a;
  EXPECT_GE(std::stoull(m[1]), 100u);
  EXPECT_EQ(std::stoull(m[2]), 0u);
  const auto received_a = std::stoull(m[1]);
  auto log_b = ReadFile(bus.logs[1]);
  ASSERT_TRUE(std::regex_search(log_b, m, served)) << log_b;
  EXPECT_LE(std::stoull(m[1]), pings) << "echo-b received requests addressed to echo-a";
  EXPECT_EQ(std::stoull(m[2]), 0u);
  std::printf("[ measured ] 100 requests pinned to echo-a: echo-a received %llu, echo-b %s "
              "(client pings in all: %llu)\n",
              static_cast<unsigned long long>(received_a), m[1].str().c_str(),
              static_cast<unsigned long long>(pings));
}

// Issue 17: the target filter and large requests. A request of 256 points with 32-double warm
// starts (~85 kB, fragmented over UDP) reaches its replica and is answered, pinned or not.
TEST(Rpc, AFragmentedRequestPassesTheTargetFilter) {
  Bus bus;
  bus.Start("echo-a");
  bus.Start("echo-b");
  dds::Participant participant(bus.Options("client"));
  EchoClient client(participant, EchoOptions());
  ASSERT_TRUE(client.WaitForReplicas(2, 10s));
  for (std::size_t k = 0; k < 6; ++k) {
    auto request = MakeRequest(k, 256);
    for (auto& p : request.points()) p.warm_start(std::vector<double>(32, 1.0));
    auto r = client.Submit(request, k % 3 == 0 ? std::string() : (k % 3 == 1 ? "echo-a" : "echo-b")).get();
    ExpectEcho(request, r);
  }
  EXPECT_EQ(client.counters().resent, 0u);
}

// Issue 17 (found by the soak): a replica SIGKILLed and restarted under its instance name within
// the participant lease is a new incarnation — the client pings it again before it sends it
// anything (before: it stayed "ready" and requests were written to a reader not yet matched).
TEST(Rpc, AReplicaRestartedUnderItsNameIsPingedAgainAndServes) {
  Bus bus;
  auto& first = bus.Start("echo-r");
  dds::Participant participant(bus.Options("client"));
  EchoClient client(participant, EchoOptions());
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));
  for (std::size_t k = 0; k < 5; ++k) ExpectEcho(MakeRequest(k, 1), client.Submit(MakeRequest(k, 1)).get());
  const auto pings_before = client.counters().pings;
  first.Signal(SIGKILL);
  ASSERT_TRUE(first.WaitFor(5000ms).has_value());
  bus.Start("echo-r");  // same name, new process, well inside the 3 s lease of the old one
  const auto until = Clock::now() + 10s;
  while (Clock::now() < until &&
         !(client.counters().pings > pings_before && client.ReadyReplicas().size() == 1)) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GT(client.counters().pings, pings_before) << "the new incarnation was never pinged";
  for (std::size_t k = 5; k < 25; ++k) ExpectEcho(MakeRequest(k, 1), client.Submit(MakeRequest(k, 1)).get());
  auto c = client.counters();
  EXPECT_EQ(c.failed + c.timed_out, 0u);
  std::printf("[ measured ] restarted under its name: pings %llu -> %llu, resent %llu\n",
              static_cast<unsigned long long>(pings_before), static_cast<unsigned long long>(c.pings),
              static_cast<unsigned long long>(c.resent));
}

TEST(Rpc, DroppedRequestTimesOutWithinTimeoutPlusOneSecondOthersOk) {
  Bus bus;
  bus.Start("echo-drop", {"--test-drop-request", "7"});
  dds::Participant participant(bus.Options("client"));
  auto o = EchoOptions();
  o.timeout = 1500ms;
  EchoClient client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));
  std::vector<v1::TrimRequest> sent;
  std::vector<std::future<EchoClient::Result>> futures;
  auto t0 = Clock::now();
  for (std::size_t k = 0; k < 20; ++k) {
    sent.push_back(MakeRequest(k, 2));
    futures.push_back(client.Submit(sent.back()));
  }
  for (std::size_t k = 0; k < futures.size(); ++k) {
    auto r = futures[k].get();
    if (r.request_id == 7) {
      auto took = Clock::now() - t0;
      EXPECT_EQ(r.status.code, StatusCode::kTimeout) << r.status.message;
      EXPECT_NE(r.status.message.find("request 7"), std::string::npos) << r.status.message;
      EXPECT_LE(took, o.timeout + 1s);
      EXPECT_EQ(r.attempts, o.max_attempts);
    } else {
      ExpectEcho(sent[k], r);
    }
  }
  EXPECT_EQ(client.counters().timed_out, 1u);
}

TEST(Rpc, SigkilledReplicaMidRunEveryRequestAnsweredExactlyOnce) {
  Bus bus;
  auto& victim = bus.Start("echo-victim", {"--test-crash-after", "60", "--test-delay-max-ms", "2"});
  bus.Start("echo-survivor", {"--test-delay-max-ms", "2"});
  dds::Participant participant(bus.Options("client"));
  auto o = EchoOptions();
  o.window = 64;
  o.timeout = 20s;            // outlives the 3 s lease
  o.attempt_timeout = 6s;     // detection comes from the replica set, not from a time-out
  o.max_attempts = 3;
  EchoClient client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(2, 10s));
  std::vector<v1::TrimRequest> sent;
  std::vector<std::future<EchoClient::Result>> futures;
  for (std::size_t k = 0; k < 400; ++k) {
    sent.push_back(MakeRequest(k, 1));
    futures.push_back(client.Submit(sent.back()));
  }
  auto death = victim.WaitFor(20s);
  auto died_at = Clock::now();
  ASSERT_TRUE(death.has_value());
  EXPECT_EQ(*death, 128 + SIGKILL);
  std::set<std::uint64_t> ids;
  for (std::size_t k = 0; k < futures.size(); ++k) {
    auto r = futures[k].get();
    ExpectEcho(sent[k], r);
    EXPECT_TRUE(ids.insert(r.request_id).second) << "request answered twice: " << r.request_id;
  }
  EXPECT_EQ(ids.size(), 400u);
  auto c = client.counters();
  EXPECT_EQ(c.answered, 400u);
  EXPECT_GT(c.resent, 0u);
  EXPECT_GT(c.answered_per_replica["echo-victim"], 0u);
  auto departures = client.departures();
  ASSERT_EQ(departures.count("echo-victim"), 1u);
  auto detect = departures["echo-victim"] - died_at;
  EXPECT_LE(detect, 4s) << "lease 3 s + 1 s";
  std::printf("[ measured ] victim left the replica set %.2f s after SIGKILL; resent %llu, "
              "victim answered %llu\n",
              std::chrono::duration<double>(detect).count(),
              static_cast<unsigned long long>(c.resent),
              static_cast<unsigned long long>(c.answered_per_replica["echo-victim"]));
}

TEST(Rpc, SigtermWithRequestsInFlightAnswersOkOrShuttingDownAndExitsZero) {
  Bus bus;
  auto& replica = bus.Start("echo-term", {"--test-delay-max-ms", "10"});
  dds::Participant participant(bus.Options("client"));
  auto o = EchoOptions();
  o.window = 64;
  o.timeout = 4s;
  EchoClient client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));
  std::vector<std::future<EchoClient::Result>> futures;
  for (std::size_t k = 0; k < 200; ++k) futures.push_back(client.Submit(MakeRequest(k, 1)));
  for (std::size_t k = 0; k < 100; ++k) futures[k].wait();
  auto term_at = Clock::now();
  replica.Signal(SIGTERM);
  std::map<StatusCode, int> by_code;
  int sent_not_ok = 0;
  for (auto& f : futures) {
    auto r = f.get();
    ++by_code[r.status.code];
    if (r.attempts > 0 && r.status.code != StatusCode::kOk &&
        r.status.code != StatusCode::kShuttingDown) {
      ++sent_not_ok;
      ADD_FAILURE() << "a sent request ended " << ToString(r.status.code) << ": " << r.status.message;
    }
    // Never sent: the replica had left, nobody else serves (kUnavailable "no live echo replica").
    if (r.attempts == 0) {
      EXPECT_EQ(r.status.code, StatusCode::kUnavailable) << r.status.message;
    }
  }
  auto code = replica.WaitFor(std::chrono::duration_cast<std::chrono::milliseconds>(
      5s - (Clock::now() - term_at)));
  ASSERT_TRUE(code.has_value()) << "no exit within 5 s of SIGTERM";
  EXPECT_EQ(*code, 0);
  EXPECT_GE(by_code[StatusCode::kOk], 100);
  // The replica's own account: every request it received was answered, and exactly as many
  // kShuttingDown answers reached the client as it sent.
  auto log = ReadFile(bus.logs[0]);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(received (\d+) \((\d+) for other replicas, (\d+) filtered\), answered (\d+) \((\d+) kShuttingDown, (\d+) kBusy\))"))) << log;
  EXPECT_EQ(std::stoi(m[1]) - std::stoi(m[2]) - std::stoi(m[3]), std::stoi(m[4]));
  EXPECT_EQ(std::stoi(m[5]), by_code[StatusCode::kShuttingDown]);
  std::printf("[ measured ] after SIGTERM: kOk %d, kShuttingDown %d, never sent %d\n",
              by_code[StatusCode::kOk], by_code[StatusCode::kShuttingDown],
              by_code[StatusCode::kUnavailable]);
  EXPECT_EQ(sent_not_ok, 0);
}

TEST(Rpc, ServiceFetchesModelByHashOnceThenServesFromCache) {
  Bus bus;
  dds::Participant participant(bus.Options("holder"));
  dds::WorkQueue queue;
  dds::ModelHolder holder(participant, queue, "holder-" + std::to_string(getpid()));
  const std::string text = "# proto-message: hector.doc.Aircraft\nheader { kind: \"aircraft\" }\n";
  auto ref = holder.Add("aircraft", "bo105-test", text);
  bus.Start("echo-models");
  EchoClient client(participant, EchoOptions());
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));
  for (int k = 0; k < 5; ++k) {
    auto req = MakeRequest(static_cast<std::size_t>(k), 1);
    req.aircraft(ref);
    auto r = client.Submit(req).get();
    ASSERT_EQ(r.status.code, StatusCode::kOk) << r.status.message;
    EXPECT_EQ(r.reply->points()[0].flags(), text.size());
    EXPECT_EQ(r.status.message, "model bo105-test (1 fetch(es), " + std::to_string(k) + " hit(s))");
  }
  EXPECT_GE(holder.requests_served(), 1u);
  EXPECT_LE(holder.requests_served(), 2u);  // one fetch; at most one resend of it

  auto unknown = MakeRequest(0, 1);
  v1::ModelRef missing = ref;
  missing.sha256(std::string(64, '0'));
  unknown.aircraft(missing);
  auto r = client.Submit(unknown).get();
  EXPECT_EQ(r.status.code, StatusCode::kUnknownModel) << r.status.message;
  queue.Stop();
}

}  // namespace
}  // namespace hector::test
