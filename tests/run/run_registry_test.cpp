// The orchestrator's command handler without DDS: submit → queued/running → done, status,
// cancel, chunked results whose concatenation hashes to result_sha256, and error replies.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "hector/common/sha256.hpp"
#include "run_registry.hpp"

namespace hector::orchestrator {
namespace {

v1::OrchestratorCommand Cmd(v1::CommandVerb verb, const std::string& run, std::uint32_t chunk = 0) {
  v1::OrchestratorCommand c;
  c.verb(verb);
  c.run(run);
  c.chunk_index(chunk);
  return c;
}

std::string WaitState(RunRegistry& r, const std::string& run, const std::string& not_state) {
  for (int i = 0; i < 500; ++i) {
    v1::OrchestratorCommandReply reply;
    r.Handle(Cmd(v1::kCommandStatus, run), reply);
    if (reply.state() != not_state && reply.state() != "queued") return reply.state();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "timeout";
}

TEST(RunRegistry, ResultTravelsInChunksThatHashToTheWhole) {
  // 2.5 chunks of a deterministic pseudo-random payload.
  std::string payload(kResultChunkBytes * 5 / 2, '\0');
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>((i * 2654435761u) >> 13);
  RunRegistry registry([&](const std::string& bundle, RunContext& c) {
    EXPECT_EQ(bundle, "bundle-bytes");
    c.set_progress("flight iteration 1");
    return payload;
  });
  auto submit = Cmd(v1::kCommandSubmit, "run-1");
  const std::string b = "bundle-bytes";
  submit.bundle().assign(b.begin(), b.end());
  v1::OrchestratorCommandReply reply;
  ASSERT_TRUE(registry.Handle(submit, reply).ok());
  EXPECT_EQ(reply.run(), "run-1");
  ASSERT_EQ(WaitState(registry, "run-1", "running"), "done");

  std::string joined;
  std::uint32_t count = 1;
  std::string sha;
  for (std::uint32_t i = 0; i < count; ++i) {
    v1::OrchestratorCommandReply chunk;
    ASSERT_TRUE(registry.Handle(Cmd(v1::kCommandResults, "run-1", i), chunk).ok());
    count = chunk.chunk_count();
    EXPECT_EQ(chunk.chunk_index(), i);
    EXPECT_LE(chunk.chunk().size(), kResultChunkBytes);
    sha = chunk.result_sha256();
    joined.append(chunk.chunk().begin(), chunk.chunk().end());
  }
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(joined, payload);
  EXPECT_EQ(Sha256Hex(joined), sha);

  v1::OrchestratorCommandReply past;
  EXPECT_EQ(registry.Handle(Cmd(v1::kCommandResults, "run-1", 3), past).code, StatusCode::kBadRequest);
  // A resent submit with the same run id is the same run, not a second one.
  v1::OrchestratorCommandReply again;
  EXPECT_TRUE(registry.Handle(submit, again).ok());
  EXPECT_EQ(again.state(), "done");
}

TEST(RunRegistry, FailureAndUnknownRunsAreAnsweredWithReasons) {
  RunRegistry registry([](const std::string&, RunContext&) -> std::string {
    throw std::runtime_error("aircraft bo105: does not load");
  });
  v1::OrchestratorCommandReply reply;
  EXPECT_EQ(registry.Handle(Cmd(v1::kCommandSubmit, "x"), reply).code, StatusCode::kBadRequest)
      << "a submit without a bundle";
  auto submit = Cmd(v1::kCommandSubmit, "bad");
  submit.bundle().push_back(1);
  ASSERT_TRUE(registry.Handle(submit, reply).ok());
  ASSERT_EQ(WaitState(registry, "bad", "running"), "failed");
  v1::OrchestratorCommandReply status;
  auto s = registry.Handle(Cmd(v1::kCommandStatus, "bad"), status);
  EXPECT_NE(s.message.find("does not load"), std::string::npos) << s.message;
  v1::OrchestratorCommandReply results;
  EXPECT_EQ(registry.Handle(Cmd(v1::kCommandResults, "bad"), results).code, StatusCode::kFailed);
  v1::OrchestratorCommandReply unknown;
  EXPECT_EQ(registry.Handle(Cmd(v1::kCommandStatus, "nope"), unknown).code,
            StatusCode::kBadRequest);
}

TEST(RunRegistry, CancelReachesTheRunningMission) {
  RunRegistry registry([](const std::string&, RunContext& c) -> std::string {
    while (!*c.cancel) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    throw std::runtime_error("cancelled at segment 3");
  });
  auto submit = Cmd(v1::kCommandSubmit, "long");
  submit.bundle().push_back(1);
  v1::OrchestratorCommandReply reply;
  ASSERT_TRUE(registry.Handle(submit, reply).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  v1::OrchestratorCommandReply cancel;
  ASSERT_TRUE(registry.Handle(Cmd(v1::kCommandCancel, "long"), cancel).ok());
  EXPECT_EQ(WaitState(registry, "long", "running"), "cancelled");
}

// The real mission loop does not throw on cancel: it returns its partial result (status
// kCancelled). The run still ends cancelled and `results` serves no result.
TEST(RunRegistry, ACancelledRunThatReturnsAPartialResultEndsCancelledWithoutAResult) {
  RunRegistry registry([](const std::string&, RunContext& c) -> std::string {
    while (!*c.cancel) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return "partial result of a cancelled mission";
  });
  auto submit = Cmd(v1::kCommandSubmit, "partial");
  submit.bundle().push_back(1);
  v1::OrchestratorCommandReply reply;
  ASSERT_TRUE(registry.Handle(submit, reply).ok());
  EXPECT_EQ(WaitState(registry, "partial", "queued"), "running");
  v1::OrchestratorCommandReply cancel;
  ASSERT_TRUE(registry.Handle(Cmd(v1::kCommandCancel, "partial"), cancel).ok());
  EXPECT_EQ(WaitState(registry, "partial", "running"), "cancelled");
  v1::OrchestratorCommandReply results;
  const auto status = registry.Handle(Cmd(v1::kCommandResults, "partial"), results);
  EXPECT_EQ(status.code, StatusCode::kFailed);
  EXPECT_NE(status.message.find("partial result is discarded"), std::string::npos) << status.message;
  EXPECT_TRUE(results.chunk().empty());
}

}  // namespace
}  // namespace hector::orchestrator
