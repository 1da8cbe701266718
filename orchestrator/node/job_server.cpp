#include "job_server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>

#include "hector/common/chunks.hpp"
#include "hector/common/sha256.hpp"

namespace hector::orchestrator {

using store::JobState;

v2::JobState ToWire(JobState state) {
  switch (state) {
    case JobState::kQueued: return v2::kJobQueued;
    case JobState::kRunning: return v2::kJobRunning;
    case JobState::kSucceeded: return v2::kJobSucceeded;
    case JobState::kFailed: return v2::kJobFailed;
    case JobState::kCancelled: return v2::kJobCancelled;
  }
  return v2::kJobFailed;
}

v2::JobInfo ToWire(const store::JobRecord& r, const std::string& orchestrator) {
  v2::JobInfo i;
  i.job(r.job);
  i.orchestrator(orchestrator);
  i.submission_id(r.submission_id);
  i.kind(r.kind);
  i.name(r.name);
  i.priority(r.priority);
  i.state(ToWire(r.state));
  i.failure(r.failure);
  i.has_result(!r.result_sha256.empty() && r.state != JobState::kCancelled);
  i.points_done(r.points_done);
  i.points_total(r.points_total);
  i.submitted_at_ms(r.submitted_at_ms);
  i.started_at_ms(r.started_at_ms.value_or(-1));
  i.finished_at_ms(r.finished_at_ms.value_or(-1));
  i.message(r.message);
  return i;
}

JobServer::JobServer(store::JobStore& store, JobExecutor& executor, JobEvents& events,
                     JobServerOptions options)
    : store_(store), executor_(executor), events_(events), options_(std::move(options)) {
  options_.max_concurrent_jobs = std::max(1, options_.max_concurrent_jobs);
}

JobServer::~JobServer() { Stop(std::chrono::milliseconds(0)); }

void JobServer::Announce(const store::JobRecord& record, const std::string& stage,
                         std::uint32_t iteration) {
  try {
    events_.State(ToWire(record, options_.instance), stage, iteration);
  } catch (const std::exception& e) {
    spdlog::warn("job {}: announcing its state failed: {}", record.job, e.what());
  }
}

std::vector<store::JobRecord> JobServer::Start() {
  auto recovered = store_.Recover("the orchestrator stopped or crashed while it ran; "
                                  "it runs again (a sweep from its last completed point)");
  for (const auto& r : recovered) spdlog::info("job {}: recovered, queued again", r.job);
  ApplyRetention();
  for (const auto& r : store_.Jobs()) Announce(r);
  std::lock_guard lock(mutex_);
  intake_open_ = true;
  for (int i = 0; i < options_.max_concurrent_jobs; ++i) {
    workers_.emplace_back([this] { Worker(); });
  }
  return recovered;
}

void JobServer::Stop(std::chrono::milliseconds grace) {
  std::unique_lock lock(mutex_);
  intake_open_ = false;
  if (workers_.empty()) return;
  stopping_ = true;  // no worker takes another job
  cv_.notify_all();
  if (!cv_.wait_for(lock, grace, [this] { return active_.empty(); })) {
    for (auto& [job, a] : active_) {
      spdlog::info("job {}: the grace period is over: interrupting it (queued again)", job);
      a->interrupt = true;
      a->cancel = true;
    }
  }
  auto workers = std::move(workers_);
  workers_.clear();
  lock.unlock();
  for (auto& w : workers) w.join();
}

void JobServer::Worker() {
  for (;;) {
    std::shared_ptr<Active> active;
    store::JobRecord job;
    {
      std::unique_lock lock(mutex_);
      for (;;) {
        if (stopping_) return;
        std::optional<store::JobRecord> next;
        try {
          next = store_.NextQueued();
          if (next) job = store_.Move(next->job, JobState::kRunning, "running");
        } catch (const std::exception& e) {
          spdlog::error("job store: taking the next job failed: {}", e.what());
          next.reset();
        }
        if (next) break;
        cv_.wait_for(lock, std::chrono::seconds(60));
        if (!stopping_) {
          lock.unlock();
          ApplyRetention();
          lock.lock();
        }
      }
      active = std::make_shared<Active>();
      active_[job.job] = active;
    }
    Announce(job, "running");
    RunOne(job, active);
    {
      std::lock_guard lock(mutex_);
      active_.erase(job.job);
    }
    cv_.notify_all();
    ApplyRetention();
  }
}

void JobServer::RunOne(const store::JobRecord& job, const std::shared_ptr<Active>& active) {
  JobContext context;
  context.job = job.job;
  context.cancel = &active->cancel;
  std::mutex progress_mutex;
  auto last_store = std::chrono::steady_clock::time_point{};
  context.progress = [&](std::uint64_t done, std::uint64_t total, const std::string& stage,
                         std::uint32_t iteration, const std::string& message) {
    std::lock_guard lock(progress_mutex);
    store::JobRecord r = job;
    r.state = JobState::kRunning;
    r.points_done = done;
    r.points_total = total;
    r.message = message;
    r.started_at_ms = job.started_at_ms;
    // The store keeps the progress for `status` at most every 200 ms (and at every point done);
    // the topic gets every change.
    const auto now = std::chrono::steady_clock::now();
    if (now - last_store > std::chrono::milliseconds(200) || done == total) {
      try {
        store_.SetProgress(job.job, done, total, message);
      } catch (const std::exception& e) {
        spdlog::warn("job {}: progress not stored: {}", job.job, e.what());
      }
      last_store = now;
    }
    Announce(r, stage, iteration);
  };
  context.stored_point = [this, &job](std::uint64_t index) { return store_.Point(job.job, index); };
  context.completed_point = [&, this](std::uint64_t index, std::uint64_t total, const std::string& label,
                                      const std::string& status, double fuel_burn_kg,
                                      const std::string& result) {
    store_.SavePoint(job.job, index, result);  // throws: the job fails rather than lose a point
    v2::JobPointEvent e;
    e.job(job.job);
    e.orchestrator(options_.instance);
    e.index(index);
    e.points_total(total);
    e.label(label);
    e.status(status);
    e.fuel_burn_kg(fuel_burn_kg);
    try {
      events_.Point(e);
    } catch (const std::exception& ex) {
      spdlog::warn("job {}: point event not published: {}", job.job, ex.what());
    }
  };

  std::optional<JobOutcome> outcome;
  std::string error;
  try {
    outcome = executor_.Run(store_.Bundle(job), context);
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown exception in the job";
  }
  store::JobRecord final_record;
  try {
    if (active->interrupt) {
      final_record = store_.Move(job.job, JobState::kQueued,
                                 "interrupted by a stop of the orchestrator; runs again at its "
                                 "restart (a sweep from its last completed point)");
    } else if (active->cancel) {
      final_record = store_.Move(job.job, JobState::kCancelled,
                                 "cancelled while running; the partial result is discarded");
    } else if (!error.empty()) {
      final_record = store_.Move(job.job, JobState::kFailed, error, "error");
    } else {
      final_record = store_.Finish(job.job, outcome->state, outcome->result,
                                   outcome->message.empty() ? JobStateName(outcome->state) : outcome->message,
                                   outcome->failure);
    }
  } catch (const std::exception& e) {
    spdlog::error("job {}: recording its end failed: {}", job.job, e.what());
    return;
  }
  spdlog::info("job {}: {} ({})", job.job, JobStateName(final_record.state), final_record.message);
  Announce(final_record, JobStateName(final_record.state));
}

void JobServer::ApplyRetention() {
  std::vector<std::string> expired;
  {
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    for (auto it = reads_.begin(); it != reads_.end();) {
      if (now >= it->second) {
        expired.push_back(it->first);
        it = reads_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const auto& j : expired) store_.EndRead(j);
  try {
    const auto age = std::chrono::milliseconds(static_cast<long long>(options_.retain_days * 86400e3));
    for (const auto& j : store_.Retain(age, options_.retain_jobs, store::NowMs())) {
      spdlog::info("job {}: removed by retention (--retain-days {}, --retain-jobs {})", j,
                   options_.retain_days, options_.retain_jobs);
      events_.Removed(j);
    }
  } catch (const std::exception& e) {
    spdlog::warn("retention failed: {}", e.what());
  }
}

Status JobServer::Handle(const v2::JobCommand& command, v2::JobCommandReply& reply) {
  reply.queue_full(false);
  reply.chunk_index(0);
  reply.chunk_count(0);
  auto one = [&](const store::JobRecord& r) { reply.jobs({ToWire(r, options_.instance)}); };
  switch (command.verb()) {
    case v2::kJobPing:
      return {StatusCode::kOk, "ready"};
    case v2::kJobSubmit: {
      {
        std::lock_guard lock(mutex_);
        if (!intake_open_) {
          return {StatusCode::kShuttingDown,
                  options_.instance + " is stopping and takes no new job: submit to another orchestrator"};
        }
      }
      if (command.submission_id().empty()) {
        return {StatusCode::kBadRequest, "submit: field submission_id is empty (a client-generated UUID)"};
      }
      if (auto existing = store_.FindBySubmission(command.submission_id())) {
        one(*existing);
        return {StatusCode::kOk, "already submitted"};
      }
      if (command.bundle().empty()) return {StatusCode::kBadRequest, "submit carries no bundle"};
      const std::string bundle(command.bundle().begin(), command.bundle().end());
      JobDescription d;
      try {
        d = executor_.Describe(bundle);
      } catch (const std::exception& e) {
        return {StatusCode::kBadRequest, std::string("submit refused: ") + e.what()};
      }
      try {
        store::SubmitOutcome out;
        {
          // Under the lock workers take jobs with: "queued" is announced before any worker can
          // announce "running" (the progress topic keeps the last state of each job).
          std::lock_guard lock(mutex_);
          out = store_.Submit(command.submission_id(), d.kind, d.name, command.priority(), bundle,
                              options_.max_queued);
          if (out.created) Announce(out.job, "queued");
        }
        one(out.job);
        if (out.created) cv_.notify_all();
        return {StatusCode::kOk, out.created ? "queued" : "already submitted"};
      } catch (const store::QueueFull& e) {
        reply.queue_full(true);
        return {StatusCode::kUnavailable, options_.instance + ": " + e.what() + " (--max-queued)"};
      }
    }
    case v2::kJobList: {
      std::vector<v2::JobInfo> jobs;
      for (const auto& r : store_.Jobs()) jobs.push_back(ToWire(r, options_.instance));
      reply.jobs(std::move(jobs));
      return {StatusCode::kOk, std::to_string(reply.jobs().size()) + " job(s)"};
    }
    case v2::kJobStatus:
    case v2::kJobCancel:
    case v2::kJobFetch: {
      auto r = store_.Find(command.job());
      if (!r) {
        return {StatusCode::kBadRequest,
                "no job '" + command.job() + "' on orchestrator " + options_.instance +
                    " (removed by retention, or never submitted here)"};
      }
      if (command.verb() == v2::kJobStatus) {
        one(*r);
        return {StatusCode::kOk, r->message};
      }
      if (command.verb() == v2::kJobCancel) {
        {
          // Under the lock a worker takes jobs with: a queued job is either cancelled here or
          // already running (then its flag stops it), never both.
          std::lock_guard lock(mutex_);
          r = store_.Find(command.job());
          if (r->state == JobState::kQueued) {
            *r = store_.Move(r->job, JobState::kCancelled, "cancelled before it started");
          } else if (r->state == JobState::kRunning) {
            auto it = active_.find(r->job);
            if (it != active_.end()) it->second->cancel = true;
            r->message = "cancelling: stops at its next point boundary";
          }
        }
        if (r->state == JobState::kCancelled) Announce(*r, "cancelled");
        one(*r);
        return {StatusCode::kOk, IsTerminal(r->state) && r->state != JobState::kCancelled
                                     ? "already " + std::string(JobStateName(r->state))
                                     : r->message};
      }
      one(*r);
      return Fetch(command, reply);
    }
  }
  return {StatusCode::kBadRequest, "unknown job verb " + std::to_string(static_cast<int>(command.verb()))};
}

Status JobServer::Fetch(const v2::JobCommand& command, v2::JobCommandReply& reply) {
  const auto& info = reply.jobs().front();
  const std::string key = command.job() + "#" + std::to_string(static_cast<int>(command.payload())) +
                          "#" + std::to_string(command.point());
  std::string bytes;
  std::string sha;
  {
    std::lock_guard lock(mutex_);
    if (cache_.key == key) {
      bytes = cache_.bytes;
      sha = cache_.sha256;
    }
  }
  if (sha.empty()) {
    auto record = store_.Find(command.job());
    std::optional<std::string> payload;
    switch (command.payload()) {
      case v2::kPayloadResult:
        if (!info.has_result()) {
          if (info.state() == v2::kJobCancelled) {
            return {StatusCode::kFailed, "job " + command.job() + " was cancelled: " + info.message() +
                                             " (no partial result is served)"};
          }
          if (info.state() == v2::kJobFailed) {
            return {StatusCode::kFailed, "job " + command.job() + " failed: " + info.message()};
          }
          return {StatusCode::kUnavailable, "job " + command.job() + " is not finished (" + info.message() + ")"};
        }
        payload = store_.Result(*record);
        break;
      case v2::kPayloadPointResult:
        if (info.state() == v2::kJobCancelled) {
          return {StatusCode::kFailed, "job " + command.job() + " was cancelled: its points are not served"};
        }
        payload = store_.Point(command.job(), command.point());
        if (!payload) {
          return {StatusCode::kUnavailable, "job " + command.job() + " has no result for point " +
                                                std::to_string(command.point()) + " (yet)"};
        }
        break;
      case v2::kPayloadBundle:
        payload = store_.Bundle(*record);
        break;
      default:
        return {StatusCode::kBadRequest, "fetch: unknown payload " + std::to_string(static_cast<int>(command.payload()))};
    }
    if (!payload) return {StatusCode::kFailed, "job " + command.job() + ": its stored payload is missing"};
    bytes = std::move(*payload);
    sha = Sha256Hex(bytes);
    std::lock_guard lock(mutex_);
    cache_ = {key, bytes, sha};
  }
  const std::size_t count = ChunkCount(bytes.size(), kJobChunkBytes);
  const std::size_t index = command.chunk_index();
  const auto span = ChunkAt(bytes.size(), kJobChunkBytes, index);
  if (!span) {
    return {StatusCode::kBadRequest,
            "chunk " + std::to_string(index) + " of " + std::to_string(count) + " does not exist"};
  }
  {
    // A fetch protects its job from retention until its last chunk, or the lease runs out.
    std::lock_guard lock(mutex_);
    auto it = reads_.find(command.job());
    if (index + 1 == count) {
      if (it != reads_.end()) {
        reads_.erase(it);
        store_.EndRead(command.job());
      }
    } else if (it == reads_.end()) {
      reads_[command.job()] = std::chrono::steady_clock::now() + options_.read_lease;
      store_.BeginRead(command.job());
    } else {
      it->second = std::chrono::steady_clock::now() + options_.read_lease;
    }
  }
  reply.chunk_index(static_cast<std::uint32_t>(index));
  reply.chunk_count(static_cast<std::uint32_t>(count));
  reply.payload_sha256(sha);
  reply.chunk().assign(bytes.begin() + static_cast<std::ptrdiff_t>(span->begin),
                       bytes.begin() + static_cast<std::ptrdiff_t>(span->end));
  return {StatusCode::kOk, "chunk"};
}

}  // namespace hector::orchestrator
