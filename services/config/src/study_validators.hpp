#pragma once
// Semantic validators of the study documents (idl/hector/proto/study.proto), registered in
// DocumentTypes() beside the mission and aircraft validators.
#include <google/protobuf/message.h>

#include <optional>
#include <string>

#include "hector/config/checker.hpp"
#include "hector/proto/aircraft.pb.h"

namespace hector::config {

/// The aircraft document a mission or a study names (`aircraft`, relative to the file `c`
/// checks; `referrer` "mission" or "study" for the rule): an error at `aircraft` when it does not
/// load or is not a hector.doc.Aircraft, and nullopt.
std::optional<doc::Aircraft> LoadReferencedAircraft(const std::string& aircraft,
                                                    const std::string& referrer, Checker& c);

void ValidatePerformanceStudy(const google::protobuf::Message& message, Checker& c);
void ValidatePayloadRangeStudy(const google::protobuf::Message& message, Checker& c);
/// A sweep (hector.doc.SweepStudy): the base mission loads, every axis is known, given once,
/// with values or a grid (not both), every value in its range and leaving a mission that
/// validates, at most 10000 points.
void ValidateSweepStudy(const google::protobuf::Message& message, Checker& c);
/// A launch document (hector.doc.Launch, launch.proto): hosts named once, reached one way, known
/// roles, unique instance names, a discovery server on a host with an address, bounded restart
/// policy and timeouts.
void ValidateLaunch(const google::protobuf::Message& message, Checker& c);

}  // namespace hector::config
