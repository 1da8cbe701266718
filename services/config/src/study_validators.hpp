#pragma once
// Semantic validators of the study documents (idl/hector/proto/study.proto), registered in
// DocumentTypes() beside the mission and aircraft validators.
#include <google/protobuf/message.h>

#include "hector/config/checker.hpp"

namespace hector::config {

void ValidatePerformanceStudy(const google::protobuf::Message& message, Checker& c);
void ValidatePayloadRangeStudy(const google::protobuf::Message& message, Checker& c);

}  // namespace hector::config
