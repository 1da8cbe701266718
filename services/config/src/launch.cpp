#include "hector/config/launch.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace hector::config {

bool IsLaunchRole(const std::string& role) {
  return role == "trim" || role == "engine" || role == "emissions" || role == "orchestrator";
}

std::string LaunchInstanceName(const doc::LaunchProcess& process, const std::string& host,
                               int index) {
  if (index < process.instance_names_size()) return process.instance_names(index);
  const std::string base = process.role() + "-" + host;
  return process.replicas() <= 1 ? base : base + "-" + std::to_string(index + 1);
}

std::string ShellQuote(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789@%+=:,./_-") == std::string::npos;
  if (plain) return word;
  std::string out = "'";
  for (char ch : word) {
    if (ch == '\'') {
      out += "'\\''";
    } else {
      out += ch;
    }
  }
  return out + "'";
}

std::vector<std::string> LaunchHostPlan::Wrap(
    const std::vector<std::string>& command,
    const std::vector<std::pair<std::string, std::string>>& env) const {
  std::vector<std::string> argv = prefix;
  if (ssh.empty()) {
    argv.insert(argv.end(), command.begin(), command.end());
    return argv;
  }
  // ssh joins its arguments into one remote shell command: quote every word; `exec` keeps the
  // remote pid the command's own.
  std::string remote = "exec";
  if (!env.empty()) {
    remote += " env";
    for (const auto& [k, v] : env) remote += " " + ShellQuote(k + "=" + v);
  }
  for (const auto& w : command) remote += " " + ShellQuote(w);
  argv.push_back(remote);
  return argv;
}

const LaunchHostPlan& LaunchPlan::host(const std::string& name) const {
  for (const auto& h : hosts) {
    if (h.name == name) return h;
  }
  throw std::out_of_range("no host " + name + " in the launch plan");
}

namespace {

std::string Expand(std::string word, const doc::LaunchHost& h) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{host}", h.name()},
                                   {"{address}", h.address()}}) {
    for (auto pos = word.find(key); pos != std::string::npos; pos = word.find(key, pos)) {
      word.replace(pos, key.size(), value);
      pos += value.size();
    }
  }
  return word;
}

std::string Resolve(const std::string& path, const std::string& document_dir) {
  if (path.empty()) return path;
  std::filesystem::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return std::filesystem::absolute(std::filesystem::path(document_dir) / p).lexically_normal().string();
}

}  // namespace

LaunchPlan PlanLaunch(const doc::Launch& launch, const std::string& document_dir,
                      const std::string& local_bin_dir) {
  LaunchPlan plan;
  plan.name = launch.header().name();
  plan.domain_id = launch.domain_id();
  if (!launch.namespace_().empty()) plan.namespace_name = launch.namespace_();
  // A shipped profile name (no slash) passes as is: each host resolves it in its own share dir.
  plan.profile = launch.profile().find('/') == std::string::npos
                     ? launch.profile()
                     : Resolve(launch.profile(), document_dir);
  if (!launch.log_level().empty()) plan.log_level = launch.log_level();
  plan.security_dir = Resolve(launch.security_dir(), document_dir);
  if (launch.ready_timeout_s() > 0.0) plan.ready_timeout_s = launch.ready_timeout_s();
  const auto& r = launch.restart();
  if (!r.mode().empty()) plan.restart_mode = r.mode();
  if (r.max_restarts() > 0) plan.max_restarts = static_cast<int>(r.max_restarts());
  if (r.backoff_initial_s() > 0.0) plan.backoff_initial_s = r.backoff_initial_s();
  if (r.backoff_max_s() > 0.0) plan.backoff_max_s = r.backoff_max_s();

  for (const auto& h : launch.hosts()) {
    LaunchHostPlan hp;
    hp.name = h.name();
    hp.address = h.address();
    hp.ssh = h.ssh();
    if (!h.ssh().empty()) {
      hp.prefix = {"ssh", "-o", "BatchMode=yes", h.ssh(), "--"};
    } else {
      for (const auto& w : h.command_prefix()) hp.prefix.push_back(Expand(w, h));
    }
    hp.bin_dir = !h.bin_dir().empty() ? h.bin_dir() : (h.ssh().empty() ? local_bin_dir : "/usr/bin");
    plan.hosts.push_back(std::move(hp));
  }

  if (launch.has_discovery_server()) {
    const auto& d = launch.discovery_server();
    const int port = d.port() == 0 ? 11811 : static_cast<int>(d.port());
    const auto& host = plan.host(d.host());
    plan.discovery_server =
        std::to_string(d.id()) + "@" + host.address + ":" + std::to_string(port);
    LaunchPlanProcess p;
    p.stage = LaunchPlanProcess::Stage::kDiscoveryServer;
    p.host = host.name;
    p.role = "discovery-server";
    p.instance = "discovery-server";
    p.grace_period_s = 5.0;
    p.stop_signal = 2;  // SIGINT
    p.argv = host.Wrap({"fast-discovery-server", "-i", std::to_string(d.id()), "-l", host.address,
                        "-p", std::to_string(port)});
    plan.processes.push_back(std::move(p));
  }

  for (const auto& h : launch.hosts()) {
    const auto& host = plan.host(h.name());
    for (const auto& proc : h.processes()) {
      const int replicas = proc.replicas() == 0 ? 1 : static_cast<int>(proc.replicas());
      for (int i = 0; i < replicas; ++i) {
        LaunchPlanProcess p;
        p.stage = proc.role() == "orchestrator" ? LaunchPlanProcess::Stage::kOrchestrator
                                                : LaunchPlanProcess::Stage::kService;
        p.host = h.name();
        p.role = proc.role();
        p.instance = LaunchInstanceName(proc, h.name(), i);
        p.grace_period_s = proc.grace_period_s() > 0.0 ? proc.grace_period_s()
                           : proc.role() == "orchestrator" ? 30.0
                                                           : 10.0;
        for (const auto& [k, v] : proc.environment()) p.environment.emplace_back(k, v);
        std::sort(p.environment.begin(), p.environment.end());
        std::vector<std::string> cmd = {host.bin_dir + "/hector-" + proc.role(),
                                        "--domain-id", std::to_string(plan.domain_id),
                                        "--namespace", plan.namespace_name,
                                        "--log-level", plan.log_level,
                                        "--instance-name", p.instance};
        if (!plan.profile.empty()) cmd.insert(cmd.end(), {"--profile", plan.profile});
        if (!plan.discovery_server.empty()) {
          cmd.insert(cmd.end(), {"--discovery-server", plan.discovery_server});
        }
        if (!plan.security_dir.empty()) {
          p.identity_dir = plan.security_dir + "/" + proc.role();
          cmd.insert(cmd.end(), {"--identity", p.identity_dir});
        }
        cmd.insert(cmd.end(), proc.args().begin(), proc.args().end());
        p.argv = host.Wrap(cmd, host.ssh.empty() ? std::vector<std::pair<std::string, std::string>>{}
                                                 : p.environment);
        plan.processes.push_back(std::move(p));
      }
    }
  }
  std::stable_sort(plan.processes.begin(), plan.processes.end(),
                   [](const auto& a, const auto& b) { return a.stage < b.stage; });
  return plan;
}

}  // namespace hector::config
