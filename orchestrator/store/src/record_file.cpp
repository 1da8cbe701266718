#include "hector/store/record_file.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <set>

#include "sqlite_statement.hpp"

namespace hector::store {

namespace {

using sqlite::Exec;
using sqlite::Statement;

// rosbag2's sqlite3 storage layout (topics, messages, the timestamp index) plus interface_hash
// and a metadata table.
constexpr const char* kSchema = R"sql(
CREATE TABLE topics (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  type TEXT NOT NULL,
  serialization_format TEXT NOT NULL,
  offered_qos_profiles TEXT NOT NULL,
  interface_hash TEXT
);
CREATE TABLE messages (
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL,
  timestamp INTEGER NOT NULL,
  data BLOB NOT NULL
);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
CREATE TABLE metadata (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
)sql";

// Columns a reader needs, per table.
const std::map<std::string, std::set<std::string>>& RequiredColumns() {
  static const std::map<std::string, std::set<std::string>> k = {
      {"topics",
       {"id", "name", "type", "serialization_format", "offered_qos_profiles", "interface_hash"}},
      {"messages", {"id", "topic_id", "timestamp", "data"}},
      {"metadata", {"key", "value"}},
  };
  return k;
}

sqlite3* Open(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string why = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw StoreError("record file " + path + ": cannot open: " + why);
  }
  return db;
}

std::vector<std::uint8_t> ToBytes(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

RecordWriter::RecordWriter(const std::string& path) : path_(path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    throw StoreError("record file " + path +
                     ": already exists (hector record never overwrites; remove it or choose "
                     "another -o)");
  }
  db_ = Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  try {
    Exec(db_, "PRAGMA journal_mode=WAL");
    Exec(db_, "PRAGMA synchronous=NORMAL");
    Exec(db_, kSchema);
    insert_ = std::make_unique<Statement>(
        db_, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?1, ?2, ?3)");
  } catch (...) {
    insert_.reset();
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

RecordWriter::~RecordWriter() {
  try {
    Close();
  } catch (const StoreError&) {
    // Close() is where errors are reported; a destructor must not throw.
  }
}

void RecordWriter::Begin() {
  if (!in_transaction_) {
    Exec(db_, "BEGIN IMMEDIATE");
    in_transaction_ = true;
  }
}

std::int64_t RecordWriter::AddTopic(const RecordTopic& t) {
  Statement s(db_,
              "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles, "
              "interface_hash) VALUES (?1, ?2, ?3, ?4, ?5)");
  s.Bind(1, t.name).Bind(2, t.type).Bind(3, t.serialization_format).Bind(4, t.offered_qos_profiles);
  if (t.interface_hash.empty()) {
    s.Null(5);
  } else {
    s.Bind(5, t.interface_hash);
  }
  s.Run();
  return sqlite3_last_insert_rowid(db_);
}

void RecordWriter::SetMetadata(const std::string& key, const std::string& value) {
  Statement s(db_, "INSERT OR REPLACE INTO metadata (key, value) VALUES (?1, ?2)");
  s.Bind(1, key).Bind(2, value).Run();
}

void RecordWriter::Add(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data,
                       std::size_t size) {
  if (db_ == nullptr) throw StoreError("record file " + path_ + ": write after Close()");
  Begin();
  insert_->Reset();
  insert_->Bind(1, topic_id).Bind(2, timestamp_ns).Blob(3, data, size).Run();
  ++messages_;
}

void RecordWriter::Flush() {
  if (db_ == nullptr || !in_transaction_) return;
  Exec(db_, "COMMIT");
  in_transaction_ = false;
}

void RecordWriter::Close() {
  if (db_ == nullptr) return;
  Flush();
  insert_.reset();
  // Back to a rollback journal: the closed file is one self-contained database, and read-only
  // readers (record info, replay) need no -wal/-shm files beside it.
  Exec(db_, "PRAGMA journal_mode=DELETE");
  if (sqlite3_close(db_) != SQLITE_OK) {
    const std::string why = sqlite3_errmsg(db_);
    db_ = nullptr;
    throw StoreError("record file " + path_ + ": close failed: " + why);
  }
  db_ = nullptr;
}

RecordReader::RecordReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw StoreError("record file " + path + ": no such file");
  }
  db_ = Open(path, SQLITE_OPEN_READONLY);
  try {
    for (const auto& [table, columns] : RequiredColumns()) {
      std::set<std::string> present;
      Statement s(db_, "PRAGMA table_info(" + table + ")");
      while (s.Step()) present.insert(s.Text(1));
      if (present.empty()) {
        throw StoreError("record file " + path + ": not a hector record file: table '" + table +
                         "' is missing");
      }
      for (const auto& c : columns) {
        if (present.count(c) == 0) {
          throw StoreError("record file " + path + ": not a hector record file: table '" + table +
                           "' has no column '" + c + "'");
        }
      }
    }
  } catch (const StoreError& e) {
    // A file that is not SQLite fails at the first statement ("file is not a database").
    const std::string what = e.what();
    const std::string sqlite_says = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    if (what.rfind("record file ", 0) == 0) throw;
    throw StoreError("record file " + path + ": not a hector record file (SQLite: " + sqlite_says +
                     ")");
  }
}

RecordReader::~RecordReader() { sqlite3_close(db_); }

std::vector<RecordTopic> RecordReader::Topics() const {
  Statement s(db_,
              "SELECT id, name, type, serialization_format, offered_qos_profiles, interface_hash "
              "FROM topics ORDER BY id");
  std::vector<RecordTopic> out;
  while (s.Step()) {
    out.push_back(RecordTopic{s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4), s.Text(5)});
  }
  return out;
}

std::map<std::string, std::string> RecordReader::Metadata() const {
  Statement s(db_, "SELECT key, value FROM metadata");
  std::map<std::string, std::string> out;
  while (s.Step()) out[s.Text(0)] = s.Text(1);
  return out;
}

std::string RecordReader::Meta(const std::string& key) const {
  Statement s(db_, "SELECT value FROM metadata WHERE key = ?1");
  s.Bind(1, key);
  return s.Step() ? s.Text(0) : std::string();
}

std::vector<RecordTopicStats> RecordReader::Stats() const {
  std::vector<RecordTopicStats> out;
  for (auto& t : Topics()) out.push_back(RecordTopicStats{std::move(t), 0, 0, {}, {}});
  Statement s(db_,
              "SELECT topic_id, COUNT(*), SUM(LENGTH(data)), MIN(timestamp), MAX(timestamp) "
              "FROM messages GROUP BY topic_id");
  while (s.Step()) {
    for (auto& t : out) {
      if (t.topic.id != s.Int(0)) continue;
      t.messages = static_cast<std::uint64_t>(s.Int(1));
      t.bytes = static_cast<std::uint64_t>(s.Int(2));
      t.first_ns = s.Int(3);
      t.last_ns = s.Int(4);
    }
  }
  return out;
}

void RecordReader::ForEach(const std::vector<std::int64_t>& topic_ids,
                           const std::function<bool(const RecordMessage&)>& f) const {
  std::string where;
  for (auto id : topic_ids) where += (where.empty() ? "" : ", ") + std::to_string(id);
  Statement s(db_, "SELECT topic_id, timestamp, data FROM messages" +
                       (where.empty() ? std::string() : " WHERE topic_id IN (" + where + ")") +
                       " ORDER BY timestamp, id");
  RecordMessage m;
  while (s.Step()) {
    m.topic_id = s.Int(0);
    m.timestamp_ns = s.Int(1);
    m.data = ToBytes(s.Bytes(2));
    if (!f(m)) return;
  }
}

}  // namespace hector::store
