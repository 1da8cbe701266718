// `hector node list [--json] [--timeout S] [--all-namespaces]`: hector processes from discovery.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "hector/common/identity.hpp"
#include "hector/dds/node_lister.hpp"
#include "hector/dds/participant.hpp"

namespace hector::cli {

void AddNodeCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run) {
  struct Args {
    bool json = false;
    double timeout_s = 2.0;
    bool all_namespaces = false;
  };
  auto args = std::make_shared<Args>();
  auto* node = app.add_subcommand("node", "hector processes on the bus");
  node->require_subcommand(1);
  auto* list = node->add_subcommand("list", "list hector processes (instance, role, host, pid, "
                                            "state, interface hash); marks incompatible and stale");
  list->add_flag("--json", args->json, "JSON on stdout");
  list->add_option("--timeout", args->timeout_s, "longest discovery wait, seconds")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  list->add_flag("--all-namespaces", args->all_namespaces, "every namespace of the domain");
  list->callback([&run, &flags, args] {
    run = [&flags, args] {
      auto options = dds::ToParticipantOptions(flags, "cli", MakeInstanceId("cli", ""));
      options.monitor = true;  // SUPER_CLIENT behind a discovery server
      dds::Participant participant(options);
      dds::NodeListOptions lo;
      lo.timeout = std::chrono::milliseconds(static_cast<long>(args->timeout_s * 1000.0));
      lo.all_namespaces = args->all_namespaces;
      auto nodes = dds::ListNodes(participant, lo);
      if (args->json) {
        nlohmann::json out = {{"domain_id", flags.domain_id},
                              {"namespace", flags.namespace_name},
                              {"nodes", nlohmann::json::array()}};
        for (const auto& n : nodes) out["nodes"].push_back(dds::ToJson(n));
        std::cout << out.dump(2) << std::endl;
      } else {
        std::printf("%-40s %-13s %-16s %8s %-9s %-12s %s\n", "INSTANCE", "ROLE", "HOST", "PID",
                    "STATE", "INTERFACE", "NOTE");
        for (const auto& n : nodes) {
          std::string note;
          if (!n.compatible) note += "incompatible ";
          if (n.stale) note += "stale";
          std::printf("%-40s %-13s %-16s %8ld %-9s %-12s %s\n", n.instance_id.c_str(),
                      n.role.c_str(), n.host.c_str(), n.pid, n.state.c_str(),
                      n.interface_hash.substr(0, 12).c_str(), note.c_str());
        }
        if (nodes.empty()) {
          std::fprintf(stderr, "no hector process in namespace '%s' on domain %d\n",
                       flags.namespace_name.c_str(), flags.domain_id);
        }
      }
      return kExitOk;
    };
  });
}

}  // namespace hector::cli
