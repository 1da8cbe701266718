#pragma once
// What `hector run` and `hector performance` share to run a bundle where missions run
// (architecture §1 "How `hector run` gets services"): the services of --services
// auto|private|existing, the submit → status → results exchange with hector-orchestrator over the
// command topics, and the progress line on stderr.
#include <signal.h>

#include <functional>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "hector/dds/common_flags.hpp"
#include "hector/dds/participant.hpp"
#include "hector/proto/bundle.pb.h"
#include "service_launcher.hpp"

namespace hector::cli {

using ProgressFn = std::function<void(const std::string&)>;

/// The progress line of `tool` ("hector run"): rewritten in place on a terminal; to a file or pipe
/// one line per stage (the text before " segment " or " points "), so logs stay readable.
void ProgressLine(const std::string& tool, bool quiet, const std::string& text);
bool StderrIsTerminal();

/// The CLI's participant in the namespace that has the services, and the private set it
/// started, if any.
struct ServiceSession {
  dds::CommonFlags use;  // the namespace actually used
  std::unique_ptr<ServiceLauncher> launcher;
  std::unique_ptr<dds::Participant> participant;
  /// Deletes the participant and stops a private set; returns how many needed SIGKILL.
  int Close();
};

/// `mode` auto: wait <= 2 s for every role of `roles` ready and compatible in the namespace,
/// else start a complete private set (never a mix); private: always start one, in the fresh
/// namespace "run-<first 8 of run_id>", `replicas` of each service role and one orchestrator;
/// existing: throw naming each role missing.
ServiceSession OpenServices(const std::string& mode, int replicas, const dds::CommonFlags& flags,
                            const std::string& run_id, const std::vector<std::string>& roles,
                            const ProgressFn& progress);

/// Submit + watch + results (issue 15): submits `bundle` as a job (its run id the submission id)
/// to an orchestrator in the participant's namespace, reports its progress from the progress
/// topic through `progress`, and fetches its result (chunks checked by SHA-256): the serialized
/// result. Ctrl-C or SIGTERM cancels the job and throws Interrupted; a job that ends without a
/// result (failed with an error, cancelled) or outlives `timeout_s` throws with its reason.
std::string SubmitAndFetch(dds::Participant& participant, const doc::MissionBundle& bundle,
                           double timeout_s, const ProgressFn& progress);

/// While alive, SIGINT and SIGTERM only count (an async-signal-safe handler); `requested()` says
/// whether one arrived since construction. The previous handlers come back at destruction.
class InterruptWatch {
 public:
  InterruptWatch();
  ~InterruptWatch();
  InterruptWatch(const InterruptWatch&) = delete;
  InterruptWatch& operator=(const InterruptWatch&) = delete;
  bool requested() const;

 private:
  int before_;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace hector::cli
