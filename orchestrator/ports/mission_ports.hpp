#pragma once
// Implementations of the orchestrator core's ports (hector/mission/ports.hpp):
//  - InProcess*Port (here): call a model's batch solver (the same Solve*Batch the service runs) in
//    this process, synchronously; no DDS participant, and no Fast DDS header in what includes this.
//  - Dds*Port (dds_ports.hpp): send the same v1 request through a dds::RequestClient (many
//    requests in flight, spread over every live replica, re-sent on timeout).
// Both build requests and read replies with port_wire, so their answers are bit-identical.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <vector>

#include "emissions_msgs.h"
#include "engine_msgs.h"
#include "hector/common/status.hpp"
#include "hector/mission/mission_result.hpp"
#include "hector/mission/ports.hpp"
#include "orchestrator_msgs.h"
#include "trim_msgs.h"

namespace hector::ports {

using TrimSolver = std::function<Status(const v1::TrimRequest&, v1::TrimReply&)>;
using EngineSolver = std::function<Status(const v1::EngineRequest&, v1::EngineReply&)>;
using RatingSolver = std::function<Status(const v1::EngineRatingRequest&, v1::EngineRatingReply&)>;
using EmissionsSolver = std::function<Status(const v1::EmissionsRequest&, v1::EmissionsReply&)>;

/// Counts requests, points and the largest number in flight at once (thread-safe).
class CounterSet {
 public:
  void Begin(std::size_t points);
  void End();
  /// A reply from `instance` answered a request of `points` points.
  void Served(const std::string& instance, std::size_t points);
  mission::PortCounters Get() const;
  /// Requests and points answered per server instance (provenance).
  std::vector<mission::ServiceRecord> Records(const std::string& service) const;

 private:
  mutable std::mutex mutex_;
  mission::PortCounters counters_;
  std::uint64_t in_flight_ = 0;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> served_;
};

class InProcessTrimPort final : public mission::TrimPort {
 public:
  InProcessTrimPort(TrimSolver solver, v1::ModelRef aircraft, int engine_count);
  std::future<std::vector<mission::TrimAnswer>> Submit(
      std::vector<mission::TrimQuery> queries) override;
  mission::PortCounters counters() const override { return counters_.Get(); }

 private:
  TrimSolver solver_;
  v1::ModelRef aircraft_;
  int engine_count_;
  CounterSet counters_;
};

class InProcessEnginePort final : public mission::EnginePort {
 public:
  /// `rating` may be empty: SubmitRating then throws (the base class's answer).
  InProcessEnginePort(EngineSolver solver, v1::ModelRef engine, RatingSolver rating = {});
  std::future<std::vector<mission::EngineAnswer>> Submit(
      std::vector<mission::EngineQuery> queries) override;
  std::future<std::vector<mission::RatingAnswer>> SubmitRating(
      std::vector<mission::RatingQuery> queries) override;
  mission::PortCounters counters() const override { return counters_.Get(); }

 private:
  EngineSolver solver_;
  RatingSolver rating_;
  v1::ModelRef engine_;
  CounterSet counters_;
};

/// One combustor model (reference + solver) per calibration name.
struct CombustorBinding {
  v1::ModelRef combustor;
  EmissionsSolver solver;  // in-process only
};

class InProcessEmissionsPort final : public mission::EmissionsPort {
 public:
  explicit InProcessEmissionsPort(std::map<std::string, CombustorBinding> calibrations);
  std::future<std::vector<mission::EmissionsAnswer>> Submit(
      std::vector<mission::EmissionsQuery> queries) override;
  mission::PortCounters counters() const override { return counters_.Get(); }

 private:
  std::map<std::string, CombustorBinding> calibrations_;
  CounterSet counters_;
};

}  // namespace hector::ports
