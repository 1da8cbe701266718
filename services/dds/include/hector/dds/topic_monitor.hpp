#pragma once
// The discovery and reading side of `hector topic list|info|echo|hz`: endpoint snapshots from the
// discovery graph, reader QoS compatible with a topic's writers, and period statistics from
// source timestamps. Output formatting lives in the CLI.
#include <chrono>
#include <cstdint>
#include <deque>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hector/dds/discovery_graph.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/type_registry.hpp"

namespace hector::dds {

/// Which endpoints a monitor looks at.
struct EndpointScope {
  std::string namespace_name;  // partition the endpoints must carry (unless all_namespaces)
  bool all_namespaces = false;
  std::string topic;  // empty = every topic
  bool writers_only = false;
  bool Matches(const DiscoveredEndpoint& e) const;
};

struct DiscoveryWait {
  std::chrono::milliseconds timeout{2000};  // upper bound on the wait
  std::chrono::milliseconds settle{400};    // quiet period that ends the wait early
  std::chrono::milliseconds min_wait{500};
};

/// Waits until at least one endpoint in `scope` is known and the endpoint picture has been quiet
/// for `settle` (not before `min_wait`), or `timeout` passes; returns the endpoints in scope
/// (never the local participant's).
std::vector<DiscoveredEndpoint> CollectEndpoints(const Participant& participant,
                                                 const EndpointScope& scope,
                                                 const DiscoveryWait& wait);

/// One topic as `topic list` shows it.
struct TopicSummary {
  std::string name;
  std::vector<std::string> type_names;  // normally one; several = a type conflict on the bus
  std::size_t writers = 0;
  std::size_t readers = 0;
  std::vector<std::string> partitions;  // union over the endpoints
};
std::vector<TopicSummary> SummarizeTopics(const std::vector<DiscoveredEndpoint>& endpoints);

/// An endpoint with its participant (instance, role, pid, host) for `topic info -v`.
nlohmann::ordered_json ToJson(const DiscoveredEndpoint& endpoint,
                              const std::optional<PeerParticipant>& peer);

/// What a monitor reader is for: echo (every message; late joiners get TRANSIENT_LOCAL history),
/// counting (a deep VOLATILE reader that counts live traffic only) or recording (deep like
/// counting, TRANSIENT_LOCAL like echo, so a recording starts with the writers' history).
enum class ReaderPurpose { kEcho, kCount, kRecord };

/// Reader QoS for `topic` that matches its discovered `writers`: the built-in status reader
/// profile for hector/v1/node/status, the rpc reader profile otherwise; RELIABLE only when every
/// writer is; TRANSIENT_LOCAL only when every writer offers it (echo); a liveliness lease no
/// shorter than any writer's. kCount and kRecord: KEEP_LAST 1024 per instance, max_instances 64,
/// max_samples 65536, dynamic payloads. Throws ConfigError when the profile cannot be read.
eprosima::fastdds::dds::DataReaderQos MonitorReaderQos(
    const Participant& participant, const std::string& topic,
    const std::vector<DiscoveredEndpoint>& writers, ReaderPurpose purpose);

/// Statistics of the period between consecutive messages over a sliding window of source
/// timestamps (kept sorted: messages of several writers may arrive out of order).
class RateWindow {
 public:
  explicit RateWindow(std::size_t window_periods) : window_(window_periods) {}
  void Add(std::int64_t source_timestamp_ns);
  struct Stats {
    double rate_hz = 0.0;  // 1 / mean period
    double mean_s = 0.0;
    double min_s = 0.0;
    double max_s = 0.0;
    double std_dev_s = 0.0;   // population standard deviation of the period
    std::size_t periods = 0;  // periods in the window
  };
  /// Empty until two messages were seen.
  std::optional<Stats> Compute() const;
  std::uint64_t messages() const { return messages_; }

 private:
  std::size_t window_;
  std::deque<std::int64_t> stamps_;  // sorted ascending, at most window_ + 1
  std::uint64_t messages_ = 0;
};

/// The built-in writer profile hector processes use for `topic` (status, progress, job progress,
/// segment/point streams; the rpc writer for every other topic): what `hector replay` writes with.
const char* WriterProfileOf(const std::string& topic);

/// A reader of one topic for a monitor (echo, hz, bw, record), on the participant's subscriber,
/// with MonitorReaderQos; deleted with the object.
class MonitorReader {
 public:
  /// Throws ConfigError naming the topic when Fast DDS refuses the reader.
  MonitorReader(Participant& participant, const std::string& topic, const TopicType& type,
                const std::vector<DiscoveredEndpoint>& writers, ReaderPurpose purpose);
  ~MonitorReader();
  MonitorReader(const MonitorReader&) = delete;
  MonitorReader& operator=(const MonitorReader&) = delete;

  eprosima::fastdds::dds::DataReader* get() const { return reader_; }
  const TopicType& type() const { return type_; }
  /// Takes the next valid sample: true with `info` set (and `json` when given); false when none is
  /// left. Throws std::runtime_error on a take error.
  bool TakeNext(eprosima::fastdds::dds::SampleInfo& info, OrderedJson* json = nullptr);
  /// The CDR bytes of the sample last taken.
  std::vector<std::uint8_t> SerializeLast();

 private:
  Participant& participant_;
  const TopicType& type_;
  eprosima::fastdds::dds::TypeSupport support_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  void* sample_ = nullptr;
};

/// Bytes per second and message sizes over a sliding window of source time (`hector topic bw`):
/// the messages whose source timestamps lie within `window_s` of the newest one.
class BandwidthWindow {
 public:
  explicit BandwidthWindow(double window_s);
  void Add(std::int64_t source_timestamp_ns, std::size_t size_bytes);
  struct Stats {
    double bytes_per_s = 0.0;     // mean size × messages_per_s
    double messages_per_s = 0.0;  // (messages - 1) / span
    double mean_bytes = 0.0;
    std::size_t min_bytes = 0;
    std::size_t max_bytes = 0;
    std::size_t messages = 0;  // in the window
    double span_s = 0.0;       // newest - oldest source timestamp in the window
  };
  /// Empty until the window holds two messages with different timestamps.
  std::optional<Stats> Compute() const;
  std::uint64_t messages() const { return messages_; }

 private:
  std::int64_t window_ns_;
  std::deque<std::pair<std::int64_t, std::size_t>> samples_;  // sorted by timestamp
  std::uint64_t messages_ = 0;
};

}  // namespace hector::dds
