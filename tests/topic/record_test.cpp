// `hector record`, `record info` and `replay` against hector-test-stream (a writer of known
// content, rate and size) over loopback DDS. Isolation: domain 60 + a namespace per test.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "files.hpp"
#include "hector/common/build_info.hpp"
#include "hector/dds/type_registry.hpp"
#include "hector/store/record_file.hpp"
#include "process.hpp"
#include "test_stream.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kCount = 30;
constexpr std::size_t kPoints = 12;  // > 8: echo truncates by default

const dds::TopicType& StreamType() {
  const auto* t = dds::FindTopicType("hector::v1::TrimRequest");
  if (t == nullptr) throw std::runtime_error("TrimRequest is not registered");
  return *t;
}

/// `hector record --all` while hector-test-stream writes kCount messages in `ns`; the recorder is
/// stopped with SIGINT once the writer has had every message acknowledged.
std::string RecordStream(const std::string& ns, const std::string& dir) {
  const std::string file = dir + "/stream.db";
  SpawnOptions ro;
  ro.stderr_path = dir + "/record.log";
  auto recorder = ChildProcess::Spawn(HectorCli(ns, {"record", "--all", "-o", file}), ro);
  SpawnOptions wo;
  wo.stderr_path = dir + "/stream.log";
  auto writer = ChildProcess::Spawn(
      {BinPath("hector-test-stream"), "--domain-id", std::to_string(TestDomain()), "--namespace",
       ns, "--count", std::to_string(kCount), "--rate-hz", "20", "--points",
       std::to_string(kPoints), "--wait-readers"},
      wo);
  EXPECT_EQ(writer.WaitFor(60s), 0) << ReadText(dir + "/stream.log");
  recorder.Signal(SIGINT);
  EXPECT_EQ(recorder.WaitFor(30s), 0) << ReadText(dir + "/record.log");
  return file;
}

TEST(Record, InfoCountsTheMessagesOfAKnownStream) {
  const auto ns = UniqueNamespace("rec");
  const auto dir = MakeTempDir();
  const auto file = RecordStream(ns, dir);
  auto r = RunCommand({BinPath("hector"), "record", "info", file, "--json"}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  ASSERT_EQ(j["topics"].size(), 1u) << j.dump(2) << ReadText(dir + "/record.log");
  const auto& t = j["topics"][0];
  EXPECT_EQ(t["name"], kStreamTopic);
  EXPECT_EQ(t["type"], "hector::v1::TrimRequest");
  EXPECT_EQ(t["serialization_format"], "cdr");
  EXPECT_EQ(t["messages"], kCount) << j.dump(2);
  EXPECT_EQ(j["messages"], kCount);
  EXPECT_EQ(j["metadata"]["namespace"], ns);
  EXPECT_EQ(j["metadata"]["domain_id"], std::to_string(TestDomain()));
  EXPECT_EQ(j["metadata"]["interface_hash"], std::string(InterfaceHash()));
  EXPECT_LT(j["start_ns"].get<std::int64_t>(), j["end_ns"].get<std::int64_t>());

  // Every payload is the CDR of what the writer sent, in order.
  auto& type = StreamType();
  auto ts = type.make_type_support();
  std::uint64_t bytes = 0;
  std::uint64_t i = 0;
  void* sample = ts.create_data();
  store::RecordReader reader(file);
  reader.ForEach({}, [&](const store::RecordMessage& m) {
    auto sent = MakeStreamSample(i, kPoints);
    EXPECT_EQ(m.data, dds::Serialize(ts, &sent)) << "message " << i;
    dds::Deserialize(ts, m.data, sample);
    EXPECT_EQ(type.to_json(sample), type.to_json(&sent)) << "message " << i;
    bytes += m.data.size();
    ++i;
    return true;
  });
  ts.delete_data(sample);
  EXPECT_EQ(i, kCount);
  EXPECT_EQ(t["bytes"], bytes);

  // The text form names the topic with its count.
  auto text = RunCommand({BinPath("hector"), "record", "info", file}, 30s);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find(std::string(kStreamTopic)), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(" " + std::to_string(kCount) + " msgs"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("namespace '" + ns + "'"), std::string::npos) << text.out;
}

/// `topic echo --json [--full]` in `ns` while `hector replay file` plays into it; returns the
/// echoed lines.
std::vector<std::string> EchoOfReplay(const std::string& file, const std::string& ns,
                                      const std::string& dir, bool full) {
  SpawnOptions eo;
  eo.stdout_path = dir + "/echo-" + ns + ".out";
  eo.stderr_path = dir + "/echo-" + ns + ".log";
  std::vector<std::string> echo_args = {"topic", "echo", kStreamTopic, "--json", "--timeout", "60"};
  if (full) echo_args.push_back("--full");
  auto echo = ChildProcess::Spawn(HectorCli(ns, echo_args), eo);
  auto replay =
      RunCommand(HectorCli(ns, {"replay", file, "--rate", "4", "--wait-for-readers", "30"}), 90s);
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.err.find(std::to_string(kCount) + " message(s)"), std::string::npos)
      << replay.err;
  echo.Signal(SIGINT);
  EXPECT_EQ(echo.WaitFor(30s), 0) << ReadText(eo.stderr_path);
  return NonEmptyLines(ReadText(eo.stdout_path));
}

TEST(Replay, IntoAFreshNamespaceShowsTheSameMessagesToEcho) {
  const auto dir = MakeTempDir();
  const auto file = RecordStream(UniqueNamespace("rec-src"), dir);
  auto& type = StreamType();

  // --full: every message whole, equal field by field to what the writer sent.
  auto lines = EchoOfReplay(file, UniqueNamespace("replay-full"), dir, true);
  ASSERT_EQ(lines.size(), kCount) << "echo saw " << lines.size() << " messages";
  for (std::uint64_t i = 0; i < kCount; ++i) {
    auto j = nlohmann::json::parse(lines[i], nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << lines[i];
    auto sent = MakeStreamSample(i, kPoints);
    EXPECT_EQ(j, nlohmann::json::parse(type.to_json(&sent).dump())) << "message " << i;
    EXPECT_EQ(j["header"]["request_id"], i);
    ASSERT_EQ(j["points"].size(), kPoints);
    EXPECT_EQ(j["points"][kPoints - 1]["airspeed_m_per_s"], static_cast<double>(i) + 5.5);
  }

  // Default: the 12 points print as 8 and a marker element, still valid JSON.
  auto cut = EchoOfReplay(file, UniqueNamespace("replay-cut"), dir, false);
  ASSERT_EQ(cut.size(), kCount);
  auto j = nlohmann::json::parse(cut.front(), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << cut.front();
  ASSERT_EQ(j["points"].size(), 9u) << j.dump();
  EXPECT_EQ(j["points"][8], "... 4 more");
  EXPECT_EQ(j["points"][7]["altitude_m"], 700.0);
}

/// A record file of one stream message whose metadata says `interface_hash`.
std::string FileWithHash(const std::string& dir, const std::string& interface_hash) {
  const std::string path = dir + "/hash.db";
  store::RecordWriter w(path);
  w.SetMetadata(store::record_keys::kInterfaceHash, interface_hash);
  auto id = w.AddTopic({0, kStreamTopic, "hector::v1::TrimRequest", "cdr", "[]", interface_hash});
  auto ts = StreamType().make_type_support();
  auto sample = MakeStreamSample(0, 2);
  auto bytes = dds::Serialize(ts, &sample);
  w.Add(id, 1, bytes.data(), bytes.size());
  w.Close();
  return path;
}

TEST(Replay, RefusesAnotherInterfaceHashNamingBothUnlessForced) {
  const auto ns = UniqueNamespace("hash");
  const std::string other(64, '0');
  const auto file = FileWithHash(MakeTempDir(), other);
  auto r = RunCommand(HectorCli(ns, {"replay", file}), 30s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(other), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::string(InterfaceHash())), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;

  auto forced = RunCommand(HectorCli(ns, {"replay", file, "--force"}), 30s);
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(forced.err.find("1 message(s)"), std::string::npos) << forced.err;
}

TEST(Replay, RefusesACorruptFileAndRecordInfoToo) {
  const auto dir = MakeTempDir();
  const std::string bad = dir + "/corrupt.db";
  std::ofstream(bad) << std::string(4096, 'x');
  for (auto args :
       {std::vector<std::string>{"replay", bad}, std::vector<std::string>{"record", "info", bad}}) {
    auto r = RunCommand(HectorCli(UniqueNamespace("bad"), args), 30s);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not a hector record file"), std::string::npos) << r.err;
  }
  // A topic the file does not have: named, with the file's topics.
  const auto file = FileWithHash(dir, std::string(InterfaceHash()));
  auto r = RunCommand(
      HectorCli(UniqueNamespace("bad"), {"replay", file, "--topic", "hector/v1/none"}), 30s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no topic 'hector/v1/none' (topics: " + std::string(kStreamTopic)),
            std::string::npos)
      << r.err;
}

TEST(Record, RefusesAnExistingOutputAndAmbiguousTopics) {
  const auto dir = MakeTempDir();
  const auto file = FileWithHash(dir, std::string(InterfaceHash()));
  auto exists =
      RunCommand(HectorCli(UniqueNamespace("exists"), {"record", "--all", "-o", file}), 30s);
  EXPECT_EQ(exists.exit_code, 1) << exists.err;
  EXPECT_NE(exists.err.find(file + ": already exists"), std::string::npos) << exists.err;
  auto neither =
      RunCommand(HectorCli(UniqueNamespace("neither"), {"record", "-o", dir + "/n.db"}), 30s);
  EXPECT_EQ(neither.exit_code, 2) << neither.err;
  EXPECT_NE(neither.err.find("--all"), std::string::npos) << neither.err;
}

}  // namespace
}  // namespace hector::test
