#include "hector/dds/service_main.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <mutex>
#include <thread>

#include "hector/common/errors.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/logging.hpp"
#include "hector/common/spawn.hpp"
#include "hector/dds/common_flags.hpp"
#include "hector/dds/node_status_publisher.hpp"
#include "hector/dds/shutdown.hpp"

namespace hector::dds {

void AddCommonFlags(CLI::App& app, CommonFlags& flags) {
  app.add_option("--domain-id", flags.domain_id, "DDS domain id (tests use 1..99)")
      ->envname("HECTOR_DOMAIN_ID")
      ->capture_default_str();
  app.add_option("--namespace", flags.namespace_name, "namespace (DDS partition) of this study")
      ->envname("HECTOR_NAMESPACE")
      ->capture_default_str();
  app.add_option("--profile", flags.profile,
                 "Fast DDS XML profile (default: share/hector/profiles/localhost.xml)")
      ->envname("HECTOR_PROFILE");
  app.add_option("--log-level", flags.log_level,
                 "trace|debug|info|warn|error|critical|off (logs go to stderr)")
      ->envname("HECTOR_LOG_LEVEL")
      ->capture_default_str();
  app.add_option("--discovery-server", flags.discovery_server,
                 "[ID@]HOST[:PORT] of a fast-discovery-server (default port 11811, id 0): this "
                 "process becomes its CLIENT (monitors: SUPER_CLIENT) whatever the profile says")
      ->envname("HECTOR_DISCOVERY_SERVER");
  app.add_option("--identity", flags.identity,
                 "DDS Security identity: <dir of hector security init>/<role> (secure profiles only)")
      ->envname("HECTOR_IDENTITY");
}

ParticipantOptions ToParticipantOptions(const CommonFlags& flags, std::string role,
                                        std::string instance_id) {
  ParticipantOptions options;
  options.domain_id = flags.domain_id;
  options.namespace_name = flags.namespace_name;
  options.profile = flags.profile;
  options.discovery_server = flags.discovery_server;
  options.identity = flags.identity;
  options.role = std::move(role);
  options.instance_id = std::move(instance_id);
  return options;
}

int RunService(int argc, char** argv, const ServiceSpec& spec) {
  StopWithParentIfAsked();  // a child of `hector launch` or `hector run --services private`
  ShutdownSignal shutdown;  // first: every later thread inherits the blocked signal mask
  CLI::App app{spec.description, "hector-" + spec.role};
  CommonFlags flags;
  std::string instance_name;
  std::size_t queue_depth = WorkQueue::kDefaultCapacity;
  unsigned threads = ComputePool::HardwareThreads();
  AddCommonFlags(app, flags);
  app.add_option("--threads", threads,
                 "compute threads a request's points are spread over (default: the host's "
                 "hardware concurrency); results are bit-identical whatever the number")
      ->check(CLI::Range(1u, 1024u))
      ->capture_default_str();
  app.add_option("--queue-depth", queue_depth,
                 "requests waiting to be computed beyond which a request is answered kBusy at once "
                 "(the client tries another replica)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}))
      ->capture_default_str();
  app.add_option("--instance-name", instance_name,
                 "instance id (default <role>-<host>-<pid>-<start>)");
  if (spec.add_flags) spec.add_flags(app);
#ifdef HECTOR_TEST_HOOKS
  long long test_crash_after = -1;
  if (app.get_option_no_throw("--test-crash-after") == nullptr) {  // a service may define its own
    app.add_option("--test-crash-after", test_crash_after,
                   "test build only: SIGKILL this process when a request arrives after N points "
                   "served");
  }
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::string instance_id = MakeInstanceId(spec.role, instance_name);
  try {
    SetupLogging(instance_id, flags.log_level);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "hector-%s: %s\n", spec.role.c_str(), e.what());
    return 2;
  }
  if (spec.resolve_instance) {
    try {
      const std::string resolved = spec.resolve_instance(flags, instance_id);
      if (resolved != instance_id) {
        instance_id = resolved;
        SetupLogging(instance_id, flags.log_level);
      }
    } catch (const ConfigError& e) {
      spdlog::error("{}", e.what());
      return 2;
    } catch (const std::exception& e) {
      spdlog::error("start-up failed: {}", e.what());
      return 1;
    }
  }

  try {
    Participant participant(ToParticipantOptions(flags, spec.role, instance_id));
    WorkQueue queue(queue_depth, threads, spec.concurrent_requests ? threads : 1);
    auto servers = spec.make_servers(participant, queue, instance_id);
#ifdef HECTOR_TEST_HOOKS
    for (auto& s : servers) s->SetTestCrashAfter(test_crash_after);
#endif
    // The status thread reads the servers' counters; the shutdown below deletes the servers while
    // it still beats (found by TSan: a heartbeat read a server's vptr during its destructor).
    std::mutex servers_mutex;
    {
      NodeStatusPublisher status(participant, [&] {
        std::lock_guard lock(servers_mutex);
        NodeStatusPublisher::Load load;
        load.load = queue.TakeLoad();
        load.queued_requests = queue.queued();
        load.queue_capacity = queue.capacity();
        std::uint64_t points = 0;
        std::int64_t ns = 0;
        for (const auto& s : servers) {
          load.requests_served += s->counters().answered.load();
          points += s->counters().points.load();
          ns += s->counters().compute_ns.load();
        }
        load.per_point_cost_s = points > 0 ? static_cast<double>(ns) * 1e-9 / static_cast<double>(points) : 0.0;
        return load;
      });
      status.SetState(v1::kNodeReady);
      spdlog::info("ready on domain {} namespace {} ({} request topic(s), {} compute thread(s))",
                   flags.domain_id, flags.namespace_name, servers.size(), threads);
      shutdown.Wait();
      spdlog::info("signal {} received: stopping", shutdown.signal_number());
      status.SetState(v1::kNodeStopping);
      if (spec.before_stop) spec.before_stop();
      queue.Stop();  // answers queued requests, and any arriving from now on, kShuttingDown
      // Grace period: clients see the `stopping` status and stop sending before the readers go,
      // so a request they send is still answered (kShuttingDown) rather than lost.
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      for (const auto& s : servers) {
        const auto& c = s->counters();
        spdlog::info("served: received {} ({} for other replicas, {} filtered), answered {} ({} "
                     "kShuttingDown, {} kBusy), write failures {}",
                     c.received.load(), c.dropped_not_addressed.load(),
                     c.dropped_by_filter.load(), c.answered.load(), c.shutting_down.load(),
                     c.busy.load(), c.write_failures.load());
      }
      std::vector<std::unique_ptr<ServerBase>> closing;
      {
        std::lock_guard lock(servers_mutex);
        closing.swap(servers);  // the heartbeats from now on count no server
      }
      closing.clear();  // readers first, writers after their acknowledgments
    }
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("start-up failed: {}", e.what());
    return 1;
  }
  spdlog::info("stopped");
  return 0;
}

}  // namespace hector::dds
