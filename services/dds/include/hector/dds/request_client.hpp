#pragma once
// The client end of hector's addressed request/reply (architecture §1): many requests in flight
// over every live replica of a role, correlation by header, readiness ping per replica, bounded
// retries on different replicas with backoff, per-request relative timeouts, counters.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "hector/common/identity.hpp"
#include "hector/common/status.hpp"
#include "hector/dds/convert.hpp"
#include "hector/dds/replica_set.hpp"
#include "hector/dds/rpc_channel.hpp"

namespace hector::dds {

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
  std::uint64_t timed_out = 0;       // requests completed kTimeout
  std::uint64_t failed = 0;          // requests completed kFailed (retries exhausted)
  std::uint64_t duplicates = 0;      // replies to an already completed request (dropped)
  std::uint64_t write_failures = 0;
  std::uint64_t pings = 0;
  std::map<std::string, std::uint64_t> sent_per_replica;
  std::map<std::string, std::uint64_t> answered_per_replica;
};

template <class Reply>
struct CallResult {
  std::uint64_t request_id = 0;
  Status status;                     // the reply's status, or kTimeout / kFailed / kUnavailable
  std::optional<Reply> reply;
  std::string server_instance;       // who answered ("" when nobody did)
  std::uint32_t attempts = 0;
};

template <class Request, class RequestPubSub, class Reply, class ReplyPubSub>
class RequestClient {
 public:
  using Result = CallResult<Reply>;

  RequestClient(Participant& participant, ClientOptions options)
      : options_(std::move(options)),
        client_id_(RandomUuid()),
        replicas_(participant, options_.role),
        channel_(participant, options_.request_topic, options_.reply_topic,
                 [this](Reply&& r) { OnReply(std::move(r)); }) {
    options_.Validate();
    if (options_.run_id.empty()) options_.run_id = RandomUuid();
    adaptive_ = options_.attempt_timeout.count() <= 0;
    max_attempt_timeout_ = options_.timeout / static_cast<int>(options_.max_attempts);
    if (adaptive_) options_.attempt_timeout = max_attempt_timeout_;
    thread_ = std::thread([this] { Run(); });
  }

  ~RequestClient() {
    // Detach every pending request under the lock, then complete it: a reply arriving while the
    // channel is still up finds nothing pending (a duplicate), so no promise is set twice.
    std::map<std::uint64_t, Pending> detached;
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
      wake_ = true;
      detached.swap(pending_);
      queue_.clear();
    }
    cv_.notify_all();
    thread_.join();
    for (auto& [id, p] : detached) {
      Complete(p, {StatusCode::kFailed, "client stopped before request " + std::to_string(id) +
                                            " was answered"});
    }
  }

  RequestClient(const RequestClient&) = delete;
  RequestClient& operator=(const RequestClient&) = delete;

  /// Queues one request (its header is filled here) and returns its result-to-be. A non-empty
  /// `target` pins it to that replica (every attempt goes there; it waits for that replica to be
  /// ready, up to the timeout): commands about state one replica holds, e.g. a job.
  std::future<Result> Submit(Request request, std::string target = {}) {
    std::vector<Outgoing> out;
    std::future<Result> f;
    {
      std::lock_guard lock(mutex_);
      auto id = ++next_id_;
      auto& p = pending_[id];
      p.id = id;
      p.pinned = std::move(target);
      p.request = std::move(request);
      p.submitted = Clock::now();
      p.deadline = p.submitted + options_.timeout;
      p.not_before = p.submitted;
      f = p.promise.get_future();
      if (queue_.empty() && in_flight_ < options_.window) {
        // Window open and nobody waiting ahead: send from the caller's thread (one thread
        // wake-up less per request than going through the dispatcher).
        SendLocked(id, p.submitted, &out);
      } else {
        queue_.push_back(id);
      }
      Wake();  // the dispatcher re-plans: a queued request, or a new attempt deadline
    }
    cv_.notify_all();
    WriteAll(out);
    return f;
  }

  /// Submits every request (at most `window` in flight) and waits for all; results in order.
  std::vector<Result> Call(std::vector<Request> requests) {
    std::vector<std::future<Result>> futures;
    futures.reserve(requests.size());
    for (auto& r : requests) futures.push_back(Submit(std::move(r)));
    std::vector<Result> out;
    out.reserve(futures.size());
    for (auto& f : futures) out.push_back(f.get());
    return out;
  }

  /// Blocks until at least `n` replicas answered their readiness ping, or the timeout.
  bool WaitForReplicas(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return ready_cv_.wait_for(lock, timeout, [&] { return ReadyCountLocked() >= n; });
  }

  /// Replicas in the live set (ready or still being pinged).
  std::size_t LiveReplicaCount() const {
    std::lock_guard lock(mutex_);
    return replicas_state_.size();
  }

  std::vector<std::string> ReadyReplicas() const {
    std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [id, r] : replicas_state_) {
      if (r.ready) out.push_back(id);
    }
    return out;
  }

  ClientCounters counters() const {
    std::lock_guard lock(mutex_);
    return counters_;
  }
  const std::string& client_id() const { return client_id_; }
  const ClientOptions& options() const { return options_; }
  /// The first time each replica was seen to leave the live set (steady clock).
  std::map<std::string, std::chrono::steady_clock::time_point> departures() const {
    std::lock_guard lock(mutex_);
    return departures_;
  }

 private:
  using Clock = std::chrono::steady_clock;

  struct Pending {
    std::uint64_t id = 0;
    Request request;
    std::promise<Result> promise;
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
    std::size_t in_flight = 0;
  };

  /// A request or ping to write once the lock is released (DDS writes never hold mutex_: a
  /// blocking write would stall the reply listener, which needs the lock).
  struct Outgoing {
    std::uint64_t id = 0;
    std::uint32_t attempts = 0;  // the attempt this write is (0 for a ping)
    std::string target;
    Request request;
  };

  /// Sets the dispatcher's wake-up flag (under mutex_; the caller notifies cv_).
  void Wake() { wake_ = true; }

  /// Writes `out` outside the lock; a failed write puts its request back in the queue.
  void WriteAll(std::vector<Outgoing>& out) {
    for (auto& o : out) {
      if (channel_.Write(o.request)) continue;
      std::lock_guard lock(mutex_);
      ++counters_.write_failures;
      if (o.attempts == 0) continue;  // a ping: the next refresh pings again
      auto it = pending_.find(o.id);
      if (it == pending_.end()) continue;
      auto& p = it->second;
      if (!p.in_flight || p.target != o.target || p.attempts != o.attempts) continue;
      ReleaseTarget(p);
      --p.attempts;
      --counters_.sent;
      --counters_.sent_per_replica[o.target];
      if (!p.tried.empty()) p.tried.pop_back();
      p.not_before = Clock::now() + options_.backoff;
      queue_.push_back(o.id);
      Wake();
      cv_.notify_all();
    }
    out.clear();
  }

  /// The wait of attempt `attempt` (1-based): fixed, or the adaptive timeout doubled per
  /// resend, bounded by [min_attempt_timeout, timeout / max_attempts].
  std::chrono::milliseconds AttemptTimeoutLocked(std::uint32_t attempt) const {
    if (!adaptive_) return options_.attempt_timeout;
    auto base = max_attempt_timeout_;
    if (rtt_samples_ > 0) {
      const double rto_ms = srtt_ms_ + 4.0 * rttvar_ms_;
      base = std::chrono::milliseconds(static_cast<long long>(std::ceil(rto_ms)));
    }
    base = std::clamp(base, std::min(options_.min_attempt_timeout, max_attempt_timeout_),
                      max_attempt_timeout_);
    const std::chrono::milliseconds scaled = base * (1LL << std::min<std::uint32_t>(attempt - 1, 10));
    return std::min(max_attempt_timeout_, scaled);
  }

  void SampleRoundTripLocked(Clock::duration rtt) {
    const double ms = std::chrono::duration<double, std::milli>(rtt).count();
    if (rtt_samples_++ == 0) {
      srtt_ms_ = ms;
      rttvar_ms_ = ms / 2.0;
    } else {
      rttvar_ms_ = 0.75 * rttvar_ms_ + 0.25 * std::abs(srtt_ms_ - ms);
      srtt_ms_ = 0.875 * srtt_ms_ + 0.125 * ms;
    }
  }

 public:
  /// The smoothed round trip measured so far (ms; 0 before the first reply) and the attempt
  /// timeout a first attempt would get now.
  double smoothed_round_trip_ms() const {
    std::lock_guard lock(mutex_);
    return srtt_ms_;
  }
  std::chrono::milliseconds current_attempt_timeout() const {
    std::lock_guard lock(mutex_);
    return AttemptTimeoutLocked(1);
  }

 private:
  std::size_t ReadyCountLocked() const {
    std::size_t n = 0;
    for (const auto& [id, r] : replicas_state_) n += r.ready ? 1 : 0;
    return n;
  }

  void Complete(Pending& p, Status status, std::optional<Reply> reply = std::nullopt,
                std::string server = "") {
    Result r;
    r.request_id = p.id;
    r.status = std::move(status);
    r.reply = std::move(reply);
    r.server_instance = std::move(server);
    r.attempts = p.attempts;
    p.promise.set_value(std::move(r));
  }

  void ReleaseTarget(Pending& p) {
    if (!p.in_flight) return;
    p.in_flight = false;
    auto it = replicas_state_.find(p.target);
    if (it != replicas_state_.end() && it->second.in_flight > 0) --it->second.in_flight;
    --in_flight_;
  }

  std::string TriedList(const Pending& p) const {
    std::string s;
    for (const auto& t : p.tried) s += (s.empty() ? "" : ", ") + t;
    return s.empty() ? "none" : s;
  }

  /// A failed attempt: resend (to another replica if possible) or complete the request.
  void Retry(std::uint64_t id, Pending& p, const std::string& why, Clock::time_point now) {
    ReleaseTarget(p);
    p.last_problem = why;
    if (p.attempts >= options_.max_attempts) {
      ++counters_.failed;
      Complete(p, {StatusCode::kFailed, "request " + std::to_string(id) + " of client " +
                                            client_id_ + " failed after " +
                                            std::to_string(p.attempts) + " attempt(s) on " +
                                            TriedList(p) + ": " + why});
      pending_.erase(id);
      return;
    }
    auto backoff = options_.backoff * (1 << std::min<std::uint32_t>(p.attempts - 1, 8));
    p.not_before = now + backoff;
    ++counters_.resent;
    queue_.push_front(id);
    Wake();
  }

  void OnReply(Reply&& reply) {
    const auto& h = reply.header();
    if (h.request().client_id() != client_id_) return;  // another client's reply
    std::lock_guard lock(mutex_);
    auto id = h.request().request_id();
    // A readiness ping?
    for (auto& [name, r] : replicas_state_) {
      if (r.ping_id != 0 && r.ping_id == id) {
        r.ping_id = 0;
        if (!r.ready) {
          r.ready = true;
          ready_cv_.notify_all();
        }
        Wake();
        cv_.notify_all();
        return;
      }
    }
    auto it = pending_.find(id);
    if (it == pending_.end()) {
      ++counters_.duplicates;
      return;
    }
    auto& p = it->second;
    auto status = FromWire(reply.status());
    if (status.code == StatusCode::kShuttingDown || status.code == StatusCode::kTimeout) {
      // The replica could not compute it: another replica may (bounded by max_attempts). The
      // request may already wait for a resend (its replica left the set before this answer).
      bool other = false;
      for (const auto& [name, r] : replicas_state_) other |= r.ready && name != h.server_instance();
      if (!other && status.code == StatusCode::kShuttingDown) {
        // Nobody else can serve it: a kShuttingDown answer is the final word.
        ReleaseTarget(p);
        queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
        ++counters_.answered;
        ++counters_.answered_per_replica[h.server_instance()];
        Complete(p, status, std::move(reply), h.server_instance());
        pending_.erase(it);
      } else if (p.in_flight && p.target == h.server_instance() &&
                 h.request().attempt() + 1 == p.attempts) {
        // Only the answer to the attempt in flight: a late kTimeout of an earlier attempt (that
        // replica was busy, the client resent meanwhile) says nothing about the current one.
        Retry(id, p, h.server_instance() + " answered " + std::string(ToString(status.code)),
              Clock::now());
      }
      Wake();
      cv_.notify_all();
      return;
    }
    if (p.attempts == 1 && h.request().attempt() == 0 && p.in_flight &&
        p.target == h.server_instance()) {
      SampleRoundTripLocked(Clock::now() - p.attempt_sent);  // never a resent one (Karn)
    }
    ReleaseTarget(p);
    queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
    ++counters_.answered;
    ++counters_.answered_per_replica[h.server_instance()];
    std::string server = h.server_instance();
    Complete(p, status, std::move(reply), server);
    pending_.erase(it);
    Wake();  // the window has room again
    cv_.notify_all();
  }

  Request MakeRequest(const Request& base, std::uint64_t id, std::uint32_t attempt,
                      const std::string& target, Clock::time_point deadline, Clock::time_point now) {
    Request r = base;
    RequestHeader h;
    h.run_id = options_.run_id;
    h.client_id = client_id_;
    h.request_id = id;
    h.attempt = attempt;
    h.target_instance = target;
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
    h.timeout_ms = static_cast<std::uint32_t>(std::max<long long>(left, 1));
    r.header(ToWire(h));
    return r;
  }

  /// Chooses a ready replica for `p`: its pinned replica if any, else untried first, then the
  /// least loaded.
  std::optional<std::string> Choose(const Pending& p) {
    if (!p.pinned.empty()) {
      auto it = replicas_state_.find(p.pinned);
      if (it == replicas_state_.end() || !it->second.ready) return std::nullopt;
      return p.pinned;
    }
    std::optional<std::string> best;
    std::size_t best_load = 0;
    bool best_untried = false;
    // Rotate the start so equal loads spread round-robin.
    std::vector<std::string> names;
    for (const auto& [name, r] : replicas_state_) {
      if (r.ready) names.push_back(name);
    }
    if (names.empty()) return std::nullopt;
    std::rotate(names.begin(), names.begin() + static_cast<long>(rr_++ % names.size()), names.end());
    for (const auto& name : names) {
      bool untried = std::find(p.tried.begin(), p.tried.end(), name) == p.tried.end();
      auto load = replicas_state_[name].in_flight;
      if (!best || (untried && !best_untried) || (untried == best_untried && load < best_load)) {
        best = name;
        best_load = load;
        best_untried = untried;
      }
    }
    return best;
  }

  void RefreshReplicasLocked(Clock::time_point now, std::vector<Outgoing>* out) {
    auto live = replicas_.Poll();
    std::set<std::string> live_set(live.begin(), live.end());
    for (const auto& name : live) {
      if (replicas_state_.count(name) == 0) replicas_state_[name] = ReplicaState{};
    }
    for (auto it = replicas_state_.begin(); it != replicas_state_.end();) {
      if (live_set.count(it->first) != 0) {
        ++it;
        continue;
      }
      departures_.emplace(it->first, now);
      // Every request in flight on a departed replica is resent at once.
      std::string gone = it->first;
      it = replicas_state_.erase(it);
      std::vector<std::uint64_t> orphans;
      for (auto& [id, p] : pending_) {
        if (p.in_flight && p.target == gone) orphans.push_back(id);
      }
      for (auto id : orphans) {
        auto& p = pending_[id];
        p.in_flight = false;
        --in_flight_;
        Retry(id, p, gone + " left the replica set", now);
      }
    }
    // Readiness pings (also proves the reply path matched, fastdds-notes #2).
    for (auto& [name, r] : replicas_state_) {
      if (r.ready) continue;
      if (r.ping_id == 0 || now - r.ping_sent >= options_.ping_interval) {
        r.ping_id = kPingIdBit | ++next_ping_;
        r.ping_sent = now;
        Outgoing o;
        o.id = r.ping_id;
        o.target = name;
        o.request = MakeRequest(Request{}, r.ping_id, 0, name, now + options_.ping_interval, now);
        ++counters_.pings;
        out->push_back(std::move(o));
      }
    }
  }

  enum class SendOutcome { kSent, kRequeued, kNoReplica, kGone };

  /// Sends (or requeues) request `id`, popped from the queue by the caller.
  SendOutcome SendLocked(std::uint64_t id, Clock::time_point now, std::vector<Outgoing>* out) {
    auto it = pending_.find(id);
    if (it == pending_.end()) return SendOutcome::kGone;
    auto& p = it->second;
    if (p.in_flight) return SendOutcome::kGone;
    auto target = Choose(p);
    if (!target || p.not_before > now) {
      queue_.push_back(id);
      // A pinned request waiting for its replica does not hold back the others.
      return target || !p.pinned.empty() ? SendOutcome::kRequeued : SendOutcome::kNoReplica;
    }
    ++p.attempts;
    p.target = *target;
    p.tried.push_back(*target);
    p.attempt_sent = now;
    p.attempt_deadline = p.attempts >= options_.max_attempts
                             ? p.deadline  // the last attempt: all that is left
                             : std::min(p.deadline, now + AttemptTimeoutLocked(p.attempts));
    // The attempt's own deadline travels in the request: a replica that gets to it later (after
    // the client has resent it elsewhere) answers kTimeout instead of computing it twice.
    Outgoing o;
    o.id = id;
    o.attempts = p.attempts;
    o.target = *target;
    o.request = MakeRequest(p.request, id, p.attempts - 1, *target, p.attempt_deadline, now);
    out->push_back(std::move(o));
    p.in_flight = true;
    ++in_flight_;
    ++replicas_state_[*target].in_flight;
    ++counters_.sent;
    ++counters_.sent_per_replica[*target];
    return SendOutcome::kSent;
  }

  /// The dispatcher: expires attempts and requests, resends, pings new replicas and fills the
  /// window; it sleeps until the next deadline, back-off or replica refresh, or until woken (a
  /// submit, a reply, a failed write).
  void Run() {
    std::vector<Outgoing> out;
    auto last_refresh = Clock::time_point{};
    std::unique_lock lock(mutex_);
    while (!stop_) {
      wake_ = false;
      auto now = Clock::now();
      if (now - last_refresh >= RefreshPeriodLocked()) {
        RefreshReplicasLocked(now, &out);
        last_refresh = now;
      }
      // Expired attempts and requests.
      std::vector<std::uint64_t> expired;
      for (auto& [id, p] : pending_) {
        if (now >= p.deadline || (p.in_flight && now >= p.attempt_deadline)) expired.push_back(id);
      }
      for (auto id : expired) {
        auto& p = pending_[id];
        if (now >= p.deadline) {
          ReleaseTarget(p);
          queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
          ++counters_.timed_out;
          std::string why = p.attempts == 0
                                ? (p.pinned.empty() ? "no live " + options_.role + " replica"
                                                    : p.pinned + " is not live")
                                : std::to_string(p.attempts) + " attempt(s) on " + TriedList(p);
          Complete(p, {p.attempts == 0 ? StatusCode::kUnavailable : StatusCode::kTimeout,
                       "request " + std::to_string(id) + " of client " + client_id_ +
                           ": no reply within " + std::to_string(options_.timeout.count()) +
                           " ms (" + why + ")"});
          pending_.erase(id);
        } else {
          Retry(id, p, "no reply from " + p.target + " within " +
                           std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                              p.attempt_deadline - p.attempt_sent)
                                              .count()) +
                           " ms", now);
        }
      }
      // Send while the window has room.
      std::size_t scanned = 0, n = queue_.size();
      while (in_flight_ < options_.window && scanned < n && !queue_.empty()) {
        auto id = queue_.front();
        queue_.pop_front();
        ++scanned;
        if (SendLocked(id, now, &out) == SendOutcome::kNoReplica) break;
      }
      if (!out.empty()) {
        lock.unlock();
        WriteAll(out);
        lock.lock();
        if (wake_) continue;  // a failed write requeued a request, or a reply came meanwhile
      }
      const auto next = NextWakeLocked(last_refresh, now);
      cv_.wait_until(lock, next, [this] { return stop_ || wake_; });
    }
  }

  /// How often the live replica set is polled: often while anything waits on it (requests,
  /// replicas not yet ready), rarely when idle.
  std::chrono::milliseconds RefreshPeriodLocked() const {
    bool unready = false;
    for (const auto& [name, r] : replicas_state_) unready |= !r.ready;
    return pending_.empty() && !unready ? std::chrono::milliseconds(100)
                                        : std::chrono::milliseconds(10);
  }

  /// The earliest of: the next replica refresh, every request deadline, every in-flight
  /// attempt's deadline and every queued request's back-off end still to come. (A queued request
  /// already due waits for what it lacks — a ready replica or room in the window — and whatever
  /// brings that wakes the dispatcher: a refresh, a ping answer, a reply.)
  Clock::time_point NextWakeLocked(Clock::time_point last_refresh, Clock::time_point now) const {
    auto next = last_refresh + RefreshPeriodLocked();
    for (const auto& [id, p] : pending_) {
      next = std::min(next, p.deadline);
      if (p.in_flight) next = std::min(next, p.attempt_deadline);
    }
    for (auto id : queue_) {
      auto it = pending_.find(id);
      if (it != pending_.end() && it->second.not_before > now) {
        next = std::min(next, it->second.not_before);
      }
    }
    return next;
  }

  ClientOptions options_;
  std::string client_id_;
  ReplicaSet replicas_;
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
  bool stop_ = false;
  bool wake_ = false;  // set (under mutex_) by anything that gives the dispatcher work
  bool adaptive_ = true;
  std::chrono::milliseconds max_attempt_timeout_{0};
  double srtt_ms_ = 0.0, rttvar_ms_ = 0.0;
  std::uint64_t rtt_samples_ = 0;
  RpcChannel<Request, RequestPubSub, Reply, ReplyPubSub> channel_;
  std::thread thread_;
};

}  // namespace hector::dds
