// The durable job store (issue 15 item 2; orchestrator/store): the job state machine, a store round
// trip (bundles and results as bytes, by hash), idempotent submit, the bounded queue, priorities,
// recovery of interrupted jobs, retention that never drops a job being read, and a store written
// by a process killed mid-write that opens clean with every committed job whole.
#include "hector/store/job_store.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <thread>

namespace hector::store {
namespace {

std::filesystem::path StoreDir() {
  return std::filesystem::temp_directory_path() / ("hector-store-" + std::to_string(::getpid()));
}

/// Removes this run's store directory at the end.
class RemoveStores : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(StoreDir()); }
};
const auto* const kRemoveStores = ::testing::AddGlobalTestEnvironment(new RemoveStores);

std::filesystem::path TempStore(const std::string& name) {
  auto dir = StoreDir();
  std::filesystem::create_directories(dir);
  auto p = dir / (name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
  return p;
}

constexpr JobState kAll[] = {JobState::kQueued, JobState::kRunning, JobState::kSucceeded,
                             JobState::kFailed, JobState::kCancelled};

TEST(JobState, EveryTransitionOfTheMachineAndNoOther) {
  const std::set<std::pair<JobState, JobState>> legal = {
      {JobState::kQueued, JobState::kRunning},     {JobState::kQueued, JobState::kCancelled},
      {JobState::kRunning, JobState::kSucceeded},  {JobState::kRunning, JobState::kFailed},
      {JobState::kRunning, JobState::kCancelled},  {JobState::kRunning, JobState::kQueued}};
  for (auto from : kAll) {
    for (auto to : kAll) {
      EXPECT_EQ(IsLegalTransition(from, to), legal.count({from, to}) == 1)
          << JobStateName(from) << " -> " << JobStateName(to);
    }
    EXPECT_EQ(ParseJobState(JobStateName(from)), from);
  }
  EXPECT_FALSE(ParseJobState("done"));
  EXPECT_TRUE(IsTerminal(JobState::kCancelled));
  EXPECT_FALSE(IsTerminal(JobState::kRunning));
}

TEST(JobStore, RoundTripWithTransitionsProgressAndResultBytes) {
  const auto path = TempStore("roundtrip");
  const std::string bundle("bundle\0with\xff bytes", 18);
  const std::string result("result\0\x01\x02", 9);
  std::string id;
  {
    JobStore s(path.string(), "orch-a");
    const auto sub = s.Submit("sub-1", "mission", "patm", 0, bundle);
    ASSERT_TRUE(sub.created);
    id = sub.job.job;
    EXPECT_EQ(id, "orch-a/1");
    EXPECT_EQ(sub.job.state, JobState::kQueued);
    s.Move(id, JobState::kRunning, "started");
    s.SetProgress(id, 3, 12, "points 3/12");
    const auto done = s.Finish(id, JobState::kSucceeded, result, "converged");
    EXPECT_EQ(done.state, JobState::kSucceeded);
    EXPECT_TRUE(done.finished_at_ms.has_value());
  }
  JobStore s(path.string(), "orch-a");  // reopened: everything is on disk
  const auto j = s.Find(id);
  ASSERT_TRUE(j);
  EXPECT_EQ(j->state, JobState::kSucceeded);
  EXPECT_EQ(j->points_done, 12u) << "a succeeded job has done all its points (its last progress was 3/12)";
  EXPECT_EQ(j->points_total, 12u);
  EXPECT_EQ(s.Bundle(*j), bundle);
  EXPECT_EQ(s.Result(*j).value_or(""), result);
  const auto t = s.Transitions(id);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_FALSE(t[0].from);
  EXPECT_EQ(t[0].to, JobState::kQueued);
  EXPECT_EQ(t[1].to, JobState::kRunning);
  EXPECT_EQ(t[2].to, JobState::kSucceeded);
  EXPECT_EQ(t[2].message, "converged");
  EXPECT_LE(t[0].at_ms, t[2].at_ms);
  EXPECT_EQ(IsoUtc(0), "1970-01-01T00:00:00.000Z");
}

TEST(JobStore, ResentSubmitAnswersTheSameJobAndIllegalMovesAreRefused) {
  JobStore s(TempStore("idempotent").string(), "orch-a");
  const auto a = s.Submit("sub-1", "mission", "patm", 0, "b");
  const auto b = s.Submit("sub-1", "mission", "patm", 0, "b");
  EXPECT_TRUE(a.created);
  EXPECT_FALSE(b.created);
  EXPECT_EQ(a.job.job, b.job.job);
  EXPECT_EQ(s.Jobs().size(), 1u);
  s.Move(a.job.job, JobState::kCancelled, "cancelled while queued");
  try {
    s.Move(a.job.job, JobState::kRunning, "start");
    ADD_FAILURE() << "a cancelled job started";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("cancelled -> running is not a legal transition"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(s.Find(a.job.job)->state, JobState::kCancelled);
  EXPECT_THROW(s.Move("orch-a/99", JobState::kRunning, ""), StoreError);
  EXPECT_THROW(s.Finish(a.job.job, JobState::kCancelled, "r", ""), StoreError);
}

TEST(JobStore, PriorityThenAgeAndABoundedQueue) {
  JobStore s(TempStore("queue").string(), "o");
  const auto low = s.Submit("1", "mission", "a", 0, "x", 3);
  const auto high = s.Submit("2", "mission", "b", 5, "y", 3);
  const auto low2 = s.Submit("3", "mission", "c", 0, "z", 3);
  EXPECT_THROW(s.Submit("4", "mission", "d", 0, "w", 3), QueueFull);
  EXPECT_EQ(s.NextQueued()->job, high.job.job);
  s.Move(high.job.job, JobState::kRunning, "");
  EXPECT_EQ(s.NextQueued()->job, low.job.job);  // same priority: the older first
  s.Move(low.job.job, JobState::kRunning, "");
  EXPECT_EQ(s.NextQueued()->job, low2.job.job);
  EXPECT_NO_THROW(s.Submit("4", "mission", "d", 0, "w", 3));  // room again
}

TEST(JobStore, RecoverPutsRunningJobsBackInTheQueueKeepingSweepPoints) {
  const auto path = TempStore("recover");
  std::string id;
  {
    JobStore s(path.string(), "o");
    id = s.Submit("1", "sweep", "s", 0, "bundle").job.job;
    s.Move(id, JobState::kRunning, "started");
    s.SavePoint(id, 0, "point 0");
    s.SavePoint(id, 1, "point 1");
  }
  JobStore s(path.string(), "o");
  const auto back = s.Recover("orchestrator restarted");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].state, JobState::kQueued);
  EXPECT_EQ(back[0].message, "interrupted: orchestrator restarted");
  const auto points = s.Points(id);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].second, "point 1");
  EXPECT_TRUE(s.Recover("again").empty());
}

TEST(JobStore, RetentionByAgeAndCountNeverDropsAJobBeingRead) {
  JobStore s(TempStore("retain").string(), "o");
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) {
    const auto j = s.Submit(std::to_string(i), "mission", "m", 0, "bundle " + std::to_string(i)).job.job;
    s.Move(j, JobState::kRunning, "");
    s.Finish(j, JobState::kSucceeded, "result " + std::to_string(i), "");
    ids.push_back(j);
  }
  const auto queued = s.Submit("q", "mission", "m", 0, "queued bundle").job.job;
  s.BeginRead(ids[0]);  // the oldest is being downloaded
  const auto removed = s.Retain(std::chrono::milliseconds(0), 2, NowMs());
  EXPECT_EQ(removed, (std::vector<std::string>{ids[1]}));  // ids[0] is read, ids[2..3] the newest
  EXPECT_TRUE(s.Find(ids[0]));
  EXPECT_EQ(s.Result(*s.Find(ids[0])).value_or(""), "result 0");
  EXPECT_TRUE(s.Find(queued));
  s.EndRead(ids[0]);
  const auto later = s.Retain(std::chrono::milliseconds(1), 0, NowMs() + 60000);  // all old now
  EXPECT_EQ(later.size(), 3u);
  EXPECT_TRUE(s.Find(queued));  // never a queued job
  EXPECT_EQ(s.Bundle(*s.Find(queued)), "queued bundle");
}

TEST(JobStore, AStoreWrittenByAKilledProcessOpensWithEveryCommittedJobWhole) {
  const auto path = TempStore("killed");
  { JobStore init(path.string(), "o"); }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      JobStore s(path.string(), "o");
      for (int i = 0;; ++i) {
        const auto j = s.Submit("k" + std::to_string(i), "mission", "m", 0, std::string(4096, 'a' + i % 26)).job.job;
        s.Move(j, JobState::kRunning, "");
        s.Finish(j, JobState::kSucceeded, std::string(8192, 'r'), "");
      }
    } catch (...) {
    }
    ::_exit(1);
  }
  // Let it write, then kill it in the middle of whatever it is doing.
  for (int i = 0; i < 200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    try {
      JobStore peek(path.string(), "o");
      if (peek.Jobs().size() >= 20) break;
    } catch (const StoreError&) {
    }
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  JobStore s(path.string(), "o");  // the open runs the integrity check
  const auto jobs = s.Jobs();
  ASSERT_GE(jobs.size(), 20u);
  s.Recover("killed");
  for (const auto& j : s.Jobs()) {
    // Every job is whole: its bundle is there, its transitions end in its state, and a finished
    // one has its result.
    EXPECT_EQ(s.Bundle(j).size(), 4096u) << j.job;
    const auto t = s.Transitions(j.job);
    ASSERT_FALSE(t.empty()) << j.job;
    EXPECT_EQ(t.back().to, j.state) << j.job;
    if (j.state == JobState::kSucceeded) {
      EXPECT_EQ(s.Result(j).value_or("").size(), 8192u) << j.job;
    }
    EXPECT_TRUE(j.state == JobState::kSucceeded || j.state == JobState::kQueued) << j.job;
  }
}

}  // namespace
}  // namespace hector::store
