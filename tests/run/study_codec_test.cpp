// The study result codec (hector.doc.StudyResultMsg) loses nothing: every field of
// PerformanceStudy and of the structs it holds, each set to its own value (odd doubles: -0,
// subnormal, NaN with a payload, huge), comes back bit-identical, optionals set and unset alike;
// a study run on the real Bo 105 trim (in-process) through RunStudy survives the round trip
// bit for bit and does not depend on the concurrency. The engine's power available comes from
// a closed-form fake rating here, so the codec test does not move with the engine's limits.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "hector/common/sha256.hpp"
#include "mission_job.hpp"
#include "process.hpp"
#include "study_job.hpp"

namespace hector::job {
namespace {

using mission::CeilingValue;
using mission::HoverCeiling;
using mission::PerformanceCurve;
using mission::PerformancePoint;
using mission::PerformanceStudy;
using mission::PowerAvailable;
using mission::SpeedOptimum;

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// Distinct values for every field, with the awkward doubles among them.
struct Values {
  int k = 0;
  double D() {
    ++k;
    switch (k % 7) {
      case 0: return -0.0;
      case 1: return std::numeric_limits<double>::denorm_min() * k;
      case 2: return std::bit_cast<double>(0x7ff8000000000000ull | static_cast<std::uint64_t>(k));
      case 3: return 1e300 * k;
      default: return std::nextafter(k / 3.0, 1e9);
    }
  }
  int I() { return ++k; }
  std::string S() { return "s" + std::to_string(++k); }
  std::vector<double> V() { return {D(), D(), D()}; }
};

#define EXPECT_BITS(a, b) EXPECT_EQ(Bits(a), Bits(b)) << #a
#define EXPECT_OPT_BITS(a, b)                             \
  do {                                                    \
    ASSERT_EQ((a).has_value(), (b).has_value()) << #a;    \
    if ((a).has_value()) {                                \
      EXPECT_EQ(Bits(*(a)), Bits(*(b))) << #a;           \
    }                                                     \
  } while (0)

void ExpectVec(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(Bits(a[i]), Bits(b[i])) << i;
}

void ExpectSame(const CeilingValue& a, const CeilingValue& b) {
  EXPECT_OPT_BITS(a.altitude_m, b.altitude_m);
  EXPECT_EQ(a.limited_by, b.limited_by);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

void ExpectSame(const std::optional<SpeedOptimum>& a, const std::optional<SpeedOptimum>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_BITS(a->airspeed_kt, b->airspeed_kt);
  EXPECT_BITS(a->value, b->value);
  EXPECT_EQ(a->evaluations, b->evaluations);
  EXPECT_EQ(a->at_grid_edge, b->at_grid_edge);
}

void ExpectSame(const PerformanceStudy& a, const PerformanceStudy& b) {
  const auto &ra = a.request, &rb = b.request;
  ExpectVec(ra.gross_masses_kg, rb.gross_masses_kg);
  ExpectVec(ra.altitudes_m, rb.altitudes_m);
  EXPECT_BITS(ra.isa_dev_K, rb.isa_dev_K);
  ExpectVec(ra.speeds_kt, rb.speeds_kt);
  ExpectVec(ra.ceiling_isa_devs_K, rb.ceiling_isa_devs_K);
  EXPECT_BITS(ra.ige_skid_height_m, rb.ige_skid_height_m);
  EXPECT_EQ(ra.engine_count, rb.engine_count);
  EXPECT_BITS(ra.transmission_takeoff_per_engine_W, rb.transmission_takeoff_per_engine_W);
  EXPECT_BITS(ra.transmission_mcp_per_engine_W, rb.transmission_mcp_per_engine_W);
  EXPECT_EQ(ra.concurrency, rb.concurrency);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t i = 0; i < a.curves.size(); ++i) {
    const auto &x = a.curves[i], &y = b.curves[i];
    EXPECT_BITS(x.request.gross_mass_kg, y.request.gross_mass_kg);
    EXPECT_BITS(x.request.altitude_m, y.request.altitude_m);
    EXPECT_BITS(x.request.isa_dev_K, y.request.isa_dev_K);
    ExpectVec(x.request.speeds_kt, y.request.speeds_kt);
    EXPECT_BITS(x.request.search_tolerance_kt, y.request.search_tolerance_kt);
    EXPECT_EQ(x.request.max_search_evaluations, y.request.max_search_evaluations);
    EXPECT_EQ(x.request.power_limits, y.request.power_limits);
    EXPECT_BITS(x.request.transmission_mcp_per_engine_W, y.request.transmission_mcp_per_engine_W);
    EXPECT_BITS(x.request.max_speed_search_limit_kt, y.request.max_speed_search_limit_kt);
    EXPECT_BITS(x.request.climb_tolerance_m_per_s, y.request.climb_tolerance_m_per_s);
    ASSERT_EQ(x.points.size(), y.points.size());
    for (std::size_t j = 0; j < x.points.size(); ++j) {
      const auto &p = x.points[j], &q = y.points[j];
      EXPECT_BITS(p.airspeed_kt, q.airspeed_kt);
      EXPECT_BITS(p.total_power_kW, q.total_power_kW);
      EXPECT_BITS(p.engine_power_hp, q.engine_power_hp);
      EXPECT_BITS(p.fuel_flow_kg_per_h, q.fuel_flow_kg_per_h);
      EXPECT_BITS(p.specific_range_km_per_kg, q.specific_range_km_per_kg);
      EXPECT_EQ(p.feasible, q.feasible);
      EXPECT_EQ(p.flags, q.flags);
      EXPECT_EQ(p.reason, q.reason);
    }
    ExpectSame(x.vbe, y.vbe);
    ExpectSame(x.vbr, y.vbr);
    EXPECT_OPT_BITS(x.hover_fuel_flow_kg_per_h, y.hover_fuel_flow_kg_per_h);
    EXPECT_EQ(x.hover_reason, y.hover_reason);
    EXPECT_OPT_BITS(x.max_speed_kt, y.max_speed_kt);
    EXPECT_EQ(x.max_speed_limited_by, y.max_speed_limited_by);
    EXPECT_EQ(x.max_speed_reason, y.max_speed_reason);
    EXPECT_OPT_BITS(x.max_rate_of_climb_m_per_s, y.max_rate_of_climb_m_per_s);
    EXPECT_EQ(x.rate_of_climb_reason, y.rate_of_climb_reason);
    ASSERT_EQ(x.mcp_at_vbe.has_value(), y.mcp_at_vbe.has_value());
    if (x.mcp_at_vbe) {
      EXPECT_EQ(x.mcp_at_vbe->ok, y.mcp_at_vbe->ok);
      EXPECT_EQ(x.mcp_at_vbe->message, y.mcp_at_vbe->message);
      EXPECT_BITS(x.mcp_at_vbe->total_W, y.mcp_at_vbe->total_W);
      EXPECT_EQ(x.mcp_at_vbe->limited_by, y.mcp_at_vbe->limited_by);
    }
  }
  ASSERT_EQ(a.ceilings.size(), b.ceilings.size());
  for (std::size_t i = 0; i < a.ceilings.size(); ++i) {
    const auto &x = a.ceilings[i], &y = b.ceilings[i];
    EXPECT_BITS(x.request.gross_mass_kg, y.request.gross_mass_kg);
    EXPECT_BITS(x.request.isa_dev_K, y.request.isa_dev_K);
    EXPECT_BITS(x.request.ige_skid_height_m, y.request.ige_skid_height_m);
    EXPECT_BITS(x.request.max_altitude_m, y.request.max_altitude_m);
    EXPECT_BITS(x.request.tolerance_m, y.request.tolerance_m);
    EXPECT_EQ(x.request.max_evaluations, y.request.max_evaluations);
    ExpectSame(x.oge, y.oge);
    ExpectSame(x.ige, y.ige);
    ExpectSame(x.oge_power_minus5, y.oge_power_minus5);
    ExpectSame(x.oge_power_plus5, y.oge_power_plus5);
    ExpectSame(x.ige_power_minus5, y.ige_power_minus5);
    ExpectSame(x.ige_power_plus5, y.ige_power_plus5);
    EXPECT_EQ(x.limited_by, y.limited_by);
  }
}

PerformanceStudy EveryFieldSet(bool with_optionals) {
  Values v;
  PerformanceStudy s;
  auto& r = s.request;
  r.gross_masses_kg = v.V();
  r.altitudes_m = v.V();
  r.isa_dev_K = v.D();
  r.speeds_kt = v.V();
  r.ceiling_isa_devs_K = v.V();
  r.ige_skid_height_m = v.D();
  r.engine_count = v.I();
  r.transmission_takeoff_per_engine_W = v.D();
  r.transmission_mcp_per_engine_W = v.D();
  r.concurrency = v.I();
  for (int i = 0; i < 2; ++i) {
    PerformanceCurve c;
    c.request.gross_mass_kg = v.D();
    c.request.altitude_m = v.D();
    c.request.isa_dev_K = v.D();
    c.request.speeds_kt = v.V();
    c.request.search_tolerance_kt = v.D();
    c.request.max_search_evaluations = v.I();
    c.request.power_limits = i == 0;
    c.request.transmission_mcp_per_engine_W = v.D();
    c.request.max_speed_search_limit_kt = v.D();
    c.request.climb_tolerance_m_per_s = v.D();
    for (int j = 0; j < 3; ++j) {
      PerformancePoint p;
      p.airspeed_kt = v.D();
      p.total_power_kW = v.D();
      p.engine_power_hp = v.D();
      p.fuel_flow_kg_per_h = v.D();
      p.specific_range_km_per_kg = v.D();
      p.feasible = j % 2 == 0;
      p.flags = static_cast<std::uint32_t>(v.I()) | 0x80000000u;
      p.reason = v.S();
      c.points.push_back(p);
    }
    if (with_optionals) {
      c.vbe = SpeedOptimum{v.D(), v.D(), v.I(), true};
      c.vbr = SpeedOptimum{v.D(), v.D(), v.I(), false};
      c.hover_fuel_flow_kg_per_h = v.D();
      c.max_speed_kt = v.D();
      c.max_rate_of_climb_m_per_s = v.D();
      c.mcp_at_vbe = PowerAvailable{true, v.S(), v.D(), v.S()};
    }
    c.hover_reason = v.S();
    c.max_speed_limited_by = v.S();
    c.max_speed_reason = v.S();
    c.rate_of_climb_reason = v.S();
    s.curves.push_back(c);
  }
  for (int i = 0; i < 2; ++i) {
    HoverCeiling h;
    h.request.gross_mass_kg = v.D();
    h.request.isa_dev_K = v.D();
    h.request.ige_skid_height_m = v.D();
    h.request.max_altitude_m = v.D();
    h.request.tolerance_m = v.D();
    h.request.max_evaluations = v.I();
    for (CeilingValue* c : {&h.oge, &h.ige, &h.oge_power_minus5, &h.oge_power_plus5,
                            &h.ige_power_minus5, &h.ige_power_plus5}) {
      if (with_optionals) c->altitude_m = v.D();
      c->limited_by = v.S();
      c->reason = v.S();
      c->evaluations = v.I();
    }
    h.limited_by = v.S();
    s.ceilings.push_back(h);
  }
  return s;
}

TEST(StudyCodec, EveryFieldComesBackBitIdentical) {
  for (bool optionals : {true, false}) {
    StudyResult r;
    r.kind = kPerformanceStudyKind;
    r.name = "every-field";
    r.performance = EveryFieldSet(optionals);
    r.provenance.strings["services"] = "dds";
    r.provenance.numbers["resent_requests"] = 2.0;
    r.provenance.services.push_back({"trim", "trim-a", 7, 9});
    r.provenance.trim_counters = {11, 13, 4};
    const auto back = ParseStudyResult(SerializeStudyResult(r));
    EXPECT_EQ(back.kind, r.kind);
    EXPECT_EQ(back.name, r.name);
    ASSERT_TRUE(back.performance.has_value());
    ExpectSame(*r.performance, *back.performance);
    EXPECT_EQ(back.provenance.strings, r.provenance.strings);
    EXPECT_EQ(back.provenance.numbers, r.provenance.numbers);
    ASSERT_EQ(back.provenance.services.size(), 1u);
    EXPECT_EQ(back.provenance.services[0].instance_id, "trim-a");
    EXPECT_EQ(back.provenance.trim_counters.max_in_flight, 4u);
  }
}

TEST(StudyCodec, RejectsBytesThatAreNotAStudyResult) {
  EXPECT_THROW(ParseStudyResult("not a result"), std::runtime_error);
  EXPECT_THROW(ParseStudyResult(""), std::runtime_error);
  StudyResult kind_only;
  kind_only.kind = kPerformanceStudyKind;  // no study member
  EXPECT_THROW(ParseStudyResult(SerializeStudyResult(kind_only)), std::runtime_error);
}

/// The engine port with a fake take-off / max-continuous rating (a linear lapse with altitude),
/// so the study's maximum speed, climb and ceilings run on the real trim.
class RatedEngine final : public mission::EnginePort {
 public:
  explicit RatedEngine(mission::EnginePort& inner) : inner_(inner) {}
  std::future<std::vector<mission::EngineAnswer>> Submit(std::vector<mission::EngineQuery> q) override {
    return inner_.Submit(std::move(q));
  }
  std::future<std::vector<mission::RatingAnswer>> SubmitRating(
      std::vector<mission::RatingQuery> queries) override {
    std::vector<mission::RatingAnswer> out;
    for (const auto& q : queries) {
      mission::RatingAnswer a;
      a.ok = true;
      const double sl = q.rating == "take-off" ? 310e3 : 285e3;
      a.shaft_power_W = sl * (1.0 - q.altitude_m / 15000.0) * (1.0 - 0.004 * q.isa_dev_K);
      a.limiting = "tot";
      out.push_back(a);
    }
    std::promise<std::vector<mission::RatingAnswer>> p;
    p.set_value(std::move(out));
    return p.get_future();
  }
  mission::PortCounters counters() const override { return inner_.counters(); }

 private:
  mission::EnginePort& inner_;
};

StudyResult RunSmallStudy(int concurrency) {
  const std::string text =
      "# proto-message: hector.doc.PerformanceStudy\n"
      "header { kind: \"performance-study\" name: \"codec\" version: 1 provenance { source: \"test\" } }\n"
      "aircraft: \"" + test::SourcePath("data/aircraft/bo105.textproto") + "\"\n"
      "gross_masses_kg: [2000, 2400]\n"
      "speeds { min_kt: 40 step_kt: 20 max_kt: 140 }\n"
      "ceiling_isa_devs_K: [0]\n"
      "concurrency: " + std::to_string(concurrency) + "\n";
  const auto bundle = BuildStudyBundle("<flags>", text, "run-codec");
  const auto study = LoadStudy(bundle);
  auto trim = MakeInProcessTrimPort(study.aircraft, study.aircraft_ref);
  auto engine = MakeInProcessEnginePort(study.engine, study.engine_ref);
  RatedEngine rated(*engine);
  return RunStudy(study, {trim.get(), &rated, nullptr});
}

TEST(StudyCodec, ARealStudyRoundTripsAndDoesNotDependOnConcurrency) {
  const auto serial = RunSmallStudy(1);
  ASSERT_TRUE(serial.performance.has_value());
  const auto& s = *serial.performance;
  ASSERT_EQ(s.curves.size(), 2u);
  ASSERT_EQ(s.ceilings.size(), 2u);
  EXPECT_TRUE(s.curves[0].vbe.has_value());
  EXPECT_TRUE(s.curves[0].max_speed_kt.has_value()) << s.curves[0].max_speed_reason;
  EXPECT_TRUE(s.ceilings[0].oge.altitude_m.has_value()) << s.ceilings[0].oge.reason;
  const auto back = ParseStudyResult(SerializeStudyResult(serial));
  ExpectSame(s, *back.performance);
  const auto parallel = RunSmallStudy(4);
  // The request records the concurrency; everything computed is the same to the bit.
  auto p = *parallel.performance;
  EXPECT_EQ(p.request.concurrency, 4);
  p.request.concurrency = s.request.concurrency;
  ExpectSame(s, p);
}

}  // namespace
}  // namespace hector::job
