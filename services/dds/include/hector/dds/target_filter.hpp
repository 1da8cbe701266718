#pragma once
// The content filter on a request's target instance (issue 17): a replica's request reader is a
// ContentFilteredTopic of class kTargetFilterClass with its instance id as the one parameter, so
// a request addressed to another replica is neither delivered to it nor deserialised by it; the
// server's own IsAddressedTo check stays behind it. Every Participant registers the factory (a
// reader's filter is created from it). The filter runs on the reader's side: request writers are
// created without writer-side filtering (CreateRequestWriter), because Fast DDS 2.9's writer-side
// filtering fails on fragmented samples ("Cannot add RTPS submessage to the CDRMessage. Buffer
// too small", and the request is never delivered: Rpc.AFragmentedRequestPassesTheTargetFilter).
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

#include <cstddef>
#include <string_view>

namespace eprosima::fastdds::dds {
class DataWriter;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace hector::dds {

class Participant;

inline constexpr const char* kTargetFilterClass = "HECTOR_TARGET_INSTANCE";

/// True when the serialized request (CDR encapsulation, then a v1::RequestHeader as its first
/// member, as in every hector request type) is addressed to `instance` or to anyone. A payload
/// that does not decode is accepted: the reader's checked type support then drops it and counts
/// nothing twice.
bool AcceptsTarget(const unsigned char* data, std::size_t size, std::string_view instance);

/// The factory of kTargetFilterClass filters (one per process, registered on every participant).
class TargetFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  static TargetFilterFactory& Instance();
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;
};

/// A request writer of the rpc profile (kRpcWriterProfile) with writer-side content filtering off
/// (see above); nullptr when Fast DDS refuses it.
eprosima::fastdds::dds::DataWriter* CreateRequestWriter(Participant& participant,
                                                        eprosima::fastdds::dds::Topic* topic);

}  // namespace hector::dds
