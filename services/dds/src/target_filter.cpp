#include "hector/dds/target_filter.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <string>

#include "hector/dds/participant.hpp"
#include "hector/dds/profiles.hpp"
#include "hector_common.h"

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;

bool AcceptsTarget(const unsigned char* data, std::size_t size, std::string_view instance) {
  if (data == nullptr || size < 4) return true;
  try {
    // Fast CDR reads from the buffer only; the const_cast is for its constructor's signature.
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<unsigned char*>(data)), size);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    v1::RequestHeader header;
    header.deserialize(cdr);
    return header.target_instance().empty() || header.target_instance() == instance;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return true;
  }
}

namespace {

class TargetFilter final : public fdds::IContentFilter {
 public:
  explicit TargetFilter(std::string instance) : instance_(std::move(instance)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*sample_info*/,
                const GUID_t& /*reader_guid*/) const override {
    return AcceptsTarget(payload.data, payload.length, instance_);
  }

 private:
  std::string instance_;
};

}  // namespace

TargetFilterFactory& TargetFilterFactory::Instance() {
  static TargetFilterFactory factory;
  return factory;
}

TargetFilterFactory::ReturnCode_t TargetFilterFactory::create_content_filter(
    const char* /*filter_class_name*/, const char* /*type_name*/,
    const fdds::TopicDataType* /*data_type*/, const char* /*filter_expression*/,
    const ParameterSeq& filter_parameters, fdds::IContentFilter*& filter_instance) {
  if (filter_parameters.length() != 1 || filter_parameters[0] == nullptr) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  // Called again with the same instance on a parameter change: replace it.
  delete static_cast<TargetFilter*>(filter_instance);
  filter_instance = new TargetFilter(filter_parameters[0]);
  return ReturnCode_t::RETCODE_OK;
}

TargetFilterFactory::ReturnCode_t TargetFilterFactory::delete_content_filter(
    const char* /*filter_class_name*/, fdds::IContentFilter* filter_instance) {
  delete static_cast<TargetFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

fdds::DataWriter* CreateRequestWriter(Participant& participant, fdds::Topic* topic) {
  fdds::DataWriterQos qos;
  if (participant.publisher()->get_datawriter_qos_from_profile(kRpcWriterProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return nullptr;
  }
  qos.writer_resource_limits().reader_filters_allocation =
      eprosima::fastrtps::ResourceLimitedContainerConfig::fixed_size_configuration(0);
  return participant.publisher()->create_datawriter(topic, qos);
}

}  // namespace hector::dds
