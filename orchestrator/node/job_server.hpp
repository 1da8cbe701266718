#pragma once
// The job server of hector-orchestrator (issue 15): the handler of hector/v2/job/command over the
// durable job store (orchestrator/store). Jobs are submitted (idempotent by the client's
// submission id, bounded by --max-queued), run by up to --max-concurrent-jobs workers in priority
// then age order, cancelled (a queued job never starts; a running one stops at its next point
// boundary and ends cancelled, its partial result discarded), and fetched in chunks (result,
// sweep point result, bundle). A stop lets running jobs finish within the grace period and puts
// the rest back in the queue (a sweep keeps its completed points); a restart on the same store
// recovers every interrupted job. Every state change is announced through JobEvents (the DDS
// progress topic in the orchestrator).
//
// No DDS here: the v2 IDL types are plain generated structs; the executor (the mission loop and
// the studies on DDS ports) and the events are injected, so tests drive it with fakes.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hector/common/status.hpp"
#include "hector/store/job_store.hpp"
#include "job_msgs.h"

namespace hector::orchestrator {

inline constexpr std::size_t kJobChunkBytes = 192 * 1024;  // <= 256 KiB (architecture §1)

/// What a job's executor sees.
struct JobContext {
  std::string job;
  /// Set by a cancel or a stop: return (or throw) at the next point boundary.
  const std::atomic<bool>* cancel = nullptr;
  /// Progress of the running job: points done / total, stage, fuel iteration, message line.
  std::function<void(std::uint64_t done, std::uint64_t total, const std::string& stage,
                     std::uint32_t iteration, const std::string& message)>
      progress;
  /// Sweep checkpoints: the stored result of point `index` from an earlier interrupted run.
  std::function<std::optional<std::string>(std::uint64_t index)> stored_point;
  /// A point completed: stored at once (a restart resumes after it) and announced.
  std::function<void(std::uint64_t index, std::uint64_t total, const std::string& label,
                     const std::string& status, double fuel_burn_kg, const std::string& result)>
      completed_point;
};

struct JobOutcome {
  store::JobState state = store::JobState::kSucceeded;  // succeeded | failed (with a result)
  std::string failure;                                  // failed: infeasible | diverged | ...
  std::string result;                                   // serialized result
  std::string message;
};

struct JobDescription {
  std::string kind;  // mission | performance | payload_range | sweep
  std::string name;
  std::uint64_t points_total = 0;
};

class JobExecutor {
 public:
  virtual ~JobExecutor() = default;
  /// Parses the bundle and names its kind; throws with the reason (the submit is refused).
  virtual JobDescription Describe(const std::string& bundle) = 0;
  /// Runs the bundle: the outcome, or an exception with the reason (the job fails).
  virtual JobOutcome Run(const std::string& bundle, JobContext& context) = 0;
};

/// Where the job server announces changes.
class JobEvents {
 public:
  virtual ~JobEvents() = default;
  virtual void State(const v2::JobInfo& info, const std::string& stage, std::uint32_t iteration) = 0;
  virtual void Point(const v2::JobPointEvent& event) = 0;
  /// Retention removed the job.
  virtual void Removed(const std::string& job) = 0;
};

struct JobServerOptions {
  std::string instance;              // the orchestrator's instance id
  std::size_t max_queued = 64;       // 0 = unbounded
  int max_concurrent_jobs = 1;
  double retain_days = 30.0;         // terminal jobs older than this are removed; 0 = keep
  std::size_t retain_jobs = 1000;    // at most this many terminal jobs kept; 0 = keep all
  std::chrono::milliseconds read_lease{60000};  // a fetch protects its job this long
};

/// The wire form of a stored job.
v2::JobInfo ToWire(const store::JobRecord& record, const std::string& orchestrator);
v2::JobState ToWire(store::JobState state);

class JobServer {
 public:
  JobServer(store::JobStore& store, JobExecutor& executor, JobEvents& events,
            JobServerOptions options);
  ~JobServer();  // Stop(0) when still running
  JobServer(const JobServer&) = delete;
  JobServer& operator=(const JobServer&) = delete;

  /// Recovers interrupted jobs (running -> queued), announces every stored job's state, applies
  /// retention, and starts the workers. Returns the recovered jobs.
  std::vector<store::JobRecord> Start();

  /// The command handler (the service work queue; never blocks on a job).
  Status Handle(const v2::JobCommand& command, v2::JobCommandReply& reply);

  /// Stops intake (submits answer kShuttingDown), waits up to `grace` for the running jobs, then
  /// interrupts the rest: they stop at their next point boundary and go back to queued (a sweep
  /// keeps its completed points). Joins the workers.
  void Stop(std::chrono::milliseconds grace);

 private:
  struct Active {
    std::atomic<bool> cancel{false};
    std::atomic<bool> interrupt{false};  // a stop, not a user's cancel
  };

  void Worker();
  void RunOne(const store::JobRecord& job, const std::shared_ptr<Active>& active);
  void Announce(const store::JobRecord& record, const std::string& stage = "",
                std::uint32_t iteration = 0);
  Status Fetch(const v2::JobCommand& command, v2::JobCommandReply& reply);
  void ApplyRetention();

  store::JobStore& store_;
  JobExecutor& executor_;
  JobEvents& events_;
  JobServerOptions options_;

  std::mutex mutex_;
  std::condition_variable cv_;
  bool intake_open_ = false;
  bool stopping_ = false;
  std::map<std::string, std::shared_ptr<Active>> active_;  // running jobs
  std::map<std::string, std::chrono::steady_clock::time_point> reads_;  // open fetch leases
  struct CachedPayload {
    std::string key;  // job + payload kind + point
    std::string bytes, sha256;
  };
  CachedPayload cache_;
  std::vector<std::thread> workers_;
};

}  // namespace hector::orchestrator
