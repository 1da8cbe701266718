#include "hector/common/chunks.hpp"

#include <utility>

#include "hector/common/sha256.hpp"

namespace hector {

std::size_t ChunkCount(std::size_t total_bytes, std::size_t chunk_bytes) {
  // Written without total_bytes + chunk_bytes - 1, which wraps for sizes near SIZE_MAX.
  const std::size_t full = total_bytes / chunk_bytes;
  const std::size_t count = full + (total_bytes % chunk_bytes != 0 ? 1 : 0);
  return count == 0 ? 1 : count;
}

std::optional<ChunkSpan> ChunkAt(std::size_t total_bytes, std::size_t chunk_bytes,
                                 std::size_t index) {
  if (chunk_bytes == 0) return std::nullopt;
  const std::size_t count = ChunkCount(total_bytes, chunk_bytes);
  if (index >= count) return std::nullopt;
  ChunkSpan span;
  span.count = count;
  span.begin = index * chunk_bytes;  // index < count, so this is <= total_bytes: no overflow
  span.end = total_bytes - span.begin > chunk_bytes ? span.begin + chunk_bytes : total_bytes;
  return span;
}

namespace {

bool IsSha256Hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> ChunkAssembler::Fail(std::string why) {
  error_ = why;
  return why;
}

std::optional<std::string> ChunkAssembler::Add(std::uint32_t index, std::uint32_t count,
                                               const std::string& sha256_hex,
                                               std::string_view chunk) {
  if (error_) return error_;
  if (complete()) return Fail("chunk " + std::to_string(index) + " arrived after the last one");
  if (index != next_) {
    return Fail("chunk " + std::to_string(index) + " answered the request for chunk " +
                std::to_string(next_));
  }
  if (next_ == 0) {
    if (count == 0) return Fail("the server announced 0 chunks");
    if (!IsSha256Hex(sha256_hex)) {
      return Fail("the announced sha256 '" + sha256_hex.substr(0, 80) + "' is not 64 hex digits");
    }
    // Every chunk but the last is as long as the first and the last is not empty, so the payload
    // has at least (count - 1) * size + 1 bytes: refuse one that must exceed the limit before
    // asking for count - 1 more chunks (a count of 2^32 - 1 would otherwise mean billions of
    // requests). In 64 bits: count and a chunk's size (a CDR sequence length) are both below 2^32.
    const std::uint64_t at_least =
        count == 1 ? chunk.size() : (std::uint64_t{count} - 1) * chunk.size() + 1;
    if (chunk.size() > max_bytes_ || at_least > max_bytes_) {
      return Fail(std::to_string(count) + " chunks of " + std::to_string(chunk.size()) +
                  " bytes exceed the limit of " + std::to_string(max_bytes_) + " bytes");
    }
    count_ = count;
    sha256_ = sha256_hex;
    first_size_ = chunk.size();
    bytes_.reserve(static_cast<std::size_t>(at_least));
  } else {
    if (count != count_ || sha256_hex != sha256_) {
      return Fail("the payload changed while it was fetched");
    }
    const bool last = index + 1 == count_;
    if (last ? (chunk.size() > first_size_ || chunk.empty()) : chunk.size() != first_size_) {
      return Fail("chunk " + std::to_string(index) + " has " + std::to_string(chunk.size()) +
                  " bytes, the first had " + std::to_string(first_size_));
    }
    if (bytes_.size() + chunk.size() > max_bytes_) {
      return Fail("the payload exceeds the limit of " + std::to_string(max_bytes_) + " bytes");
    }
  }
  bytes_.append(chunk);
  ++next_;
  return std::nullopt;
}

std::optional<std::string> ChunkAssembler::Finish(std::string* payload) {
  if (error_) return error_;
  if (!complete()) {
    return Fail("only " + std::to_string(next_) + " of " + std::to_string(count_) +
                " chunks arrived");
  }
  if (Sha256Hex(bytes_) != sha256_) {
    return Fail("the fetched payload does not match its sha256 " + sha256_);
  }
  *payload = std::move(bytes_);
  bytes_.clear();
  error_ = "the payload was already taken";
  return std::nullopt;
}

}  // namespace hector
