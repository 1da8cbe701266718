#pragma once
// The four hector services spawned for an integration test in a namespace of its own, with the
// `hector` CLI pointed at them (domain from TestDomain(), logs in a temp directory).
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "process.hpp"

namespace hector::test {

inline const std::vector<std::string> kServiceRoles = {"trim", "engine", "emissions",
                                                       "orchestrator"};

struct ServiceFleet {
  std::string ns;
  std::string dir;
  std::map<std::string, ChildProcess> children;
  std::chrono::steady_clock::time_point started;

  explicit ServiceFleet(const std::string& tag) : ns(UniqueNamespace(tag)), dir(MakeTempDir()) {
    started = std::chrono::steady_clock::now();
    for (const auto& r : kServiceRoles) {
      SpawnOptions o;
      o.stderr_path = dir + "/" + r + ".log";
      o.working_dir = dir;
      std::vector<std::string> argv = {BinPath("hector-" + r), "--domain-id", std::to_string(TestDomain()),
                                       "--namespace", ns, "--log-level", "info"};
      // The orchestrator's job store lives in the test's directory, never in the user's.
      if (r == "orchestrator") argv.insert(argv.end(), {"--state-dir", dir + "/orchestrator-state"});
      children.emplace(r, ChildProcess::Spawn(argv, o));
    }
  }

  /// `hector ARGS… --domain-id D --namespace NS`.
  std::vector<std::string> Cli(std::vector<std::string> args) const {
    return HectorCli(ns, std::move(args));
  }

  std::set<long> Pids() const {
    std::set<long> s;
    for (const auto& [r, c] : children) s.insert(c.pid());
    return s;
  }

  /// `hector node list --json`; a parse failure yields a discarded value (checked by callers).
  nlohmann::json NodeList(double timeout_s = 2.0) const {
    auto r = RunCommand(Cli({"node", "list", "--json", "--timeout", std::to_string(timeout_s)}),
                        std::chrono::seconds(20));
    if (r.exit_code != 0) return nlohmann::json(nlohmann::json::value_t::discarded);
    return nlohmann::json::parse(r.out, nullptr, false);
  }

  /// Roles listed ready, compatible and fresh with the pid this fleet spawned.
  std::set<std::string> ReadyRoles(const nlohmann::json& list) const {
    std::set<std::string> ready;
    if (list.is_discarded() || !list.contains("nodes")) return ready;
    for (const auto& n : list["nodes"]) {
      auto it = children.find(n["role"].get<std::string>());
      if (it != children.end() && n["pid"].get<long>() == it->second.pid() &&
          n["state"] == "ready" && n["compatible"] == true && n["stale"] == false) {
        ready.insert(it->first);
      }
    }
    return ready;
  }

  /// Polls node list until every service is ready or the deadline; returns the last list.
  nlohmann::json WaitAllReady(std::chrono::steady_clock::time_point deadline) const {
    nlohmann::json j;
    while (std::chrono::steady_clock::now() < deadline) {
      j = NodeList(1.0);
      if (ReadyRoles(j).size() == kServiceRoles.size()) return j;
    }
    return j;
  }
  /// `limit` is scaled by HECTOR_TEST_TIME_SCALE (process.hpp).
  bool AllReadyWithin(std::chrono::seconds limit) const {
    return ReadyRoles(WaitAllReady(std::chrono::steady_clock::now() + Scaled(limit))).size() ==
           kServiceRoles.size();
  }
};

}  // namespace hector::test
