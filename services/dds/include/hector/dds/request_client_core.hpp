#pragma once
// The type-independent part of hector's addressed request/reply client (architecture §1): many
// requests in flight over every live replica of a role, correlation by header, readiness ping
// per replica, bounded retries on different replicas with back-off, per-request relative
// timeouts, busy replicas skipped, replicas chosen by the load they publish, counters. Compiled
// once (request_client_core.cpp); RequestClient<…> (request_client.hpp) is the typed shell.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hector/common/status.hpp"
#include "hector/dds/replica_set.hpp"

namespace hector::dds {

class Participant;

struct ClientOptions {
  std::string role;                   // replicas of this role serve the requests
  std::string request_topic;
  std::string reply_topic;
  std::string run_id;                 // empty = a fresh UUID
  std::size_t window = 64;            // requests in flight over all replicas (<= 256, the depth)
  std::chrono::milliseconds timeout{5000};          // per request, relative, all attempts
  /// > 0: every attempt waits this long. 0 (default): adaptive — from the round trips measured
  /// on this client (srtt + 4 rttvar, RFC 6298 style, first attempts only), at least
  /// min_attempt_timeout and at most timeout / max_attempts (also the value before any
  /// measurement); each resend waits twice the previous, the last attempt all that is left.
  std::chrono::milliseconds attempt_timeout{0};
  std::chrono::milliseconds min_attempt_timeout{200};  // below: scheduling noise on a loaded host
  std::uint32_t max_attempts = 3;     // sends per request, each to a different replica if any
  std::chrono::milliseconds backoff{20};            // before a resend, doubled per attempt
  std::chrono::milliseconds ping_interval{200};     // readiness ping repeat until answered
  /// Throws ConfigError on a window outside 1..256, zero attempts or a non-positive timeout.
  void Validate() const;
};

/// Per-client counters (monotonic).
struct ClientCounters {
  std::uint64_t sent = 0;            // request writes, first sends and resends
  std::uint64_t answered = 0;        // requests completed by a reply
  std::uint64_t resent = 0;          // resends after a time-out, a dead replica or kShuttingDown
  std::uint64_t busy = 0;            // kBusy answers (sent on at once; not an attempt)
  std::uint64_t lost_with_replica = 0;  // attempts in flight on a replica that left or restarted
                                        // (resent at once; not counted as attempts)
  std::uint64_t timed_out = 0;       // requests completed kTimeout
  std::uint64_t failed = 0;          // requests completed kFailed (retries exhausted)
  std::uint64_t duplicates = 0;      // replies to an already completed request (dropped)
  std::uint64_t write_failures = 0;
  std::uint64_t pings = 0;
  std::map<std::string, std::uint64_t> sent_per_replica;
  std::map<std::string, std::uint64_t> answered_per_replica;
};

/// How a request ended, handed to its slot exactly once.
struct Completion {
  std::uint64_t request_id = 0;
  Status status;
  std::string server_instance;       // who answered ("" when nobody did)
  std::uint32_t attempts = 0;
};

/// One submitted request as the core sees it. Write() runs outside the core's lock (possibly on
/// the dispatcher thread while another thread completes the request); Complete() runs once,
/// under the lock, with the typed reply (`reply`, owned by the caller, may be moved from) or null.
class RequestSlot {
 public:
  virtual ~RequestSlot() = default;
  virtual bool Write(const RequestHeader& header) = 0;
  virtual void Complete(Completion completion, void* reply) = 0;
};

class RequestClientCore {
 public:
  /// Writes a readiness ping (an empty request) with `header`.
  using PingWriter = std::function<bool(const RequestHeader&)>;

  /// Validates `options` (ConfigError) and subscribes to the role's NodeStatus; Start() begins.
  RequestClientCore(Participant& participant, ClientOptions options);
  /// Stop(): every request still pending completes kFailed "client stopped", once.
  ~RequestClientCore();
  RequestClientCore(const RequestClientCore&) = delete;
  RequestClientCore& operator=(const RequestClientCore&) = delete;

  /// Starts the dispatcher (pings go through `ping`); call once the reply channel exists.
  void Start(PingWriter ping);
  /// Detaches every pending request, joins the dispatcher, then completes them: a reply arriving
  /// later finds nothing pending (a duplicate). Idempotent. Call before the channel goes.
  void Stop();

  /// Queues one request; a non-empty `target` pins it to that replica. Returns its id.
  std::uint64_t Submit(std::shared_ptr<RequestSlot> slot, std::string target);
  /// A reply (header, status, the typed reply for the slot) from the reply listener.
  void OnReply(const ReplyHeader& header, const Status& status, void* reply);

  bool WaitForReplicas(std::size_t n, std::chrono::milliseconds timeout);
  /// "K replica(s) in the node-status set (A ready, B pinged), P ping(s) sent, W write failure(s)".
  std::string ReadinessReport() const;
  std::size_t LiveReplicaCount() const;
  std::vector<std::string> ReadyReplicas() const;
  ClientCounters counters() const;
  const std::string& client_id() const { return client_id_; }
  const ClientOptions& options() const { return options_; }
  std::map<std::string, std::chrono::steady_clock::time_point> departures() const;
  double smoothed_round_trip_ms() const;
  std::chrono::milliseconds current_attempt_timeout() const;

 private:
  using Clock = std::chrono::steady_clock;

  struct Pending {
    std::uint64_t id = 0;
    std::shared_ptr<RequestSlot> slot;
    Clock::time_point submitted, deadline, not_before, attempt_deadline, attempt_sent;
    std::uint32_t attempts = 0;
    bool in_flight = false;
    std::string target;
    std::string pinned;  // non-empty: only this replica may answer
    std::vector<std::string> tried;
    std::string last_problem;
  };

  struct ReplicaState {
    bool ready = false;
    std::uint64_t ping_id = 0;        // outstanding ping (0 = none)
    Clock::time_point ping_sent{};
    std::size_t in_flight = 0;        // this client's requests on it
    Clock::time_point busy_until{};   // answered kBusy: not chosen before (a reply clears it)
    ReplicaInfo published;            // its last NodeStatus load
    std::size_t last_chosen = 0;      // the choice (rr_) that last picked it
  };

  /// A request or ping to write once the lock is released (DDS writes never hold mutex_: a
  /// blocking write would stall the reply listener, which needs the lock).
  struct Outgoing {
    std::uint64_t id = 0;
    std::uint32_t attempts = 0;  // the attempt this write is (0 for a ping)
    std::string target;
    RequestHeader header;
    std::shared_ptr<RequestSlot> slot;  // null for a ping
  };
  enum class SendOutcome { kSent, kRequeued, kNoReplica, kGone };

  void WriteAll(std::vector<Outgoing>& out);
  std::chrono::milliseconds AttemptTimeoutLocked(std::uint32_t attempt) const;
  void SampleRoundTripLocked(Clock::duration rtt);
  std::size_t ReadyCountLocked() const;
  void Complete(Pending& p, Status status, void* reply = nullptr, std::string server = "");
  void ReleaseTarget(Pending& p);
  /// A reply that ends request `it`: the window, the counters, the slot, the pending entry.
  void CompleteAnsweredLocked(std::map<std::uint64_t, Pending>::iterator it, const Status& status,
                              void* reply, const std::string& server);
  static std::string TriedList(const Pending& p);
  void Retry(std::uint64_t id, Pending& p, const std::string& why, Clock::time_point now);
  void RequeueAfterBusy(std::uint64_t id, Pending& p, const std::string& server, Clock::time_point now);
  RequestHeader MakeHeader(std::uint64_t id, std::uint32_t attempt, const std::string& target,
                           Clock::time_point deadline, Clock::time_point now) const;
  std::optional<std::string> Choose(const Pending& p, Clock::time_point now);
  void RefreshReplicasLocked(Clock::time_point now, std::vector<Outgoing>* out);
  SendOutcome SendLocked(std::uint64_t id, Clock::time_point now, std::vector<Outgoing>* out);
  void Run();
  std::chrono::milliseconds RefreshPeriodLocked() const;
  Clock::time_point NextWakeLocked(Clock::time_point last_refresh, Clock::time_point now) const;

  ClientOptions options_;
  std::string client_id_;
  ReplicaSet replicas_;
  PingWriter ping_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable ready_cv_;
  std::map<std::uint64_t, Pending> pending_;
  std::deque<std::uint64_t> queue_;
  std::map<std::string, ReplicaState> replicas_state_;
  std::map<std::string, Clock::time_point> departures_;
  std::size_t in_flight_ = 0;
  std::uint64_t next_id_ = 0;     // requests: 1, 2, 3 ... in submission order
  std::uint64_t next_ping_ = 0;   // pings: kPingIdBit | n, a separate id space
  static constexpr std::uint64_t kPingIdBit = 1ULL << 63;
  std::size_t rr_ = 0;
  ClientCounters counters_;
  bool stop_ = false;  // Stop() was called: no dispatcher, no new request
  bool wake_ = false;  // set (under mutex_) by anything that gives the dispatcher work
  // The dispatcher's wait: a change that only adds a deadline notifies it when that deadline
  // comes before the one it sleeps until (while it runs it re-plans anyway).
  bool dispatcher_waiting_ = false;
  Clock::time_point planned_wake_{};
  bool WakesDispatcherLocked(Clock::time_point when) const;
  bool adaptive_ = true;
  std::chrono::milliseconds max_attempt_timeout_{0};
  double srtt_ms_ = 0.0, rttvar_ms_ = 0.0;
  std::uint64_t rtt_samples_ = 0;
  std::thread thread_;
};

}  // namespace hector::dds
