#pragma once
// Implementations of the orchestrator core's ports (hector/mission/ports.hpp):
//  - InProcess*Port: call a model's batch solver (the same Solve*Batch the service runs) in this
//    process, synchronously; no DDS participant.
//  - Dds*Port: send the same v1 request through a dds::RequestClient (many requests in flight,
//    spread over every live replica, re-sent on timeout).
// Both build requests and read replies with port_wire, so their answers are bit-identical.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "emissions_msgsPubSubTypes.h"
#include "engine_msgsPubSubTypes.h"
#include "hector/common/status.hpp"
#include "hector/dds/request_client.hpp"
#include "hector/mission/mission_result.hpp"
#include "hector/mission/ports.hpp"
#include "trim_msgsPubSubTypes.h"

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

/// Client settings shared by the DDS ports.
struct DdsPortOptions {
  std::string run_id;
  std::chrono::milliseconds timeout{30000};   // per request, all attempts
  std::uint32_t max_attempts = 3;
  std::size_t window = 64;
};

using TrimClient = dds::RequestClient<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                                      v1::TrimReplyPubSubType>;
using EngineClient = dds::RequestClient<v1::EngineRequest, v1::EngineRequestPubSubType,
                                        v1::EngineReply, v1::EngineReplyPubSubType>;
using RatingClient =
    dds::RequestClient<v1::EngineRatingRequest, v1::EngineRatingRequestPubSubType,
                       v1::EngineRatingReply, v1::EngineRatingReplyPubSubType>;
using EmissionsClient = dds::RequestClient<v1::EmissionsRequest, v1::EmissionsRequestPubSubType,
                                           v1::EmissionsReply, v1::EmissionsReplyPubSubType>;

class DdsTrimPort final : public mission::TrimPort {
 public:
  DdsTrimPort(dds::Participant& participant, v1::ModelRef aircraft, int engine_count,
              const DdsPortOptions& options);
  std::future<std::vector<mission::TrimAnswer>> Submit(
      std::vector<mission::TrimQuery> queries) override;
  mission::PortCounters counters() const override { return counters_.Get(); }
  TrimClient& client() { return client_; }
  std::vector<mission::ServiceRecord> records() const { return counters_.Records("trim"); }

 private:
  TrimClient client_;
  v1::ModelRef aircraft_;
  int engine_count_;
  std::shared_ptr<CounterSet> counters_ptr_ = std::make_shared<CounterSet>();
  CounterSet& counters_ = *counters_ptr_;
};

class DdsEnginePort final : public mission::EnginePort {
 public:
  DdsEnginePort(dds::Participant& participant, v1::ModelRef engine, const DdsPortOptions& options);
  std::future<std::vector<mission::EngineAnswer>> Submit(
      std::vector<mission::EngineQuery> queries) override;
  /// Through hector/v1/engine/rating/* (its own client: wait for its replicas too).
  std::future<std::vector<mission::RatingAnswer>> SubmitRating(
      std::vector<mission::RatingQuery> queries) override;
  mission::PortCounters counters() const override { return counters_.Get(); }
  EngineClient& client() { return client_; }
  RatingClient& rating_client() { return rating_client_; }
  std::vector<mission::ServiceRecord> records() const { return counters_.Records("engine"); }

 private:
  EngineClient client_;
  RatingClient rating_client_;
  v1::ModelRef engine_;
  std::shared_ptr<CounterSet> counters_ptr_ = std::make_shared<CounterSet>();
  CounterSet& counters_ = *counters_ptr_;
};

class DdsEmissionsPort final : public mission::EmissionsPort {
 public:
  DdsEmissionsPort(dds::Participant& participant, std::map<std::string, v1::ModelRef> combustors,
                   const DdsPortOptions& options);
  std::future<std::vector<mission::EmissionsAnswer>> Submit(
      std::vector<mission::EmissionsQuery> queries) override;
  mission::PortCounters counters() const override { return counters_.Get(); }
  EmissionsClient& client() { return client_; }
  std::vector<mission::ServiceRecord> records() const { return counters_.Records("emissions"); }

 private:
  EmissionsClient client_;
  std::map<std::string, v1::ModelRef> combustors_;
  std::shared_ptr<CounterSet> counters_ptr_ = std::make_shared<CounterSet>();
  CounterSet& counters_ = *counters_ptr_;
};

}  // namespace hector::ports
