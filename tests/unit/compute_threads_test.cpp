// Issue 18 item 2: `--threads N`. The compute pool runs every index exactly once whatever the
// number of threads, callers and nesting, and passes a body's exception on; the batch solvers the
// services run (trim, engine, engine rating, emissions) answer bit-identically with no pool, 1,
// 2 and 4 threads — every field of every point, good and bad points mixed, wall times aside.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "emissions_msgsPubSubTypes.h"
#include "emissions_wire.hpp"
#include "engine_msgsPubSubTypes.h"
#include "engine_wire.hpp"
#include "hector/common/compute_pool.hpp"
#include "hector/dds/work_queue.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "process.hpp"
#include "trim_msgsPubSubTypes.h"
#include "trim_wire.hpp"

namespace hector::test {
namespace {

TEST(ComputePool, EveryIndexRunsExactlyOnceForAnyThreadCount) {
  for (unsigned threads : {1u, 2u, 3u, 8u}) {
    ComputePool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{7},
                          std::size_t{1000}}) {
      std::vector<std::atomic<int>> hits(n);
      pool.ForEach(n, [&](std::size_t i) { ++hits[i]; });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << threads << " " << n << " " << i;
    }
  }
  EXPECT_EQ(ComputePool(0).threads(), 1u);
}

TEST(ComputePool, HelpersReallyTakePartAndConcurrentAndNestedCallersFinish) {
  ComputePool pool(3);
  // Each body waits until a second thread is inside a body too: finishes only if a helper works.
  std::atomic<int> inside{0};
  std::atomic<int> max_inside{0};
  pool.ForEach(6, [&](std::size_t) {
    const int now = ++inside;
    int seen = max_inside.load();
    while (now > seen && !max_inside.compare_exchange_weak(seen, now)) {}
    for (int k = 0; k < 2000 && max_inside.load() < 2; ++k) std::this_thread::yield();
    --inside;
  });
  EXPECT_GE(max_inside.load(), 2);
  // Four callers at once, each body running a nested ForEach: every index once, nothing hangs.
  std::vector<std::atomic<int>> hits(4 * 50 * 10);
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&, c] {
      pool.ForEach(50, [&](std::size_t i) {
        pool.ForEach(10, [&](std::size_t j) { ++hits[(c * 50 + i) * 10 + j]; });
      });
    });
  }
  for (auto& t : callers) t.join();
  for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
}

TEST(ComputePool, ABodysExceptionReachesTheCallerAfterTheOthersFinished) {
  ComputePool pool(2);
  std::atomic<int> running{0};
  EXPECT_THROW(pool.ForEach(100,
                            [&](std::size_t i) {
                              ++running;
                              if (i == 3) {
                                --running;
                                throw std::runtime_error("point 3");
                              }
                              --running;
                            }),
               std::runtime_error);
  EXPECT_EQ(running.load(), 0) << "ForEach returned while a body still ran";
  // The pool still works afterwards.
  std::atomic<int> n{0};
  pool.ForEach(10, [&](std::size_t) { ++n; });
  EXPECT_EQ(n.load(), 10);
}

// The services' work queue with two request threads (trim, engine, emissions: --threads 2): two
// requests are computed at once, a full queue still refuses, and Stop() answers what waits.
TEST(WorkQueue, TwoWorkersRunTwoRequestsAtOnceAndStopDrainsTheRest) {
  dds::WorkQueue queue(2, 2, 2);
  EXPECT_EQ(queue.workers(), 2u);
  std::atomic<int> running{0};
  std::atomic<bool> both{false};
  std::atomic<bool> release{false};
  auto blocker = [&](bool shutting_down) {
    ASSERT_FALSE(shutting_down);
    if (++running == 2) both = true;
    while (!release.load()) std::this_thread::yield();
  };
  queue.Push(blocker);
  queue.Push(blocker);
  for (int k = 0; k < 200000 && !both.load(); ++k) std::this_thread::yield();
  EXPECT_TRUE(both.load()) << "the second request waited for the first";
  // Both workers busy: two may wait, the third is refused (kBusy at the server).
  std::atomic<int> drained{0};
  auto count_drained = [&](bool shutting_down) { drained += shutting_down ? 1 : 0; };
  EXPECT_TRUE(queue.TryPush(count_drained));
  EXPECT_TRUE(queue.TryPush(count_drained));
  EXPECT_FALSE(queue.TryPush(count_drained));
  EXPECT_EQ(queue.queued(), 2u);
  std::thread stopper([&] { queue.Stop(); });
  // Once intake has stopped, TryPush answers at once (shutting down) instead of refusing.
  std::atomic<int> answered_at_once{0};
  auto probe = [&](bool shutting_down) { answered_at_once += shutting_down ? 1 : 0; };
  while (!queue.TryPush(probe)) std::this_thread::yield();
  EXPECT_EQ(answered_at_once.load(), 1);
  release = true;
  stopper.join();
  EXPECT_EQ(drained.load(), 2) << "the waiting requests are answered shutting down";
  EXPECT_EQ(queue.jobs_done(), 4u);
}

// Wall times are the only fields that may differ between two runs of the same request.
template <class Reply>
void ClearWallTimes(Reply& reply) {
  for (auto& p : reply.points()) {
    if constexpr (requires { p.point(); }) {
      p.point().summary().wall_time_s(0.0);
    } else {
      p.summary().wall_time_s(0.0);
    }
  }
}

// The CDR bytes of a reply: what "bit-identical" means (operator== would call NaN != NaN).
template <class PubSub, class Reply>
std::vector<unsigned char> Bytes(Reply& reply) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&reply)());
  EXPECT_TRUE(type.serialize(&reply, &payload));
  return {payload.data, payload.data + payload.length};
}

template <class Reply, class PubSub, class Solve>
void ExpectSameForEveryThreadCount(const Solve& solve, std::size_t expected_points,
                                   std::size_t bad_points) {
  Reply serial;
  const Status serial_status = solve(serial, nullptr);
  ASSERT_EQ(serial.points().size(), expected_points);
  // The batch is real work: all but the deliberately bad points are answered kOk.
  std::size_t ok = 0;
  for (const auto& p : serial.points()) ok += p.status().code() == v1::kOk ? 1 : 0;
  EXPECT_EQ(ok, expected_points - bad_points);
  ClearWallTimes(serial);
  for (unsigned threads : {1u, 2u, 4u}) {
    ComputePool pool(threads);
    Reply parallel;
    const Status status = solve(parallel, &pool);
    ClearWallTimes(parallel);
    EXPECT_EQ(status.code, serial_status.code) << threads;
    EXPECT_EQ(status.message, serial_status.message) << threads;
    ASSERT_EQ(parallel.points().size(), serial.points().size());
    EXPECT_EQ(Bytes<PubSub>(parallel), Bytes<PubSub>(serial)) << threads << " threads";
  }
}

TEST(BatchThreads, TrimBatchIsBitIdenticalWithAndWithoutThreads) {
  auto loaded = trim::LoadAircraftModel(SourcePath("data/aircraft/bo105.textproto"));
  ASSERT_TRUE(loaded.aircraft);
  v1::TrimRequest request;
  request.inflow(v1::kInflowSkewed);
  for (int k = 0; k < 12; ++k) {
    v1::TrimPointRequest p;
    p.airspeed_m_per_s(k == 5 ? -3.0 : 5.0 + 5.0 * k);  // point 5 is bad
    p.gross_mass_kg(2000.0 + 25.0 * k);
    p.altitude_m(300.0 * (k % 4));
    p.height_agl_m(-1.0);
    request.points().push_back(p);
  }
  ExpectSameForEveryThreadCount<v1::TrimReply, v1::TrimReplyPubSubType>(
      [&](v1::TrimReply& reply, ComputePool* pool) {
        return trim::SolveTrimBatch(*loaded.aircraft, request, reply, pool);
      },
      12, 1);
}

TEST(BatchThreads, EngineAndRatingBatchesAreBitIdenticalWithAndWithoutThreads) {
  auto loaded = engine::LoadEngineModel(SourcePath("data/engines/allison-250-c20b.textproto"));
  ASSERT_TRUE(loaded.engine);
  v1::EngineRequest request;
  for (int k = 0; k < 12; ++k) {
    v1::EnginePointRequest p;
    p.shaft_power_W(k == 7 ? -1.0 : 60e3 + 20e3 * k);  // point 7 is bad
    p.altitude_m(500.0 * (k % 3));
    p.mach(0.05 * (k % 4));
    request.points().push_back(p);
  }
  ExpectSameForEveryThreadCount<v1::EngineReply, v1::EngineReplyPubSubType>(
      [&](v1::EngineReply& reply, ComputePool* pool) {
        return engine::SolveEngineBatch(*loaded.engine, request, reply, pool);
      },
      12, 1);
  v1::EngineRatingRequest rating;
  for (int k = 0; k < 6; ++k) {
    v1::EngineRatingPoint r;
    r.rating(k == 2 ? "no-such-rating" : (k % 2 == 0 ? "take-off" : "max-continuous"));
    r.altitude_m(1000.0 * k);
    rating.points().push_back(r);
  }
  ExpectSameForEveryThreadCount<v1::EngineRatingReply, v1::EngineRatingReplyPubSubType>(
      [&](v1::EngineRatingReply& reply, ComputePool* pool) {
        return engine::SolveRatingBatch(*loaded.engine, rating, reply, pool);
      },
      6, 1);
}

TEST(BatchThreads, EmissionsBatchIsBitIdenticalWithAndWithoutThreads) {
  auto loaded = emissions::LoadCombustor(SourcePath("data/combustors/allison-250-c20b.textproto"));
  ASSERT_TRUE(loaded.model);
  v1::EmissionsRequest request;
  for (int k = 0; k < 8; ++k) {
    v1::EmissionsPointRequest p;
    p.p3_Pa(k == 3 ? -5.0 : 3.0e5 + 0.5e5 * k);  // point 3 is bad
    p.t3_K(450.0 + 15.0 * k);
    p.w3_kg_per_s(1.1 + 0.05 * k);
    p.fuel_flow_kg_per_s(0.015 + 0.002 * k);
    request.points().push_back(p);
  }
  ExpectSameForEveryThreadCount<v1::EmissionsReply, v1::EmissionsReplyPubSubType>(
      [&](v1::EmissionsReply& reply, ComputePool* pool) {
        return emissions::SolveEmissionsBatch(*loaded.model, request, reply, pool);
      },
      8, 1);
}

}  // namespace
}  // namespace hector::test
