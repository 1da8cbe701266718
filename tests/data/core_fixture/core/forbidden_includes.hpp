// Fixture for the dependency-rule checker: each line below is a forbidden include in core code.
#pragma once
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastrtps/types/TypesBase.h>
#include <fastcdr/Cdr.h>
#include <google/protobuf/message.h>
#include "hector/proto/mission.pb.h"
#include "trim_msgs.h"
#include "node_statusPubSubTypes.h"
#include <vector>
#include "hector/common/status.hpp"
