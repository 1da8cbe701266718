// `hector node list [--json] [--timeout S] [--all-namespaces]`: hector processes from discovery.
// `hector node info NAME [--json]`: one process — its NodeStatus and its endpoints with their QoS.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "hector/common/clock.hpp"
#include "hector/dds/node_lister.hpp"
#include "hector/dds/participant.hpp"
#include "monitor_support.hpp"

namespace hector::cli {

namespace {

struct Args {
  bool json = false;
  double timeout_s = 2.0;
  bool all_namespaces = false;
  std::string name;  // node info
};

std::vector<dds::NodeEntry> List(dds::Participant& participant, const Args& a) {
  dds::NodeListOptions lo;
  lo.timeout = Ms(a.timeout_s);
  lo.all_namespaces = a.all_namespaces;
  return dds::ListNodes(participant, lo);
}

int RunList(const dds::CommonFlags& flags, const Args& a) {
  dds::Participant participant(CliParticipant(flags));
  auto nodes = List(participant, a);
  if (a.json) {
    nlohmann::json out = {{"domain_id", flags.domain_id},
                          {"namespace", flags.namespace_name},
                          {"nodes", nlohmann::json::array()}};
    for (const auto& n : nodes) out["nodes"].push_back(dds::ToJson(n));
    std::cout << out.dump(2) << std::endl;
  } else {
    std::printf("%-40s %-13s %-16s %8s %-9s %-12s %s\n", "INSTANCE", "ROLE", "HOST", "PID", "STATE",
                "INTERFACE", "NOTE");
    for (const auto& n : nodes) {
      std::string note;
      if (!n.compatible) note += "incompatible ";
      if (n.stale) note += "stale";
      std::printf("%-40s %-13s %-16s %8ld %-9s %-12s %s\n", n.instance_id.c_str(), n.role.c_str(),
                  n.host.c_str(), n.pid, n.state.c_str(), n.interface_hash.substr(0, 12).c_str(),
                  note.c_str());
    }
    if (nodes.empty()) {
      std::fprintf(stderr, "no hector process in %s\n", Where(flags).c_str());
    }
  }
  return kExitOk;
}

int RunInfo(const dds::CommonFlags& flags, const Args& a) {
  dds::Participant participant(CliParticipant(flags));
  auto nodes = List(participant, a);
  const dds::NodeEntry* node = nullptr;
  std::vector<std::string> known;
  for (const auto& n : nodes) {
    known.push_back(n.instance_id);
    if (n.instance_id == a.name) node = &n;
  }
  if (node == nullptr) {
    std::fprintf(stderr, "hector node info: no hector process named '%s' in %s (known: %s)\n",
                 a.name.c_str(), Where(flags).c_str(),
                 known.empty() ? "none" : Join(known).c_str());
    return kExitInvalid;
  }
  // Its endpoints: EDP follows PDP, so wait for the endpoint picture to settle as `topic list`.
  std::vector<dds::DiscoveredEndpoint> endpoints;
  if (!node->guid_prefix.empty()) {
    dds::DiscoveryWait wait;
    wait.timeout = Ms(a.timeout_s);
    for (auto& e : dds::CollectEndpoints(
             participant, dds::EndpointScope{flags.namespace_name, true, "", false}, wait)) {
      if (e.guid_prefix == node->guid_prefix) endpoints.push_back(std::move(e));
    }
  }
  std::stable_sort(endpoints.begin(), endpoints.end(),
                   [](const auto& x, const auto& y) { return x.IsWriter() && !y.IsWriter(); });
  // The start time travels as a participant property (hector.started_at_ms, by its host's
  // clock; NodeStatus v1 has no field for it): the uptime is by this host's clock against it.
  const long long now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
  const bool has_start = node->started_at_ms > 0;
  const double uptime_s = has_start ? static_cast<double>(now_ms - node->started_at_ms) * 1e-3 : 0.0;
  if (a.json) {
    nlohmann::json out = dds::ToJson(*node);
    out["started_at"] = has_start ? nlohmann::json(IsoUtc(node->started_at_ms)) : nlohmann::json(nullptr);
    out["uptime_s"] = has_start ? nlohmann::json(uptime_s) : nlohmann::json(nullptr);
    out["endpoints"] = nlohmann::json::array();
    for (const auto& e : endpoints) {
      auto j = dds::ToJson(e, std::nullopt);  // ordered_json: key order as `topic info -v`
      j.erase("participant");
      out["endpoints"].push_back(nlohmann::json::parse(j.dump()));
    }
    std::cout << out.dump(2) << std::endl;
    return kExitOk;
  }
  const auto& n = *node;
  std::printf(
      "Instance: %s\nRole: %s\nHost: %s\nPID: %ld\nState: %s%s%s\nVersion: %s\n"
      "Interface hash: %s%s\nNamespace: %s\n",
      n.instance_id.c_str(), n.role.c_str(), n.host.c_str(), n.pid, n.state.c_str(),
      n.stale ? " (stale)" : "", n.guid_prefix.empty() ? " (left discovery)" : "",
      n.version.c_str(), n.interface_hash.c_str(), n.compatible ? "" : " (incompatible)",
      n.namespace_name.c_str());
  if (n.has_status) {
    std::printf(
        "Load: %.3f\nRequests served: %llu\nPer-point cost: %.6f s\nQueued: %u of %u\n"
        "Heartbeats: %llu (last received %.1f s ago)\n",
        n.load, static_cast<unsigned long long>(n.requests_served), n.per_point_cost_s,
        n.queued_requests, n.queue_capacity,
        static_cast<unsigned long long>(n.heartbeat_seq), n.heartbeat_age_s);
  } else {
    std::printf("Status: no NodeStatus received within %.1f s\n", a.timeout_s);
  }
  if (has_start) {
    std::printf("Started: %s (its host's clock)\nUptime: %.1f s\n", IsoUtc(n.started_at_ms).c_str(),
                uptime_s);
  } else {
    std::printf("Uptime: unknown (the process does not announce its start)\n");
  }
  std::printf("Endpoints: %zu\n", endpoints.size());
  for (const auto& e : endpoints) {
    std::printf("  %s %s [%s%s]\n    %s, %s, partitions: %s\n", e.IsWriter() ? "writer" : "reader",
                e.topic_name.c_str(), e.type_name.c_str(), e.keyed ? ", keyed" : "",
                e.reliability.c_str(), e.durability.c_str(), Join(e.partitions).c_str());
  }
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace

void AddNodeCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  auto* node = app.add_subcommand("node", "hector processes on the bus");
  node->require_subcommand(1);

  auto list_args = std::make_shared<Args>();
  auto* list = node->add_subcommand("list",
                                    "list hector processes (instance, role, host, pid, "
                                    "state, interface hash); marks incompatible and stale");
  list->add_flag("--json", list_args->json, "JSON on stdout");
  list->add_option("--timeout", list_args->timeout_s, "longest discovery wait, seconds")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  list->add_flag("--all-namespaces", list_args->all_namespaces, "every namespace of the domain");
  list->callback([&run, &flags, list_args] {
    run = [&flags, list_args] { return RunList(flags, *list_args); };
  });

  auto info_args = std::make_shared<Args>();
  auto* info = node->add_subcommand(
      "info",
      "one hector process: host, pid, state, version, interface hash, load, requests "
      "served, and its writers and readers with their QoS");
  info->add_option("name", info_args->name, "instance name, as `hector node list` shows it")
      ->required();
  info->add_flag("--json", info_args->json, "JSON on stdout");
  info->add_option("--timeout", info_args->timeout_s, "longest discovery wait, seconds")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  info->add_flag("--all-namespaces", info_args->all_namespaces, "look in every namespace");
  info->callback([&run, &flags, info_args] {
    run = [&flags, info_args] { return RunInfo(flags, *info_args); };
  });
}

}  // namespace hector::cli
