// hector: validate documents, inspect the bus, and (with later issues) run missions.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "hector/common/errors.hpp"
#include "hector/common/logging.hpp"

namespace hector {
namespace {
int Main(int argc, char** argv) {
  CLI::App app{"hector — mission-level rotorcraft, engine and emissions assessment", "hector"};
  app.require_subcommand(1);
  app.fallthrough();  // global flags are accepted after the subcommand too
  dds::CommonFlags flags;
  dds::AddCommonFlags(app, flags);
  std::function<int()> run;
  cli::AddValidateCommand(app, run);
  cli::AddMissionCommand(app, run);
  cli::AddEquilibriumCommand(app, flags, run);
  cli::AddEmissionsCommand(app, flags, run);
  cli::AddTrimCommand(app, flags, run);
  cli::AddEngineCommand(app, flags, run);
  cli::AddFocaCommand(app, run);
  cli::AddNodeCommand(app, flags, run);
  cli::AddTopicCommand(app, flags, run);
  cli::AddRecordCommands(app, flags, run);
  cli::AddRunCommand(app, flags, run);
  cli::AddPerformanceCommand(app, flags, run);
  cli::AddPayloadRangeCommand(app, flags, run);
  cli::AddJobCommands(app, flags, run);
  cli::AddSweepCommand(app, flags, run);
  cli::AddLaunchCommand(app, run);
  cli::AddSecurityCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : cli::kExitUsage;
  }
  try {
    SetupLogging("hector-cli", flags.log_level);
    return run ? run() : cli::kExitUsage;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "hector: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const cli::Interrupted& e) {
    std::fprintf(stderr, "\nhector: %s\n", e.what());
    return cli::kExitInterrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector: %s\n", e.what());
    return cli::kExitInvalid;
  }
}
}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
