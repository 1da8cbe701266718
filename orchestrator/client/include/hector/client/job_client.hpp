#pragma once
// The client of hector-orchestrator's job protocol (v2, issue 15), shared by the `hector` verbs
// (submit, status, watch, cancel, results, run, performance, payload-range) and the Python module:
// submit a serialized bundle to a ready orchestrator (a full queue or a stopping one: the next),
// then address every later command to the orchestrator the job id names; watch a job on the
// progress topic (TRANSIENT_LOCAL: a late watcher sees the current state at once; no polling);
// fetch a result, a sweep point's result or the bundle in chunks checked by SHA-256.
//
// No protobuf here (bundles and results are bytes); DDS through the participant the caller owns.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hector/common/clock.hpp"
#include "hector/dds/participant.hpp"

namespace hector::client {

/// One job as an orchestrator reports it (hector status --json keys).
struct JobStatus {
  std::string job;           // "<orchestrator instance>/<n>"
  std::string orchestrator;
  std::string submission_id;
  std::string kind;          // mission | performance | payload_range | sweep
  std::string name;
  int priority = 0;
  std::string state;         // queued | running | succeeded | failed | cancelled
  std::string failure;       // failed: infeasible | not_converged | ... | error
  bool has_result = false;
  std::uint64_t points_done = 0;
  std::uint64_t points_total = 0;
  std::int64_t submitted_at_ms = 0;
  std::optional<std::int64_t> started_at_ms, finished_at_ms;
  std::string message;
  bool terminal() const { return state == "succeeded" || state == "failed" || state == "cancelled"; }
};

/// A progress event of `Watch`: a state change or progress (point == false), or a completed study
/// point (point == true).
struct JobEvent {
  JobStatus status;           // the job's state as of this event
  std::string stage;          // mission: flight | emissions | mean | done; study: its kind
  std::uint32_t iteration = 0;
  bool point = false;
  std::uint64_t point_index = 0;
  std::string point_label;    // sweep: "payload_kg=300 isa_dev_K=10"
  std::string point_status;   // converged, not_converged, ...
  double point_fuel_burn_kg = 0.0;
};

/// A command refused or failed: `code` is the v1 status code name (kBadRequest, kUnavailable,
/// kTimeout…), kBusy when every orchestrator refused a submit (full or stopping), or kDenied when
/// DDS Security refused this participant the command writer (read-only client).
class JobError : public std::runtime_error {
 public:
  JobError(std::string code, const std::string& message)
      : std::runtime_error(message), code_(std::move(code)) {}
  const std::string& code() const { return code_; }

 private:
  std::string code_;
};

struct JobClientOptions {
  std::chrono::milliseconds command_timeout{20000};  // per command, all attempts
  std::chrono::milliseconds orchestrator_wait{10000};  // for the first ready orchestrator
};

/// The orchestrator a job id names (the part before its last '/').
std::string OrchestratorOf(const std::string& job);
/// ISO 8601 UTC with milliseconds of a Unix epoch time in ms (the store's format).
using hector::IsoUtc;

class JobClient {
 public:
  /// Creates the command client and the progress and point readers on `participant`. With DDS
  /// Security permissions that refuse the command writer (--identity of the observer role) the
  /// client is read-only: Orchestrators, Status, List and Watch work from the node status and
  /// progress topics, every other verb throws JobError kDenied saying why.
  explicit JobClient(dds::Participant& participant, JobClientOptions options = {});
  ~JobClient();
  JobClient(const JobClient&) = delete;
  JobClient& operator=(const JobClient&) = delete;

  /// Ready orchestrators (their instance ids), waiting up to `wait` for at least one, then until
  /// every live one answered and `settle` has passed since this client started (discovery of the
  /// others takes time), at most `settle` more.
  std::vector<std::string> Orchestrators(std::chrono::milliseconds wait,
                                         std::chrono::milliseconds settle = std::chrono::milliseconds(0));
  /// Orchestrators() with the options' orchestrator wait (it returns at the first answer, so a
  /// loaded or secure bus, whose handshakes take seconds, gets the same wait as a submit); throws
  /// JobError kUnavailable naming the namespace and the wait when none answered.
  std::vector<std::string> RequireOrchestrators();

  /// Submits a serialized hector.doc.MissionBundle with a fresh submission id (or the given one):
  /// to each ready orchestrator in turn, `prefer` first when given and ready, until one accepts (a
  /// full queue or a stopping orchestrator: the next). Throws JobError naming every refusal;
  /// `refusals()` lists those of the last submit that succeeded elsewhere.
  JobStatus Submit(const std::string& bundle, int priority = 0, std::string submission_id = "",
                   const std::string& prefer = "");
  const std::vector<std::string>& refusals() const;

  JobStatus Status(const std::string& job);
  /// Every job of every ready orchestrator in the namespace (newest first per orchestrator).
  std::vector<JobStatus> List();
  JobStatus Cancel(const std::string& job);

  /// The job's serialized result (a hector.doc.MissionResultMsg or StudyResultMsg); throws JobError
  /// when it has none (running, cancelled, failed without a result).
  std::string Result(const std::string& job);
  /// The full mission result of sweep point `index`.
  std::string PointResult(const std::string& job, std::uint64_t index);
  /// The submitted bundle.
  std::string Bundle(const std::string& job);

  /// Calls `on_event` with the job's current state, then with every change and study point, until
  /// the job is terminal (returns its final status), `stop()` returns true (returns the last
  /// status: a detach), or `timeout` passes with no terminal state (throws JobError kTimeout).
  /// Event-driven: the readers' listeners wake it; `stop` is checked at least every 100 ms.
  JobStatus Watch(const std::string& job, const std::function<void(const JobEvent&)>& on_event,
                  const std::function<bool()>& stop, std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hector::client
