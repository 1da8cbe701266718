#pragma once
// The runs an orchestrator holds (submit → queued → running → done | cancelled | failed) and the
// command handler of hector/v1/orchestrator/command: submit, status, cancel, results (the
// serialized result in chunks of at most kResultChunkBytes, each reply naming index, count and
// the SHA-256 of the whole result).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "hector/common/status.hpp"
#include "orchestrator_msgs.h"

namespace hector::orchestrator {

inline constexpr std::size_t kResultChunkBytes = 192 * 1024;  // <= 256 KiB (architecture §1)
inline constexpr std::size_t kMaxRunsKept = 16;

/// What the executor of one run sees.
struct RunContext {
  std::string run_id;
  const std::atomic<bool>* cancel = nullptr;
  /// Progress text for `status` (thread-safe).
  std::function<void(const std::string&)> set_progress;
};

/// Executes a submitted bundle: returns the serialized result, or throws with a reason.
using RunExecutor = std::function<std::string(const std::string& bundle, RunContext& context)>;

class RunRegistry {
 public:
  explicit RunRegistry(RunExecutor executor);
  ~RunRegistry();  // cancels and joins the worker
  RunRegistry(const RunRegistry&) = delete;
  RunRegistry& operator=(const RunRegistry&) = delete;

  /// The command handler (runs on the service work queue; never blocks on a mission).
  Status Handle(const v1::OrchestratorCommand& command, v1::OrchestratorCommandReply& reply);

 private:
  struct Run {
    std::string id;
    std::string bundle;
    std::string state = "queued";
    std::string progress;
    std::string error;
    std::string result;
    std::string result_sha256;
    std::atomic<bool> cancel{false};
  };
  void Worker();
  std::shared_ptr<Run> Find(const std::string& id);

  RunExecutor executor_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, std::shared_ptr<Run>> runs_;
  std::deque<std::string> order_;   // submission order, for eviction
  std::deque<std::shared_ptr<Run>> queue_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace hector::orchestrator
