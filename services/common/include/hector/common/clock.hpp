#pragma once
// Wall-clock times as hector stores and prints them: milliseconds since the Unix epoch (UTC) and
// ISO 8601 UTC with milliseconds ("2026-12-17T07:01:09.123Z"). The job store and the job client's
// JSON use them.
#include <cstdint>
#include <string>

namespace hector {

std::int64_t NowMs();
std::string IsoUtc(std::int64_t ms);

}  // namespace hector
