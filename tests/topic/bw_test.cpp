// `hector topic bw` against hector-test-stream, a writer of known rate and message size, over
// loopback DDS. Isolation: domain 63 + a namespace of its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "files.hpp"
#include "hector/dds/type_registry.hpp"
#include "process.hpp"
#include "test_stream.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

TEST(Bw, MeasuresRateTimesTheSerializedSizeOfAKnownWriter) {
  constexpr double kRateHz = 20.0;
  constexpr std::size_t kPoints = 40;
  const auto ns = UniqueNamespace("bw");
  const auto dir = MakeTempDir();
  SpawnOptions wo;
  wo.stderr_path = dir + "/stream.log";
  auto writer = ChildProcess::Spawn(
      {BinPath("hector-test-stream"), "--domain-id", std::to_string(TestDomain()), "--namespace",
       ns, "--count", "0", "--rate-hz", "20", "--points", std::to_string(kPoints)},
      wo);
  auto r = RunCommand(
      HectorCli(ns, {"topic", "bw", kStreamTopic, "--json", "--window", "3", "--timeout", "7"}),
      40s);
  ASSERT_EQ(r.exit_code, 0) << r.err << ReadText(dir + "/stream.log");
  auto lines = NonEmptyLines(r.out);
  ASSERT_FALSE(lines.empty()) << r.err;
  auto last = nlohmann::json::parse(lines.back(), nullptr, false);
  ASSERT_FALSE(last.is_discarded()) << lines.back();
  EXPECT_EQ(last["topic"], kStreamTopic);

  // The size is exact: every message is the CDR of MakeStreamSample(i, 40), one size for all i.
  auto ts = dds::FindTopicType("hector::v1::TrimRequest")->make_type_support();
  auto sample = MakeStreamSample(7, kPoints);
  const auto size = static_cast<double>(dds::Serialize(ts, &sample).size());
  EXPECT_EQ(last["size_mean_bytes"].get<double>(), size) << last.dump();
  EXPECT_EQ(last["size_min_bytes"].get<double>(), size) << last.dump();
  EXPECT_EQ(last["size_max_bytes"].get<double>(), size) << last.dump();
  // Rates come from source timestamps of a writer paced on its steady clock: generous ±30 %.
  const double rate = last["messages_per_s"].get<double>();
  const double bytes_per_s = last["bytes_per_s"].get<double>();
  EXPECT_NEAR(rate, kRateHz, 0.3 * kRateHz) << last.dump();
  EXPECT_NEAR(bytes_per_s, kRateHz * size, 0.3 * kRateHz * size) << last.dump();
  EXPECT_GE(last["window_messages"].get<int>(), 10) << last.dump();

  // While the writer runs: the text form of echo truncates the 40 points to 8 and a marker line.
  auto echo = RunCommand(HectorCli(ns, {"topic", "echo", kStreamTopic, "--once"}), 30s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  auto echo_lines = NonEmptyLines(echo.out);
  ASSERT_GE(echo_lines.size(), 2u) << echo.out;
  EXPECT_EQ(echo_lines[echo_lines.size() - 2], "  - \u2026 (32 more)") << echo.out;
  EXPECT_EQ(std::count(echo_lines.begin(), echo_lines.end(), "    warm_start: []"), 8) << echo.out;
  std::printf(
      "[ measured ] topic bw: %.1f B/s, %.3f msg/s, %.0f B per message (expected %.1f B/s)\n",
      bytes_per_s, rate, size, kRateHz * size);
}

TEST(Bw, ATopicWithoutWriterExitsThree) {
  auto r = RunCommand(
      HectorCli(UniqueNamespace("bw-none"), {"topic", "bw", kStreamTopic, "--timeout", "2"}), 30s);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("no writer"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace hector::test
