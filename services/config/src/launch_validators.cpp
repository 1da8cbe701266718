// Semantic validation of launch documents (idl/hector/proto/launch.proto).
#include <arpa/inet.h>

#include <regex>
#include <set>

#include "hector/config/launch.hpp"
#include "hector/proto/launch.pb.h"
#include "study_validators.hpp"

namespace hector::config {

namespace {

const std::regex& NamePattern() {
  static const std::regex kName("[a-z0-9][a-z0-9._-]*");
  return kName;
}

bool IsIpv4(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

void ValidateLaunch(const google::protobuf::Message& message, Checker& c) {
  const auto& l = dynamic_cast<const doc::Launch&>(message);
  c.InRange("domain_id", l.domain_id(), 0, 232);
  if (!l.namespace_().empty()) {
    c.Check(std::regex_match(l.namespace_(), NamePattern()), "namespace", Quoted(l.namespace_()),
            "a namespace matches [a-z0-9][a-z0-9._-]*");
  }
  static const std::set<std::string> kLevels = {"", "trace", "debug", "info", "warn",
                                                "error", "critical", "off"};
  c.Check(kLevels.count(l.log_level()) != 0, "log_level", Quoted(l.log_level()),
          "trace|debug|info|warn|error|critical|off");
  if (l.ready_timeout_s() != 0.0) c.InRange("ready_timeout_s", l.ready_timeout_s(), 0.1, 3600.0);
  if (l.has_restart()) {
    auto r = c.Child("restart");
    const auto& p = l.restart();
    r.Check(p.mode().empty() || p.mode() == "on-failure" || p.mode() == "always" ||
                p.mode() == "never",
            "mode", Quoted(p.mode()), "on-failure | always | never");
    r.Check(p.max_restarts() <= 1000, "max_restarts", std::to_string(p.max_restarts()),
            "at most 1000");
    const double initial = p.backoff_initial_s() == 0.0 ? 1.0 : p.backoff_initial_s();
    const double max = p.backoff_max_s() == 0.0 ? 30.0 : p.backoff_max_s();
    if (p.backoff_initial_s() != 0.0) r.InRange("backoff_initial_s", p.backoff_initial_s(), 0.01, 600.0);
    r.Check(max >= initial, "backoff_max_s", max, "backoff_max_s >= backoff_initial_s");
  }
  c.Check(l.hosts_size() > 0, "hosts", "0 hosts", "a launch document names at least one host");
  std::set<std::string> hosts_seen, instances_seen;
  std::map<std::string, const doc::LaunchHost*> by_name;
  int processes = 0;
  for (int i = 0; i < l.hosts_size(); ++i) {
    const auto& h = l.hosts(i);
    auto hc = c.Child("hosts", i);
    if (hc.Check(std::regex_match(h.name(), NamePattern()), "name", Quoted(h.name()),
                 "a host name matches [a-z0-9][a-z0-9._-]*")) {
      hc.Check(hosts_seen.insert(h.name()).second, "name", Quoted(h.name()),
               "host names are unique in the document");
      by_name[h.name()] = &h;
    }
    if (!h.address().empty()) {
      hc.Check(IsIpv4(h.address()), "address", Quoted(h.address()), "an IPv4 address (a.b.c.d)");
    }
    hc.Check(h.ssh().empty() || h.command_prefix_size() == 0, "ssh", Quoted(h.ssh()),
             "a host is reached by ssh or by a command prefix, not both");
    for (int k = 0; k < h.command_prefix_size(); ++k) {
      hc.Check(!h.command_prefix(k).empty(), "command_prefix", "\"\"",
               "each command_prefix word is non-empty");
    }
    for (int j = 0; j < h.processes_size(); ++j) {
      const auto& p = h.processes(j);
      auto pc = hc.Child("processes", j);
      pc.Check(IsLaunchRole(p.role()), "role", Quoted(p.role()),
               "trim | engine | emissions | orchestrator");
      const int replicas = p.replicas() == 0 ? 1 : static_cast<int>(p.replicas());
      pc.Check(replicas <= 64, "replicas", std::to_string(p.replicas()), "at most 64");
      processes += replicas;
      if (p.instance_names_size() > 0) {
        pc.Check(p.instance_names_size() == replicas, "instance_names",
                 std::to_string(p.instance_names_size()) + " names",
                 "one instance name per replica (" + std::to_string(replicas) + ")");
      }
      for (int k = 0; k < p.instance_names_size(); ++k) {
        const auto& n = p.instance_names(k);
        pc.Check(std::regex_match(n, NamePattern()), "instance_names", Quoted(n),
                 "an instance name matches [a-z0-9][a-z0-9._-]*");
      }
      for (int k = 0; k < replicas && k < 64; ++k) {
        const std::string n = LaunchInstanceName(p, h.name(), k);
        pc.Check(instances_seen.insert(n).second, "instance_names", Quoted(n),
                 "instance names (given, or <role>-<host>[-<n>] by default) are unique in the "
                 "document");
      }
      static const std::regex kEnv("[A-Za-z_][A-Za-z0-9_]*");
      for (const auto& [key, value] : p.environment()) {
        pc.Check(std::regex_match(key, kEnv), "environment", Quoted(key),
                 "an environment variable name matches [A-Za-z_][A-Za-z0-9_]*");
      }
      if (p.grace_period_s() != 0.0) pc.InRange("grace_period_s", p.grace_period_s(), 0.1, 600.0);
    }
  }
  c.Check(processes > 0, "hosts", "no process", "a launch document starts at least one process");
  if (l.has_discovery_server()) {
    auto dc = c.Child("discovery_server");
    const auto& d = l.discovery_server();
    auto it = by_name.find(d.host());
    if (dc.Check(it != by_name.end(), "host", Quoted(d.host()),
                 "the discovery server runs on a host of this document")) {
      dc.Check(!it->second->address().empty(), "host", Quoted(d.host()),
               "the discovery server's host has an address (every process connects to it)");
    }
    dc.Check(d.port() <= 65535, "port", std::to_string(d.port()), "a UDP port 1..65535 (0 = 11811)");
    dc.Check(d.id() <= 255, "id", std::to_string(d.id()), "a server id 0..255");
    // fast-discovery-server runs without DDS Security: secured clients cannot authenticate it
    // (measured: no process becomes ready, and Fast DDS 2.9 aborts in
    // SecurityManager::encode_rtps_message).
    dc.Check(l.security_dir().empty(), "host", Quoted(d.host()),
             "a discovery server is not combined with security_dir (the shipped "
             "fast-discovery-server is unsecured): use multicast (secure-lan) discovery");
  }
}

}  // namespace hector::config
