#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

#include "hector/dds/common_flags.hpp"

namespace hector::cli {

/// Exit codes of `hector` (README, "Exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalid = 1;     // a document failed validation / a command failed
inline constexpr int kExitUsage = 2;       // bad flags or configuration
inline constexpr int kExitTimeout = 3;     // nothing answered within --timeout
inline constexpr int kExitCancelled = 4;   // the job ended cancelled (watch, results)
inline constexpr int kExitInterrupted = 130;  // Ctrl-C / SIGTERM (watch detached; run cancelled its job)

/// Ctrl-C / SIGTERM while a command waits on a job (exit code kExitInterrupted).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The check of every number flag: the whole text parses and is finite ("nan", "inf", "",
/// "1e999" and "12abc" are refused, exit 2). Ranges are the request's own rules (the service's
/// validators), applied to the request the flags build.
inline const CLI::Validator& FiniteNumber() {
  static const CLI::Validator validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) {
          return "value \"" + text + "\" violates: a finite number";
        }
        return {};
      },
      "FINITE");
  return validator;
}

/// Each command registers its subcommand and sets `run` when selected.
void AddValidateCommand(CLI::App& app, std::function<int()>& run);
void AddMissionCommand(CLI::App& app, std::function<int()>& run);
void AddEquilibriumCommand(CLI::App& app, const dds::CommonFlags& flags,
                           std::function<int()>& run);
void AddEmissionsCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
void AddFocaCommand(CLI::App& app, std::function<int()>& run);
void AddTrimCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
void AddEngineCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
void AddNodeCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
void AddRunCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
void AddPerformanceCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
void AddPayloadRangeCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
/// `hector sweep FILE`: a sweep study (issue 15 item 1).
void AddSweepCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
void AddTopicCommand(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
/// `hector launch FILE [--check]`: processes of a launch document on their hosts (issue 16).
void AddLaunchCommand(CLI::App& app, std::function<int()>& run);
/// `hector record [info]` and `hector replay` (issue 16 item 5).
void AddRecordCommands(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);
/// `hector security init DIR`: CA, identities, governance, permissions (issue 16 item 4).
void AddSecurityCommand(CLI::App& app, std::function<int()>& run);
/// submit, status (alias jobs), watch, cancel, results (issue 15).
void AddJobCommands(CLI::App& app, const dds::CommonFlags& flags, std::function<int()>& run);

}  // namespace hector::cli
