#pragma once
#include <string>

namespace hector::dds {

/// Routes the Fast DDS log (stdout with colours by default, fastdds-notes #14) to spdlog on
/// stderr, with Fast DDS verbosity following the spdlog level (warning unless debug/trace).
/// Call before any other Fast DDS call; idempotent.
void RouteMiddlewareLog();

/// Drains the Fast DDS log queue (before exit, so no line is lost).
void FlushMiddlewareLog();

}  // namespace hector::dds
