// Fuzz target `chunks`: the chunked transfer of job results and bundles (hector/common/chunks.hpp;
// the orchestrator's job server cuts with ChunkAt, the job client reassembles with
// ChunkAssembler). The first byte picks the half:
// - even: round trip. A chunk size (1..4096 bytes) and a payload from the input; every chunk the
//   server would send, in order, must reassemble into exactly the payload.
// - odd: a hostile or broken server. The input is a sequence of replies (index, count, hash,
//   chunk); the assembler must stop at the first broken rule, never ask past the announced count,
//   never hold more than its limit, and hand out a payload only when it hashes to the announced
//   SHA-256.
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "hector/common/chunks.hpp"
#include "hector/common/sha256.hpp"

namespace {

using hector::fuzz::ByteReader;
using hector::fuzz::Violated;

constexpr std::size_t kMaxBytes = 64 * 1024;  // the assembler's limit in this target

void RoundTrip(ByteReader& in) {
  const std::size_t chunk_bytes = 1 + in.U16() % 4096;
  const std::string payload(in.Rest());
  const std::string sha = hector::Sha256Hex(payload);
  hector::ChunkAssembler assembler(payload.size() + 1);
  const std::size_t count = hector::ChunkCount(payload.size(), chunk_bytes);
  for (std::size_t i = 0; i < count; ++i) {
    if (assembler.next_index() != i) Violated("the assembler asks for the wrong chunk");
    const auto span = hector::ChunkAt(payload.size(), chunk_bytes, i);
    if (!span || span->count != count || span->begin > span->end || span->end > payload.size()) {
      Violated("ChunkAt gave no or a bad span for an existing chunk");
    }
    const auto why = assembler.Add(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(count), sha,
                                   std::string_view(payload).substr(span->begin, span->end - span->begin));
    if (why) Violated("an honest chunk was refused: " + *why);
  }
  if (hector::ChunkAt(payload.size(), chunk_bytes, count)) Violated("ChunkAt gave a chunk past the count");
  std::string out;
  if (const auto why = assembler.Finish(&out)) Violated("an honest payload was refused: " + *why);
  if (out != payload) Violated("the reassembled payload differs from the one sent");
}

struct Reply {
  std::uint32_t index, count;
  int hash_choice;
  std::string garbage_hash;
  std::string chunk;
};

void Hostile(ByteReader& in) {
  // Parse every reply first: the "true" hash is that of all chunks together, so an input can
  // reach a complete, correctly hashed payload.
  std::vector<Reply> replies;
  while (in.remaining() > 0 && replies.size() < 64) {
    Reply r;
    const std::uint8_t flags = in.U8();
    // Usually the index asked for, and a small count; sometimes anything.
    r.index = (flags & 1) ? in.U32() : static_cast<std::uint32_t>(replies.size());
    r.count = (flags & 2) ? in.U32() : in.U8();
    r.hash_choice = (flags >> 2) & 3;  // 0, 3: the true hash; 1: garbage; 2: the true one altered
    if (r.hash_choice == 1) r.garbage_hash = std::string(in.Bytes(in.U8() % 80));
    r.chunk = std::string(in.Bytes(in.U16() % 512));
    replies.push_back(std::move(r));
  }
  std::string all;
  for (const auto& r : replies) all += r.chunk;
  const std::string true_hash = hector::Sha256Hex(all);
  std::string altered = true_hash;
  altered[0] = altered[0] == '0' ? '1' : '0';

  hector::ChunkAssembler assembler(kMaxBytes);
  std::size_t accepted_bytes = 0;
  std::optional<std::uint32_t> announced;
  for (const auto& r : replies) {
    if (assembler.complete()) break;  // the client stops asking
    const std::uint32_t asked = assembler.next_index();
    const std::string& hash = r.hash_choice == 1 ? r.garbage_hash : r.hash_choice == 2 ? altered : true_hash;
    const auto why = assembler.Add(r.index, r.count, hash, r.chunk);
    if (why) {
      if (!assembler.Add(asked, r.count, hash, r.chunk)) Violated("the assembler accepted a reply after an error");
      return;
    }
    if (r.index != asked) Violated("a reply for another chunk was accepted");
    if (!announced) announced = r.count;
    if (r.count != *announced) Violated("a changed chunk count was accepted");
    accepted_bytes += r.chunk.size();
    if (accepted_bytes > kMaxBytes) Violated("the assembler holds more than its limit");
    if (assembler.next_index() > *announced) Violated("the assembler asks past the announced count");
  }
  std::string payload;
  if (!assembler.Finish(&payload)) {
    if (!assembler.complete()) Violated("an incomplete payload was handed out");
    if (payload.size() != accepted_bytes) Violated("the payload is not the accepted chunks");
    // The announced hash (every accepted reply carried the same one) must be the payload's.
    const std::string& first_hash = replies[0].hash_choice == 1   ? replies[0].garbage_hash
                                    : replies[0].hash_choice == 2 ? altered
                                                                  : true_hash;
    if (hector::Sha256Hex(payload) != first_hash) Violated("a payload with a wrong sha256 was handed out");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  ByteReader in(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    RoundTrip(in);
  } else {
    Hostile(in);
  }
  return 0;
}

// Seeds: an honest transfer of a few chunks in both halves, and a single empty chunk.
extern "C" int HectorFuzzWriteSeeds(const char* dir) {
  auto write = [&](const std::string& name, const std::string& bytes) {
    hector::fuzz::WriteFileText(std::string(dir) + "/seed-" + name, bytes);
  };
  std::string payload;
  for (int i = 0; i < 700; ++i) payload += static_cast<char>('a' + i % 26);
  write("round-trip", std::string("\x00\x00\x01", 3) + payload);  // chunk size 257
  write("round-trip-empty", std::string("\x00\x10\x00", 3));
  // Hostile half, honest content: three replies of 300, 300 and 100 bytes, count 3, true hash.
  std::string hostile = "\x01";
  for (int i = 0; i < 3; ++i) {
    const std::uint16_t n = i < 2 ? 300 : 100;
    hostile += '\x00';  // flags: index asked for, small count, the true hash
    hostile += '\x03';  // count
    hostile += static_cast<char>(n & 0xff);
    hostile += static_cast<char>(n >> 8);
    hostile += payload.substr(0, n);
  }
  write("honest-server", hostile);
  return 3;
}
