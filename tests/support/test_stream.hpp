#pragma once
// The messages of hector-test-stream (tests/support/stream_writer.cpp): a TrimRequest whose
// content is a function of its index, so a test can rebuild what was sent and compare it with
// what `topic echo`, `record` and `replay` show.
#include <cstdint>
#include <string>

#include "trim_msgs.h"

namespace hector::test {

inline constexpr const char* kStreamTopic = "hector/v1/test/stream";

/// Message `index` with `points` points: header.request_id = index, header.run_id = "stream",
/// point k: airspeed_m_per_s = index + 0.5 k, altitude_m = 100 k. Every message of one `points`
/// count has the same CDR size.
inline v1::TrimRequest MakeStreamSample(std::uint64_t index, std::size_t points) {
  v1::TrimRequest r;
  r.header().run_id("stream");
  r.header().request_id(index);
  r.points().resize(points);
  for (std::size_t k = 0; k < points; ++k) {
    r.points()[k].airspeed_m_per_s(static_cast<double>(index) + 0.5 * static_cast<double>(k));
    r.points()[k].altitude_m(100.0 * static_cast<double>(k));
  }
  return r;
}

}  // namespace hector::test
