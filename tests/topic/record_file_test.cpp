// The record file of `hector record` / `replay` (hector/store/record_file.hpp): the rosbag2
// sqlite3 layout read back by plain SQL, messages in timestamp order, per-topic figures, and the
// refusals (existing output, a file that is not SQLite, a SQLite file of another schema). No DDS.
#include "hector/store/record_file.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace hector::store {
namespace {

std::vector<std::uint8_t> Bytes(std::initializer_list<int> v) {
  std::vector<std::uint8_t> out;
  for (int b : v) out.push_back(static_cast<std::uint8_t>(b));
  return out;
}

void Add(RecordWriter& w, std::int64_t topic, std::int64_t ts, const std::vector<std::uint8_t>& d) {
  w.Add(topic, ts, d.data(), d.size());
}

/// The column names of `table` by plain SQLite (not through the reader under test).
std::vector<std::string> Columns(const std::string& path, const std::string& table) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, ("PRAGMA table_info(" + table + ")").c_str(), -1, &s, nullptr);
  std::vector<std::string> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 1)));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

std::string WriteSample(const std::string& dir) {
  const std::string path = dir + "/sample.db";
  RecordWriter w(path);
  w.SetMetadata(record_keys::kInterfaceHash, "abc");
  w.SetMetadata(record_keys::kNamespace, "ns1");
  auto a = w.AddTopic({0, "hector/v1/a", "hector::v1::A", "cdr", "[]", "abc"});
  auto b = w.AddTopic({0, "hector/v1/b", "hector::v1::B", "cdr", "[{}]", "abc"});
  w.AddTopic({0, "hector/v1/silent", "hector::v1::C", "cdr", "[]", ""});
  Add(w, a, 300, Bytes({3}));
  Add(w, b, 100, Bytes({1, 1}));
  w.Flush();
  Add(w, a, 200, Bytes({2, 2, 2}));
  Add(w, b, 200, Bytes({4}));  // same timestamp as the previous a: insertion order breaks ties
  w.Close();
  EXPECT_EQ(w.messages(), 4u);
  return path;
}

TEST(RecordFile, HasTheRosbag2TablesPlusInterfaceHashAndMetadata) {
  auto path = WriteSample(test::MakeTempDir());
  EXPECT_EQ(Columns(path, "topics"),
            (std::vector<std::string>{"id", "name", "type", "serialization_format",
                                      "offered_qos_profiles", "interface_hash"}));
  EXPECT_EQ(Columns(path, "messages"),
            (std::vector<std::string>{"id", "topic_id", "timestamp", "data"}));
  EXPECT_EQ(Columns(path, "metadata"), (std::vector<std::string>{"key", "value"}));
  // Closed: the WAL was checkpointed into the one file.
  std::ifstream wal(path + "-wal");
  EXPECT_FALSE(wal.good()) << path << "-wal left behind";
}

TEST(RecordFile, ReadsTopicsMetadataAndMessagesInTimestampOrder) {
  RecordReader r(WriteSample(test::MakeTempDir()));
  auto topics = r.Topics();
  ASSERT_EQ(topics.size(), 3u);
  EXPECT_EQ(topics[0].name, "hector/v1/a");
  EXPECT_EQ(topics[1].type, "hector::v1::B");
  EXPECT_EQ(topics[1].offered_qos_profiles, "[{}]");
  EXPECT_EQ(topics[0].serialization_format, "cdr");
  EXPECT_EQ(topics[0].interface_hash, "abc");
  EXPECT_EQ(topics[2].interface_hash, "");  // NULL column reads as empty
  EXPECT_EQ(r.Meta(record_keys::kNamespace), "ns1");
  EXPECT_EQ(r.Meta("absent"), "");
  EXPECT_EQ(r.Metadata().size(), 2u);

  std::vector<std::pair<std::int64_t, std::int64_t>> order;  // (timestamp, topic)
  std::vector<std::vector<std::uint8_t>> data;
  r.ForEach({}, [&](const RecordMessage& m) {
    order.emplace_back(m.timestamp_ns, m.topic_id);
    data.push_back(m.data);
    return true;
  });
  const auto a = topics[0].id;
  const auto b = topics[1].id;
  EXPECT_EQ(order, (std::vector<std::pair<std::int64_t, std::int64_t>>{
                       {100, b}, {200, a}, {200, b}, {300, a}}));
  EXPECT_EQ(data[1], Bytes({2, 2, 2}));

  // One topic only, and an early stop.
  std::size_t seen = 0;
  r.ForEach({a}, [&](const RecordMessage& m) {
    EXPECT_EQ(m.topic_id, a);
    ++seen;
    return false;
  });
  EXPECT_EQ(seen, 1u);
}

TEST(RecordFile, StatsCountBytesAndFirstLastPerTopic) {
  RecordReader r(WriteSample(test::MakeTempDir()));
  auto stats = r.Stats();
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_EQ(stats[0].messages, 2u);
  EXPECT_EQ(stats[0].bytes, 4u);
  EXPECT_EQ(stats[0].first_ns, 200);
  EXPECT_EQ(stats[0].last_ns, 300);
  EXPECT_EQ(stats[1].messages, 2u);
  EXPECT_EQ(stats[1].bytes, 3u);
  EXPECT_EQ(stats[2].messages, 0u);
  EXPECT_FALSE(stats[2].first_ns.has_value());
}

TEST(RecordFile, NeverOverwritesAnExistingFile) {
  auto path = WriteSample(test::MakeTempDir());
  try {
    RecordWriter again(path);
    FAIL() << "an existing file was opened for writing";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
}

TEST(RecordFile, RefusesAFileThatIsNotSqliteNamingIt) {
  const std::string path = test::MakeTempDir() + "/garbage.db";
  std::ofstream(path) << "this is not a database, just some text that is long enough\n";
  try {
    RecordReader r(path);
    FAIL() << "garbage accepted";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("not a hector record file"), std::string::npos) << what;
    EXPECT_NE(what.find("file is not a database"), std::string::npos) << what;
  }
}

TEST(RecordFile, RefusesASqliteFileOfAnotherSchemaNamingTheTableAndColumn) {
  const std::string dir = test::MakeTempDir();
  auto make = [&](const std::string& name, const std::string& sql) {
    const std::string path = dir + "/" + name;
    sqlite3* db = nullptr;
    sqlite3_open(path.c_str(), &db);
    sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
    sqlite3_close(db);
    return path;
  };
  auto no_messages = make("a.db", "CREATE TABLE topics(id INTEGER)");
  try {
    RecordReader r(no_messages);
    FAIL() << "accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("table 'messages' is missing"), std::string::npos)
        << e.what();
  }
  // rosbag2's own layout lacks interface_hash and metadata: named as such.
  auto rosbag2 = make("b.db",
                      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT "
                      "NOT NULL, serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT "
                      "NULL); CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT "
                      "NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL); CREATE TABLE "
                      "metadata(key TEXT, value TEXT)");
  try {
    RecordReader r(rosbag2);
    FAIL() << "accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("table 'topics' has no column 'interface_hash'"),
              std::string::npos)
        << e.what();
  }
  try {
    RecordReader r(dir + "/absent.db");
    FAIL() << "accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hector::store
