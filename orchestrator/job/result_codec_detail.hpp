#pragma once
// Conversions of result_codec.cpp shared with the study codec (study_codec.cpp).
#include "hector/mission/mission_result.hpp"
#include "hector/proto/result.pb.h"

namespace hector::job::detail {

void ProvenanceToMsg(const mission::Provenance& v, doc::ProvenanceMsg* m);
void ProvenanceFromMsg(const doc::ProvenanceMsg& m, mission::Provenance* v);

}  // namespace hector::job::detail
