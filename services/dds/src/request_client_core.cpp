#include "hector/dds/request_client_core.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "hector/common/errors.hpp"
#include "hector/common/identity.hpp"

namespace hector::dds {

void ClientOptions::Validate() const {
  if (window < 1 || window > 256) {
    throw ConfigError({"client"}, "window", std::to_string(window),
                      "1 <= window <= 256 (the rpc history depth)");
  }
  if (max_attempts < 1) {
    throw ConfigError({"client"}, "max_attempts", std::to_string(max_attempts), "max_attempts >= 1");
  }
  if (timeout.count() <= 0) {
    throw ConfigError({"client"}, "timeout_ms", std::to_string(timeout.count()), "timeout > 0");
  }
  if (attempt_timeout.count() < 0 || min_attempt_timeout.count() <= 0) {
    throw ConfigError({"client"}, "attempt_timeout_ms", std::to_string(attempt_timeout.count()),
                      "attempt_timeout >= 0 (0 = adaptive) and min_attempt_timeout > 0");
  }
  if (role.empty() || request_topic.empty() || reply_topic.empty()) {
    throw ConfigError({"client"}, "role/topics", role, "role and both topic names must be set");
  }
}

namespace {
/// A replica this much slower per point than the fastest candidate (by its published cost) is
/// weighted by the ratio; below it the costs count as equal (measurement noise, request mix).
constexpr double kCostRatioThreshold = 1.25;
/// A ready replica no choice picked in this many gets the next one (a probe): its published cost
/// is measured on the requests it serves, so without probes a replica whose first requests were
/// expensive (cold starts) would look slow, and get nothing, for the rest of the run.
constexpr std::size_t kProbeAfterChoices = 16;
}  // namespace

RequestClientCore::RequestClientCore(Participant& participant, ClientOptions options)
    : options_((options.Validate(), std::move(options))),
      client_id_(RandomUuid()),
      replicas_(participant, options_.role) {
  if (options_.run_id.empty()) options_.run_id = RandomUuid();
  adaptive_ = options_.attempt_timeout.count() <= 0;
  max_attempt_timeout_ = options_.timeout / static_cast<int>(options_.max_attempts);
  if (adaptive_) options_.attempt_timeout = max_attempt_timeout_;
}

RequestClientCore::~RequestClientCore() { Stop(); }

void RequestClientCore::Start(PingWriter ping) {
  std::lock_guard lock(mutex_);
  if (thread_.joinable() || stop_) return;
  ping_ = std::move(ping);
  thread_ = std::thread([this] { Run(); });
}

void RequestClientCore::Stop() {
  std::map<std::uint64_t, Pending> detached;
  {
    std::lock_guard lock(mutex_);
    if (stop_) return;
    stop_ = true;
    wake_ = true;
    detached.swap(pending_);
    queue_.clear();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  for (auto& [id, p] : detached) {
    Complete(p, {StatusCode::kFailed, "client stopped before request " + std::to_string(id) +
                                          " was answered"});
  }
}

std::uint64_t RequestClientCore::Submit(std::shared_ptr<RequestSlot> slot, std::string target) {
  std::vector<Outgoing> out;
  std::uint64_t id = 0;
  bool notify = true;
  {
    std::lock_guard lock(mutex_);
    id = ++next_id_;
    if (stop_) {
      Pending p;
      p.id = id;
      p.slot = std::move(slot);
      Complete(p, {StatusCode::kFailed, "client stopped before request " + std::to_string(id) +
                                            " was sent"});
      return id;
    }
    auto& p = pending_[id];
    p.id = id;
    p.pinned = std::move(target);
    p.slot = std::move(slot);
    p.submitted = Clock::now();
    p.deadline = p.submitted + options_.timeout;
    p.not_before = p.submitted;
    if (queue_.empty() && in_flight_ < options_.window) {
      // Window open and nobody waiting ahead: send from the caller's thread (one thread
      // wake-up less per request than going through the dispatcher), and wake the dispatcher
      // only if this attempt ends before it would wake anyway.
      SendLocked(id, p.submitted, &out);
      notify = !p.in_flight || WakesDispatcherLocked(p.attempt_deadline);
    } else {
      queue_.push_back(id);
    }
    if (notify) wake_ = true;  // the dispatcher re-plans: a queued request, or an earlier deadline
  }
  if (notify) cv_.notify_all();
  WriteAll(out);
  return id;
}

bool RequestClientCore::WaitForReplicas(std::size_t n, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return ready_cv_.wait_for(lock, timeout, [&] { return ReadyCountLocked() >= n; });
}

std::string RequestClientCore::ReadinessReport() const {
  std::lock_guard lock(mutex_);
  std::string ready, waiting;
  for (const auto& [id, r] : replicas_state_) {
    std::string& list = r.ready ? ready : waiting;
    list += (list.empty() ? "" : ", ") + id;
  }
  return std::to_string(replicas_state_.size()) + " replica(s) in the node-status set (ready: " +
         (ready.empty() ? "none" : ready) + "; pinged, no answer: " + (waiting.empty() ? "none" : waiting) + "), " +
         std::to_string(counters_.pings) + " ping(s) sent, " + std::to_string(counters_.write_failures) +
         " write failure(s)";
}

std::size_t RequestClientCore::LiveReplicaCount() const {
  std::lock_guard lock(mutex_);
  return replicas_state_.size();
}

std::vector<std::string> RequestClientCore::ReadyReplicas() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [id, r] : replicas_state_) {
    if (r.ready) out.push_back(id);
  }
  return out;
}

ClientCounters RequestClientCore::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

std::map<std::string, std::chrono::steady_clock::time_point> RequestClientCore::departures() const {
  std::lock_guard lock(mutex_);
  return departures_;
}

double RequestClientCore::smoothed_round_trip_ms() const {
  std::lock_guard lock(mutex_);
  return srtt_ms_;
}

std::chrono::milliseconds RequestClientCore::current_attempt_timeout() const {
  std::lock_guard lock(mutex_);
  return AttemptTimeoutLocked(1);
}

void RequestClientCore::WriteAll(std::vector<Outgoing>& out) {
  for (auto& o : out) {
    const bool written = o.slot ? o.slot->Write(o.header) : (ping_ && ping_(o.header));
    if (written) continue;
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
    wake_ = true;
    cv_.notify_all();
  }
  out.clear();
}

std::chrono::milliseconds RequestClientCore::AttemptTimeoutLocked(std::uint32_t attempt) const {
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

void RequestClientCore::SampleRoundTripLocked(Clock::duration rtt) {
  const double ms = std::chrono::duration<double, std::milli>(rtt).count();
  if (rtt_samples_++ == 0) {
    srtt_ms_ = ms;
    rttvar_ms_ = ms / 2.0;
  } else {
    rttvar_ms_ = 0.75 * rttvar_ms_ + 0.25 * std::abs(srtt_ms_ - ms);
    srtt_ms_ = 0.875 * srtt_ms_ + 0.125 * ms;
  }
}

std::size_t RequestClientCore::ReadyCountLocked() const {
  std::size_t n = 0;
  for (const auto& [id, r] : replicas_state_) n += r.ready ? 1 : 0;
  return n;
}

void RequestClientCore::Complete(Pending& p, Status status, void* reply, std::string server) {
  if (!p.slot) return;
  Completion c;
  c.request_id = p.id;
  c.status = std::move(status);
  c.server_instance = std::move(server);
  c.attempts = p.attempts;
  auto slot = std::move(p.slot);  // once: the slot is gone from the pending entry
  slot->Complete(std::move(c), reply);
}

void RequestClientCore::ReleaseTarget(Pending& p) {
  if (!p.in_flight) return;
  p.in_flight = false;
  auto it = replicas_state_.find(p.target);
  if (it != replicas_state_.end() && it->second.in_flight > 0) --it->second.in_flight;
  --in_flight_;
}

std::string RequestClientCore::TriedList(const Pending& p) {
  std::string s;
  for (const auto& t : p.tried) s += (s.empty() ? "" : ", ") + t;
  return s.empty() ? "none" : s;
}

void RequestClientCore::Retry(std::uint64_t id, Pending& p, const std::string& why,
                              Clock::time_point now) {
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
  auto backoff = options_.backoff * (1 << std::min<std::uint32_t>(p.attempts > 0 ? p.attempts - 1 : 0, 8));
  p.not_before = now + backoff;
  ++counters_.resent;
  queue_.push_front(id);
  wake_ = true;
}

void RequestClientCore::RequeueAfterBusy(std::uint64_t id, Pending& p, const std::string& server,
                                         Clock::time_point now) {
  // Nothing was computed: not an attempt. The replica is skipped for about one round trip (or
  // until it answers something else), and the request goes out again at once — to another
  // replica if one is free, else to the first that frees up, within the request's deadline.
  ++counters_.busy;
  ReleaseTarget(p);
  --p.attempts;  // the write still counts in `sent`
  p.last_problem = server + " answered kBusy (work queue full)";
  const double hold_ms = rtt_samples_ > 0 ? std::clamp(srtt_ms_, 5.0, 50.0) : 20.0;
  auto r = replicas_state_.find(server);
  if (r != replicas_state_.end()) {
    r->second.busy_until = now + std::chrono::microseconds(static_cast<long long>(hold_ms * 1000.0));
  }
  p.not_before = now;
  queue_.push_front(id);
  wake_ = true;
}

void RequestClientCore::OnReply(const ReplyHeader& h, const Status& status, void* reply) {
  if (h.request.client_id != client_id_) return;  // another client's reply
  std::lock_guard lock(mutex_);
  const auto id = h.request.request_id;
  const auto now = Clock::now();
  // A readiness ping? (Any answer, kBusy included, proves the reply path.)
  for (auto& [name, r] : replicas_state_) {
    if (r.ping_id != 0 && r.ping_id == id) {
      r.ping_id = 0;
      if (!r.ready) {
        r.ready = true;
        ready_cv_.notify_all();
      }
      if (!queue_.empty()) {  // requests waiting for a ready replica
        wake_ = true;
        cv_.notify_all();
      }
      return;
    }
  }
  auto it = pending_.find(id);
  if (it == pending_.end()) {
    ++counters_.duplicates;
    return;
  }
  auto& p = it->second;
  const bool current_attempt =
      p.in_flight && p.target == h.server_instance && h.request.attempt + 1 == p.attempts;
  if (status.code == StatusCode::kBusy) {
    if (current_attempt) RequeueAfterBusy(id, p, h.server_instance, now);
    cv_.notify_all();
    return;
  }
  if (auto r = replicas_state_.find(h.server_instance); r != replicas_state_.end()) {
    r->second.busy_until = {};  // it computed something: its queue has room again
  }
  if (status.code == StatusCode::kShuttingDown || status.code == StatusCode::kTimeout) {
    // The replica could not compute it: another replica may (bounded by max_attempts). The
    // request may already wait for a resend (its replica left the set before this answer).
    bool other = false;
    for (const auto& [name, r] : replicas_state_) other |= r.ready && name != h.server_instance;
    if (!other && status.code == StatusCode::kShuttingDown) {
      // Nobody else can serve it: a kShuttingDown answer is the final word.
      CompleteAnsweredLocked(it, status, reply, h.server_instance);
    } else if (current_attempt) {
      // Only the answer to the attempt in flight: a late kTimeout of an earlier attempt (that
      // replica was busy, the client resent meanwhile) says nothing about the current one.
      Retry(id, p, h.server_instance + " answered " + std::string(ToString(status.code)), now);
    }
    wake_ = true;
    cv_.notify_all();
    return;
  }
  if (p.attempts == 1 && h.request.attempt == 0 && current_attempt) {
    SampleRoundTripLocked(now - p.attempt_sent);  // never a resent one (Karn)
  }
  CompleteAnsweredLocked(it, status, reply, h.server_instance);
  if (!queue_.empty()) {  // the window has room again for a queued request
    wake_ = true;
    cv_.notify_all();
  }
}

bool RequestClientCore::WakesDispatcherLocked(Clock::time_point when) const {
  return !dispatcher_waiting_ || when < planned_wake_;
}

void RequestClientCore::CompleteAnsweredLocked(std::map<std::uint64_t, Pending>::iterator it,
                                               const Status& status, void* reply,
                                               const std::string& server) {
  auto& p = it->second;
  ReleaseTarget(p);
  queue_.erase(std::remove(queue_.begin(), queue_.end(), p.id), queue_.end());
  ++counters_.answered;
  ++counters_.answered_per_replica[server];
  Complete(p, status, reply, server);
  pending_.erase(it);
}

RequestHeader RequestClientCore::MakeHeader(std::uint64_t id, std::uint32_t attempt,
                                            const std::string& target, Clock::time_point deadline,
                                            Clock::time_point now) const {
  RequestHeader h;
  h.run_id = options_.run_id;
  h.client_id = client_id_;
  h.request_id = id;
  h.attempt = attempt;
  h.target_instance = target;
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
  h.timeout_ms = static_cast<std::uint32_t>(std::max<long long>(left, 1));
  return h;
}

/// Chooses a ready replica for `p`: its pinned replica if any; else, among the ready replicas
/// not holding off after a kBusy, untried ones first, then the smallest expected wait
/// (backlog + 1) x cost: backlog = this client's requests in flight there plus the requests
/// of others it published as queued, cost = its published per-point cost relative to the
/// fastest candidate (ratios under kCostRatioThreshold count as 1). Ties go round-robin. When
/// every candidate was tried: the one tried least by this request, not the last one tried. A
/// first attempt goes to a replica no choice picked in kProbeAfterChoices (a probe).
std::optional<std::string> RequestClientCore::Choose(const Pending& p, Clock::time_point now) {
  if (!p.pinned.empty()) {
    auto it = replicas_state_.find(p.pinned);
    if (it == replicas_state_.end() || !it->second.ready || it->second.busy_until > now) {
      return std::nullopt;
    }
    return p.pinned;
  }
  std::vector<std::string> names;
  double min_cost = 0.0;
  for (const auto& [name, r] : replicas_state_) {
    if (!r.ready || r.busy_until > now) continue;
    names.push_back(name);
    const double c = r.published.per_point_cost_s;
    if (c > 0.0 && (min_cost == 0.0 || c < min_cost)) min_cost = c;
  }
  if (names.empty()) return std::nullopt;
  const std::size_t choice = ++rr_;
  std::rotate(names.begin(), names.begin() + static_cast<long>(choice % names.size()), names.end());
  auto untried = [&](const std::string& name) {
    return std::find(p.tried.begin(), p.tried.end(), name) == p.tried.end();
  };
  const bool any_untried = std::any_of(names.begin(), names.end(), untried);
  auto expected_wait = [&](const std::string& name) {
    const auto& r = replicas_state_.at(name);
    const std::size_t others =
        r.published.queued_requests > r.in_flight ? r.published.queued_requests - r.in_flight : 0;
    double ratio = 1.0;
    if (min_cost > 0.0 && r.published.per_point_cost_s > 0.0) {
      ratio = r.published.per_point_cost_s / min_cost;
      if (ratio < kCostRatioThreshold) ratio = 1.0;
    }
    return static_cast<double>(r.in_flight + others + 1) * ratio;
  };
  // Every candidate tried already: the one this request tried least, and not the one of its last
  // attempt if another is as good (that attempt's replica just failed it), then the wait.
  auto tries = [&](const std::string& name) {
    return std::count(p.tried.begin(), p.tried.end(), name);
  };
  const std::string last = p.tried.empty() ? std::string() : p.tried.back();
  std::optional<std::string> best;
  std::tuple<long, bool, double> best_key{};
  for (const auto& name : names) {
    if (any_untried && !untried(name)) continue;
    const std::tuple<long, bool, double> key{static_cast<long>(tries(name)), name == last,
                                             expected_wait(name)};
    if (!best || key < best_key) {
      best = name;
      best_key = key;
    }
  }
  // A first attempt probes the replica left out longest once it has missed kProbeAfterChoices
  // choices (a resend keeps the rules above: it must not go back to the replica that failed it).
  if (p.tried.empty()) {
    std::size_t longest = kProbeAfterChoices;
    for (const auto& name : names) {
      const std::size_t missed = choice - replicas_state_.at(name).last_chosen;
      if (missed > longest) {
        longest = missed;
        best = name;
      }
    }
  }
  if (best) replicas_state_.at(*best).last_chosen = choice;
  return best;
}

void RequestClientCore::RefreshReplicasLocked(Clock::time_point now, std::vector<Outgoing>* out) {
  auto live = replicas_.PollWithLoad();
  std::map<std::string, const ReplicaInfo*> live_set;
  for (const auto& info : live) live_set[info.instance] = &info;
  for (auto it = replicas_state_.begin(); it != replicas_state_.end();) {
    auto found = live_set.find(it->first);
    // Gone, or restarted under its name (another process holds the instance id now: the requests
    // in flight died with the old one, and the new one must answer a ping before it gets any).
    const bool restarted = found != live_set.end() && !it->second.published.incarnation.empty() &&
                           found->second->incarnation != it->second.published.incarnation;
    if (found != live_set.end() && !restarted) {
      ++it;
      continue;
    }
    departures_.emplace(it->first, now);
    // Every request in flight on a departed replica is resent at once. The attempt died with the
    // replica (not refused by it): it does not count, the request's deadline still bounds it.
    std::string gone = it->first;
    it = replicas_state_.erase(it);
    std::vector<std::uint64_t> orphans;
    for (auto& [id, p] : pending_) {
      if (p.in_flight && p.target == gone) orphans.push_back(id);
    }
    for (auto id : orphans) {
      auto& p = pending_[id];
      ReleaseTarget(p);
      if (p.attempts > 0) --p.attempts;
      ++counters_.lost_with_replica;
      Retry(id, p, gone + (restarted ? " restarted" : " left the replica set"), now);
    }
  }
  for (const auto& info : live) replicas_state_[info.instance].published = info;
  // Readiness pings (also proves the reply path matched, fastdds-notes #2).
  for (auto& [name, r] : replicas_state_) {
    if (r.ready) continue;
    if (r.ping_id == 0 || now - r.ping_sent >= options_.ping_interval) {
      r.ping_id = kPingIdBit | ++next_ping_;
      r.ping_sent = now;
      Outgoing o;
      o.id = r.ping_id;
      o.target = name;
      o.header = MakeHeader(r.ping_id, 0, name, now + options_.ping_interval, now);
      ++counters_.pings;
      out->push_back(std::move(o));
    }
  }
}

RequestClientCore::SendOutcome RequestClientCore::SendLocked(std::uint64_t id,
                                                             Clock::time_point now,
                                                             std::vector<Outgoing>* out) {
  auto it = pending_.find(id);
  if (it == pending_.end()) return SendOutcome::kGone;
  auto& p = it->second;
  if (p.in_flight) return SendOutcome::kGone;
  auto target = p.not_before > now ? std::nullopt : Choose(p, now);
  if (!target) {
    queue_.push_back(id);
    // A request in back-off or pinned to a replica that cannot take it does not hold back the
    // others; without any replica to take it, nothing queued behind it can be sent either.
    return p.not_before > now || !p.pinned.empty() ? SendOutcome::kRequeued
                                                   : SendOutcome::kNoReplica;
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
  o.header = MakeHeader(id, p.attempts - 1, *target, p.attempt_deadline, now);
  o.slot = p.slot;
  out->push_back(std::move(o));
  p.in_flight = true;
  ++in_flight_;
  ++replicas_state_[*target].in_flight;
  ++counters_.sent;
  ++counters_.sent_per_replica[*target];
  return SendOutcome::kSent;
}

void RequestClientCore::Run() {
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
        StatusCode code = StatusCode::kTimeout;
        std::string why;
        if (p.attempts > 0) {
          why = std::to_string(p.attempts) + " attempt(s) on " + TriedList(p);
        } else if (!p.last_problem.empty()) {
          code = StatusCode::kBusy;  // never computed: every replica it reached was full
          why = "not computed; last: " + p.last_problem;
        } else {
          code = StatusCode::kUnavailable;
          why = p.pinned.empty() ? "no live " + options_.role + " replica" : p.pinned + " is not live";
        }
        Complete(p, {code, "request " + std::to_string(id) + " of client " + client_id_ +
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
    planned_wake_ = next;
    dispatcher_waiting_ = true;
    cv_.wait_until(lock, next, [this] { return stop_ || wake_; });
    dispatcher_waiting_ = false;
  }
}

std::chrono::milliseconds RequestClientCore::RefreshPeriodLocked() const {
  bool unready = false;
  for (const auto& [name, r] : replicas_state_) unready |= !r.ready;
  // 10 ms while a replica must answer its ping or a request waits in the queue (for a replica or
  // room in the window); else 100 ms, also with requests in flight: a departed replica's requests
  // are resent at its next refresh, and a reply, a new request or an attempt deadline wakes the
  // dispatcher sooner.
  return queue_.empty() && !unready ? std::chrono::milliseconds(100) : std::chrono::milliseconds(10);
}

/// The earliest of: the next replica refresh, every request deadline, every in-flight attempt's
/// deadline, every queued request's back-off end and every busy replica's hold end still to come.
/// (A queued request already due waits for what it lacks — a ready replica or room in the
/// window — and whatever brings that wakes the dispatcher: a refresh, a ping answer, a reply.)
RequestClientCore::Clock::time_point RequestClientCore::NextWakeLocked(
    Clock::time_point last_refresh, Clock::time_point now) const {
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
  if (!queue_.empty()) {
    for (const auto& [name, r] : replicas_state_) {
      if (r.busy_until > now) next = std::min(next, r.busy_until);
    }
  }
  return next;
}

}  // namespace hector::dds
