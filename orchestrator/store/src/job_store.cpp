#include "hector/store/job_store.hpp"

#include <sqlite3.h>

#include <set>

#include "hector/common/sha256.hpp"
#include "sqlite_statement.hpp"

namespace hector::store {

namespace {

using sqlite::Exec;
using sqlite::Statement;
using sqlite::Transaction;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS documents (
  sha256 TEXT PRIMARY KEY,
  bytes BLOB NOT NULL
);
CREATE TABLE IF NOT EXISTS jobs (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  job TEXT NOT NULL UNIQUE,
  submission_id TEXT NOT NULL UNIQUE,
  kind TEXT NOT NULL,
  name TEXT NOT NULL,
  priority INTEGER NOT NULL,
  state TEXT NOT NULL,
  bundle_sha256 TEXT NOT NULL REFERENCES documents(sha256),
  result_sha256 TEXT NOT NULL DEFAULT '',
  submitted_at_ms INTEGER NOT NULL,
  started_at_ms INTEGER,
  finished_at_ms INTEGER,
  points_done INTEGER NOT NULL DEFAULT 0,
  points_total INTEGER NOT NULL DEFAULT 0,
  message TEXT NOT NULL DEFAULT '',
  failure TEXT NOT NULL DEFAULT ''
);
CREATE TABLE IF NOT EXISTS meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS transitions (
  job TEXT NOT NULL REFERENCES jobs(job) ON DELETE CASCADE,
  from_state TEXT,
  to_state TEXT NOT NULL,
  at_ms INTEGER NOT NULL,
  message TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS points (
  job TEXT NOT NULL REFERENCES jobs(job) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  result_sha256 TEXT NOT NULL REFERENCES documents(sha256),
  PRIMARY KEY (job, idx)
);
CREATE INDEX IF NOT EXISTS transitions_job ON transitions(job);
)sql";

constexpr const char* kJobColumns =
    "job, submission_id, kind, name, priority, state, bundle_sha256, result_sha256, "
    "submitted_at_ms, started_at_ms, finished_at_ms, points_done, points_total, message, failure";

JobRecord ReadJob(const Statement& s) {
  JobRecord j;
  j.job = s.Text(0);
  j.submission_id = s.Text(1);
  j.kind = s.Text(2);
  j.name = s.Text(3);
  j.priority = static_cast<int>(s.Int(4));
  const auto state = ParseJobState(s.Text(5));
  if (!state) throw StoreError("job store: job " + j.job + " has an unknown state '" + s.Text(5) + "'");
  j.state = *state;
  j.bundle_sha256 = s.Text(6);
  j.result_sha256 = s.Text(7);
  j.submitted_at_ms = s.Int(8);
  if (!s.IsNull(9)) j.started_at_ms = s.Int(9);
  if (!s.IsNull(10)) j.finished_at_ms = s.Int(10);
  j.points_done = static_cast<std::uint64_t>(s.Int(11));
  j.points_total = static_cast<std::uint64_t>(s.Int(12));
  j.message = s.Text(13);
  j.failure = s.Text(14);
  return j;
}

void PutDocument(sqlite3* db, const std::string& sha, const std::string& bytes) {
  Statement(db, "INSERT OR IGNORE INTO documents(sha256, bytes) VALUES(?1, ?2)").Bind(1, sha).Blob(2, bytes).Run();
}

}  // namespace

const char* JobStateName(JobState s) {
  switch (s) {
    case JobState::kQueued: return "queued";
    case JobState::kRunning: return "running";
    case JobState::kSucceeded: return "succeeded";
    case JobState::kFailed: return "failed";
    case JobState::kCancelled: return "cancelled";
  }
  return "unknown";
}

std::optional<JobState> ParseJobState(const std::string& name) {
  for (auto s : {JobState::kQueued, JobState::kRunning, JobState::kSucceeded, JobState::kFailed,
                 JobState::kCancelled}) {
    if (name == JobStateName(s)) return s;
  }
  return std::nullopt;
}

bool IsTerminal(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled;
}

bool IsLegalTransition(JobState from, JobState to) {
  switch (from) {
    case JobState::kQueued: return to == JobState::kRunning || to == JobState::kCancelled;
    case JobState::kRunning:
      return to == JobState::kSucceeded || to == JobState::kFailed || to == JobState::kCancelled ||
             to == JobState::kQueued;
    default: return false;
  }
}

JobStore::JobStore(const std::string& path, std::string instance)
    : path_(path), instance_(std::move(instance)) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError("job store " + path + ": cannot open: " + why);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    Statement wal(db_, "PRAGMA journal_mode=WAL");
    if (!wal.Step() || wal.Text(0) != "wal") {
      throw StoreError("job store " + path + ": WAL mode refused (journal_mode " + wal.Text(0) + ")");
    }
    Exec(db_, "PRAGMA synchronous=NORMAL");
    Exec(db_, "PRAGMA foreign_keys=ON");
    Exec(db_, kSchema);
    Statement check(db_, "PRAGMA quick_check");
    if (!check.Step() || check.Text(0) != "ok") {
      throw StoreError("job store " + path + ": integrity check failed: " + check.Text(0));
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

JobStore::~JobStore() { sqlite3_close(db_); }

std::optional<JobRecord> JobStore::FindLocked(const std::string& where, const std::string& key) const {
  Statement s(db_, std::string("SELECT ") + kJobColumns + " FROM jobs WHERE " + where + " = ?1");
  s.Bind(1, key);
  if (!s.Step()) return std::nullopt;
  return ReadJob(s);
}

SubmitOutcome JobStore::Submit(const std::string& submission_id, const std::string& kind,
                               const std::string& name, int priority, const std::string& bundle,
                               std::size_t max_queued) {
  if (submission_id.empty()) throw StoreError("job store: submit: the submission id is empty");
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  if (auto existing = FindLocked("submission_id", submission_id)) {
    tx.Commit();
    return {*existing, false};
  }
  if (max_queued > 0) {
    Statement q(db_, "SELECT COUNT(*) FROM jobs WHERE state = 'queued'");
    q.Step();
    if (static_cast<std::size_t>(q.Int(0)) >= max_queued) {
      throw QueueFull("job store: the queue is full (" + std::to_string(max_queued) + " queued jobs)");
    }
  }
  const std::string sha = Sha256Hex(bundle);
  PutDocument(db_, sha, bundle);
  // sqlite_sequence only grows: a job id is never reused, even after Retain removed the newest.
  Statement seq(db_, "SELECT COALESCE((SELECT seq FROM sqlite_sequence WHERE name = 'jobs'), 0) + 1");
  seq.Step();
  const std::string job = instance_ + "/" + std::to_string(seq.Int(0));
  const auto now = NowMs();
  Statement(db_,
            "INSERT INTO jobs(job, submission_id, kind, name, priority, state, bundle_sha256, "
            "submitted_at_ms, message) VALUES(?1, ?2, ?3, ?4, ?5, 'queued', ?6, ?7, 'queued')")
      .Bind(1, job)
      .Bind(2, submission_id)
      .Bind(3, kind)
      .Bind(4, name)
      .Bind(5, static_cast<std::int64_t>(priority))
      .Bind(6, sha)
      .Bind(7, now)
      .Run();
  Statement(db_, "INSERT INTO transitions(job, from_state, to_state, at_ms, message) VALUES(?1, NULL, 'queued', ?2, 'submitted')")
      .Bind(1, job)
      .Bind(2, now)
      .Run();
  auto record = FindLocked("job", job);
  tx.Commit();
  return {*record, true};
}

JobRecord JobStore::MoveLocked(const std::string& job, JobState to, const std::string& message,
                               std::int64_t now_ms) {
  auto current = FindLocked("job", job);
  if (!current) throw StoreError("job store: no job " + job);
  if (!IsLegalTransition(current->state, to)) {
    throw StoreError("job store: job " + job + ": " + JobStateName(current->state) + " -> " +
                     JobStateName(to) + " is not a legal transition (queued -> running | cancelled; "
                     "running -> succeeded | failed | cancelled | queued; terminal states are final)");
  }
  Statement u(db_,
              "UPDATE jobs SET state = ?2, message = ?3, "
              "started_at_ms = CASE WHEN ?2 = 'running' THEN ?4 ELSE started_at_ms END, "
              "finished_at_ms = CASE WHEN ?2 IN ('succeeded', 'failed', 'cancelled') THEN ?4 ELSE finished_at_ms END "
              "WHERE job = ?1");
  u.Bind(1, job).Bind(2, std::string(JobStateName(to))).Bind(3, message).Bind(4, now_ms).Run();
  Statement(db_, "INSERT INTO transitions(job, from_state, to_state, at_ms, message) VALUES(?1, ?2, ?3, ?4, ?5)")
      .Bind(1, job)
      .Bind(2, std::string(JobStateName(current->state)))
      .Bind(3, std::string(JobStateName(to)))
      .Bind(4, now_ms)
      .Bind(5, message)
      .Run();
  return *FindLocked("job", job);
}

JobRecord JobStore::Move(const std::string& job, JobState to, const std::string& message,
                         const std::string& failure) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  auto r = MoveLocked(job, to, message, NowMs());
  if (!failure.empty()) {
    Statement(db_, "UPDATE jobs SET failure = ?2 WHERE job = ?1").Bind(1, job).Bind(2, failure).Run();
    r.failure = failure;
  }
  tx.Commit();
  return r;
}

std::string JobStore::Identity(const std::string& proposed) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement(db_, "INSERT OR IGNORE INTO meta(key, value) VALUES('instance', ?1)").Bind(1, proposed).Run();
  Statement s(db_, "SELECT value FROM meta WHERE key = 'instance'");
  s.Step();
  instance_ = s.Text(0);
  tx.Commit();
  return instance_;
}

void JobStore::SetProgress(const std::string& job, std::uint64_t done, std::uint64_t total,
                           const std::string& message) {
  std::lock_guard lock(mutex_);
  Statement u(db_, "UPDATE jobs SET points_done = ?2, points_total = ?3, message = ?4 WHERE job = ?1 AND state = 'running'");
  u.Bind(1, job).Bind(2, static_cast<std::int64_t>(done)).Bind(3, static_cast<std::int64_t>(total)).Bind(4, message).Run();
  if (sqlite3_changes(db_) != 1) throw StoreError("job store: progress of " + job + ": no running job of that id");
}

JobRecord JobStore::Finish(const std::string& job, JobState final_state, const std::string& result,
                           const std::string& message, const std::string& failure) {
  if (final_state != JobState::kSucceeded && final_state != JobState::kFailed) {
    throw StoreError("job store: finish " + job + ": a result ends succeeded or failed, not " +
                     JobStateName(final_state));
  }
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  const std::string sha = Sha256Hex(result);
  PutDocument(db_, sha, result);
  auto r = MoveLocked(job, final_state, message, NowMs());
  // A finished job has done all its points (the last progress stored may be throttled).
  Statement(db_, "UPDATE jobs SET result_sha256 = ?2, failure = ?3, points_done = CASE WHEN ?4 = 'succeeded' "
                 "THEN points_total ELSE points_done END WHERE job = ?1")
      .Bind(1, job)
      .Bind(2, sha)
      .Bind(3, failure)
      .Bind(4, std::string(JobStateName(final_state)))
      .Run();
  r = *FindLocked("job", job);
  r.failure = failure;
  tx.Commit();
  return r;
}

void JobStore::SavePoint(const std::string& job, std::uint64_t index, const std::string& result) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  const std::string sha = Sha256Hex(result);
  PutDocument(db_, sha, result);
  Statement(db_, "INSERT OR REPLACE INTO points(job, idx, result_sha256) VALUES(?1, ?2, ?3)")
      .Bind(1, job)
      .Bind(2, static_cast<std::int64_t>(index))
      .Bind(3, sha)
      .Run();
  tx.Commit();
}

std::vector<std::pair<std::uint64_t, std::string>> JobStore::Points(const std::string& job) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT p.idx, d.bytes FROM points p JOIN documents d ON d.sha256 = p.result_sha256 WHERE p.job = ?1 ORDER BY p.idx");
  s.Bind(1, job);
  std::vector<std::pair<std::uint64_t, std::string>> out;
  while (s.Step()) out.emplace_back(static_cast<std::uint64_t>(s.Int(0)), s.Bytes(1));
  return out;
}

std::optional<std::string> JobStore::Point(const std::string& job, std::uint64_t index) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT d.bytes FROM points p JOIN documents d ON d.sha256 = p.result_sha256 WHERE p.job = ?1 AND p.idx = ?2");
  s.Bind(1, job).Bind(2, static_cast<std::int64_t>(index));
  if (!s.Step()) return std::nullopt;
  return s.Bytes(0);
}

std::optional<JobRecord> JobStore::Find(const std::string& job) const {
  std::lock_guard lock(mutex_);
  return FindLocked("job", job);
}

std::optional<JobRecord> JobStore::FindBySubmission(const std::string& submission_id) const {
  std::lock_guard lock(mutex_);
  return FindLocked("submission_id", submission_id);
}

std::vector<JobRecord> JobStore::Jobs() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kJobColumns + " FROM jobs ORDER BY seq DESC");
  std::vector<JobRecord> out;
  while (s.Step()) out.push_back(ReadJob(s));
  return out;
}

std::vector<Transition> JobStore::Transitions(const std::string& job) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT from_state, to_state, at_ms, message FROM transitions WHERE job = ?1 ORDER BY rowid");
  s.Bind(1, job);
  std::vector<Transition> out;
  while (s.Step()) {
    Transition t;
    if (!s.IsNull(0)) t.from = ParseJobState(s.Text(0));
    t.to = ParseJobState(s.Text(1)).value_or(JobState::kQueued);
    t.at_ms = s.Int(2);
    t.message = s.Text(3);
    out.push_back(std::move(t));
  }
  return out;
}

std::string JobStore::Bundle(const JobRecord& job) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT bytes FROM documents WHERE sha256 = ?1");
  s.Bind(1, job.bundle_sha256);
  if (!s.Step()) throw StoreError("job store: job " + job.job + ": its bundle " + job.bundle_sha256 + " is missing");
  return s.Bytes(0);
}

std::optional<std::string> JobStore::Result(const JobRecord& job) const {
  if (job.result_sha256.empty()) return std::nullopt;
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT bytes FROM documents WHERE sha256 = ?1");
  s.Bind(1, job.result_sha256);
  if (!s.Step()) throw StoreError("job store: job " + job.job + ": its result " + job.result_sha256 + " is missing");
  return s.Bytes(0);
}

std::optional<JobRecord> JobStore::NextQueued() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kJobColumns +
                       " FROM jobs WHERE state = 'queued' ORDER BY priority DESC, seq ASC LIMIT 1");
  if (!s.Step()) return std::nullopt;
  return ReadJob(s);
}

std::vector<JobRecord> JobStore::Recover(const std::string& reason) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  std::vector<std::string> running;
  {
    Statement s(db_, "SELECT job FROM jobs WHERE state = 'running' ORDER BY seq");
    while (s.Step()) running.push_back(s.Text(0));
  }
  const auto now = NowMs();
  std::vector<JobRecord> out;
  for (const auto& j : running) out.push_back(MoveLocked(j, JobState::kQueued, "interrupted: " + reason, now));
  tx.Commit();
  return out;
}

void JobStore::BeginRead(const std::string& job) {
  std::lock_guard lock(mutex_);
  ++readers_[job];
}

void JobStore::EndRead(const std::string& job) {
  std::lock_guard lock(mutex_);
  auto it = readers_.find(job);
  if (it != readers_.end() && --it->second <= 0) readers_.erase(it);
}

std::vector<std::string> JobStore::Retain(std::chrono::milliseconds max_age, std::size_t max_jobs,
                                          std::int64_t now_ms) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  std::vector<std::pair<std::string, std::int64_t>> terminal;  // newest first
  {
    Statement s(db_, "SELECT job, finished_at_ms FROM jobs WHERE state IN ('succeeded', 'failed', 'cancelled') "
                     "ORDER BY finished_at_ms DESC, seq DESC");
    while (s.Step()) terminal.emplace_back(s.Text(0), s.IsNull(1) ? 0 : s.Int(1));
  }
  std::vector<std::string> removed;
  for (std::size_t i = 0; i < terminal.size(); ++i) {
    const auto& [job, finished] = terminal[i];
    const bool too_old = max_age.count() > 0 && finished < now_ms - max_age.count();
    const bool too_many = max_jobs > 0 && i >= max_jobs;
    if (!(too_old || too_many) || readers_.count(job) != 0) continue;
    Statement(db_, "DELETE FROM jobs WHERE job = ?1").Bind(1, job).Run();
    removed.push_back(job);
  }
  if (!removed.empty()) {
    Exec(db_,
         "DELETE FROM documents WHERE sha256 NOT IN (SELECT bundle_sha256 FROM jobs) AND sha256 NOT IN "
         "(SELECT result_sha256 FROM jobs) AND sha256 NOT IN (SELECT result_sha256 FROM points)");
  }
  tx.Commit();
  return removed;
}

}  // namespace hector::store
