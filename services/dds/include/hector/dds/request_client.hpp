#pragma once
// The client end of hector's addressed request/reply (architecture §1), typed: a thin shell over
// RequestClientCore (request_client_core.hpp, compiled once), which holds the protocol — many
// requests in flight over every live replica of a role, correlation by header, readiness pings,
// bounded retries on other replicas, adaptive attempt timeouts, kBusy replicas skipped, replicas
// weighted by their published load, counters. This header adds the request and reply types and
// the DDS channel only.
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hector/dds/convert.hpp"
#include "hector/dds/request_client_core.hpp"
#include "hector/dds/rpc_channel.hpp"

namespace hector::dds {

template <class Reply>
struct CallResult {
  std::uint64_t request_id = 0;
  Status status;                     // the reply's status, or kTimeout / kFailed / kUnavailable / kBusy
  std::optional<Reply> reply;
  std::string server_instance;       // who answered ("" when nobody did)
  std::uint32_t attempts = 0;
};

template <class Request, class RequestPubSub, class Reply, class ReplyPubSub>
class RequestClient {
 public:
  using Result = CallResult<Reply>;

  RequestClient(Participant& participant, ClientOptions options)
      : core_(participant, std::move(options)),
        channel_(participant, core_.options().request_topic, core_.options().reply_topic,
                 [this](Reply&& r) { OnReply(std::move(r)); }) {
    core_.Start([this](const RequestHeader& header) {
      Request ping;  // no points: a readiness ping
      ping.header(ToWire(header));
      return channel_.Write(ping);
    });
  }

  /// Every request still pending completes kFailed "client stopped", exactly once, before the
  /// channel goes (a reply arriving meanwhile finds nothing pending).
  ~RequestClient() { core_.Stop(); }

  RequestClient(const RequestClient&) = delete;
  RequestClient& operator=(const RequestClient&) = delete;

  /// Queues one request (its header is filled here) and returns its result-to-be. A non-empty
  /// `target` pins it to that replica (every attempt goes there; it waits for that replica to be
  /// ready, up to the timeout): commands about state one replica holds, e.g. a job.
  std::future<Result> Submit(Request request, std::string target = {}) {
    auto slot = std::make_shared<Slot>(channel_, std::move(request));
    auto f = slot->promise.get_future();
    core_.Submit(std::move(slot), std::move(target));
    return f;
  }

  /// Submits every request (at most `window` in flight) and waits for all; results in order.
  std::vector<Result> Call(std::vector<Request> requests) {
    std::vector<std::future<Result>> futures;
    futures.reserve(requests.size());
    for (auto& r : requests) futures.push_back(Submit(std::move(r)));
    std::vector<Result> out;
    out.reserve(futures.size());
    for (auto& f : futures) out.push_back(f.get());
    return out;
  }

  /// Blocks until at least `n` replicas answered their readiness ping, or the timeout.
  bool WaitForReplicas(std::size_t n, std::chrono::milliseconds timeout) {
    return core_.WaitForReplicas(n, timeout);
  }
  /// Why no replica may be ready yet, for an error message: the live set and its readiness, the
  /// pings sent, and how many request readers and reply writers the channel has matched.
  std::string ReadinessReport() const {
    return core_.ReadinessReport() + "; request writer matched " + std::to_string(channel_.MatchedServers()) +
           " reader(s), reply reader matched " + std::to_string(channel_.MatchedReplyWriters()) + " writer(s)";
  }
  /// Replicas in the live set (ready or still being pinged).
  std::size_t LiveReplicaCount() const { return core_.LiveReplicaCount(); }
  std::vector<std::string> ReadyReplicas() const { return core_.ReadyReplicas(); }
  ClientCounters counters() const { return core_.counters(); }
  const std::string& client_id() const { return core_.client_id(); }
  const ClientOptions& options() const { return core_.options(); }
  /// The first time each replica was seen to leave the live set (steady clock).
  std::map<std::string, std::chrono::steady_clock::time_point> departures() const {
    return core_.departures();
  }
  /// The smoothed round trip measured so far (ms; 0 before the first reply) and the attempt
  /// timeout a first attempt would get now.
  double smoothed_round_trip_ms() const { return core_.smoothed_round_trip_ms(); }
  std::chrono::milliseconds current_attempt_timeout() const {
    return core_.current_attempt_timeout();
  }

 private:
  using Channel = RpcChannel<Request, RequestPubSub, Reply, ReplyPubSub>;

  /// One request and its promise. Write() copies the request with the attempt's header.
  struct Slot final : RequestSlot {
    Slot(Channel& c, Request r) : channel(c), request(std::move(r)) {}
    bool Write(const RequestHeader& header) override {
      Request r = request;
      r.header(ToWire(header));
      return channel.Write(r);
    }
    void Complete(Completion done, void* reply) override {
      Result r;
      r.request_id = done.request_id;
      r.status = std::move(done.status);
      if (reply != nullptr) r.reply = std::move(*static_cast<Reply*>(reply));
      r.server_instance = std::move(done.server_instance);
      r.attempts = done.attempts;
      promise.set_value(std::move(r));
    }
    Channel& channel;
    const Request request;
    std::promise<Result> promise;
  };

  void OnReply(Reply&& reply) {
    if (reply.header().request().client_id() != core_.client_id()) return;  // another client's
    core_.OnReply(FromWire(reply.header()), FromWire(reply.status()), &reply);
  }

  RequestClientCore core_;
  Channel channel_;
};

}  // namespace hector::dds
