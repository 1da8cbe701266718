#pragma once
#include <csignal>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hector/common/errors.hpp"
#include "hector/common/status.hpp"
#include "hector/dds/convert.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/security.hpp"
#include "hector/dds/target_filter.hpp"
#include "hector/dds/work_queue.hpp"
#include "hector/dds/type_support.hpp"

namespace hector::dds {

namespace detail {
/// Time the current request spent on one-off work that is not the model's (fetching and parsing a
/// model document on a cache miss): RequestServer leaves it out of `compute_ns`, so the per-point
/// cost a replica publishes — by which clients weigh replicas — is not inflated for good by its
/// first request (a replica that looks slower is chosen less and would never dilute it).
inline thread_local std::int64_t t_not_compute_ns = 0;
}  // namespace detail

/// Called by a handler's helper (ParsedModelCache) on the request's thread.
inline void NoteNotComputeTime(std::chrono::nanoseconds spent) {
  detail::t_not_compute_ns += spent.count();
}

/// Counters of one request server.
struct ServerCounters {
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> dropped_not_addressed{0};
  std::atomic<std::uint64_t> dropped_by_filter{0};
  std::atomic<std::uint64_t> answered{0};
  std::atomic<std::uint64_t> shutting_down{0};   // of `answered`, answered kShuttingDown
  std::atomic<std::uint64_t> busy{0};            // of `answered`, answered kBusy (queue full)
  std::atomic<std::uint64_t> points{0};
  std::atomic<std::uint64_t> write_failures{0};
  std::atomic<std::int64_t> compute_ns{0};
};

class ServerBase {
 public:
  virtual ~ServerBase() = default;
  virtual const ServerCounters& counters() const = 0;
#ifdef HECTOR_TEST_HOOKS
  /// Test builds only (`--test-crash-after N`, HECTOR_TEST_HOOKS): SIGKILL the process when a
  /// request with points arrives after N points were served, to test failover. Negative = off.
  void SetTestCrashAfter(long long points) { test_crash_after_points_ = points; }

 protected:
  long long test_crash_after_points_ = -1;
#endif
};

/// Serves one request/reply topic pair: takes requests addressed to this instance (or to anyone),
/// runs the handler on the process's WorkQueue, writes the reply with the request's header and a
/// status. An exception from the handler becomes a kFailed reply, never a crash; a request whose
/// relative timeout has passed before it is computed is answered kTimeout; a request drained at
/// shutdown is answered kShuttingDown; a request arriving while the bounded WorkQueue is full is
/// answered kBusy at once, from the listener thread, without being computed (readiness pings are
/// never refused).
template <class Request, class RequestPubSub, class Reply, class ReplyPubSub>
class RequestServer final : public ServerBase {
 public:
  /// Fills `reply` (points, per-point status) and returns the reply status.
  using Handler = std::function<Status(const Request&, Reply&)>;

  RequestServer(Participant& participant, WorkQueue& queue, const std::string& request_topic,
                const std::string& reply_topic, std::string instance, Handler handler)
      : participant_(participant),
        queue_(queue),
        instance_(std::move(instance)),
        handler_(std::move(handler)),
        listener_(this) {
    namespace fdds = eprosima::fastdds::dds;
    auto* req_topic =
        participant_.GetTopic(request_topic, MakeTypeSupport<RequestPubSub>());
    auto* rep_topic = participant_.GetTopic(reply_topic, MakeTypeSupport<ReplyPubSub>());
    writer_ = participant_.publisher()->create_datawriter_with_profile(rep_topic, kRpcWriterProfile);
    if (writer_ == nullptr) {
      throw ConfigError({reply_topic}, "datawriter", kRpcWriterProfile,
                        MustBeCreatedRule(participant_.options(), true));
    }
    // Only requests addressed to this instance (or to anyone) reach the reader: target_filter.hpp.
    // Not on a secure bus: there a filtered reader of the trim service missed the orchestrator's
    // readiness pings for 10 s in 2 of 4 runs of SecureBus.Roles… (2026-12-22; the payload the
    // filter sees may be the protected one). There IsAddressedTo alone drops the others' requests.
    fdds::TopicDescription* source = req_topic;
    if (participant_.options().identity.empty()) {
      const std::vector<std::string> params{instance_};
      filtered_ = participant_.get()->create_contentfilteredtopic(
          request_topic + "/to/" + instance_, req_topic, "target_instance", params,
          kTargetFilterClass);
      if (filtered_ == nullptr) {
        throw ConfigError({request_topic}, "content filtered topic", instance_,
                          "Fast DDS must create the target-instance filter");
      }
      source = filtered_;
    }
    reader_ = participant_.subscriber()->create_datareader_with_profile(
        source, kRpcReaderProfile, &listener_, fdds::StatusMask::data_available());
    if (reader_ == nullptr) {
      throw ConfigError({request_topic}, "datareader", kRpcReaderProfile,
                        MustBeCreatedRule(participant_.options(), false));
    }
  }

  ~RequestServer() override {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
    if (filtered_ != nullptr) participant_.get()->delete_contentfilteredtopic(filtered_);
    writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500000000));
    participant_.publisher()->delete_datawriter(writer_);
  }

  const ServerCounters& counters() const override { return counters_; }

  /// Optional intake filter, run on the listener thread before a request is queued: a request it
  /// rejects is neither computed nor answered (counted `dropped_by_filter`). Set before traffic.
  void SetIntakeFilter(std::function<bool(const Request&)> accept) { accept_ = std::move(accept); }

 private:
  class Listener final : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(RequestServer* server) : server_(server) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      server_->TakeAll(reader);
    }

   private:
    RequestServer* server_;
  };

  void TakeAll(eprosima::fastdds::dds::DataReader* reader) {
    for (;;) {
      auto request = std::make_shared<Request>();
      eprosima::fastdds::dds::SampleInfo info;
      if (reader->take_next_sample(request.get(), &info) != ReturnCode_t::RETCODE_OK) return;
      if (!info.valid_data) continue;
      ++counters_.received;
      if (!IsAddressedTo(FromWire(request->header()), instance_)) {
        ++counters_.dropped_not_addressed;
        continue;
      }
      if (accept_ && !accept_(*request)) {
        ++counters_.dropped_by_filter;
        continue;
      }
      auto received_at = std::chrono::steady_clock::now();
      auto job = [this, request, received_at](bool shutting_down) {
        Serve(*request, received_at, shutting_down);
      };
      if (IsPing(*request)) {
        queue_.Push(std::move(job));
      } else if (!queue_.TryPush(std::move(job))) {
        AnswerBusy(*request);
      }
    }
  }

  static bool IsPing(const Request& request) {
    if constexpr (requires { request.points(); }) {
      return request.points().empty();
    } else {
      return false;
    }
  }

  void AnswerBusy(const Request& request) {
    Reply reply;
    reply.header(ToWire(ReplyHeader{FromWire(request.header()), instance_}));
    reply.status(ToWire(Status{StatusCode::kBusy, "work queue of " + instance_ + " is full (" +
                                                      std::to_string(queue_.capacity()) +
                                                      " requests waiting)"}));
    if (!writer_->write(&reply)) {
      ++counters_.write_failures;
      return;
    }
    ++counters_.answered;
    ++counters_.busy;
  }

  void Serve(const Request& request, std::chrono::steady_clock::time_point received_at,
             bool shutting_down) {
#ifdef HECTOR_TEST_HOOKS
    if constexpr (requires { request.points(); }) {
      if (test_crash_after_points_ >= 0 && !request.points().empty() &&
          static_cast<long long>(counters_.points.load()) >= test_crash_after_points_) {
        spdlog::warn("--test-crash-after {}: killing this process", test_crash_after_points_);
        raise(SIGKILL);
      }
    }
#endif
    Reply reply;
    reply.header(ToWire(ReplyHeader{FromWire(request.header()), instance_}));
    Status status;
    auto timeout = std::chrono::milliseconds(request.header().timeout_ms());
    if (shutting_down) {
      status = {StatusCode::kShuttingDown, instance_ + " is shutting down"};
    } else if (timeout.count() > 0 && std::chrono::steady_clock::now() - received_at > timeout) {
      status = {StatusCode::kTimeout, "request expired in the queue of " + instance_};
    } else {
      auto t0 = std::chrono::steady_clock::now();
      detail::t_not_compute_ns = 0;
      try {
        status = handler_(request, reply);
      } catch (const std::exception& e) {
        status = {StatusCode::kFailed, std::string("server error: ") + e.what()};
      } catch (...) {
        status = {StatusCode::kFailed, "server error: unknown exception"};
      }
      counters_.compute_ns += std::max<std::int64_t>(
          0, std::chrono::duration_cast<std::chrono::nanoseconds>(
                 std::chrono::steady_clock::now() - t0)
                     .count() -
                 detail::t_not_compute_ns);
      if constexpr (requires { request.points(); }) {
        counters_.points += request.points().size();
      } else {
        counters_.points += 1;
      }
    }
    reply.status(ToWire(status));
    if (!writer_->write(&reply)) {
      ++counters_.write_failures;
      spdlog::error("reply write failed for request {} of client {}",
                    request.header().request_id(), request.header().client_id());
      return;
    }
    ++counters_.answered;
    if (status.code == StatusCode::kShuttingDown) ++counters_.shutting_down;
  }

  Participant& participant_;
  WorkQueue& queue_;
  std::string instance_;
  Handler handler_;
  std::function<bool(const Request&)> accept_;
  Listener listener_;
  ServerCounters counters_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

/// Handler of a service whose physics has not landed: an empty batch is a readiness ping (kOk);
/// any point is answered kUnavailable "model not implemented", per point and per reply.
template <class Request, class Reply>
std::function<Status(const Request&, Reply&)> MakeNotImplementedHandler(std::string what) {
  return [what = std::move(what)](const Request& request, Reply& reply) -> Status {
    if (request.points().empty()) return {StatusCode::kOk, "ready"};
    Status unavailable{StatusCode::kUnavailable, what + " model not implemented"};
    reply.points().resize(request.points().size());
    for (auto& p : reply.points()) p.status(ToWire(unavailable));
    return unavailable;
  };
}

}  // namespace hector::dds
