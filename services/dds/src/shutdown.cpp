#include "hector/dds/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

namespace hector::dds {

namespace {
sigset_t ShutdownSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);  // internal wake-up used by the destructor
  return set;
}
}  // namespace

ShutdownSignal::ShutdownSignal() {
  sigset_t set = ShutdownSet();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] {
    sigset_t wait_set = ShutdownSet();
    int sig = 0;
    while (sigwait(&wait_set, &sig) == 0) {
      if (sig == SIGUSR2) return;
      Request(sig);
    }
  });
}

ShutdownSignal::~ShutdownSignal() {
  pthread_kill(thread_.native_handle(), SIGUSR2);
  thread_.join();
}

void ShutdownSignal::Wait() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return requested_.load(); });
}

void ShutdownSignal::Request(int signal_number) {
  {
    std::lock_guard lock(mutex_);
    if (!requested_.load()) signal_.store(signal_number);
    requested_.store(true);
  }
  cv_.notify_all();
}

}  // namespace hector::dds
