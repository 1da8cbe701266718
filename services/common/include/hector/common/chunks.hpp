#pragma once
// Payloads too large for one DDS sample (job results, bundles: architecture §1, at most 256 KiB
// per sample) travel in chunks: the server cuts the payload with ChunkAt, the client puts the
// replies back together with ChunkAssembler. Both are pure (no DDS) so the reassembly, which
// trusts nothing it receives, is unit-tested and fuzzed on its own (tests/fuzz/chunks_fuzz.cpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hector {

/// Where chunk `index` of a payload lies: bytes [begin, end) of it, one of `count` chunks.
struct ChunkSpan {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t count = 0;
};

/// The number of chunks of a payload of `total_bytes` cut into `chunk_bytes` pieces: at least 1,
/// since an empty payload is still served (as one empty chunk). `chunk_bytes` must be > 0.
std::size_t ChunkCount(std::size_t total_bytes, std::size_t chunk_bytes);

/// Chunk `index` of a payload of `total_bytes`, or nullopt when there is no such chunk.
std::optional<ChunkSpan> ChunkAt(std::size_t total_bytes, std::size_t chunk_bytes,
                                 std::size_t index);

/// Reassembles a payload from chunk replies taken in order 0, 1, …. The server's contract, checked
/// for every reply: the reply is the chunk asked for; count and SHA-256 are those of the first
/// reply (else the payload changed while it was fetched); every chunk but the last has the size of
/// the first, the last is not longer and only a single-chunk payload may be empty; the whole is at
/// most `max_bytes` (decided from the first reply, before anything else is asked for) and hashes to
/// the announced SHA-256. A violated rule is an error message; nothing throws.
class ChunkAssembler {
 public:
  explicit ChunkAssembler(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  /// The index to ask for next (0 before the first reply).
  std::uint32_t next_index() const { return next_; }

  /// True once every announced chunk was added.
  bool complete() const { return count_ != 0 && next_ == count_; }

  /// Takes the reply to the request for next_index(). Returns the broken rule, or nullopt. After
  /// an error the assembler accepts nothing more.
  std::optional<std::string> Add(std::uint32_t index, std::uint32_t count,
                                 const std::string& sha256_hex, std::string_view chunk);

  /// The payload once complete() and its SHA-256 matches; else the reason.
  std::optional<std::string> Finish(std::string* payload);

 private:
  std::optional<std::string> Fail(std::string why);

  std::size_t max_bytes_;
  std::uint32_t next_ = 0;
  std::uint32_t count_ = 0;
  std::size_t first_size_ = 0;
  std::string sha256_;
  std::string bytes_;
  std::optional<std::string> error_;
};

}  // namespace hector
