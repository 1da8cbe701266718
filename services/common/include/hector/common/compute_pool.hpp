#pragma once
// The compute threads of one service process (`--threads N`, issue 18 item 2). A batch request's
// points are independent (each carries its own warm start), so the batch solvers run them with
// ForEach: point i is computed by whichever thread claims it and writes only its own slot of the
// reply, and the batch status is folded in point order afterwards. The result is bit-identical
// whatever the number of threads; only the wall times in the replies differ.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace hector {

class ComputePool {
 public:
  /// `threads` computing threads in all, the caller of ForEach being one of them (so 1 = no
  /// helper thread, everything on the caller). 0 is taken as 1.
  explicit ComputePool(unsigned threads);
  ~ComputePool();
  ComputePool(const ComputePool&) = delete;
  ComputePool& operator=(const ComputePool&) = delete;

  unsigned threads() const { return threads_; }

  /// Runs body(0) … body(n-1), each exactly once, on the caller and the helper threads, and
  /// returns when all have returned. Safe to call from several threads at once and from inside a
  /// body (the caller always works on its own range, so nothing waits on a queued task). The
  /// first exception a body throws is rethrown here after every claimed index has finished;
  /// indices not yet claimed when it was thrown are skipped.
  void ForEach(std::size_t n, const std::function<void(std::size_t)>& body);

  /// The host's hardware concurrency (at least 1): the default of `--threads`.
  static unsigned HardwareThreads();

 private:
  struct Batch;
  void Help();
  static bool Work(Batch& batch);

  unsigned threads_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Batch>> open_;  // batches with indices left to claim
  bool stopping_ = false;
  std::vector<std::thread> helpers_;
};

/// ForEach on `pool`, or a plain loop on the caller when `pool` is null (in-process callers).
void ForEachPoint(ComputePool* pool, std::size_t n, const std::function<void(std::size_t)>& body);

}  // namespace hector
