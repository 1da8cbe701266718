// The printer registry of `hector topic echo`: every v1 topic type is registered, prints its IDL
// fields in order (nested structs as objects, sequences as arrays, enums by name, octets as hex),
// and a default and a filled sample survive CDR serialization with identical JSON. Also the field
// paths of --field and the period statistics of `topic hz`. No DDS participant.
#include "hector/dds/type_registry.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "emissions_msgs.h"
#include "engine_msgs.h"
#include "hector/dds/topic_monitor.hpp"
#include "node_status.h"
#include "job_msgs.h"
#include "orchestrator_msgs.h"
#include "trim_msgs.h"

namespace hector::dds {
namespace {

using Keys = std::vector<std::string>;

Keys KeysOf(const OrderedJson& j) {
  Keys k;
  for (auto it = j.begin(); it != j.end(); ++it) k.push_back(it.key());
  return k;
}

const Keys kRequestHeaderKeys = {"run_id",  "client_id",       "request_id",
                                 "attempt", "target_instance", "timeout_ms"};
const Keys kStatusKeys = {"code", "message"};
const Keys kSummaryKeys = {"termination", "iterations", "final_residual", "wall_time_s", "message"};

// Top-level keys of each topic type, in IDL order (idl/hector/*.idl).
const std::map<std::string, Keys> kTopLevelKeys = {
    {"hector::v1::TrimRequest", {"header", "aircraft", "inflow", "options", "points"}},
    {"hector::v1::TrimReply", {"header", "status", "points"}},
    {"hector::v1::EngineRequest", {"header", "engine", "options", "points"}},
    {"hector::v1::EngineReply", {"header", "status", "points"}},
    {"hector::v1::EngineRatingRequest", {"header", "engine", "options", "points"}},
    {"hector::v1::EngineRatingReply", {"header", "status", "points"}},
    {"hector::v1::EmissionsRequest", {"header", "combustor", "calibration", "options", "points"}},
    {"hector::v1::EmissionsReply", {"header", "status", "points"}},
    {"hector::v1::EquilibriumRequest", {"header", "thermo", "options", "points"}},
    {"hector::v1::EquilibriumReply", {"header", "status", "points"}},
    {"hector::v2::JobCommand",
     {"header", "verb", "job", "submission_id", "priority", "payload", "point", "chunk_index",
      "bundle"}},
    {"hector::v2::JobCommandReply",
     {"header", "status", "queue_full", "jobs", "chunk_index", "chunk_count", "payload_sha256",
      "chunk"}},
    {"hector::v2::JobProgress", {"job", "info", "stage", "iteration", "updated_at_ms"}},
    {"hector::v2::JobPointEvent",
     {"job", "orchestrator", "index", "points_total", "label", "status", "fuel_burn_kg"}},
    {"hector::v1::NodeStatus",
     {"instance_id", "role", "host", "pid", "version", "interface_hash", "namespace_name", "state",
      "heartbeat_seq", "heartbeat_unix_ns", "load", "per_point_cost_s", "requests_served", "queued_requests",
                          "queue_capacity"}},
    {"hector::v1::MissionProgress",
     {"orchestrator_instance", "run_id", "mission", "iteration", "segments_done", "segments_total",
      "fuel_burn_kg", "state"}},
    {"hector::v1::MissionSegment",
     {"orchestrator_instance", "run_id", "iteration", "index", "t_start_s", "t_end_s", "altitude_m",
      "airspeed_m_per_s", "mass_kg", "engine_power_W", "fuel_flow_kg_per_s", "ei_nox_g_per_kg"}},
    {"hector::v1::ModelRequest", {"header", "model"}},
    {"hector::v1::ModelReply", {"header", "status", "model", "text"}},
};

v1::RequestHeader Header() {
  v1::RequestHeader h;
  h.run_id("run-7");
  h.client_id("client-3");
  h.request_id(42);
  h.attempt(1);
  h.target_instance("trim-a");
  h.timeout_ms(2500);
  return h;
}
v1::ReplyHeader Reply() {
  v1::ReplyHeader r;
  r.request(Header());
  r.server_instance("trim-a");
  return r;
}
v1::Status St(v1::StatusCode code, const std::string& message) {
  v1::Status s;
  s.code(code);
  s.message(message);
  return s;
}
v1::SolverSummary Summary() {
  v1::SolverSummary s;
  s.termination(v1::kTerminationNoConvergence);
  s.iterations(17);
  s.final_residual(1.5e-3);
  s.wall_time_s(0.25);
  s.message("stalled");
  return s;
}
v1::ModelRef Model(const std::string& kind) {
  v1::ModelRef m;
  m.kind(kind);
  m.name("bo105");
  m.sha256(std::string(64, 'a'));
  return m;
}
v1::SolverOptions Options() {
  v1::SolverOptions o;
  o.max_iterations(50);
  o.wall_time_cap_s(2.0);
  o.tolerance(1e-8);
  return o;
}

// Fills a sample of each type with non-default values in every field kind.
const std::map<std::string, std::function<void(void*)>> kFill = {
    {"hector::v1::TrimRequest",
     [](void* p) {
       auto& s = *static_cast<v1::TrimRequest*>(p);
       s.header(Header());
       s.aircraft(Model("aircraft"));
       s.inflow(v1::kInflowPetersHe);
       s.options(Options());
       v1::TrimPointRequest pt;
       pt.airspeed_m_per_s(41.2);
       pt.altitude_m(1500.0);
       pt.gross_mass_kg(2300.0);
       pt.warm_start({0.1, 0.2, 0.3});
       s.points({pt, pt});
     }},
    {"hector::v1::TrimReply",
     [](void* p) {
       auto& s = *static_cast<v1::TrimReply*>(p);
       s.header(Reply());
       s.status(St(v1::kOk, "ok"));
       v1::TrimPointResult r;
       r.status(St(v1::kNoConvergence, "max iterations"));
       r.total_power_W(350e3);
       r.theta0_rad(0.15);
       r.converged(false);
       r.iterations(50);
       r.flags(0x5);
       r.summary(Summary());
       r.warm_start({1.0, 2.0});
       s.points({r});
     }},
    {"hector::v1::EngineRequest",
     [](void* p) {
       auto& s = *static_cast<v1::EngineRequest*>(p);
       s.header(Header());
       s.engine(Model("engine"));
       s.options(Options());
       v1::EnginePointRequest pt;
       pt.shaft_power_W(250e3);
       pt.mach(0.12);
       s.points({pt});
     }},
    {"hector::v1::EngineReply",
     [](void* p) {
       auto& s = *static_cast<v1::EngineReply*>(p);
       s.header(Reply());
       s.status(St(v1::kUnavailable, "engine model not implemented"));
       v1::ComponentPoint c;
       c.name("compressor");
       c.pressure_ratio(7.2);
       c.surge_margin(0.18);
       v1::EnginePointResult r;
       r.status(St(v1::kOk, ""));
       r.t4_K(1300.0);
       r.components({c, c, c});
       r.summary(Summary());
       s.points({r});
     }},
    {"hector::v1::EngineRatingRequest",
     [](void* p) {
       auto& s = *static_cast<v1::EngineRatingRequest*>(p);
       s.header(Header());
       s.engine(Model("engine"));
       s.options(Options());
       v1::EngineRatingPoint pt;
       pt.rating("max-continuous");
       pt.altitude_m(1500.0);
       pt.mach(0.15);
       s.points({pt});
     }},
    {"hector::v1::EngineRatingReply",
     [](void* p) {
       auto& s = *static_cast<v1::EngineRatingReply*>(p);
       s.header(Reply());
       s.status(St(v1::kOk, ""));
       v1::EngineRatingResult r;
       r.status(St(v1::kOk, ""));
       r.shaft_power_W(257e3);
       r.limiting("tot");
       v1::EnginePointResult e;
       e.tot_K(1052.15);
       e.summary(Summary());
       r.point(e);
       s.points({r});
     }},
    {"hector::v1::EmissionsRequest",
     [](void* p) {
       auto& s = *static_cast<v1::EmissionsRequest*>(p);
       s.header(Header());
       s.combustor(Model("combustor"));
       s.calibration(Model("calibration"));
       s.options(Options());
       v1::EmissionsPointRequest pt;
       pt.p3_Pa(7e5);
       pt.t3_K(600.0);
       s.points({pt});
     }},
    {"hector::v1::EmissionsReply",
     [](void* p) {
       auto& s = *static_cast<v1::EmissionsReply*>(p);
       s.header(Reply());
       s.status(St(v1::kOk, ""));
       v1::ZoneResult z;
       z.name("primary");
       z.T_K(2100.0);
       z.phi(0.9);
       v1::EmissionsPointResult r;
       r.status(St(v1::kInfeasible, "lean blow-out"));
       r.co_resolved(true);
       r.ei_nox_g_per_kg(8.5);
       r.zones({z, z});
       r.summary(Summary());
       s.points({r});
     }},
    {"hector::v1::EquilibriumRequest",
     [](void* p) {
       auto& s = *static_cast<v1::EquilibriumRequest*>(p);
       s.header(Header());
       s.thermo(Model("thermo"));
       s.options(Options());
       v1::EquilibriumPointRequest pt;
       pt.problem(v1::kProblemTP);
       pt.fuel("Jet-A(L)");
       pt.phi(0.9);
       pt.t_in_K(500.0);
       pt.t_K(2000.0);
       pt.p_atm(7.0);
       pt.species({"N2", "NO"});
       s.points({pt});
     }},
    {"hector::v1::EquilibriumReply",
     [](void* p) {
       auto& s = *static_cast<v1::EquilibriumReply*>(p);
       s.header(Reply());
       s.status(St(v1::kOk, ""));
       v1::EquilibriumPointResult r;
       r.status(St(v1::kNoConvergence, "no convergence in 200 iterations"));
       r.T_K(2100.0);
       r.species({"N2", "NO"});
       r.X({0.99, 0.01});
       r.summary(Summary());
       r.warm_start({2100.0, 3.5, -10.0});
       s.points({r});
     }},
    {"hector::v2::JobCommand",
     [](void* p) {
       auto& s = *static_cast<v2::JobCommand*>(p);
       s.header(Header());
       s.verb(v2::kJobSubmit);
       s.submission_id("sub-7");
       s.priority(3);
       s.bundle({0x00, 0xff, 0x10});
     }},
    {"hector::v2::JobCommandReply",
     [](void* p) {
       auto& s = *static_cast<v2::JobCommandReply*>(p);
       s.header(Reply());
       s.status(St(v1::kShuttingDown, "bye"));
       v2::JobInfo info;
       info.job("orchestrator-h-1-x/7");
       info.state(v2::kJobRunning);
       info.kind("sweep");
       info.started_at_ms(-1);
       s.jobs({info});
       s.chunk_index(1);
       s.chunk_count(3);
       s.payload_sha256(std::string(64, 'b'));
       s.chunk({0xde, 0xad});
     }},
    {"hector::v2::JobProgress",
     [](void* p) {
       auto& s = *static_cast<v2::JobProgress*>(p);
       s.job("orchestrator-h-1-x/7");
       v2::JobInfo info;
       info.job("orchestrator-h-1-x/7");
       info.state(v2::kJobFailed);
       info.failure("diverged");
       s.info(info);
       s.stage("study");
     }},
    {"hector::v2::JobPointEvent",
     [](void* p) {
       auto& s = *static_cast<v2::JobPointEvent*>(p);
       s.job("orchestrator-h-1-x/7");
       s.index(11);
       s.points_total(12);
       s.label("payload_kg=300 isa_dev_K=10");
       s.status("converged");
       s.fuel_burn_kg(61.5);
     }},
    {"hector::v1::NodeStatus",
     [](void* p) {
       auto& s = *static_cast<v1::NodeStatus*>(p);
       s.instance_id("trim-host-1-x");
       s.role("trim");
       s.host("host");
       s.pid(1234);
       s.state(v1::kNodeBusy);
       s.heartbeat_seq(9);
       s.heartbeat_unix_ns(1700000000123456789LL);
       s.load(0.5);
       s.requests_served(77);
     }},
    {"hector::v1::MissionProgress",
     [](void* p) {
       auto& s = *static_cast<v1::MissionProgress*>(p);
       s.orchestrator_instance("orch-1");
       s.run_id("run-7");
       s.mission("patm");
       s.segments_done(3);
       s.segments_total(10);
       s.fuel_burn_kg(12.5);
       s.state("running");
     }},
    {"hector::v1::MissionSegment",
     [](void* p) {
       auto& s = *static_cast<v1::MissionSegment*>(p);
       s.orchestrator_instance("orch-1");
       s.index(4);
       s.t_end_s(30.0);
       s.engine_power_W(200e3);
     }},
    {"hector::v1::ModelRequest",
     [](void* p) {
       auto& s = *static_cast<v1::ModelRequest*>(p);
       s.header(Header());
       s.model(Model("aircraft"));
     }},
    {"hector::v1::ModelReply",
     [](void* p) {
       auto& s = *static_cast<v1::ModelReply*>(p);
       s.header(Reply());
       s.status(St(v1::kUnknownModel, "no such hash"));
       s.model(Model("aircraft"));
       s.text("# proto-message: hector.doc.Aircraft\nname: \"bo105\"\n");
     }},
};

/// JSON of the sample after a CDR round trip through the registered TypeSupport.
OrderedJson ThroughCdr(const TopicType& type, eprosima::fastdds::dds::TypeSupport& ts,
                       void* sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(ts.get_serialized_size_provider(sample)());
  EXPECT_TRUE(ts.serialize(sample, &payload)) << type.type_name;
  void* copy = ts.create_data();
  EXPECT_TRUE(ts.deserialize(&payload, copy)) << type.type_name;
  auto j = type.to_json(copy);
  ts.delete_data(copy);
  return j;
}

TEST(TopicTypeRegistry, RegistersEveryTopicTypeOfTheIdl) {
  std::set<std::string> registered;
  for (const auto& t : TopicTypes()) registered.insert(t.type_name);
  std::set<std::string> expected;
  for (const auto& [name, keys] : kTopLevelKeys) expected.insert(name);
  EXPECT_EQ(registered, expected);
  EXPECT_NE(FindTopicType("hector::v1::NodeStatus"), nullptr);
  EXPECT_EQ(FindTopicType("hector::v1::Status"), nullptr);  // a nested type, not a topic type
  EXPECT_EQ(FindTopicType("std_msgs::msg::String"), nullptr);
}

TEST(TopicTypeRegistry, DefaultAndFilledSamplesRoundTripWithTheirIdlKeys) {
  for (const auto& type : TopicTypes()) {
    SCOPED_TRACE(type.type_name);
    ASSERT_EQ(kFill.count(type.type_name), 1u);
    auto ts = type.make_type_support();
    EXPECT_EQ(ts.get_type_name(), type.type_name);
    void* sample = ts.create_data();

    auto empty = type.to_json(sample);
    EXPECT_EQ(KeysOf(empty), kTopLevelKeys.at(type.type_name));
    EXPECT_EQ(ThroughCdr(type, ts, sample), empty);

    kFill.at(type.type_name)(sample);
    auto filled = type.to_json(sample);
    EXPECT_EQ(KeysOf(filled), kTopLevelKeys.at(type.type_name));
    EXPECT_NE(filled, empty);
    EXPECT_EQ(ThroughCdr(type, ts, sample), filled);
    if (filled.contains("header")) {
      const auto& h =
          filled["header"].contains("request") ? filled["header"]["request"] : filled["header"];
      EXPECT_EQ(KeysOf(h), kRequestHeaderKeys);
      EXPECT_EQ(h["request_id"], 42);
      EXPECT_EQ(h["target_instance"], "trim-a");
    }
    if (filled.contains("status") && filled["status"].is_object()) {  // JobPointEvent: a string
      EXPECT_EQ(KeysOf(filled["status"]), kStatusKeys);
    }
    ts.delete_data(sample);
  }
}

OrderedJson Filled(const std::string& type_name) {
  const auto* type = FindTopicType(type_name);
  EXPECT_NE(type, nullptr);
  auto ts = type->make_type_support();
  void* sample = ts.create_data();
  kFill.at(type_name)(sample);
  auto j = type->to_json(sample);
  ts.delete_data(sample);
  return j;
}

TEST(TopicTypeRegistry, NestedStructsSequencesAndEnumsPrintByName) {
  auto trim = Filled("hector::v1::TrimReply");
  ASSERT_EQ(trim["points"].size(), 1u);
  const auto& pt = trim["points"][0];
  EXPECT_EQ(KeysOf(pt),
            (Keys{"status", "airspeed_m_per_s", "total_power_W", "main_rotor_power_W",
                  "tail_rotor_power_W", "engine_power_W", "power_margin_W", "theta0_rad",
                  "theta1s_rad", "theta1c_rad", "theta0_tail_rad", "pitch_rad", "roll_rad",
                  "inflow_ratio", "converged", "iterations", "flags", "summary", "warm_start"}));
  EXPECT_EQ(pt["status"]["code"], "kNoConvergence");
  EXPECT_EQ(pt["converged"], false);
  EXPECT_EQ(pt["flags"], 5);
  EXPECT_EQ(KeysOf(pt["summary"]), kSummaryKeys);
  EXPECT_EQ(pt["summary"]["termination"], "kTerminationNoConvergence");
  EXPECT_EQ(pt["warm_start"], OrderedJson::array({1.0, 2.0}));
  EXPECT_EQ(trim["header"]["server_instance"], "trim-a");

  auto treq = Filled("hector::v1::TrimRequest");
  EXPECT_EQ(treq["inflow"], "kInflowPetersHe");
  EXPECT_EQ(treq["points"].size(), 2u);
  EXPECT_EQ(KeysOf(treq["options"]), (Keys{"max_iterations", "wall_time_cap_s", "tolerance"}));
  EXPECT_EQ(KeysOf(treq["aircraft"]), (Keys{"kind", "name", "sha256"}));

  auto engine = Filled("hector::v1::EngineReply");
  ASSERT_EQ(engine["points"][0]["components"].size(), 3u);
  EXPECT_EQ(KeysOf(engine["points"][0]["components"][0]),
            (Keys{"name", "corrected_speed", "corrected_flow_kg_per_s", "pressure_ratio",
                  "efficiency", "beta", "surge_margin"}));
  EXPECT_EQ(engine["status"]["code"], "kUnavailable");

  auto emissions = Filled("hector::v1::EmissionsReply");
  EXPECT_EQ(KeysOf(emissions["points"][0]["zones"][1]),
            (Keys{"name", "T_K", "phi", "residence_time_s"}));
  EXPECT_EQ(emissions["points"][0]["status"]["code"], "kInfeasible");

  auto eq_req = Filled("hector::v1::EquilibriumRequest");
  EXPECT_EQ(KeysOf(eq_req["points"][0]),
            (Keys{"problem", "fuel", "phi", "t_in_K", "t_K", "p_atm", "species", "warm_start"}));
  EXPECT_EQ(eq_req["points"][0]["problem"], "kProblemTP");
  auto eq = Filled("hector::v1::EquilibriumReply");
  EXPECT_EQ(KeysOf(eq["points"][0]), (Keys{"status", "T_K", "far", "species", "X", "converged",
                                           "iterations", "summary", "warm_start"}));
  EXPECT_EQ(eq["points"][0]["species"][1], "NO");

  auto command = Filled("hector::v2::JobCommand");
  EXPECT_EQ(command["verb"], "kJobSubmit");
  EXPECT_EQ(command["bundle"], "00ff10");  // octets as hex
  auto reply = Filled("hector::v2::JobCommandReply");
  EXPECT_EQ(reply["chunk"], "dead");
  EXPECT_EQ(reply["jobs"][0]["state"], "kJobRunning");
  EXPECT_EQ(reply["jobs"][0]["started_at_ms"], -1);
  EXPECT_EQ(Filled("hector::v2::JobProgress")["info"]["failure"], "diverged");

  auto status = Filled("hector::v1::NodeStatus");
  EXPECT_EQ(status["state"], "kNodeBusy");
  EXPECT_EQ(status["heartbeat_unix_ns"], 1700000000123456789LL);
  EXPECT_EQ(status["pid"], 1234);
}

TEST(TopicTypeRegistry, UnknownEnumValuesAndNonFiniteNumbersStayPrintable) {
  const auto* type = FindTopicType("hector::v1::TrimReply");
  ASSERT_NE(type, nullptr);
  v1::TrimReply reply;
  v1::Status st;
  st.code(static_cast<v1::StatusCode>(42));  // a peer with another interface
  reply.status(st);
  v1::TrimPointResult pt;
  pt.theta0_rad(std::nan(""));
  reply.points({pt});
  auto j = type->to_json(&reply);
  EXPECT_EQ(j["status"]["code"], "unknown(42)");
  EXPECT_TRUE(j["points"][0]["theta0_rad"].is_number_float());
  EXPECT_NE(j.dump().find("\"theta0_rad\":null"), std::string::npos) << j.dump();
}

TEST(TopicTypeRegistry, FieldPathsResolveKeysAndIndices) {
  auto trim = Filled("hector::v1::TrimReply");
  const auto* code = FindField(trim, "points.0.status.code");
  ASSERT_NE(code, nullptr);
  EXPECT_EQ(*code, "kNoConvergence");
  ASSERT_NE(FindField(trim, "header.request.run_id"), nullptr);
  EXPECT_EQ(*FindField(trim, "header.request.run_id"), "run-7");
  EXPECT_EQ(FindField(trim, "points.1"), nullptr);          // out of range
  EXPECT_EQ(FindField(trim, "points.x"), nullptr);          // not an index
  EXPECT_EQ(FindField(trim, "status.code.more"), nullptr);  // below a scalar

  const auto& reply_type = *FindTopicType("hector::v1::TrimReply");
  EXPECT_EQ(CheckFieldPath(reply_type, "points.0.status.code"), "");
  EXPECT_EQ(CheckFieldPath(reply_type, "header.server_instance"), "");
  auto bad = CheckFieldPath(reply_type, "header.nope");
  EXPECT_NE(bad.find("has no field 'nope'"), std::string::npos) << bad;
  EXPECT_NE(bad.find("server_instance"), std::string::npos) << bad;  // lists what exists
  EXPECT_NE(CheckFieldPath(reply_type, "points.status"), "");
  EXPECT_NE(CheckFieldPath(*FindTopicType("hector::v1::NodeStatus"), "pid.x"), "");
}

TEST(TopicRateWindow, PeriodStatisticsFromSortedSourceTimestamps) {
  // Four writers at 1 Hz, a quarter period apart, arriving out of order: 4 Hz.
  std::vector<std::int64_t> stamps;
  for (int i = 0; i < 21; ++i) stamps.push_back(1'000'000'000LL + i * 250'000'000LL);
  std::mt19937 rng(7);
  std::shuffle(stamps.begin(), stamps.end(), rng);
  RateWindow window(1000);
  EXPECT_FALSE(window.Compute().has_value());
  for (auto s : stamps) window.Add(s);
  auto st = window.Compute();
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->periods, 20u);
  EXPECT_NEAR(st->rate_hz, 4.0, 1e-9);
  EXPECT_NEAR(st->min_s, 0.25, 1e-9);
  EXPECT_NEAR(st->max_s, 0.25, 1e-9);
  EXPECT_NEAR(st->std_dev_s, 0.0, 1e-6);
  EXPECT_EQ(window.messages(), 21u);

  // The window keeps the newest N periods: after a 1 s gap, 2 periods of 0.5 s and 1 of 1 s.
  RateWindow small(3);
  for (std::int64_t t :
       {0LL, 100'000'000LL, 200'000'000LL, 1'200'000'000LL, 1'700'000'000LL, 2'200'000'000LL}) {
    small.Add(t);
  }
  auto s3 = small.Compute();
  ASSERT_TRUE(s3.has_value());
  EXPECT_EQ(s3->periods, 3u);
  EXPECT_NEAR(s3->mean_s, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(s3->min_s, 0.5, 1e-9);
  EXPECT_NEAR(s3->max_s, 1.0, 1e-9);
  EXPECT_NEAR(s3->std_dev_s, std::sqrt(2.0) / 6.0, 1e-9);
}

TEST(TopicEchoTruncation, LongArraysKeepTheirFirstElementsAndAMarkerAtEveryDepth) {
  auto marker = [](std::size_t n) { return "... " + std::to_string(n) + " more"; };
  OrderedJson v = OrderedJson::parse(
      R"({"short": [1, 2, 3], "exact": [1, 2, 3, 4], "long": [0, 1, 2, 3, 4, 5],
          "nested": {"points": [{"w": [9, 9, 9, 9, 9]}, {"w": []}, {"w": [1]}, {}, {}]},
          "text": "abcdefghijklmnop", "n": 1.5})");
  auto t = TruncateArrays(v, 4, marker);
  EXPECT_EQ(t["short"], v["short"]);
  EXPECT_EQ(t["exact"], v["exact"]);  // exactly the limit: untouched
  EXPECT_EQ(t["long"], OrderedJson::parse(R"([0, 1, 2, 3, "... 2 more"])"));
  ASSERT_EQ(t["nested"]["points"].size(), 5u);  // 4 kept + the marker
  EXPECT_EQ(t["nested"]["points"][4], "... 1 more");
  EXPECT_EQ(t["nested"]["points"][0]["w"], OrderedJson::parse(R"([9, 9, 9, 9, "... 1 more"])"));
  EXPECT_EQ(t["text"], v["text"]);  // strings are not arrays
  EXPECT_EQ(t["n"], 1.5);
  EXPECT_EQ(KeysOf(t), KeysOf(v));  // field order kept
  // Still one valid JSON document.
  EXPECT_EQ(OrderedJson::parse(t.dump()), t);
}

TEST(TopicEchoTruncation, ATrimRequestOfTwentyPointsShowsEightByDefault) {
  const auto* type = FindTopicType("hector::v1::TrimRequest");
  ASSERT_NE(type, nullptr);
  v1::TrimRequest r;
  r.points().resize(20);
  for (std::size_t k = 0; k < 20; ++k) r.points()[k].altitude_m(static_cast<double>(k));
  auto full = type->to_json(&r);
  auto cut = TruncateArrays(full, kEchoMaxArrayElements,
                            [](std::size_t n) { return "... " + std::to_string(n) + " more"; });
  ASSERT_EQ(cut["points"].size(), 9u);
  EXPECT_EQ(cut["points"][7]["altitude_m"], 7.0);
  EXPECT_EQ(cut["points"][8], "... 12 more");
  EXPECT_EQ(full["points"].size(), 20u);  // the input is not modified
}

TEST(TopicBwWindow, BytesAndMessagesPerSecondOverSourceTime) {
  BandwidthWindow w(10.0);
  EXPECT_FALSE(w.Compute().has_value());
  // 11 messages 100 ms apart, out of order, sizes 100 and 300 alternating.
  for (int i : {0, 2, 1, 3, 4, 5, 6, 7, 8, 10, 9}) {
    w.Add(1'000'000'000LL + i * 100'000'000LL, i % 2 == 0 ? 100 : 300);
  }
  auto s = w.Compute();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->messages, 11u);
  EXPECT_NEAR(s->span_s, 1.0, 1e-12);
  EXPECT_NEAR(s->messages_per_s, 10.0, 1e-9);
  EXPECT_NEAR(s->mean_bytes, (6 * 100.0 + 5 * 300.0) / 11.0, 1e-9);
  EXPECT_NEAR(s->bytes_per_s, s->mean_bytes * 10.0, 1e-9);
  EXPECT_EQ(s->min_bytes, 100u);
  EXPECT_EQ(s->max_bytes, 300u);
  EXPECT_EQ(w.messages(), 11u);
}

TEST(TopicBwWindow, OldMessagesLeaveTheWindow) {
  BandwidthWindow w(0.5);
  for (int i = 0; i <= 20; ++i) w.Add(i * 100'000'000LL, static_cast<std::size_t>(10 + i));
  auto s = w.Compute();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->messages, 6u);  // 1.5 s … 2.0 s
  EXPECT_EQ(s->min_bytes, 25u);
  EXPECT_EQ(s->max_bytes, 30u);
  EXPECT_NEAR(s->messages_per_s, 10.0, 1e-9);
  EXPECT_EQ(w.messages(), 21u);
  // Two messages of one timestamp give no rate.
  BandwidthWindow same(1.0);
  same.Add(5, 1);
  same.Add(5, 1);
  EXPECT_FALSE(same.Compute().has_value());
}

}  // namespace
}  // namespace hector::dds
