#include "hector/dds/work_queue.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>

namespace hector::dds {

WorkQueue::WorkQueue(std::size_t capacity, unsigned threads, unsigned workers)
    : capacity_(capacity), pool_(threads), load_since_(std::chrono::steady_clock::now()) {
  workers = std::max(workers, 1u);
  threads_.reserve(workers);
  for (unsigned i = 0; i < workers; ++i) threads_.emplace_back([this] { Run(); });
}

WorkQueue::~WorkQueue() { Stop(); }

bool WorkQueue::PushLocked(Job& job, bool bounded, std::unique_lock<std::mutex>& lock) {
  if (stopping_) {
    lock.unlock();
    job(true);  // intake stopped: answer at once
    return true;
  }
  if (bounded && jobs_.size() >= capacity_) return false;
  jobs_.push_back(std::move(job));
  lock.unlock();
  cv_.notify_one();
  return true;
}

void WorkQueue::Push(Job job) {
  std::unique_lock lock(mutex_);
  PushLocked(job, false, lock);
}

bool WorkQueue::TryPush(Job job) {
  std::unique_lock lock(mutex_);
  return PushLocked(job, true, lock);
}

std::size_t WorkQueue::queued() const {
  std::lock_guard lock(mutex_);
  return jobs_.size();
}

void WorkQueue::Stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  std::lock_guard join(join_mutex_);  // Stop() from the destructor after an explicit Stop()
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
}

double WorkQueue::TakeLoad() {
  auto now = std::chrono::steady_clock::now();
  auto span = std::chrono::duration_cast<std::chrono::nanoseconds>(now - load_since_).count();
  load_since_ = now;
  auto busy = busy_ns_.exchange(0);
  if (span <= 0) return 0.0;
  double load = static_cast<double>(busy) / (static_cast<double>(span) * static_cast<double>(threads_.size()));
  return load > 1.0 ? 1.0 : load;
}

void WorkQueue::Run() {
  for (;;) {
    Job job;
    bool draining = false;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      draining = stopping_;
    }
    auto t0 = std::chrono::steady_clock::now();
    try {
      job(draining);
    } catch (const std::exception& e) {
      spdlog::error("job failed: {}", e.what());
    } catch (...) {
      spdlog::error("job failed with an unknown exception");
    }
    busy_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::steady_clock::now() - t0)
                    .count();
    ++jobs_done_;
  }
}

}  // namespace hector::dds
