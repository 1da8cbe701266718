#pragma once
// Conversions of result_codec.cpp shared with the study codec (study_codec.cpp).
#include "hector/mission/mission_result.hpp"
#include "hector/proto/result.pb.h"

namespace hector::job::detail {

void ProvenanceToMsg(const mission::Provenance& v, doc::ProvenanceMsg* m);
void ProvenanceFromMsg(const doc::ProvenanceMsg& m, mission::Provenance* v);

/// `message` serialized with map entries in key order. Plain SerializeToString writes a map in
/// its hash order, which is not fixed, so the same result could give other bytes (and another
/// SHA-256) after a decode and re-encode (found by tests/fuzz/result_codec_fuzz.cpp). Results are
/// stored and served by hash and a sweep point's stored result must be bit-identical, so every
/// result is encoded deterministically. Throws std::runtime_error naming `what` if it cannot be.
std::string SerializeDeterministic(const google::protobuf::Message& message, const char* what);

}  // namespace hector::job::detail
