#pragma once
// The orchestrator's durable job store (issue 15 item 2): jobs, their documents (bundles by hash),
// every state transition with its time, progress, results by hash and per-point checkpoints of
// sweeps, in one SQLite database in WAL mode. Every change is one transaction, so a process killed
// at any instant leaves the store as it was before or after the change, never between; a restarted
// orchestrator calls Recover() to put the interrupted jobs back in the queue.
//
// No DDS and no protobuf here: bundles and results are opaque bytes (the orchestrator serializes
// them). Thread-safe: one connection, serialized by a mutex.
#include <chrono>
#include <map>
#include <stdexcept>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hector/common/clock.hpp"
#include "hector/store/store_error.hpp"

struct sqlite3;

namespace hector::store {

/// Job states (the v2 wire enum mirrors it). Terminal: succeeded, failed, cancelled.
enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };
const char* JobStateName(JobState state);
std::optional<JobState> ParseJobState(const std::string& name);
bool IsTerminal(JobState state);

/// The state machine: queued -> running | cancelled; running -> succeeded | failed | cancelled |
/// queued (interrupted: a stop or a crash, run again from its start or its last checkpoint).
/// Nothing leaves a terminal state.
bool IsLegalTransition(JobState from, JobState to);

// StoreError (store_error.hpp): open, corrupt, I/O, and refused operations (unknown job, illegal
// transition); the message names the job, the states and the rule.

struct JobRecord {
  std::string job;            // id: "<orchestrator instance>/<n>"
  std::string submission_id;  // client-generated; a resent submit with it answers this job
  std::string kind;           // mission | performance | payload_range | sweep
  std::string name;
  int priority = 0;           // higher first
  JobState state = JobState::kQueued;
  std::string bundle_sha256;
  std::string result_sha256;  // empty until a result is stored
  std::int64_t submitted_at_ms = 0;  // Unix epoch, milliseconds (UTC)
  std::optional<std::int64_t> started_at_ms;
  std::optional<std::int64_t> finished_at_ms;
  std::uint64_t points_done = 0;
  std::uint64_t points_total = 0;
  std::string message;  // the last transition's reason or the progress line
  std::string failure;  // failed: infeasible | diverged | not-converged | error
};

struct Transition {
  std::optional<JobState> from;  // nullopt for the submit
  JobState to = JobState::kQueued;
  std::int64_t at_ms = 0;
  std::string message;
};

struct SubmitOutcome {
  JobRecord job;
  bool created = false;  // false: the submission id was known (an idempotent resend)
};

class JobStore {
 public:
  /// Opens (creating) the store at `path` (WAL mode, foreign keys, a busy timeout). `instance`
  /// names the orchestrator: job ids are "<instance>/<n>". Throws StoreError naming the path.
  JobStore(const std::string& path, std::string instance);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  /// A new queued job with its bundle (stored once per hash), or the existing job of the same
  /// submission id. `max_queued` > 0 bounds the queue: a full queue throws QueueFull.
  SubmitOutcome Submit(const std::string& submission_id, const std::string& kind,
                       const std::string& name, int priority, const std::string& bundle,
                       std::size_t max_queued = 0);

  /// Moves a job to `to`, recording the transition; throws StoreError for an unknown job or an
  /// illegal transition (the job is left unchanged).
  JobRecord Move(const std::string& job, JobState to, const std::string& message,
                 const std::string& failure = "");

  /// Progress of a running job (no transition recorded).
  void SetProgress(const std::string& job, std::uint64_t done, std::uint64_t total,
                   const std::string& message);

  /// Stores the result (by hash) and moves the job to `final_state` (succeeded, or failed with
  /// an infeasible / diverged result) in one transaction.
  JobRecord Finish(const std::string& job, JobState final_state, const std::string& result,
                   const std::string& message, const std::string& failure = "");

  /// Sweep checkpoints: the result of point `index`, kept across a restart.
  void SavePoint(const std::string& job, std::uint64_t index, const std::string& result);
  std::vector<std::pair<std::uint64_t, std::string>> Points(const std::string& job) const;
  /// The stored result of one point; nullopt when it has none.
  std::optional<std::string> Point(const std::string& job, std::uint64_t index) const;

  std::optional<JobRecord> Find(const std::string& job) const;
  std::optional<JobRecord> FindBySubmission(const std::string& submission_id) const;
  /// Every job, newest first.
  std::vector<JobRecord> Jobs() const;
  std::vector<Transition> Transitions(const std::string& job) const;
  std::string Bundle(const JobRecord& job) const;
  /// The stored result of a finished job; nullopt when none.
  std::optional<std::string> Result(const JobRecord& job) const;

  /// The next queued job to run: highest priority, then oldest submission; nullopt when none.
  std::optional<JobRecord> NextQueued() const;

  /// After a crash or a stop: every running job back to queued ("interrupted: …"). Returns them.
  std::vector<JobRecord> Recover(const std::string& reason);

  /// A client reading a result: while a read is open the job is never removed by Retain.
  void BeginRead(const std::string& job);
  void EndRead(const std::string& job);

  /// Removes terminal jobs finished before now - max_age (when max_age > 0) and, beyond the
  /// newest `max_jobs` terminal jobs (when > 0), the oldest — never one being read, never a
  /// queued or running one; then the documents no job refers to. Returns the removed job ids.
  std::vector<std::string> Retain(std::chrono::milliseconds max_age, std::size_t max_jobs,
                                  std::int64_t now_ms);

  const std::string& path() const { return path_; }

  /// The orchestrator identity this store belongs to: the first call on a new store records
  /// `proposed`; every later call (a restart) returns the recorded one, so the job ids a client
  /// holds keep naming a live orchestrator. New job ids use it.
  std::string Identity(const std::string& proposed);

 private:
  JobRecord MoveLocked(const std::string& job, JobState to, const std::string& message, std::int64_t now_ms);
  std::optional<JobRecord> FindLocked(const std::string& where, const std::string& key) const;

  std::string path_;
  std::string instance_;
  sqlite3* db_ = nullptr;
  mutable std::mutex mutex_;
  std::map<std::string, int> readers_;
};

/// A full queue (Submit with max_queued).
class QueueFull : public StoreError {
 public:
  using StoreError::StoreError;
};

/// The store's clock: milliseconds since the Unix epoch (UTC), printed as ISO 8601 UTC.
using hector::IsoUtc;
using hector::NowMs;

}  // namespace hector::store
