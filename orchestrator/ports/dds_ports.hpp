#pragma once
// The DDS implementations of the orchestrator core's ports (hector/mission/ports.hpp): the same v1
// requests as the in-process ports (mission_ports.hpp), sent through a dds::RequestClient (many
// requests in flight, spread over every live replica, re-sent on timeout). Only the orchestrator
// service includes this (it pulls in Fast DDS).
#include <chrono>
#include <memory>
#include <string>

#include "emissions_msgsPubSubTypes.h"
#include "engine_msgsPubSubTypes.h"
#include "hector/dds/request_client.hpp"
#include "mission_ports.hpp"
#include "trim_msgsPubSubTypes.h"

namespace hector::ports {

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
