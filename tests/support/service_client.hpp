#pragma once
// A test's client of one service role: its own participant in the test namespace on the test
// domain, a document holder (models travel as data: the service fetches them by hash) and a
// request client on the role's request/reply topics.
#include <unistd.h>

#include <chrono>
#include <string>

#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "process.hpp"

namespace hector::test {

template <class Request, class RequestPubSub, class Reply, class ReplyPubSub>
class ServiceClient {
 public:
  ServiceClient(const std::string& ns, const std::string& role, const char* request_topic,
                const char* reply_topic,
                std::chrono::milliseconds timeout = std::chrono::seconds(20))
      : participant(ParticipantFor(ns, role)),
        holder(participant, queue, participant.options().instance_id),
        client(participant, ClientFor(role, request_topic, reply_topic, timeout)) {}
  ~ServiceClient() { queue.Stop(); }
  ServiceClient(const ServiceClient&) = delete;
  ServiceClient& operator=(const ServiceClient&) = delete;

  dds::Participant participant;
  dds::WorkQueue queue;
  dds::ModelHolder holder;
  dds::RequestClient<Request, RequestPubSub, Reply, ReplyPubSub> client;

 private:
  static dds::ParticipantOptions ParticipantFor(const std::string& ns, const std::string& role) {
    dds::ParticipantOptions po;
    po.domain_id = TestDomain();
    po.namespace_name = ns;
    po.role = "cli";
    po.instance_id = role + "-test-" + std::to_string(getpid());
    return po;
  }
  static dds::ClientOptions ClientFor(const std::string& role, const char* request_topic,
                                      const char* reply_topic, std::chrono::milliseconds timeout) {
    dds::ClientOptions o;
    o.role = role;
    o.request_topic = request_topic;
    o.reply_topic = reply_topic;
    o.timeout = timeout;
    return o;
  }
};

}  // namespace hector::test
