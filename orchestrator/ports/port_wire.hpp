#pragma once
// The one place where the orchestrator's port queries become v1 wire requests and v1 replies
// become port answers. The in-process ports and the DDS ports both use it, and the services run
// the same Solve*Batch on the same request, so `hector run --in-process` and a run through the
// services give bit-identical numbers.
#include <vector>

#include "emissions_msgs.h"
#include "engine_msgs.h"
#include "hector/mission/ports.hpp"
#include "trim_msgs.h"

namespace hector::ports {

v1::TrimRequest ToTrimRequest(const std::vector<mission::TrimQuery>& queries,
                              const v1::ModelRef& aircraft);
/// `engine_count` engines share the power equally (the trim model's convention).
std::vector<mission::TrimAnswer> FromTrimReply(const v1::TrimReply& reply, std::size_t expected,
                                               int engine_count);

v1::EngineRequest ToEngineRequest(const std::vector<mission::EngineQuery>& queries,
                                  const v1::ModelRef& engine);
std::vector<mission::EngineAnswer> FromEngineReply(const v1::EngineReply& reply,
                                                   std::size_t expected);

v1::EngineRatingRequest ToRatingRequest(const std::vector<mission::RatingQuery>& queries,
                                        const v1::ModelRef& engine);
std::vector<mission::RatingAnswer> FromRatingReply(const v1::EngineRatingReply& reply,
                                                   std::size_t expected);

/// All queries of one request share one calibration (one combustor model reference).
v1::EmissionsRequest ToEmissionsRequest(const std::vector<mission::EmissionsQuery>& queries,
                                        const v1::ModelRef& combustor);
std::vector<mission::EmissionsAnswer> FromEmissionsReply(const v1::EmissionsReply& reply,
                                                         std::size_t expected);

/// Answers for a request that failed as a whole (transport, model fetch): every point !ok.
template <class Answer>
std::vector<Answer> FailedAnswers(std::size_t n, const std::string& message) {
  std::vector<Answer> out(n);
  for (auto& a : out) {
    a.ok = false;
    a.message = message;
  }
  return out;
}

}  // namespace hector::ports
