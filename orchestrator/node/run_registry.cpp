#include "run_registry.hpp"

#include <algorithm>
#include <exception>

#include "hector/common/identity.hpp"
#include "hector/common/sha256.hpp"

namespace hector::orchestrator {

RunRegistry::RunRegistry(RunExecutor executor) : executor_(std::move(executor)) {
  worker_ = std::thread([this] { Worker(); });
}

RunRegistry::~RunRegistry() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    for (auto& [id, run] : runs_) run->cancel = true;
  }
  cv_.notify_all();
  worker_.join();
}

std::shared_ptr<RunRegistry::Run> RunRegistry::Find(const std::string& id) {
  auto it = runs_.find(id);
  return it == runs_.end() ? nullptr : it->second;
}

void RunRegistry::Worker() {
  while (true) {
    std::shared_ptr<Run> run;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      run = queue_.front();
      queue_.pop_front();
      if (run->cancel) {
        run->state = "cancelled";
        continue;
      }
      run->state = "running";
    }
    RunContext context;
    context.run_id = run->id;
    context.cancel = &run->cancel;
    context.set_progress = [this, run](const std::string& text) {
      std::lock_guard lock(mutex_);
      run->progress = text;
    };
    std::string result;
    std::string error;
    try {
      result = executor_(run->bundle, context);
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown exception in the mission run";
    }
    std::lock_guard lock(mutex_);
    run->bundle.clear();
    if (!error.empty()) {
      run->state = run->cancel ? "cancelled" : "failed";
      run->error = error;
    } else if (run->cancel) {
      // The mission loop stops between requests and returns a partial result marked cancelled:
      // the run ends cancelled and that partial result is never served as a result (issue 15).
      run->state = "cancelled";
      run->error = "cancelled while running; the partial result is discarded";
    } else {
      run->state = "done";
      run->result_sha256 = Sha256Hex(result);
      run->result = std::move(result);
    }
  }
}

Status RunRegistry::Handle(const v1::OrchestratorCommand& command,
                           v1::OrchestratorCommandReply& reply) {
  reply.chunk_count(0);
  reply.chunk_index(0);
  std::lock_guard lock(mutex_);
  switch (command.verb()) {
    case v1::kCommandPing:
      return {StatusCode::kOk, "ready"};
    case v1::kCommandSubmit: {
      if (command.bundle().empty()) {
        return {StatusCode::kBadRequest, "submit carries no mission bundle"};
      }
      auto run = std::make_shared<Run>();
      run->id = command.run().empty() ? RandomUuid() : command.run();
      if (runs_.count(run->id) != 0) {
        // A resent submit (the first reply was lost): answer with the existing run.
        reply.run(run->id);
        reply.state(runs_[run->id]->state);
        return {StatusCode::kOk, "already submitted"};
      }
      run->bundle.assign(command.bundle().begin(), command.bundle().end());
      runs_[run->id] = run;
      order_.push_back(run->id);
      while (order_.size() > kMaxRunsKept) {
        auto old = Find(order_.front());
        if (old && (old->state == "queued" || old->state == "running")) break;
        runs_.erase(order_.front());
        order_.pop_front();
      }
      queue_.push_back(run);
      cv_.notify_all();
      reply.run(run->id);
      reply.state(run->state);
      return {StatusCode::kOk, "queued"};
    }
    case v1::kCommandStatus:
    case v1::kCommandCancel:
    case v1::kCommandResults: {
      auto run = Find(command.run());
      reply.run(command.run());
      if (!run) return {StatusCode::kBadRequest, "no run '" + command.run() + "' on this orchestrator"};
      if (command.verb() == v1::kCommandCancel) {
        run->cancel = true;
        if (run->state == "queued") run->state = "cancelled";
      }
      reply.state(run->state);
      if (command.verb() != v1::kCommandResults) {
        return {StatusCode::kOk, run->state == "failed" ? run->error : run->progress};
      }
      if (run->state == "failed" || run->state == "cancelled") {
        return {StatusCode::kFailed, "run " + run->state + ": " + run->error};
      }
      if (run->state != "done") {
        return {StatusCode::kUnavailable, "run is " + run->state + " (" + run->progress + ")"};
      }
      const std::size_t count =
          std::max<std::size_t>(1, (run->result.size() + kResultChunkBytes - 1) / kResultChunkBytes);
      const std::size_t index = command.chunk_index();
      if (index >= count) {
        return {StatusCode::kBadRequest, "chunk " + std::to_string(index) + " of " +
                                             std::to_string(count) + " does not exist"};
      }
      const std::size_t begin = index * kResultChunkBytes;
      const std::size_t end = std::min(run->result.size(), begin + kResultChunkBytes);
      reply.chunk_index(static_cast<std::uint32_t>(index));
      reply.chunk_count(static_cast<std::uint32_t>(count));
      reply.result_sha256(run->result_sha256);
      reply.chunk().assign(run->result.begin() + static_cast<std::ptrdiff_t>(begin),
                           run->result.begin() + static_cast<std::ptrdiff_t>(end));
      return {StatusCode::kOk, "chunk"};
    }
  }
  return {StatusCode::kBadRequest, "unknown command verb"};
}

}  // namespace hector::orchestrator
