// `hector topic list|info|echo|hz|bw`: live monitoring of the bus (the ros2 topic verbs), from
// endpoint discovery and the printer registry of the generated types. Data on stdout,
// diagnostics on stderr.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <functional>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "monitor_support.hpp"
#include "hector/common/errors.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/shutdown.hpp"
#include "hector/dds/topic_monitor.hpp"
#include "hector/dds/type_registry.hpp"

namespace hector::cli {

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = MonitorClock;
using dds::MonitorReader;
using dds::OrderedJson;

// --- YAML-like text rendering of a sample (ros2 topic echo style) ------------------------------

bool IsScalar(const OrderedJson& v) { return !v.is_object() && !v.is_array(); }

std::string Scalar(const OrderedJson& v) {
  if (!v.is_string()) return v.dump();
  const auto& s = v.get_ref<const std::string&>();
  bool plain = !s.empty() && s.find_first_of("\n\r\t\"'#") == std::string::npos &&
               s.find(": ") == std::string::npos && s.front() != ' ' && s.back() != ' ' &&
               std::string("-[]{}!&*|>%@`,?:").find(s.front()) == std::string::npos;
  return plain ? s : v.dump();
}

std::vector<std::string> Render(const OrderedJson& v);

std::vector<std::string> RenderObject(const OrderedJson& obj) {
  std::vector<std::string> lines;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const auto& v = it.value();
    if (IsScalar(v)) {
      lines.push_back(it.key() + ": " + Scalar(v));
    } else if (v.empty()) {
      lines.push_back(it.key() + (v.is_object() ? ": {}" : ": []"));
    } else if (v.is_array() && std::all_of(v.begin(), v.end(), IsScalar)) {
      std::string row;
      for (const auto& e : v) row += (row.empty() ? "" : ", ") + Scalar(e);
      lines.push_back(it.key() + ": [" + row + "]");
    } else {
      lines.push_back(it.key() + ":");
      for (const auto& l : Render(v)) lines.push_back("  " + l);
    }
  }
  return lines;
}

std::vector<std::string> Render(const OrderedJson& v) {
  if (IsScalar(v)) return {Scalar(v)};
  if (v.is_object()) return RenderObject(v);
  std::vector<std::string> lines;
  for (const auto& e : v) {
    auto sub = IsScalar(e) ? std::vector<std::string>{Scalar(e)} : Render(e);
    if (sub.empty()) sub.push_back(e.is_object() ? "{}" : "[]");
    lines.push_back("- " + sub.front());
    for (std::size_t i = 1; i < sub.size(); ++i) lines.push_back("  " + sub[i]);
  }
  return lines;
}

// --- list ----------------------------------------------------------------------------------------

struct ListArgs {
  bool types = false;
  bool json = false;
  bool all_namespaces = false;
  double timeout_s = 2.0;
};

int RunList(const dds::CommonFlags& flags, const ListArgs& a) {
  dds::Participant participant(CliParticipant(flags));
  dds::EndpointScope scope{flags.namespace_name, a.all_namespaces, "", false};
  dds::DiscoveryWait wait;
  wait.timeout = Ms(a.timeout_s);
  auto topics = dds::SummarizeTopics(dds::CollectEndpoints(participant, scope, wait));
  if (a.json) {
    OrderedJson out;
    out["domain_id"] = flags.domain_id;
    out["namespace"] = a.all_namespaces ? OrderedJson() : OrderedJson(flags.namespace_name);
    out["topics"] = OrderedJson::array();
    for (const auto& t : topics) {
      OrderedJson j;
      j["name"] = t.name;
      j["type"] =
          t.type_names.size() == 1 ? OrderedJson(t.type_names.front()) : OrderedJson(t.type_names);
      j["writers"] = t.writers;
      j["readers"] = t.readers;
      j["partitions"] = t.partitions;
      out["topics"].push_back(std::move(j));
    }
    std::cout << out.dump(2) << std::endl;
  } else {
    for (const auto& t : topics) {
      std::string line = t.name;
      if (a.types) line += " [" + Join(t.type_names) + "]";
      if (a.all_namespaces) line += "  (partitions: " + Join(t.partitions) + ")";
      std::cout << line << '\n';
    }
    std::cout.flush();
  }
  for (const auto& t : topics) {
    if (t.type_names.size() > 1) {
      std::fprintf(stderr, "hector topic list: %s carries several types: %s\n", t.name.c_str(),
                   Join(t.type_names).c_str());
    }
  }
  if (topics.empty()) {
    std::fprintf(stderr, "no topic in %s within %.1f s\n",
                 a.all_namespaces ? ("domain " + std::to_string(flags.domain_id)).c_str()
                                  : Where(flags).c_str(),
                 a.timeout_s);
  }
  return kExitOk;
}

// --- info ----------------------------------------------------------------------------------------

struct InfoArgs {
  std::string topic;
  bool verbose = false;
  bool json = false;
  bool all_namespaces = false;
  double timeout_s = 2.0;
};

std::string ParticipantText(const OrderedJson& p) {
  if (p["name"].is_null())
    return "(unknown participant " + p["guid_prefix"].get<std::string>() + ")";
  std::string s = p["name"].get<std::string>();
  if (!p["role"].get<std::string>().empty()) {
    s += " (role " + p["role"].get<std::string>();
    if (!p["pid"].is_null()) s += ", pid " + p["pid"].dump();
    if (!p["host"].get<std::string>().empty()) s += ", host " + p["host"].get<std::string>();
    s += ")";
  }
  return s;
}

int RunInfo(const dds::CommonFlags& flags, const InfoArgs& a) {
  dds::Participant participant(CliParticipant(flags));
  dds::EndpointScope scope{flags.namespace_name, a.all_namespaces, a.topic, false};
  dds::DiscoveryWait wait;
  wait.timeout = Ms(a.timeout_s);
  auto endpoints = dds::CollectEndpoints(participant, scope, wait);
  if (endpoints.empty()) {
    std::fprintf(stderr, "hector topic info: no writer or reader of '%s' in %s within %.1f s\n",
                 a.topic.c_str(), Where(flags).c_str(), a.timeout_s);
    return kExitTimeout;
  }
  auto summary = dds::SummarizeTopics(endpoints).front();
  // Writers first, then readers.
  std::stable_sort(endpoints.begin(), endpoints.end(),
                   [](const auto& x, const auto& y) { return x.IsWriter() && !y.IsWriter(); });
  std::vector<OrderedJson> detail;
  detail.reserve(endpoints.size());
  for (const auto& e : endpoints) {
    detail.push_back(dds::ToJson(e, participant.graph().Peer(e.guid_prefix)));
  }
  if (a.json) {
    OrderedJson out;
    out["topic"] = a.topic;
    out["type"] = summary.type_names.size() == 1 ? OrderedJson(summary.type_names.front())
                                                 : OrderedJson(summary.type_names);
    out["writers"] = summary.writers;
    out["readers"] = summary.readers;
    if (a.verbose) out["endpoints"] = detail;
    std::cout << out.dump(2) << std::endl;
    return kExitOk;
  }
  std::printf("Topic: %s\nType: %s\nWriter count: %zu\nReader count: %zu\n", a.topic.c_str(),
              Join(summary.type_names).c_str(), summary.writers, summary.readers);
  if (a.verbose) {
    for (const auto& j : detail) {
      std::printf("\n%s\n", j["kind"] == "writer" ? "Writer" : "Reader");
      std::printf("  Participant: %s\n", ParticipantText(j["participant"]).c_str());
      std::printf("  GUID: %s\n", j["guid"].get<std::string>().c_str());
      std::printf("  Type: %s%s\n", j["type"].get<std::string>().c_str(),
                  j["keyed"].get<bool>() ? " (keyed)" : "");
      std::printf("  Partitions: %s\n",
                  Join(j["partitions"].get<std::vector<std::string>>()).c_str());
      std::printf("  Reliability: %s\n", j["reliability"].get<std::string>().c_str());
      std::printf("  Durability: %s\n", j["durability"].get<std::string>().c_str());
      std::printf("  History: not carried by discovery\n");
      const auto& lv = j["liveliness"];
      std::string lease = "infinite";
      if (!lv["lease_s"].is_null()) {
        std::ostringstream s;
        s << lv["lease_s"].get<double>() << " s";
        lease = s.str();
      }
      std::printf("  Liveliness: %s, lease %s\n", lv["kind"].get<std::string>().c_str(),
                  lease.c_str());
    }
  }
  std::fflush(stdout);
  return kExitOk;
}

// --- echo ----------------------------------------------------------------------------------------

struct EchoArgs {
  std::string topic;
  bool once = false;
  std::string field;
  bool json = false;
  bool full = false;  // arrays whole (default: the first kEchoMaxArrayElements, then a marker)
  double timeout_s = 5.0;
};

/// Text output: `… (N more)`; JSON: a string element `... N more` (stays valid JSON).
OrderedJson Truncated(const OrderedJson& value, bool json) {
  return dds::TruncateArrays(value, dds::kEchoMaxArrayElements, [json](std::size_t n) {
    return json ? "... " + std::to_string(n) + " more" : "\u2026 (" + std::to_string(n) + " more)";
  });
}

int RunEcho(const dds::CommonFlags& flags, const EchoArgs& a) {
  dds::ShutdownSignal stop;  // before the participant: its threads inherit the blocked signals
  dds::Participant participant(CliParticipant(flags));
  auto deadline = Clock::now() + Ms(a.timeout_s);
  dds::EndpointScope scope{flags.namespace_name, false, a.topic, true};
  auto writers = WaitForWriters(participant, scope, deadline, stop);
  if (stop.requested()) return kExitOk;
  if (writers.empty()) {
    std::fprintf(stderr, "hector topic echo: no writer of '%s' in %s within %.1f s\n",
                 a.topic.c_str(), Where(flags).c_str(), a.timeout_s);
    return kExitTimeout;
  }
  const auto* type = TypeOfWriters("topic echo", a.topic, writers);
  if (type == nullptr) return kExitInvalid;
  if (!a.field.empty()) {
    if (auto problem = dds::CheckFieldPath(*type, a.field); !problem.empty()) {
      std::fprintf(stderr, "hector topic echo: %s\n", problem.c_str());
      return kExitUsage;
    }
  }
  MonitorReader reader(participant, a.topic, *type, writers, dds::ReaderPurpose::kEcho);
  std::size_t printed = 0;
  fdds::SampleInfo info;
  OrderedJson sample;
  while (!stop.requested()) {
    if (printed == 0 && Clock::now() >= deadline) {
      std::fprintf(stderr,
                   "hector topic echo: no message on '%s' (%zu writer(s)) in %s within %.1f s\n",
                   a.topic.c_str(), writers.size(), Where(flags).c_str(), a.timeout_s);
      return kExitTimeout;
    }
    reader.get()->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100000000));
    while (reader.TakeNext(info, &sample)) {
      const OrderedJson* value = &sample;
      if (!a.field.empty()) {
        value = dds::FindField(sample, a.field);
        if (value == nullptr) {
          std::fprintf(stderr, "hector topic echo: field '%s' is not in this message\n",
                       a.field.c_str());
          continue;
        }
      }
      OrderedJson shown;
      if (!a.full) {
        shown = Truncated(*value, a.json);
        value = &shown;
      }
      if (a.json) {
        std::cout << value->dump() << std::endl;
      } else {
        if (value->is_string()) {
          std::cout << value->get_ref<const std::string&>() << '\n';
        } else {
          for (const auto& line : Render(*value)) std::cout << line << '\n';
        }
        std::cout << "---" << std::endl;
      }
      ++printed;
      if (a.once) return kExitOk;
    }
  }
  return kExitOk;
}

// --- hz and bw: a counting reader per topic ------------------------------------------------------

struct Watched {
  std::string name;
  std::unique_ptr<MonitorReader> reader;
  bool failed = false;  // type not in the registry / disagreeing writers
};

/// The loop of `hz` and `bw`: attaches a counting reader to each topic as soon as a writer
/// appears (the first writers decide the reader QoS), passes every sample to `take` (topic
/// index, reader, info), calls `report(false)` every second and `report(true)` at the end (after
/// --timeout, or SIGINT/SIGTERM). `has_result(i)`: topic i has figures. Returns the exit code:
/// kExitInvalid when a topic's type is unusable, kExitTimeout when no topic has figures.
int WatchTopics(
    const dds::CommonFlags& flags, const char* verb, std::vector<Watched>& topics, double timeout_s,
    const std::function<void(std::size_t, MonitorReader&, const fdds::SampleInfo&)>& take,
    const std::function<void(bool)>& report, const std::function<bool(std::size_t)>& has_result,
    const std::function<std::uint64_t(std::size_t)>& messages) {
  dds::ShutdownSignal stop;  // before the participant: its threads inherit the blocked signals
  dds::Participant participant(CliParticipant(flags));
  auto start = Clock::now();
  std::optional<Clock::time_point> deadline;
  if (timeout_s > 0) deadline = start + Ms(timeout_s);
  auto next_report = start + std::chrono::seconds(1);
  fdds::SampleInfo info;
  auto drain = [&] {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (!topics[i].reader) continue;
      while (topics[i].reader->TakeNext(info)) take(i, *topics[i].reader, info);
    }
  };
  while (!stop.requested() && (!deadline || Clock::now() < *deadline)) {
    for (auto& t : topics) {
      if (t.reader || t.failed) continue;
      auto writers =
          EndpointsIn(participant, dds::EndpointScope{flags.namespace_name, false, t.name, true});
      if (writers.empty()) continue;
      const auto* type = TypeOfWriters(verb, t.name, writers);
      if (type == nullptr) {
        t.failed = true;
        continue;
      }
      t.reader = std::make_unique<MonitorReader>(participant, t.name, *type, writers,
                                                 dds::ReaderPurpose::kCount);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    drain();
    if (Clock::now() >= next_report) {
      next_report += std::chrono::seconds(1);
      report(false);
    }
  }
  drain();
  report(true);
  // The readers go before the participant (a local of this function) does.
  std::vector<bool> attached;
  for (auto& t : topics) {
    attached.push_back(t.reader != nullptr);
    t.reader.reset();
  }
  bool any_result = false;
  bool any_failed = false;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const auto& t = topics[i];
    any_failed = any_failed || t.failed;
    if (has_result(i)) {
      any_result = true;
    } else if (!t.failed) {
      double ran_s = std::chrono::duration<double>(Clock::now() - start).count();
      std::fprintf(stderr, "hector %s: %s: %s within %.1f s in %s\n", verb, t.name.c_str(),
                   attached[i] ? (std::to_string(messages(i)) + " message(s), no figures").c_str()
                            : "no writer",
                   ran_s, Where(flags).c_str());
    }
  }
  if (any_failed) return kExitInvalid;
  if (!any_result && !stop.requested()) return kExitTimeout;
  return kExitOk;
}

struct HzArgs {
  std::vector<std::string> topics;
  std::size_t window = 10000;
  double timeout_s = 0.0;
  bool json = false;
};

void ReportHz(const std::string& name, const dds::RateWindow& window, bool json) {
  auto s = window.Compute();
  if (!s) return;
  if (json) {
    OrderedJson j;
    j["topic"] = name;
    j["rate_hz"] = s->rate_hz;
    j["period_mean_s"] = s->mean_s;
    j["period_min_s"] = s->min_s;
    j["period_max_s"] = s->max_s;
    j["period_std_dev_s"] = s->std_dev_s;
    j["window"] = s->periods;
    j["messages"] = window.messages();
    std::cout << j.dump() << std::endl;
  } else {
    std::printf("%s: average rate: %.3f Hz\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                name.c_str(), s->rate_hz, s->min_s, s->max_s, s->std_dev_s, s->periods);
    std::fflush(stdout);
  }
}

int RunHz(const dds::CommonFlags& flags, const HzArgs& a) {
  std::vector<Watched> topics;
  std::vector<dds::RateWindow> windows;
  for (const auto& name : a.topics) {
    topics.push_back(Watched{name, nullptr, false});
    windows.emplace_back(a.window);
  }
  return WatchTopics(
      flags, "topic hz", topics, a.timeout_s,
      [&](std::size_t i, MonitorReader&, const fdds::SampleInfo& info) {
        windows[i].Add(info.source_timestamp.to_ns());
      },
      [&](bool) {
        for (std::size_t i = 0; i < topics.size(); ++i) ReportHz(topics[i].name, windows[i], a.json);
      },
      [&](std::size_t i) { return windows[i].Compute().has_value(); },
      [&](std::size_t i) { return windows[i].messages(); });
}

struct BwArgs {
  std::string topic;
  double window_s = 5.0;
  double timeout_s = 0.0;
  bool json = false;
};

void ReportBw(const std::string& name, const dds::BandwidthWindow& window, bool json) {
  auto s = window.Compute();
  if (!s) return;
  if (json) {
    OrderedJson j;
    j["topic"] = name;
    j["bytes_per_s"] = s->bytes_per_s;
    j["messages_per_s"] = s->messages_per_s;
    j["size_mean_bytes"] = s->mean_bytes;
    j["size_min_bytes"] = s->min_bytes;
    j["size_max_bytes"] = s->max_bytes;
    j["window_messages"] = s->messages;
    j["window_span_s"] = s->span_s;
    j["messages"] = window.messages();
    std::cout << j.dump() << std::endl;
  } else {
    std::printf("%s: %.1f B/s (%.3f msg/s) from %zu messages over %.2f s\n"
                "\tmessage size mean: %.1f B min: %zu B max: %zu B\n",
                name.c_str(), s->bytes_per_s, s->messages_per_s, s->messages, s->span_s,
                s->mean_bytes, s->min_bytes, s->max_bytes);
    std::fflush(stdout);
  }
}

int RunBw(const dds::CommonFlags& flags, const BwArgs& a) {
  std::vector<Watched> topics;
  topics.push_back(Watched{a.topic, nullptr, false});
  dds::BandwidthWindow window(a.window_s);
  return WatchTopics(
      flags, "topic bw", topics, a.timeout_s,
      [&](std::size_t, MonitorReader& reader, const fdds::SampleInfo& info) {
        window.Add(info.source_timestamp.to_ns(), reader.SerializeLast().size());
      },
      [&](bool) { ReportBw(a.topic, window, a.json); },
      [&](std::size_t) { return window.Compute().has_value(); },
      [&](std::size_t) { return window.messages(); });
}

}  // namespace

void AddTopicCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto* topic = app.add_subcommand("topic", "topics on the bus: list, info, echo, hz, bw");
  topic->require_subcommand(1);

  auto list_args = std::make_shared<ListArgs>();
  auto* list = topic->add_subcommand("list",
                                     "topics with writers or readers in the namespace "
                                     "(from endpoint discovery)");
  list->add_flag("-t,--show-types", list_args->types, "add the type of each topic");
  list->add_flag("--json", list_args->json, "JSON on stdout (always with types and counts)");
  list->add_flag("--all-namespaces", list_args->all_namespaces, "every namespace of the domain");
  list->add_option("--timeout", list_args->timeout_s, "longest discovery wait, seconds")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  list->callback([&run, &flags, list_args] {
    run = [&flags, list_args] { return RunList(flags, *list_args); };
  });

  auto info_args = std::make_shared<InfoArgs>();
  auto* info = topic->add_subcommand("info",
                                     "type, writer and reader counts of a topic; -v: each "
                                     "endpoint with its participant and QoS");
  info->add_option("topic", info_args->topic, "topic name, e.g. hector/v1/node/status")->required();
  info->add_flag("-v,--verbose", info_args->verbose, "every endpoint with its participant and QoS");
  info->add_flag("--json", info_args->json, "JSON on stdout");
  info->add_flag("--all-namespaces", info_args->all_namespaces, "every namespace of the domain");
  info->add_option("--timeout", info_args->timeout_s, "longest discovery wait, seconds")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  info->callback([&run, &flags, info_args] {
    run = [&flags, info_args] { return RunInfo(flags, *info_args); };
  });

  auto echo_args = std::make_shared<EchoArgs>();
  auto* echo = topic->add_subcommand("echo", "print the messages of a topic (separated by ---)");
  echo->add_option("topic", echo_args->topic, "topic name")->required();
  echo->add_flag("--once", echo_args->once, "print one message and exit");
  echo->add_option("--field", echo_args->field,
                   "print only this field: a.b, with sequence indices as in points.0.status");
  echo->add_flag("--json", echo_args->json, "one JSON document per message (one per line)");
  echo->add_flag("--full", echo_args->full,
                 "print arrays whole (default: the first 8 elements, then '\u2026 (N more)', in "
                 "JSON a string element '... N more')");
  echo->add_option("--timeout", echo_args->timeout_s,
                   "longest wait for a writer and the first message, seconds (exit 3 after it)")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  echo->callback([&run, &flags, echo_args] {
    run = [&flags, echo_args] { return RunEcho(flags, *echo_args); };
  });

  auto hz_args = std::make_shared<HzArgs>();
  auto* hz = topic->add_subcommand("hz", "message rate of topics, from source timestamps");
  hz->add_option("topics", hz_args->topics, "topic names")->required();
  hz->add_option("--window", hz_args->window, "periods in the sliding window")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
  hz->add_option("--timeout", hz_args->timeout_s,
                 "stop after this many seconds (0 = at SIGINT/SIGTERM); exit 3 if no rate")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  hz->add_flag("--json", hz_args->json, "one JSON line per report");
  hz->callback(
      [&run, &flags, hz_args] { run = [&flags, hz_args] { return RunHz(flags, *hz_args); }; });

  auto bw_args = std::make_shared<BwArgs>();
  auto* bw = topic->add_subcommand(
      "bw", "bandwidth of a topic: bytes/s of the CDR-serialized samples, messages/s and message "
            "sizes over a window of source time");
  bw->add_option("topic", bw_args->topic, "topic name")->required();
  bw->add_option("--window", bw_args->window_s, "window of source time, seconds")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  bw->add_option("--timeout", bw_args->timeout_s,
                 "stop after this many seconds (0 = at SIGINT/SIGTERM); exit 3 if no figures")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  bw->add_flag("--json", bw_args->json, "one JSON line per report");
  bw->callback(
      [&run, &flags, bw_args] { run = [&flags, bw_args] { return RunBw(flags, *bw_args); }; });
}

}  // namespace hector::cli
