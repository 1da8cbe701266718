#pragma once
// Conversions between the plain hector types (services/common) and the generated v1 wire types.
#include "hector/common/status.hpp"
#include "hector_common.h"

namespace hector::dds {

v1::StatusCode ToWire(StatusCode code);
/// Unknown wire values (a peer with another interface) map to kIncompatible.
StatusCode FromWire(v1::StatusCode code);

v1::Status ToWire(const Status& status);
Status FromWire(const v1::Status& status);

v1::RequestHeader ToWire(const RequestHeader& header);
RequestHeader FromWire(const v1::RequestHeader& header);

v1::ReplyHeader ToWire(const ReplyHeader& header);
ReplyHeader FromWire(const v1::ReplyHeader& header);

}  // namespace hector::dds
