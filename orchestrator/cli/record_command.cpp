// `hector record [TOPIC… | --all] -o FILE [--duration S]`, `hector record info FILE [--json]` and
// `hector replay FILE [--rate X] [--loop] [--topic T…] [--force]` (issue 16 item 5): the traffic of
// a namespace into a record file (hector/store/record_file.hpp: rosbag2's sqlite3 layout, CDR
// payloads with source timestamps) and back onto the bus with the original relative timing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "hector/common/build_info.hpp"
#include "hector/common/clock.hpp"
#include "hector/common/errors.hpp"
#include "hector/store/record_file.hpp"
#include "monitor_support.hpp"

namespace hector::cli {

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = MonitorClock;
using dds::OrderedJson;
using store::RecordReader;
using store::RecordWriter;
namespace keys = store::record_keys;

std::int64_t UnixNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// "2026-12-17T10:08:03Z" of a time in ns since the epoch.
std::string IsoOfNs(std::int64_t ns) { return IsoUtc(ns / 1000000); }

// --- record --------------------------------------------------------------------------------------

struct RecordArgs {
  std::vector<std::string> topics;
  bool all = false;
  std::string output;
  double duration_s = 0.0;  // 0 = until SIGINT/SIGTERM
};

/// The writers' QoS as discovery carried it (topics.offered_qos_profiles), a JSON array.
std::string OfferedQos(const std::vector<dds::DiscoveredEndpoint>& writers) {
  OrderedJson out = OrderedJson::array();
  for (const auto& w : writers) {
    auto j = dds::ToJson(w, std::nullopt);
    OrderedJson q;
    for (const char* k : {"reliability", "durability", "liveliness", "partitions", "keyed"}) {
      q[k] = j[k];
    }
    out.push_back(std::move(q));
  }
  return out.dump();
}

struct RecordedTopic {
  std::unique_ptr<dds::MonitorReader> reader;
  std::int64_t topic_id = 0;
  std::uint64_t messages = 0;
};

int RunRecord(const dds::CommonFlags& flags, const RecordArgs& a) {
  if (a.output.empty()) {
    std::fprintf(stderr, "hector record: -o FILE is required\n");
    return kExitUsage;
  }
  if (a.all == !a.topics.empty()) {
    std::fprintf(stderr, "hector record: give topic names or --all (not both, not neither)\n");
    return kExitUsage;
  }
  dds::ShutdownSignal stop;  // before the participant: its threads inherit the blocked signals
  std::unique_ptr<RecordWriter> file;
  try {
    file = std::make_unique<RecordWriter>(a.output);
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "hector record: %s\n", e.what());
    return kExitInvalid;
  }
  file->SetMetadata(keys::kHectorVersion, std::string(Version()));
  file->SetMetadata(keys::kInterfaceHash, std::string(InterfaceHash()));
  file->SetMetadata(keys::kDomainId, std::to_string(flags.domain_id));
  file->SetMetadata(keys::kNamespace, flags.namespace_name);
  file->SetMetadata(keys::kStartedUnixNs, std::to_string(UnixNs()));
  file->Flush();

  dds::Participant participant(CliParticipant(flags));
  const std::set<std::string> wanted(a.topics.begin(), a.topics.end());
  std::map<std::string, RecordedTopic> recorded;
  std::set<std::string> refused;  // topics of unknown or conflicting types (warned once)
  auto start = Clock::now();
  std::optional<Clock::time_point> deadline;
  if (a.duration_s > 0) deadline = start + Ms(a.duration_s);
  auto next_flush = start + std::chrono::milliseconds(100);
  auto endpoint_gen = participant.graph().EndpointGeneration() - 1;  // attach at once
  fdds::SampleInfo info;

  auto drain = [&] {
    std::size_t taken = 0;
    for (auto& [name, t] : recorded) {
      while (t.reader->TakeNext(info)) {
        auto bytes = t.reader->SerializeLast();
        file->Add(t.topic_id, info.source_timestamp.to_ns(), bytes.data(), bytes.size());
        ++t.messages;
        ++taken;
      }
    }
    return taken;
  };
  auto attach = [&] {
    std::map<std::string, std::vector<dds::DiscoveredEndpoint>> by_topic;
    for (auto& e :
         EndpointsIn(participant, dds::EndpointScope{flags.namespace_name, false, "", true})) {
      if (recorded.count(e.topic_name) != 0 || refused.count(e.topic_name) != 0) continue;
      if (!a.all && wanted.count(e.topic_name) == 0) continue;
      by_topic[e.topic_name].push_back(std::move(e));
    }
    for (const auto& [name, writers] : by_topic) {
      const auto* type = TypeOfWriters("record", name, writers);
      if (type == nullptr) {
        refused.insert(name);
        std::fprintf(stderr, "hector record: not recording '%s'\n", name.c_str());
        continue;
      }
      RecordedTopic t;
      t.reader = std::make_unique<dds::MonitorReader>(participant, name, *type, writers,
                                                      dds::ReaderPurpose::kRecord);
      t.topic_id = file->AddTopic(store::RecordTopic{
          0, name, type->type_name, "cdr", OfferedQos(writers), std::string(InterfaceHash())});
      std::fprintf(stderr, "hector record: recording %s [%s]\n", name.c_str(),
                   type->type_name.c_str());
      recorded.emplace(name, std::move(t));
    }
  };

  try {
    while (!stop.requested() && (!deadline || Clock::now() < *deadline)) {
      if (auto g = participant.graph().EndpointGeneration(); g != endpoint_gen) {
        endpoint_gen = g;
        attach();
      }
      std::size_t taken = drain();
      if (Clock::now() >= next_flush) {
        file->Flush();
        next_flush = Clock::now() + std::chrono::milliseconds(100);
      }
      if (taken == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    drain();
    file->SetMetadata(keys::kEndedUnixNs, std::to_string(UnixNs()));
    file->Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector record: %s\n", e.what());
    return kExitInvalid;
  }
  for (const auto& name : a.topics) {
    if (recorded.count(name) == 0 && refused.count(name) == 0) {
      std::fprintf(stderr, "hector record: no writer of '%s' in %s while recording\n", name.c_str(),
                   Where(flags).c_str());
    }
  }
  std::fprintf(stderr, "hector record: %llu message(s) on %zu topic(s) in %s\n",
               static_cast<unsigned long long>(file->messages()), recorded.size(),
               a.output.c_str());
  return kExitOk;
}

// --- record info ---------------------------------------------------------------------------------

struct InfoArgs {
  std::string file;
  bool json = false;
};

int RunRecordInfo(const InfoArgs& a) {
  try {
    RecordReader reader(a.file);
    auto meta = reader.Metadata();
    auto stats = reader.Stats();
    std::uint64_t messages = 0;
    std::uint64_t bytes = 0;
    std::optional<std::int64_t> first_ns;
    std::optional<std::int64_t> last_ns;
    for (const auto& t : stats) {
      messages += t.messages;
      bytes += t.bytes;
      if (t.first_ns) first_ns = std::min(first_ns.value_or(*t.first_ns), *t.first_ns);
      if (t.last_ns) last_ns = std::max(last_ns.value_or(*t.last_ns), *t.last_ns);
    }
    const double duration_s = first_ns ? static_cast<double>(*last_ns - *first_ns) * 1e-9 : 0.0;
    if (a.json) {
      OrderedJson out;
      out["file"] = a.file;
      out["metadata"] = OrderedJson(meta);
      out["messages"] = messages;
      out["bytes"] = bytes;
      out["duration_s"] = duration_s;
      out["start_ns"] = first_ns ? OrderedJson(*first_ns) : OrderedJson();
      out["end_ns"] = last_ns ? OrderedJson(*last_ns) : OrderedJson();
      out["topics"] = OrderedJson::array();
      for (const auto& t : stats) {
        out["topics"].push_back({{"name", t.topic.name},
                                 {"type", t.topic.type},
                                 {"serialization_format", t.topic.serialization_format},
                                 {"interface_hash", t.topic.interface_hash},
                                 {"messages", t.messages},
                                 {"bytes", t.bytes}});
      }
      std::cout << out.dump(2) << std::endl;
      return kExitOk;
    }
    auto m = [&](const char* k) { return meta.count(k) != 0 ? meta.at(k) : std::string("?"); };
    std::printf("File:             %s\n", a.file.c_str());
    std::printf("Hector version:   %s\n", m(keys::kHectorVersion).c_str());
    std::printf("Interface hash:   %s\n", m(keys::kInterfaceHash).c_str());
    std::printf("Recorded from:    namespace '%s' on domain %s\n", m(keys::kNamespace).c_str(),
                m(keys::kDomainId).c_str());
    std::printf("Messages:         %llu (%llu bytes)\n", static_cast<unsigned long long>(messages),
                static_cast<unsigned long long>(bytes));
    std::printf("Duration:         %.3f s\n", duration_s);
    std::printf("Start:            %s\n", first_ns ? IsoOfNs(*first_ns).c_str() : "-");
    std::printf("End:              %s\n", last_ns ? IsoOfNs(*last_ns).c_str() : "-");
    std::printf("Topics:           %zu\n", stats.size());
    for (const auto& t : stats) {
      std::printf("  %-34s %-30s %8llu msgs %10llu B\n", t.topic.name.c_str(), t.topic.type.c_str(),
                  static_cast<unsigned long long>(t.messages),
                  static_cast<unsigned long long>(t.bytes));
    }
    std::fflush(stdout);
    return kExitOk;
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "hector record info: %s\n", e.what());
    return kExitInvalid;
  }
}

// --- replay --------------------------------------------------------------------------------------

struct ReplayArgs {
  std::string file;
  double rate = 1.0;
  bool loop = false;
  std::vector<std::string> topics;
  bool force = false;
  double wait_for_readers_s = 0.0;
};

/// A typed writer of one recorded topic, with a reusable sample.
class ReplayWriter {
 public:
  ReplayWriter(dds::Participant& participant, const store::RecordTopic& topic,
               const dds::TopicType& type)
      : participant_(participant), name_(topic.name), support_(type.make_type_support()) {
    auto* t = participant_.GetTopic(topic.name, support_);
    const char* profile = dds::WriterProfileOf(topic.name);
    writer_ = participant_.publisher()->create_datawriter_with_profile(t, profile);
    if (writer_ == nullptr) {
      throw ConfigError({topic.name}, "datawriter", profile,
                        "Fast DDS must create the replay writer (see the fastdds log lines)");
    }
    sample_ = support_.create_data();
  }
  ~ReplayWriter() {
    writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    support_.delete_data(sample_);
    participant_.publisher()->delete_datawriter(writer_);
  }
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;

  bool Matched() const {
    fdds::PublicationMatchedStatus s;
    return writer_->get_publication_matched_status(s) == ReturnCode_t::RETCODE_OK &&
           s.current_count > 0;
  }
  /// Decodes and writes one recorded payload; throws std::runtime_error naming the topic.
  void Write(const std::vector<std::uint8_t>& cdr) {
    dds::Deserialize(support_, cdr, sample_);
    if (!writer_->write(sample_)) {
      throw std::runtime_error("write on " + name_ + " failed (history full or writer gone)");
    }
  }

 private:
  dds::Participant& participant_;
  std::string name_;
  fdds::TypeSupport support_;
  fdds::DataWriter* writer_ = nullptr;
  void* sample_ = nullptr;
};

/// Checks a record file against this build and the --topic selection; returns an empty string or
/// the error message.
std::string CheckReplayable(const RecordReader& reader, const ReplayArgs& a,
                            std::vector<store::RecordTopic>& selected) {
  const std::string recorded_hash = reader.Meta(keys::kInterfaceHash);
  if (recorded_hash != InterfaceHash() && !a.force) {
    return a.file + " was recorded with interface hash '" + recorded_hash +
           "' but this build's is '" + std::string(InterfaceHash()) +
           "' (idl/INTERFACE_LOCK): the CDR payloads may not decode; --force replays anyway";
  }
  auto topics = reader.Topics();
  for (const auto& name : a.topics) {
    if (std::none_of(topics.begin(), topics.end(),
                     [&](const store::RecordTopic& t) { return t.name == name; })) {
      std::vector<std::string> names;
      for (const auto& t : topics) names.push_back(t.name);
      return a.file + " has no topic '" + name + "' (topics: " + Join(names) + ")";
    }
  }
  for (auto& t : topics) {
    if (!a.topics.empty() &&
        std::find(a.topics.begin(), a.topics.end(), t.name) == a.topics.end()) {
      continue;
    }
    if (t.serialization_format != "cdr") {
      return a.file + ": topic '" + t.name + "' has serialization_format '" +
             t.serialization_format + "'; hector replays only 'cdr'";
    }
    if (dds::FindTopicType(t.type) == nullptr) {
      return a.file + ": topic '" + t.name + "' has type '" + t.type +
             "', which is not in this build's type registry";
    }
    selected.push_back(std::move(t));
  }
  return {};
}

int RunReplay(const dds::CommonFlags& flags, const ReplayArgs& a) {
  dds::ShutdownSignal stop;  // before the participant: its threads inherit the blocked signals
  std::unique_ptr<RecordReader> reader;
  std::vector<store::RecordTopic> selected;
  try {
    reader = std::make_unique<RecordReader>(a.file);
    if (auto problem = CheckReplayable(*reader, a, selected); !problem.empty()) {
      std::fprintf(stderr, "hector replay: %s\n", problem.c_str());
      return kExitInvalid;
    }
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "hector replay: %s\n", e.what());
    return kExitInvalid;
  }
  dds::Participant participant(CliParticipant(flags));
  std::map<std::int64_t, std::unique_ptr<ReplayWriter>> writers;  // by topic id
  std::vector<std::int64_t> ids;
  for (const auto& t : selected) {
    writers[t.id] = std::make_unique<ReplayWriter>(participant, t, *dds::FindTopicType(t.type));
    ids.push_back(t.id);
  }
  if (a.wait_for_readers_s > 0) {
    auto until = Clock::now() + Ms(a.wait_for_readers_s);
    auto unmatched = [&] {
      std::vector<std::string> names;
      for (const auto& t : selected) {
        if (!writers.at(t.id)->Matched()) names.push_back(t.name);
      }
      return names;
    };
    while (!stop.requested() && !unmatched().empty() && Clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (auto names = unmatched(); !names.empty()) {
      std::fprintf(stderr, "hector replay: no reader of %s after %.1f s; replaying anyway\n",
                   Join(names).c_str(), a.wait_for_readers_s);
    }
  }
  std::uint64_t written = 0;
  try {
    do {
      std::optional<std::int64_t> t0_ns;
      const auto w0 = Clock::now();
      reader->ForEach(ids, [&](const store::RecordMessage& m) {
        if (!t0_ns) t0_ns = m.timestamp_ns;
        const auto offset = std::chrono::nanoseconds(
            static_cast<std::int64_t>(static_cast<double>(m.timestamp_ns - *t0_ns) / a.rate));
        const auto due = w0 + std::chrono::duration_cast<Clock::duration>(offset);
        while (!stop.requested() && Clock::now() < due) {
          std::this_thread::sleep_for(
              std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(100)));
        }
        if (stop.requested()) return false;
        writers.at(m.topic_id)->Write(m.data);
        ++written;
        return true;
      });
    } while (a.loop && !stop.requested());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector replay: %s\n", e.what());
    return kExitInvalid;
  }
  writers.clear();  // waits for acknowledgments (≤ 2 s per writer)
  std::fprintf(stderr, "hector replay: %llu message(s) on %zu topic(s) into %s\n",
               static_cast<unsigned long long>(written), selected.size(), Where(flags).c_str());
  return kExitOk;
}

}  // namespace

void AddRecordCommands(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto record_args = std::make_shared<RecordArgs>();
  auto* record = app.add_subcommand(
      "record", "record topics of the namespace into a SQLite file (rosbag2 layout, CDR payloads)");
  record->add_option("topics", record_args->topics, "topic names (or --all)");
  record->add_flag("-a,--all", record_args->all,
                   "every topic with a writer in the namespace, discovered while recording");
  // Checked in RunRecord: a required option would also be required by `record info`.
  record->add_option("-o,--output", record_args->output, "the record file to create (required)");
  record
      ->add_option("--duration", record_args->duration_s,
                   "stop after this many seconds (0 = at SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 31536000.0))
      ->capture_default_str();
  record->callback([&run, &flags, record_args, record] {
    if (record->get_subcommands().empty()) {
      run = [&flags, record_args] { return RunRecord(flags, *record_args); };
    }
  });

  auto info_args = std::make_shared<InfoArgs>();
  auto* info = record->add_subcommand(
      "info", "topics, types, message counts, duration, start and end of a record file");
  info->add_option("file", info_args->file, "record file")->required();
  info->add_flag("--json", info_args->json, "JSON on stdout");
  info->callback([&run, info_args] { run = [info_args] { return RunRecordInfo(*info_args); }; });

  auto replay_args = std::make_shared<ReplayArgs>();
  auto* replay = app.add_subcommand(
      "replay", "publish a record file again with its original relative timing (in --namespace)");
  replay->add_option("file", replay_args->file, "record file")->required();
  replay->add_option("--rate", replay_args->rate, "speed factor (2 = twice as fast)")
      ->check(CLI::Range(0.001, 1000.0))
      ->capture_default_str();
  replay->add_flag("--loop", replay_args->loop, "start again at the end, until SIGINT/SIGTERM");
  replay->add_option("--topic", replay_args->topics, "replay only these topics (repeatable)");
  replay->add_flag("--force", replay_args->force,
                   "replay a file recorded with another interface hash");
  replay
      ->add_option("--wait-for-readers", replay_args->wait_for_readers_s,
                   "wait up to this many seconds until every topic has a matched reader")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  replay->callback([&run, &flags, replay_args] {
    run = [&flags, replay_args] { return RunReplay(flags, *replay_args); };
  });
}

}  // namespace hector::cli
