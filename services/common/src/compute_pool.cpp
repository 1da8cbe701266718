#include "hector/common/compute_pool.hpp"

#include <algorithm>
#include <atomic>

namespace hector {

struct ComputePool::Batch {
  std::size_t n = 0;
  const std::function<void(std::size_t)>* body = nullptr;
  std::atomic<std::size_t> next{0};      // next index to claim
  std::atomic<bool> failed{false};       // a body threw: claim nothing more
  std::mutex mutex;                      // guards finished, error
  std::condition_variable done_cv;
  std::size_t finished = 0;              // indices claimed and returned (or skipped)
  std::exception_ptr error;
};

ComputePool::ComputePool(unsigned threads) : threads_(std::max(threads, 1u)) {
  helpers_.reserve(threads_ - 1);
  for (unsigned i = 1; i < threads_; ++i) helpers_.emplace_back([this] { Help(); });
}

ComputePool::~ComputePool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (auto& t : helpers_) t.join();
}

unsigned ComputePool::HardwareThreads() { return std::max(std::thread::hardware_concurrency(), 1u); }

// Claims and runs indices of `batch` until none is left; true when this call finished the last.
bool ComputePool::Work(Batch& batch) {
  std::size_t done_here = 0;
  for (;;) {
    const std::size_t i = batch.next.fetch_add(1);
    if (i >= batch.n) break;
    if (!batch.failed.load()) {
      try {
        (*batch.body)(i);
      } catch (...) {
        std::lock_guard lock(batch.mutex);
        if (!batch.error) batch.error = std::current_exception();
        batch.failed = true;
      }
    }
    ++done_here;
  }
  if (done_here == 0) return false;
  std::lock_guard lock(batch.mutex);
  batch.finished += done_here;
  if (batch.finished == batch.n) {
    batch.done_cv.notify_all();
    return true;
  }
  return false;
}

void ComputePool::Help() {
  for (;;) {
    std::shared_ptr<Batch> batch;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !open_.empty(); });
      if (open_.empty()) return;  // stopping and nothing left
      batch = open_.front();
      // Every index claimed: no one needs to find this batch any more.
      if (batch->next.load() >= batch->n) {
        open_.pop_front();
        continue;
      }
    }
    Work(*batch);
  }
}

void ComputePool::ForEach(std::size_t n, const std::function<void(std::size_t)>& body) {
  if (n == 0) return;
  if (threads_ == 1 || n == 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  auto batch = std::make_shared<Batch>();
  batch->n = n;
  batch->body = &body;
  {
    std::lock_guard lock(mutex_);
    open_.push_back(batch);
  }
  cv_.notify_all();
  Work(*batch);
  {
    std::unique_lock lock(batch->mutex);
    batch->done_cv.wait(lock, [&] { return batch->finished == batch->n; });
  }
  {
    // Helpers drop a fully claimed batch when they reach it; drop ours now so `body` (the
    // caller's) is never reachable after we return.
    std::lock_guard lock(mutex_);
    open_.erase(std::remove(open_.begin(), open_.end(), batch), open_.end());
  }
  if (batch->error) std::rethrow_exception(batch->error);
}

void ForEachPoint(ComputePool* pool, std::size_t n, const std::function<void(std::size_t)>& body) {
  if (pool != nullptr) {
    pool->ForEach(n, body);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) body(i);
}

}  // namespace hector
