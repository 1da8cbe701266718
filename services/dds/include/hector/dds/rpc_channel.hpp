#pragma once
#include <spdlog/spdlog.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <string>

#include "hector/common/errors.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/target_filter.hpp"
#include "hector/dds/security.hpp"
#include "hector/dds/type_support.hpp"

namespace hector::dds {

/// The client end of one request/reply topic pair: a request writer and a reply reader (the rpc
/// QoS profiles: RELIABLE, VOLATILE, KEEP_LAST 256 >= any window). Replies are handed to
/// `on_reply` on the middleware's listener thread; the handler only records and notifies.
template <class Request, class RequestPubSub, class Reply, class ReplyPubSub>
class RpcChannel {
 public:
  using ReplyHandler = std::function<void(Reply&&)>;

  RpcChannel(Participant& participant, const std::string& request_topic,
             const std::string& reply_topic, ReplyHandler on_reply)
      : participant_(participant), on_reply_(std::move(on_reply)), listener_(this) {
    namespace fdds = eprosima::fastdds::dds;
    auto* req = participant_.GetTopic(request_topic, MakeTypeSupport<RequestPubSub>());
    auto* rep = participant_.GetTopic(reply_topic, MakeTypeSupport<ReplyPubSub>());
    writer_ = CreateRequestWriter(participant_, req);  // no writer-side filtering: target_filter.hpp
    if (writer_ == nullptr) {
      throw ConfigError({request_topic}, "datawriter", kRpcWriterProfile,
                        MustBeCreatedRule(participant_.options(), true));
    }
    reader_ = participant_.subscriber()->create_datareader_with_profile(
        rep, kRpcReaderProfile, &listener_, fdds::StatusMask::data_available());
    if (reader_ == nullptr) {
      throw ConfigError({reply_topic}, "datareader", kRpcReaderProfile,
                        MustBeCreatedRule(participant_.options(), false));
    }
  }

  ~RpcChannel() {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
    participant_.publisher()->delete_datawriter(writer_);
  }

  RpcChannel(const RpcChannel&) = delete;
  RpcChannel& operator=(const RpcChannel&) = delete;

  /// Writes one request; false when Fast DDS refused it (history full past max_blocking_time).
  bool Write(const Request& request) { return writer_->write(const_cast<Request*>(&request)); }

  /// Number of matched request readers (servers) and reply writers.
  int MatchedServers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  int MatchedReplyWriters() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }

 private:
  class Listener final : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(RpcChannel* channel) : channel_(channel) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      for (;;) {
        Reply reply;
        eprosima::fastdds::dds::SampleInfo info;
        if (reader->take_next_sample(&reply, &info) != ReturnCode_t::RETCODE_OK) return;
        if (info.valid_data) channel_->on_reply_(std::move(reply));
      }
    }

   private:
    RpcChannel* channel_;
  };

  Participant& participant_;
  ReplyHandler on_reply_;
  Listener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace hector::dds
