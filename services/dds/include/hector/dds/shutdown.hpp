#pragma once
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace hector::dds {

/// SIGINT/SIGTERM handling without DDS calls in a signal handler: the constructor blocks both
/// signals in the calling thread (construct it first in main, before any other thread starts, so
/// every thread inherits the mask) and a dedicated thread waits for them with sigwait.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  bool requested() const { return requested_.load(); }
  int signal_number() const { return signal_.load(); }
  /// Blocks until a signal arrives or Request() is called.
  void Wait();
  /// Requests shutdown from code (tests, fatal errors).
  void Request(int signal_number = 0);

 private:
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
};

}  // namespace hector::dds
