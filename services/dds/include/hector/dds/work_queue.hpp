#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "hector/common/compute_pool.hpp"

namespace hector::dds {

/// The request threads of a service process and its compute threads. Listener callbacks only
/// enqueue; `workers` threads take requests in arrival order (1 = one at a time, in order; the
/// trim, engine and emissions services take as many at once as they have compute threads, the
/// orchestrator one), and a request's points are spread over pool() (`--threads N`: the taking
/// thread and N-1 helpers), so one replica uses every core it is given, for a batch and for many
/// one-point requests alike, and still answers bit-identically (hector/common/compute_pool.hpp).
/// A job receives `shutting_down` = true when it is drained after Stop() so it can answer
/// kShuttingDown instead of computing. The queue is bounded: TryPush refuses a job when
/// `capacity` jobs already wait (those running do not count), so a server answers kBusy at once
/// instead of letting its backlog grow without limit.
class WorkQueue {
 public:
  using Job = std::function<void(bool shutting_down)>;
  static constexpr std::size_t kDefaultCapacity = 128;
  explicit WorkQueue(std::size_t capacity = kDefaultCapacity, unsigned threads = 1,
                     unsigned workers = 1);
  ~WorkQueue();
  /// Queues `job` whatever the backlog (readiness pings: tiny, bounded by the clients' ping rate).
  void Push(Job job);
  /// Queues `job` unless `capacity` jobs already wait; false = refused (the caller answers busy).
  /// After Stop() it runs the job at once with shutting_down = true and returns true.
  bool TryPush(Job job);
  std::size_t capacity() const { return capacity_; }
  /// The compute threads the handlers spread a request's points over.
  ComputePool& pool() { return pool_; }
  /// Threads taking requests (jobs running at once at most).
  unsigned workers() const { return static_cast<unsigned>(threads_.size()); }
  /// Jobs waiting now (not counting those running).
  std::size_t queued() const;
  /// Stops intake, answers every queued job with shutting_down = true, joins the thread.
  void Stop();
  /// Busy fraction of the workers since the previous call (0..1), for NodeStatus.load.
  double TakeLoad();
  std::uint64_t jobs_done() const { return jobs_done_.load(); }

 private:
  void Run();
  bool PushLocked(Job& job, bool bounded, std::unique_lock<std::mutex>& lock);
  std::size_t capacity_;
  ComputePool pool_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  std::atomic<std::uint64_t> jobs_done_{0};
  std::atomic<std::int64_t> busy_ns_{0};
  std::chrono::steady_clock::time_point load_since_;
  std::mutex join_mutex_;
  std::vector<std::thread> threads_;
};

}  // namespace hector::dds
