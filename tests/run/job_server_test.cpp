// The orchestrator's job server (issue 15) on a real SQLite store with a scripted executor: an
// idempotent submit, priorities, a bounded queue, cancel of a queued and of a running job (no
// partial result served), a failed job with its result, a stop that puts a running job back in
// the queue and a restart that recovers it (a sweep keeps its points), chunked fetches checked by
// hash, retention that spares a job being fetched, and every state change announced.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <random>
#include <thread>

#include "hector/common/sha256.hpp"
#include "job_server.hpp"

namespace hector::orchestrator {
namespace {

using namespace std::chrono_literals;
using store::JobState;

std::string TempDir() {
  auto base = std::filesystem::temp_directory_path() / ("hector-job-server-" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(base);
  return base.string();
}

/// Bundles are scripts: "ok:<result>", "fail:<failure>", "throw:<why>", "block" (until released
/// or cancelled), "sweep:<n>" (n points, each stored; stops at a point boundary when cancelled).
class ScriptedExecutor final : public JobExecutor {
 public:
  JobDescription Describe(const std::string& bundle) override {
    if (bundle.rfind("bad", 0) == 0) throw std::runtime_error("line 1: not a bundle");
    return {bundle.rfind("sweep", 0) == 0 ? "sweep" : "mission", bundle, 1};
  }
  JobOutcome Run(const std::string& bundle, JobContext& c) override {
    {
      std::lock_guard lock(m);
      started.push_back(bundle);
    }
    cv.notify_all();
    const auto colon = bundle.find(':');
    const std::string verb = bundle.substr(0, colon);
    const std::string arg = colon == std::string::npos ? "" : bundle.substr(colon + 1);
    if (verb == "ok") return {JobState::kSucceeded, "", arg, "done"};
    if (verb == "fail") return {JobState::kFailed, arg, "partial-but-real:" + arg, arg + ": reason"};
    if (verb == "throw") throw std::runtime_error(arg);
    if (verb == "block") {
      std::unique_lock lock(m);
      // A real executor checks its flag between requests: poll it.
      while (!cv.wait_for(lock, 5ms, [&] { return release || c.cancel->load(); })) {
      }
      if (c.cancel->load()) throw std::runtime_error("cancelled");
      return {JobState::kSucceeded, "", "released", "done"};
    }
    if (verb == "sweep") {
      const int n = std::stoi(arg);
      for (int i = 0; i < n; ++i) {
        if (c.cancel->load()) throw std::runtime_error("cancelled");
        std::string r;
        if (auto stored = c.stored_point(static_cast<std::uint64_t>(i))) {
          r = *stored;
          ++reused;
        } else {
          r = "point-" + std::to_string(i);
          ++computed;
          c.completed_point(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(n), "x=" + std::to_string(i),
                            "converged", i * 1.5, r);
        }
        c.progress(static_cast<std::uint64_t>(i + 1), static_cast<std::uint64_t>(n), "sweep", 0, "points");
        if (i + 1 == stop_after_points) {
          std::unique_lock lock(m);
          at_point = true;
          cv.notify_all();
          while (!cv.wait_for(lock, 5ms, [&] { return c.cancel->load(); })) {
          }
        }
      }
      return {JobState::kSucceeded, "", "table", "done"};
    }
    throw std::logic_error("unknown script " + bundle);
  }
  void Release() {
    std::lock_guard lock(m);
    release = true;
    cv.notify_all();
  }
  bool WaitStarted(std::size_t n) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, 10s, [&] { return started.size() >= n; });
  }
  bool WaitAtPoint() {
    std::unique_lock lock(m);
    return cv.wait_for(lock, 10s, [&] { return at_point; });
  }
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::string> started;
  bool release = false;
  bool at_point = false;
  int stop_after_points = -1;
  std::atomic<int> computed{0}, reused{0};
};

class RecordingEvents final : public JobEvents {
 public:
  void State(const v2::JobInfo& info, const std::string&, std::uint32_t) override {
    std::lock_guard lock(m);
    states[info.job()].push_back(info.state());
  }
  void Point(const v2::JobPointEvent& e) override {
    std::lock_guard lock(m);
    points.push_back(e.index());
  }
  void Removed(const std::string& job) override {
    std::lock_guard lock(m);
    removed.push_back(job);
  }
  std::mutex m;
  std::vector<std::string> removed;
  std::map<std::string, std::vector<v2::JobState>> states;
  std::vector<std::uint64_t> points;
};

v2::JobCommand Command(v2::JobVerb verb, const std::string& job = "") {
  v2::JobCommand c;
  c.verb(verb);
  c.job(job);
  return c;
}

v2::JobCommand Submit(const std::string& script, const std::string& submission, int priority = 0) {
  auto c = Command(v2::kJobSubmit);
  c.submission_id(submission);
  c.priority(priority);
  c.bundle().assign(script.begin(), script.end());
  return c;
}

struct Fixture {
  std::string dir = TempDir();
  std::unique_ptr<store::JobStore> store;
  ScriptedExecutor executor;
  RecordingEvents events;
  std::unique_ptr<JobServer> server;
  JobServerOptions options;
  Fixture() { options.instance = "orch-a"; }
  void Open() {
    store = std::make_unique<store::JobStore>(dir + "/jobs.sqlite", options.instance);
    server = std::make_unique<JobServer>(*store, executor, events, options);
    server->Start();
  }
  void Close() {
    server.reset();
    store.reset();
  }
  v2::JobCommandReply Call(const v2::JobCommand& c, Status* status = nullptr) {
    v2::JobCommandReply r;
    auto s = server->Handle(c, r);
    if (status != nullptr) *status = s;
    return r;
  }
  v2::JobInfo Info(const std::string& job) {
    auto r = Call(Command(v2::kJobStatus, job));
    EXPECT_EQ(r.jobs().size(), 1u);
    return r.jobs().empty() ? v2::JobInfo{} : r.jobs()[0];
  }
  v2::JobInfo WaitTerminal(const std::string& job) {
    for (int i = 0; i < 1000; ++i) {
      auto info = Info(job);
      if (info.state() != v2::kJobQueued && info.state() != v2::kJobRunning) return info;
      std::this_thread::sleep_for(10ms);
    }
    ADD_FAILURE() << job << " did not finish";
    return Info(job);
  }
  /// Every chunk of a payload, the hash checked.
  std::string Fetch(const std::string& job, v2::JobPayload payload, std::uint64_t point, Status* status) {
    std::string out;
    std::uint32_t count = 1;
    for (std::uint32_t i = 0; i < count; ++i) {
      auto c = Command(v2::kJobFetch, job);
      c.payload(payload);
      c.point(point);
      c.chunk_index(i);
      auto r = Call(c, status);
      if (!status->ok()) return "";
      count = r.chunk_count();
      out.append(r.chunk().begin(), r.chunk().end());
      EXPECT_EQ(i + 1 == count ? Sha256Hex(out) : r.payload_sha256(), r.payload_sha256());
    }
    return out;
  }
};

TEST(JobServer, SubmitIsIdempotentAndTheJobIdNamesTheOrchestrator) {
  Fixture f;
  f.Open();
  Status s;
  auto a = f.Call(Submit("ok:R1", "sub-1"), &s);
  ASSERT_TRUE(s.ok()) << s.message;
  const std::string job = a.jobs()[0].job();
  EXPECT_EQ(job.rfind("orch-a/", 0), 0u) << job;
  EXPECT_EQ(a.jobs()[0].orchestrator(), "orch-a");
  auto b = f.Call(Submit("ok:R1", "sub-1"), &s);  // the resend of a lost reply
  EXPECT_EQ(b.jobs()[0].job(), job);
  EXPECT_EQ(s.message, "already submitted");
  auto done = f.WaitTerminal(job);
  EXPECT_EQ(done.state(), v2::kJobSucceeded);
  EXPECT_TRUE(done.has_result());
  EXPECT_GE(done.finished_at_ms(), done.started_at_ms());
  EXPECT_EQ(f.executor.started.size(), 1u) << "a resent submit never runs twice";
  EXPECT_EQ(f.Fetch(job, v2::kPayloadResult, 0, &s), "R1");
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(f.Fetch(job, v2::kPayloadBundle, 0, &s), "ok:R1");
  // Announced: queued, running, succeeded (the first announcement may be the start's replay).
  // The announcement follows the store's update on the job's thread: wait for it (bounded).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (;;) {
    {
      std::lock_guard lock(f.events.m);
      const auto& st = f.events.states[job];
      if ((st.size() >= 3 && st.back() == v2::kJobSucceeded) ||
          std::chrono::steady_clock::now() > until) {
        std::string seen;
        for (auto state : st) seen += std::to_string(static_cast<int>(state)) + " ";
        ASSERT_GE(st.size(), 3u) << "announced states: " << seen;
        EXPECT_EQ(st.back(), v2::kJobSucceeded) << "announced states: " << seen;
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

TEST(JobServer, BadBundlesAndUnknownJobsAreRefusedWithTheirReason) {
  Fixture f;
  f.Open();
  Status s;
  f.Call(Submit("bad bundle", "sub-bad"), &s);
  EXPECT_EQ(s.code, StatusCode::kBadRequest);
  EXPECT_NE(s.message.find("line 1: not a bundle"), std::string::npos) << s.message;
  f.Call(Submit("ok:x", ""), &s);
  EXPECT_EQ(s.code, StatusCode::kBadRequest);
  EXPECT_NE(s.message.find("submission_id"), std::string::npos) << s.message;
  f.Call(Command(v2::kJobStatus, "orch-a/999"), &s);
  EXPECT_EQ(s.code, StatusCode::kBadRequest);
  EXPECT_NE(s.message.find("no job 'orch-a/999' on orchestrator orch-a"), std::string::npos) << s.message;
}

TEST(JobServer, PrioritiesThenAgeAndAFullQueueAnswersBusy) {
  Fixture f;
  f.options.max_queued = 3;
  f.Open();
  Status s;
  const auto blocker = f.Call(Submit("block", "s0")).jobs()[0].job();
  ASSERT_TRUE(f.executor.WaitStarted(1));
  const auto low = f.Call(Submit("ok:low", "s1", 0)).jobs()[0].job();
  const auto high = f.Call(Submit("ok:high", "s2", 5)).jobs()[0].job();
  const auto mid = f.Call(Submit("ok:mid", "s3", 1)).jobs()[0].job();
  auto full = f.Call(Submit("ok:more", "s4"), &s);
  EXPECT_TRUE(full.queue_full());
  EXPECT_EQ(s.code, StatusCode::kUnavailable);
  EXPECT_NE(s.message.find("--max-queued"), std::string::npos) << s.message;
  f.executor.Release();
  for (const auto& j : {blocker, low, high, mid}) EXPECT_EQ(f.WaitTerminal(j).state(), v2::kJobSucceeded);
  EXPECT_EQ(f.executor.started, (std::vector<std::string>{"block", "ok:high", "ok:mid", "ok:low"}));
}

TEST(JobServer, CancelledJobsNeverServeAResult) {
  Fixture f;
  f.Open();
  Status s;
  const auto running = f.Call(Submit("block", "s0")).jobs()[0].job();
  ASSERT_TRUE(f.executor.WaitStarted(1));
  const auto queued = f.Call(Submit("ok:never", "s1")).jobs()[0].job();
  auto c = f.Call(Command(v2::kJobCancel, queued), &s);
  EXPECT_EQ(c.jobs()[0].state(), v2::kJobCancelled);
  f.Call(Command(v2::kJobCancel, running), &s);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(f.WaitTerminal(running).state(), v2::kJobCancelled);
  EXPECT_FALSE(f.Info(running).has_result());
  f.Fetch(running, v2::kPayloadResult, 0, &s);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_NE(s.message.find("cancelled"), std::string::npos) << s.message;
  EXPECT_EQ(f.executor.started.size(), 1u) << "the cancelled queued job never started";
  // A cancel of a finished job changes nothing.
  f.Call(Command(v2::kJobCancel, running), &s);
  EXPECT_EQ(f.Info(running).state(), v2::kJobCancelled);
}

TEST(JobServer, AFailedJobCarriesItsFailureAndResultAnErrorHasNone) {
  Fixture f;
  f.Open();
  Status s;
  const auto diverged = f.Call(Submit("fail:diverged", "s0")).jobs()[0].job();
  const auto error = f.Call(Submit("throw:no ready replica of: trim", "s1")).jobs()[0].job();
  auto d = f.WaitTerminal(diverged);
  EXPECT_EQ(d.state(), v2::kJobFailed);
  EXPECT_EQ(d.failure(), "diverged");
  EXPECT_TRUE(d.has_result());
  EXPECT_EQ(f.Fetch(diverged, v2::kPayloadResult, 0, &s), "partial-but-real:diverged");
  auto e = f.WaitTerminal(error);
  EXPECT_EQ(e.state(), v2::kJobFailed);
  EXPECT_EQ(e.failure(), "error");
  EXPECT_FALSE(e.has_result());
  EXPECT_NE(e.message().find("no ready replica of: trim"), std::string::npos) << e.message();
}

TEST(JobServer, AStopRequeuesTheRunningSweepAndARestartResumesAfterItsLastPoint) {
  Fixture f;
  f.executor.stop_after_points = 3;
  f.Open();
  Status s;
  const auto job = f.Call(Submit("sweep:5", "s0")).jobs()[0].job();
  ASSERT_TRUE(f.executor.WaitAtPoint());
  f.server->Stop(50ms);  // the grace period ends: the sweep is interrupted at its point boundary
  EXPECT_EQ(f.store->Find(job)->state, JobState::kQueued);
  f.Call(Submit("ok:late", "s1"), &s);
  EXPECT_EQ(s.code, StatusCode::kShuttingDown) << "a stopping orchestrator takes no new job";
  f.Close();
  EXPECT_EQ(f.executor.computed.load(), 3);

  f.executor.stop_after_points = -1;
  f.Open();  // a restart on the same store
  auto done = f.WaitTerminal(job);
  EXPECT_EQ(done.state(), v2::kJobSucceeded);
  EXPECT_EQ(f.executor.computed.load(), 5) << "points 0..2 were not computed again";
  EXPECT_EQ(f.executor.reused.load(), 3);
  EXPECT_EQ(f.Fetch(job, v2::kPayloadPointResult, 4, &s), "point-4");
  EXPECT_EQ(f.Fetch(job, v2::kPayloadPointResult, 1, &s), "point-1");
  f.Fetch(job, v2::kPayloadPointResult, 9, &s);
  EXPECT_EQ(s.code, StatusCode::kUnavailable);
  std::lock_guard lock(f.events.m);
  EXPECT_EQ(f.events.points, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
}

TEST(JobServer, ACrashedRunIsRecoveredAtStart) {
  Fixture f;
  {
    // What a killed orchestrator leaves: a job the store says is running.
    store::JobStore st(f.dir + "/jobs.sqlite", "orch-a");
    auto j = st.Submit("s0", "mission", "m", 0, "ok:after-crash").job;
    st.Move(j.job, JobState::kRunning, "running");
  }
  f.Open();
  auto jobs = f.store->Jobs();
  ASSERT_EQ(jobs.size(), 1u);
  auto done = f.WaitTerminal(jobs[0].job);
  EXPECT_EQ(done.state(), v2::kJobSucceeded);
  Status s;
  EXPECT_EQ(f.Fetch(jobs[0].job, v2::kPayloadResult, 0, &s), "after-crash");
  bool interrupted = false;
  for (const auto& t : f.store->Transitions(jobs[0].job)) interrupted |= t.message.find("interrupted") != std::string::npos;
  EXPECT_TRUE(interrupted);
}

TEST(JobServer, ChunkedFetchesSpareTheirJobFromRetention) {
  Fixture f;
  f.options.retain_jobs = 1;
  f.Open();
  Status s;
  const std::string big(3 * kJobChunkBytes + 17, 'x');
  const auto first = f.Call(Submit("ok:" + big, "s0")).jobs()[0].job();
  f.WaitTerminal(first);
  auto c = Command(v2::kJobFetch, first);
  c.payload(v2::kPayloadResult);
  auto r = f.Call(c, &s);  // chunk 0 of 4: a read is open
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(r.chunk_count(), 4u);
  const auto second = f.Call(Submit("ok:small", "s1")).jobs()[0].job();
  f.WaitTerminal(second);  // retention runs after each job: keep 1, but `first` is being read
  EXPECT_TRUE(f.store->Find(first).has_value());
  EXPECT_EQ(f.Fetch(first, v2::kPayloadResult, 0, &s), big);  // the whole read completes
  const auto third = f.Call(Submit("ok:tiny", "s2")).jobs()[0].job();
  f.WaitTerminal(third);
  // Retention runs after the job's terminal state is stored and announced: wait for it (bounded)
  // rather than race it (this assertion failed once under a loaded machine). It removes the rows
  // first, then announces each removal: wait for the announcements too (under ASan the second came
  // after the rows were gone and before the check).
  auto removals = [&] {
    std::lock_guard lock(f.events.m);
    return f.events.removed.size();
  };
  for (int i = 0; i < 500 && (f.store->Find(first).has_value() || f.store->Find(second).has_value() ||
                              removals() < 2);
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(f.store->Find(first).has_value()) << "read finished: retention applies again";
  auto list = f.Call(Command(v2::kJobList));
  EXPECT_EQ(list.jobs().size(), 1u);
  std::lock_guard lock(f.events.m);
  auto removed = f.events.removed;
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{first, second})) << "removed jobs are unregistered";
}

}  // namespace
}  // namespace hector::orchestrator
