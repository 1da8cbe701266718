#pragma once
// The file of `hector record` / `hector replay` (issue 16 item 5): one SQLite database with the
// layout of rosbag2's sqlite3 storage —
//   topics(id, name, type, serialization_format, offered_qos_profiles, interface_hash)
//   messages(id, topic_id, timestamp, data)  + an index on timestamp
// — plus a key/value `metadata` table (hector version, interface hash, domain, namespace, start
// and end). `timestamp` is the sample's source timestamp in ns since the Unix epoch; `data` the
// CDR-serialized payload (serialization_format "cdr", with its 4-byte encapsulation header).
//
// No DDS here: payloads are opaque bytes. Not thread-safe: one writer thread.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hector/store/store_error.hpp"

struct sqlite3;

namespace hector::store {

namespace sqlite {
class Statement;
}

/// One row of `topics`.
struct RecordTopic {
  std::int64_t id = 0;  // assigned by RecordWriter::AddTopic
  std::string name;     // DDS topic name, e.g. hector/v1/node/status
  std::string type;     // DDS type name, e.g. hector::v1::NodeStatus
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;  // JSON array of the writers' QoS at recording time
  std::string interface_hash;        // of the recording build
};

/// Metadata keys (all values are text).
namespace record_keys {
inline constexpr const char* kHectorVersion = "hector_version";
inline constexpr const char* kInterfaceHash = "interface_hash";
inline constexpr const char* kDomainId = "domain_id";
inline constexpr const char* kNamespace = "namespace";
inline constexpr const char* kStartedUnixNs = "started_unix_ns";  // wall clock, record start
inline constexpr const char* kEndedUnixNs = "ended_unix_ns";      // wall clock, record end
}  // namespace record_keys

/// Writes a new record file. Messages are buffered in an open transaction and committed by
/// Flush() (and by Close()/the destructor), so a killed recorder loses at most the last batch.
class RecordWriter {
 public:
  /// Creates `path`; throws StoreError naming it when it exists or cannot be created.
  explicit RecordWriter(const std::string& path);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  /// Adds a topic row and returns its id.
  std::int64_t AddTopic(const RecordTopic& topic);
  void SetMetadata(const std::string& key, const std::string& value);
  /// Appends a message of topic `topic_id` (from AddTopic).
  void Add(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data,
           std::size_t size);
  /// Commits the messages added since the last flush.
  void Flush();
  /// Flushes and closes (idempotent); errors throw here rather than in the destructor.
  void Close();
  std::uint64_t messages() const { return messages_; }
  const std::string& path() const { return path_; }

 private:
  void Begin();
  std::string path_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<sqlite::Statement> insert_;  // the prepared message insert
  bool in_transaction_ = false;
  std::uint64_t messages_ = 0;
};

/// Per-topic figures of a record file.
struct RecordTopicStats {
  RecordTopic topic;
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::optional<std::int64_t> first_ns;  // empty when the topic has no message
  std::optional<std::int64_t> last_ns;
};

/// One row of `messages`.
struct RecordMessage {
  std::int64_t topic_id = 0;
  std::int64_t timestamp_ns = 0;
  std::vector<std::uint8_t> data;
};

/// Reads a record file (read-only). The constructor checks that the file is a SQLite database with
/// the tables and columns above and throws StoreError naming the file and what is missing.
class RecordReader {
 public:
  explicit RecordReader(const std::string& path);
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  std::vector<RecordTopic> Topics() const;
  std::map<std::string, std::string> Metadata() const;
  /// Value of a metadata key, or "" when absent.
  std::string Meta(const std::string& key) const;
  /// Counts, bytes and first/last timestamps per topic, in topic id order.
  std::vector<RecordTopicStats> Stats() const;
  /// Calls `f` for every message of the given topic ids (all when empty) in timestamp order (ties
  /// in insertion order); stops early when `f` returns false.
  void ForEach(const std::vector<std::int64_t>& topic_ids,
               const std::function<bool(const RecordMessage&)>& f) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace hector::store
