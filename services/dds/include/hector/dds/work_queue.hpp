#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace hector::dds {

/// The one compute thread of a service process (parallelism comes from replicas). Listener
/// callbacks only enqueue; jobs run in order. A job receives `shutting_down` = true when it is
/// drained after Stop() so it can answer kShuttingDown instead of computing.
class WorkQueue {
 public:
  using Job = std::function<void(bool shutting_down)>;
  WorkQueue();
  ~WorkQueue();
  void Push(Job job);
  /// Stops intake, answers every queued job with shutting_down = true, joins the thread.
  void Stop();
  /// Busy fraction since the previous call (0..1), for NodeStatus.load.
  double TakeLoad();
  std::uint64_t jobs_done() const { return jobs_done_.load(); }

 private:
  void Run();
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  std::atomic<std::uint64_t> jobs_done_{0};
  std::atomic<std::int64_t> busy_ns_{0};
  std::chrono::steady_clock::time_point load_since_;
  std::thread thread_;
};

}  // namespace hector::dds
