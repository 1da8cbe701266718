#include "hector/dds/type_registry.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "emissions_msgsPubSubTypes.h"
#include "engine_msgsPubSubTypes.h"
#include "hector_commonPubSubTypes.h"
#include "node_statusPubSubTypes.h"
#include "job_msgsPubSubTypes.h"
#include "orchestrator_msgsPubSubTypes.h"
#include "trim_msgsPubSubTypes.h"
#include "hector/dds/type_support.hpp"

namespace hector::dds {

namespace {

using Json = OrderedJson;

// Every overload is declared before the sequence template so that unqualified lookup inside the
// template finds them (the v1 types live in another namespace: ADL would not).
template <class T>
requires std::is_arithmetic_v<T> Json J(T v) { return Json(v); }
Json J(const std::string& v) { return Json(v); }
Json J(v1::StatusCode v);
Json J(v1::Termination v);
Json J(v1::NodeState v);
Json J(v1::InflowModel v);
Json J(v2::JobState v);
Json J(v2::JobVerb v);
Json J(v2::JobPayload v);
Json J(const v1::Status& s);
Json J(const v1::RequestHeader& s);
Json J(const v1::ReplyHeader& s);
Json J(const v1::SolverSummary& s);
Json J(const v1::ModelRef& s);
Json J(const v1::SolverOptions& s);
Json J(const v1::NodeStatus& s);
Json J(const v1::TrimPointRequest& s);
Json J(const v1::TrimRequest& s);
Json J(const v1::TrimPointResult& s);
Json J(const v1::TrimReply& s);
Json J(const v1::EnginePointRequest& s);
Json J(const v1::EngineRequest& s);
Json J(const v1::ComponentPoint& s);
Json J(const v1::EnginePointResult& s);
Json J(const v1::EngineReply& s);
Json J(const v1::EngineRatingPoint& s);
Json J(const v1::EngineRatingRequest& s);
Json J(const v1::EngineRatingResult& s);
Json J(const v1::EngineRatingReply& s);
Json J(const v1::EmissionsPointRequest& s);
Json J(const v1::EmissionsRequest& s);
Json J(const v1::ZoneResult& s);
Json J(const v1::EmissionsPointResult& s);
Json J(const v1::EmissionsReply& s);
Json J(v1::EquilibriumProblem v);
Json J(const v1::EquilibriumPointRequest& s);
Json J(const v1::EquilibriumRequest& s);
Json J(const v1::EquilibriumPointResult& s);
Json J(const v1::EquilibriumReply& s);
Json J(const v2::JobInfo& s);
Json J(const v2::JobCommand& s);
Json J(const v2::JobCommandReply& s);
Json J(const v2::JobProgress& s);
Json J(const v2::JobPointEvent& s);
Json J(const v1::MissionProgress& s);
Json J(const v1::MissionSegment& s);
Json J(const v1::ModelRequest& s);
Json J(const v1::ModelReply& s);

// sequence<octet>: a hex string (bundles and result chunks reach 256 KiB).
Json J(const std::vector<std::uint8_t>& v) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(v.size() * 2);
  for (auto b : v) {
    out.push_back(kHex[b >> 4]);
    out.push_back(kHex[b & 0x0f]);
  }
  return Json(std::move(out));
}

template <class T>
Json J(const std::vector<T>& v) {
  Json out = Json::array();
  for (const auto& e : v) out.push_back(J(e));
  return out;
}

Json Unknown(int value) { return Json("unknown(" + std::to_string(value) + ")"); }

#define HECTOR_ENUM_CASE_IN(module, name) \
  case module::name:                       \
    return Json(#name);
#define HECTOR_ENUM_CASE(name) HECTOR_ENUM_CASE_IN(v1, name)
#define HECTOR_ENUM2_CASE(name) HECTOR_ENUM_CASE_IN(v2, name)

Json J(v1::StatusCode v) {
  switch (v) {
    HECTOR_ENUM_CASE(kOk)
    HECTOR_ENUM_CASE(kBadRequest)
    HECTOR_ENUM_CASE(kUnknownModel)
    HECTOR_ENUM_CASE(kIncompatible)
    HECTOR_ENUM_CASE(kUnavailable)
    HECTOR_ENUM_CASE(kNoConvergence)
    HECTOR_ENUM_CASE(kInfeasible)
    HECTOR_ENUM_CASE(kFailed)
    HECTOR_ENUM_CASE(kShuttingDown)
    HECTOR_ENUM_CASE(kTimeout)
    HECTOR_ENUM_CASE(kBusy)
  }
  return Unknown(static_cast<int>(v));
}

Json J(v1::Termination v) {
  switch (v) {
    HECTOR_ENUM_CASE(kTerminationConverged)
    HECTOR_ENUM_CASE(kTerminationNoConvergence)
    HECTOR_ENUM_CASE(kTerminationFailure)
  }
  return Unknown(static_cast<int>(v));
}

Json J(v1::NodeState v) {
  switch (v) {
    HECTOR_ENUM_CASE(kNodeStarting)
    HECTOR_ENUM_CASE(kNodeReady)
    HECTOR_ENUM_CASE(kNodeBusy)
    HECTOR_ENUM_CASE(kNodeStopping)
  }
  return Unknown(static_cast<int>(v));
}

Json J(v1::InflowModel v) {
  switch (v) {
    HECTOR_ENUM_CASE(kInflowUniform)
    HECTOR_ENUM_CASE(kInflowSkewed)
    HECTOR_ENUM_CASE(kInflowPetersHe)
  }
  return Unknown(static_cast<int>(v));
}

Json J(v2::JobState v) {
  switch (v) {
    HECTOR_ENUM2_CASE(kJobQueued)
    HECTOR_ENUM2_CASE(kJobRunning)
    HECTOR_ENUM2_CASE(kJobSucceeded)
    HECTOR_ENUM2_CASE(kJobFailed)
    HECTOR_ENUM2_CASE(kJobCancelled)
  }
  return Unknown(static_cast<int>(v));
}

Json J(v2::JobVerb v) {
  switch (v) {
    HECTOR_ENUM2_CASE(kJobPing)
    HECTOR_ENUM2_CASE(kJobSubmit)
    HECTOR_ENUM2_CASE(kJobStatus)
    HECTOR_ENUM2_CASE(kJobList)
    HECTOR_ENUM2_CASE(kJobCancel)
    HECTOR_ENUM2_CASE(kJobFetch)
  }
  return Unknown(static_cast<int>(v));
}

Json J(v2::JobPayload v) {
  switch (v) {
    HECTOR_ENUM2_CASE(kPayloadResult)
    HECTOR_ENUM2_CASE(kPayloadPointResult)
    HECTOR_ENUM2_CASE(kPayloadBundle)
  }
  return Unknown(static_cast<int>(v));
}
Json J(v1::EquilibriumProblem v) {
  switch (v) {
    HECTOR_ENUM_CASE(kProblemHP)
    HECTOR_ENUM_CASE(kProblemTP)
  }
  return Unknown(static_cast<int>(v));
}

#undef HECTOR_ENUM2_CASE
#undef HECTOR_ENUM_CASE
#undef HECTOR_ENUM_CASE_IN

// One line per IDL field, in IDL order.
#define F(name) j[#name] = J(s.name())

Json J(const v1::Status& s) {
  Json j = Json::object();
  F(code);
  F(message);
  return j;
}

Json J(const v1::RequestHeader& s) {
  Json j = Json::object();
  F(run_id);
  F(client_id);
  F(request_id);
  F(attempt);
  F(target_instance);
  F(timeout_ms);
  return j;
}

Json J(const v1::ReplyHeader& s) {
  Json j = Json::object();
  F(request);
  F(server_instance);
  return j;
}

Json J(const v1::SolverSummary& s) {
  Json j = Json::object();
  F(termination);
  F(iterations);
  F(final_residual);
  F(wall_time_s);
  F(message);
  return j;
}

Json J(const v1::ModelRef& s) {
  Json j = Json::object();
  F(kind);
  F(name);
  F(sha256);
  return j;
}

Json J(const v1::SolverOptions& s) {
  Json j = Json::object();
  F(max_iterations);
  F(wall_time_cap_s);
  F(tolerance);
  return j;
}

Json J(const v1::NodeStatus& s) {
  Json j = Json::object();
  F(instance_id);
  F(role);
  F(host);
  F(pid);
  F(version);
  F(interface_hash);
  F(namespace_name);
  F(state);
  F(heartbeat_seq);
  F(heartbeat_unix_ns);
  F(load);
  F(per_point_cost_s);
  F(requests_served);
  F(queued_requests);
  F(queue_capacity);
  return j;
}

Json J(const v1::TrimPointRequest& s) {
  Json j = Json::object();
  F(airspeed_m_per_s);
  F(altitude_m);
  F(isa_dev_K);
  F(gross_mass_kg);
  F(climb_rate_m_per_s);
  F(turn_rate_rad_per_s);
  F(height_agl_m);
  F(warm_start);
  return j;
}

Json J(const v1::TrimRequest& s) {
  Json j = Json::object();
  F(header);
  F(aircraft);
  F(inflow);
  F(options);
  F(points);
  return j;
}

Json J(const v1::TrimPointResult& s) {
  Json j = Json::object();
  F(status);
  F(airspeed_m_per_s);
  F(total_power_W);
  F(main_rotor_power_W);
  F(tail_rotor_power_W);
  F(engine_power_W);
  F(power_margin_W);
  F(theta0_rad);
  F(theta1s_rad);
  F(theta1c_rad);
  F(theta0_tail_rad);
  F(pitch_rad);
  F(roll_rad);
  F(inflow_ratio);
  F(converged);
  F(iterations);
  F(flags);
  F(summary);
  F(warm_start);
  return j;
}

Json J(const v1::TrimReply& s) {
  Json j = Json::object();
  F(header);
  F(status);
  F(points);
  return j;
}

Json J(const v1::EnginePointRequest& s) {
  Json j = Json::object();
  F(shaft_power_W);
  F(altitude_m);
  F(mach);
  F(isa_dev_K);
  F(warm_start);
  return j;
}

Json J(const v1::EngineRequest& s) {
  Json j = Json::object();
  F(header);
  F(engine);
  F(options);
  F(points);
  return j;
}

Json J(const v1::ComponentPoint& s) {
  Json j = Json::object();
  F(name);
  F(corrected_speed);
  F(corrected_flow_kg_per_s);
  F(pressure_ratio);
  F(efficiency);
  F(beta);
  F(surge_margin);
  return j;
}

Json J(const v1::EnginePointResult& s) {
  Json j = Json::object();
  F(status);
  F(shaft_power_W);
  F(fuel_flow_kg_per_s);
  F(inlet_flow_kg_per_s);
  F(sfc_kg_per_J);
  F(p3_Pa);
  F(t3_K);
  F(w3_kg_per_s);
  F(t4_K);
  F(tot_K);
  F(opr);
  F(n1_rpm);
  F(n1_pct);
  F(components);
  F(converged);
  F(iterations);
  F(flags);
  F(summary);
  F(warm_start);
  return j;
}

Json J(const v1::EngineReply& s) {
  Json j = Json::object();
  F(header);
  F(status);
  F(points);
  return j;
}

Json J(const v1::EmissionsPointRequest& s) {
  Json j = Json::object();
  F(p3_Pa);
  F(t3_K);
  F(w3_kg_per_s);
  F(fuel_flow_kg_per_s);
  F(warm_start);
  return j;
}

Json J(const v1::EmissionsRequest& s) {
  Json j = Json::object();
  F(header);
  F(combustor);
  F(calibration);
  F(options);
  F(points);
  return j;
}

Json J(const v1::ZoneResult& s) {
  Json j = Json::object();
  F(name);
  F(T_K);
  F(phi);
  F(residence_time_s);
  return j;
}

Json J(const v1::EmissionsPointResult& s) {
  Json j = Json::object();
  F(status);
  F(ei_nox_g_per_kg);
  F(ei_co2_g_per_kg);
  F(ei_h2o_g_per_kg);
  F(co_resolved);
  F(ei_co_g_per_kg);
  F(exit_T_K);
  F(zones);
  F(converged);
  F(iterations);
  F(summary);
  F(warm_start);
  return j;
}

Json J(const v1::EmissionsReply& s) {
  Json j = Json::object();
  F(header);
  F(status);
  F(points);
  return j;
}

Json J(const v1::EquilibriumPointRequest& s) {
  Json j = Json::object();
  F(problem);
  F(fuel);
  F(phi);
  F(t_in_K);
  F(t_K);
  F(p_atm);
  F(species);
  F(warm_start);
  return j;
}

Json J(const v1::EquilibriumRequest& s) {
  Json j = Json::object();
  F(header);
  F(thermo);
  F(options);
  F(points);
  return j;
}

Json J(const v1::EquilibriumPointResult& s) {
  Json j = Json::object();
  F(status);
  F(T_K);
  F(far);
  F(species);
  F(X);
  F(converged);
  F(iterations);
  F(summary);
  F(warm_start);
  return j;
}

Json J(const v1::EquilibriumReply& s) {
  Json j = Json::object();
  F(header);
  F(status);
  F(points);
  return j;
}

Json J(const v2::JobInfo& s) {
  Json j = Json::object();
  F(job);
  F(orchestrator);
  F(submission_id);
  F(kind);
  F(name);
  F(priority);
  F(state);
  F(failure);
  F(has_result);
  F(points_done);
  F(points_total);
  F(submitted_at_ms);
  F(started_at_ms);
  F(finished_at_ms);
  F(message);
  return j;
}

Json J(const v2::JobCommand& s) {
  Json j = Json::object();
  F(header);
  F(verb);
  F(job);
  F(submission_id);
  F(priority);
  F(payload);
  F(point);
  F(chunk_index);
  F(bundle);
  return j;
}

Json J(const v2::JobCommandReply& s) {
  Json j = Json::object();
  F(header);
  F(status);
  F(queue_full);
  F(jobs);
  F(chunk_index);
  F(chunk_count);
  F(payload_sha256);
  F(chunk);
  return j;
}

Json J(const v2::JobProgress& s) {
  Json j = Json::object();
  F(job);
  F(info);
  F(stage);
  F(iteration);
  F(updated_at_ms);
  return j;
}

Json J(const v2::JobPointEvent& s) {
  Json j = Json::object();
  F(job);
  F(orchestrator);
  F(index);
  F(points_total);
  F(label);
  F(status);
  F(fuel_burn_kg);
  return j;
}

Json J(const v1::MissionProgress& s) {
  Json j = Json::object();
  F(orchestrator_instance);
  F(run_id);
  F(mission);
  F(iteration);
  F(segments_done);
  F(segments_total);
  F(fuel_burn_kg);
  F(state);
  return j;
}

Json J(const v1::MissionSegment& s) {
  Json j = Json::object();
  F(orchestrator_instance);
  F(run_id);
  F(iteration);
  F(index);
  F(t_start_s);
  F(t_end_s);
  F(altitude_m);
  F(airspeed_m_per_s);
  F(mass_kg);
  F(engine_power_W);
  F(fuel_flow_kg_per_s);
  F(ei_nox_g_per_kg);
  return j;
}

Json J(const v1::ModelRequest& s) {
  Json j = Json::object();
  F(header);
  F(model);
  return j;
}

Json J(const v1::EngineRatingPoint& s) {
  Json j = Json::object();
  F(rating);
  F(altitude_m);
  F(mach);
  F(isa_dev_K);
  F(warm_start);
  return j;
}

Json J(const v1::EngineRatingRequest& s) {
  Json j = Json::object();
  F(header);
  F(engine);
  F(options);
  F(points);
  return j;
}

Json J(const v1::EngineRatingResult& s) {
  Json j = Json::object();
  F(status);
  F(shaft_power_W);
  F(limiting);
  F(point);
  return j;
}

Json J(const v1::EngineRatingReply& s) {
  Json j = Json::object();
  F(header);
  F(status);
  F(points);
  return j;
}

Json J(const v1::ModelReply& s) {
  Json j = Json::object();
  F(header);
  F(status);
  F(model);
  F(text);
  return j;
}
#undef F

template <class T, class PubSub>
TopicType Entry() {
  TopicType t;
  t.make_type_support = [] { return MakeTypeSupport<PubSub>(); };
  t.type_name = t.make_type_support().get_type_name();
  t.to_json = [](const void* sample) { return J(*static_cast<const T*>(sample)); };
  return t;
}

std::vector<TopicType> MakeRegistry() {
  std::vector<TopicType> r = {
      Entry<v1::TrimRequest, v1::TrimRequestPubSubType>(),
      Entry<v1::TrimReply, v1::TrimReplyPubSubType>(),
      Entry<v1::EngineRequest, v1::EngineRequestPubSubType>(),
      Entry<v1::EngineReply, v1::EngineReplyPubSubType>(),
      Entry<v1::EngineRatingRequest, v1::EngineRatingRequestPubSubType>(),
      Entry<v1::EngineRatingReply, v1::EngineRatingReplyPubSubType>(),
      Entry<v1::EmissionsRequest, v1::EmissionsRequestPubSubType>(),
      Entry<v1::EmissionsReply, v1::EmissionsReplyPubSubType>(),
      Entry<v1::EquilibriumRequest, v1::EquilibriumRequestPubSubType>(),
      Entry<v1::EquilibriumReply, v1::EquilibriumReplyPubSubType>(),
      Entry<v2::JobCommand, v2::JobCommandPubSubType>(),
      Entry<v2::JobCommandReply, v2::JobCommandReplyPubSubType>(),
      Entry<v2::JobProgress, v2::JobProgressPubSubType>(),
      Entry<v2::JobPointEvent, v2::JobPointEventPubSubType>(),
      Entry<v1::NodeStatus, v1::NodeStatusPubSubType>(),
      Entry<v1::MissionProgress, v1::MissionProgressPubSubType>(),
      Entry<v1::MissionSegment, v1::MissionSegmentPubSubType>(),
      Entry<v1::ModelRequest, v1::ModelRequestPubSubType>(),
      Entry<v1::ModelReply, v1::ModelReplyPubSubType>(),
  };
  std::sort(r.begin(), r.end(),
            [](const TopicType& a, const TopicType& b) { return a.type_name < b.type_name; });
  return r;
}

// "points.0.status" → {"points", "0", "status"}.
std::vector<std::string_view> SplitPath(std::string_view path) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool ParseIndex(std::string_view part, std::size_t& index) {
  if (part.empty()) return false;
  auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
  return ec == std::errc() && ptr == part.data() + part.size();
}

}  // namespace

const std::vector<TopicType>& TopicTypes() {
  static const std::vector<TopicType> registry = MakeRegistry();
  return registry;
}

const TopicType* FindTopicType(std::string_view type_name) {
  for (const auto& t : TopicTypes()) {
    if (t.type_name == type_name) return &t;
  }
  return nullptr;
}

const OrderedJson* FindField(const OrderedJson& value, std::string_view path) {
  const OrderedJson* cur = &value;
  for (auto part : SplitPath(path)) {
    if (cur->is_object()) {
      auto it = cur->find(std::string(part));
      if (it == cur->end()) return nullptr;
      cur = &*it;
    } else if (cur->is_array()) {
      std::size_t index = 0;
      if (!ParseIndex(part, index) || index >= cur->size()) return nullptr;
      cur = &(*cur)[index];
    } else {
      return nullptr;
    }
  }
  return cur;
}

std::string CheckFieldPath(const TopicType& type, std::string_view path) {
  auto ts = type.make_type_support();
  void* sample = ts.create_data();
  OrderedJson value = type.to_json(sample);
  ts.delete_data(sample);
  const OrderedJson* cur = &value;
  std::string walked;
  for (auto part : SplitPath(path)) {
    if (cur->is_array()) {
      std::size_t index = 0;
      if (ParseIndex(part, index)) return {};  // elements exist only in real samples
      return "field '" + std::string(path) + "': '" + walked +
             "' is a sequence; expected an "
             "index, got '" +
             std::string(part) + "'";
    }
    if (!cur->is_object()) {
      return "field '" + std::string(path) + "': '" + walked + "' is not a struct";
    }
    auto it = cur->find(std::string(part));
    if (it == cur->end()) {
      std::string keys;
      for (auto k = cur->begin(); k != cur->end(); ++k) {
        if (!keys.empty()) keys += ", ";
        keys += k.key();
      }
      return "field '" + std::string(path) + "': " + type.type_name +
             (walked.empty() ? "" : "." + walked) + " has no field '" + std::string(part) +
             "' (fields: " + keys + ")";
    }
    if (!walked.empty()) walked += '.';
    walked += part;
    cur = &*it;
  }
  return {};
}

std::vector<std::uint8_t> Serialize(eprosima::fastdds::dds::TypeSupport& type, void* sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.get_serialized_size_provider(sample)());
  if (!type.serialize(sample, &payload)) {
    throw std::runtime_error("serializing a " + type.get_type_name() + " sample failed (" +
                             std::to_string(payload.max_size) + " bytes reserved)");
  }
  return {payload.data, payload.data + payload.length};
}

void Deserialize(eprosima::fastdds::dds::TypeSupport& type, const std::vector<std::uint8_t>& bytes,
                 void* sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  bool ok = false;
  try {
    ok = type.deserialize(&payload, sample);
  } catch (const std::exception&) {
    ok = false;  // e.g. a sequence length beyond the buffer (bad_alloc, fastcdr exceptions)
  }
  if (!ok) {
    throw std::runtime_error(std::to_string(bytes.size()) + " bytes do not decode as " +
                             type.get_type_name() + " (CDR)");
  }
}

OrderedJson TruncateArrays(const OrderedJson& value, std::size_t max_elements,
                           const std::function<std::string(std::size_t)>& marker) {
  if (value.is_object()) {
    OrderedJson out = OrderedJson::object();
    for (auto it = value.begin(); it != value.end(); ++it) {
      out[it.key()] = TruncateArrays(it.value(), max_elements, marker);
    }
    return out;
  }
  if (!value.is_array()) return value;
  OrderedJson out = OrderedJson::array();
  const std::size_t kept = std::min(value.size(), max_elements);
  for (std::size_t i = 0; i < kept; ++i) {
    out.push_back(TruncateArrays(value[i], max_elements, marker));
  }
  if (value.size() > kept) out.push_back(marker(value.size() - kept));
  return out;
}

}  // namespace hector::dds
