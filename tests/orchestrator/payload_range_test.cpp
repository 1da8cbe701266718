// The payload-range study (issue 14 item 3) against fake ports with an analytic fuel flow:
//   trim   P(V, m) = c0 + ci (m / m0)^2 / sqrt(V^2 + vh^2) + c V^3 (all engines, split equally),
//   engine Wf = w0 + k P (one engine),
// so every mission's fuel is the loop's integral of a closed-form rate. Checked:
//  - the secant hits the fuel: burn + reserve = F to 1e-6 relative for every point, and the
//    point's mission re-run as an ordinary mission (the loop's own guess and fixed point) ends
//    at take-off fuel F;
//  - the corners are where the mass model puts them: OW 2200 kg (the paper) has no
//    fuel-capacity corner and every point is MTOW-limited; OW 1397 kg (the build-up) has the
//    corner at payload MTOW - OW - usable = 647 kg with F = usable and take-off mass = MTOW;
//  - the maximum payload is the payload whose shortest mission burns all its fuel;
//  - a payload above it is a result with its reason; a bad request throws.
#include "hector/mission/payload_range.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <future>

#include "hector/common/errors.hpp"
#include "hector/mission/segmenter.hpp"

namespace hector::mission {
namespace {

struct Model {
  double c0_W = 100e3;
  double ci_W_m_per_s = 2.76e6;
  double m0_kg = 2000.0;
  double vh_m_per_s = 10.0;
  double c_W_s3_per_m3 = 0.9;
  double w0_kg_per_s = 0.004;
  double k_kg_per_J = 8.0e-8;
  double P(double v, double m) const {
    return c0_W +
           ci_W_m_per_s * (m / m0_kg) * (m / m0_kg) / std::sqrt(v * v + vh_m_per_s * vh_m_per_s) +
           c_W_s3_per_m3 * v * v * v;
  }
};

class Trim final : public TrimPort {
 public:
  explicit Trim(const Model& m) : m_(m) {}
  std::future<std::vector<TrimAnswer>> Submit(std::vector<TrimQuery> q) override {
    std::vector<TrimAnswer> out;
    for (const auto& x : q) {
      TrimAnswer t;
      t.ok = t.converged = true;
      t.total_power_W = m_.P(x.airspeed_m_per_s, x.gross_mass_kg);
      t.engine_power_W = {t.total_power_W / 2, t.total_power_W / 2};
      t.power_margin_W = 2e6 - t.total_power_W;
      out.push_back(t);
    }
    counters_.requests++;
    counters_.points += q.size();
    std::promise<std::vector<TrimAnswer>> p;
    p.set_value(out);
    return p.get_future();
  }
  PortCounters counters() const override { return counters_; }

 private:
  Model m_;
  PortCounters counters_;
};

class Engine final : public EnginePort {
 public:
  explicit Engine(const Model& m) : m_(m) {}
  std::future<std::vector<EngineAnswer>> Submit(std::vector<EngineQuery> q) override {
    std::vector<EngineAnswer> out;
    for (const auto& x : q) {
      EngineAnswer e;
      e.ok = e.converged = true;
      e.fuel_flow_kg_per_s = m_.w0_kg_per_s + m_.k_kg_per_J * x.shaft_power_W;
      e.sfc_kg_per_J = e.fuel_flow_kg_per_s / std::max(x.shaft_power_W, 1.0);
      out.push_back(e);
    }
    counters_.requests++;
    counters_.points += q.size();
    std::promise<std::vector<EngineAnswer>> p;
    p.set_value(out);
    return p.get_future();
  }
  PortCounters counters() const override { return counters_; }

 private:
  Model m_;
  PortCounters counters_;
};

AircraftLimits Limits(double ow_kg) {
  AircraftLimits a;
  a.operating_mass_kg = ow_kg;
  a.max_takeoff_mass_kg = 2500.0;
  a.usable_fuel_kg = 456.0;
  a.engine_count = 2;
  a.power_available_per_engine_W = 1e6;
  a.design_power_per_engine_W = 311e3;
  return a;
}

PayloadRangeRequest Request(const std::string& name, double ow_kg) {
  PayloadRangeRequest r;
  r.mass_model = name;
  r.aircraft = Limits(ow_kg);
  return r;
}

struct Fixture {
  Model model;
  Trim trim{model};
  Engine engine{model};
  MissionPorts ports() { return {&trim, &engine, nullptr}; }
};

/// The point's mission as an ordinary mission: the loop's FOCA guess and its fixed point.
MissionResult Rerun(Fixture& f, const PayloadRangeRequest& r, const PayloadRangePoint& p) {
  MissionRunOptions o;
  o.aircraft = r.aircraft;
  o.reserve = p.mission.reserve;
  o.tolerance = 1e-9;
  o.max_iterations = 40;
  o.evaluate_emissions = false;
  return RunMission(p.mission.name, SegmentMission(p.mission), f.ports(), o);
}

void ExpectFuelHit(Fixture& f, const PayloadRangeRequest& r, const PayloadRange& s) {
  for (const auto& p : s.points) {
    ASSERT_TRUE(p.converged) << p.payload_kg << ": " << p.reason;
    const double need = p.fuel_burn_kg + p.reserve_kg;
    EXPECT_LE(std::abs(need - p.fuel_kg) / need, 1e-6) << p.payload_kg;
    EXPECT_LE(std::abs(p.residual), 1e-6);
    EXPECT_GE(p.secant_iterations, 1);
    EXPECT_LE(p.secant_iterations, r.max_secant_iterations + 1);
    const auto again = Rerun(f, r, p);
    ASSERT_EQ(again.status, MissionStatus::kConverged) << again.message;
    EXPECT_NEAR(again.takeoff_fuel_kg, p.fuel_kg, 1e-6 * p.fuel_kg) << p.payload_kg;
    EXPECT_NEAR(again.range_km, p.range_km, 1e-9 * p.range_km);
    EXPECT_NEAR(again.takeoff_mass_kg, p.takeoff_mass_kg, 1e-6 * p.takeoff_mass_kg);
  }
}

const PayloadRangePoint* Corner(const PayloadRange& s, const std::string& name) {
  for (const auto& p : s.points) {
    if (p.corner == name) return &p;
  }
  return nullptr;
}

TEST(PayloadRange, PaperMassModelIsMtowLimitedOnly) {
  Fixture f;
  auto r = Request("paper", 2200.0);
  const auto s = RunPayloadRange(f.ports(), r);
  ASSERT_TRUE(s.converged) << s.message;
  EXPECT_FALSE(s.fuel_capacity_corner_payload_kg.has_value());
  EXPECT_EQ(Corner(s, "fuel_capacity"), nullptr);
  ASSERT_NE(Corner(s, "zero_payload"), nullptr);
  ASSERT_NE(Corner(s, "max_payload"), nullptr);
  // 11 payloads from 0 to the maximum (both ends are corners).
  EXPECT_EQ(s.points.size(), 11u);
  for (const auto& p : s.points) {
    EXPECT_EQ(p.limited_by, "mtow") << p.payload_kg;
    EXPECT_DOUBLE_EQ(p.takeoff_mass_kg, 2500.0);
    EXPECT_NEAR(p.fuel_kg, 2500.0 - 2200.0 - p.payload_kg, 1e-9);
  }
  ExpectFuelHit(f, r, s);
  for (size_t i = 1; i < s.points.size(); ++i) {
    EXPECT_LT(s.points[i].range_km, s.points[i - 1].range_km);
  }
  EXPECT_DOUBLE_EQ(s.max_range_km, Corner(s, "zero_payload")->range_km);
}

TEST(PayloadRange, BuildUpMassModelHasTheFuelCapacityCorner) {
  Fixture f;
  auto r = Request("flight-manual", 1397.0);
  r.payload_step_kg = 200.0;
  const auto s = RunPayloadRange(f.ports(), r);
  ASSERT_TRUE(s.converged) << s.message;
  ASSERT_TRUE(s.fuel_capacity_corner_payload_kg.has_value());
  EXPECT_DOUBLE_EQ(*s.fuel_capacity_corner_payload_kg, 2500.0 - 1397.0 - 456.0);
  const auto* c = Corner(s, "fuel_capacity");
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->payload_kg, 647.0);
  EXPECT_DOUBLE_EQ(c->fuel_kg, 456.0);
  EXPECT_DOUBLE_EQ(c->takeoff_mass_kg, 2500.0);
  EXPECT_EQ(c->limited_by, "fuel_capacity");
  for (const auto& p : s.points) {
    // Below the corner the tank limits (F = usable, lighter take-off); above it MTOW does.
    if (p.payload_kg <= 647.0) {
      EXPECT_EQ(p.limited_by, "fuel_capacity") << p.payload_kg;
      EXPECT_DOUBLE_EQ(p.fuel_kg, 456.0);
      EXPECT_NEAR(p.takeoff_mass_kg, 1397.0 + 456.0 + p.payload_kg, 1e-9);
    } else {
      EXPECT_EQ(p.limited_by, "mtow") << p.payload_kg;
      EXPECT_DOUBLE_EQ(p.takeoff_mass_kg, 2500.0);
    }
  }
  ExpectFuelHit(f, r, s);
  // Payload steps 0, 200, ..., 1000 below the maximum, plus the corners 647 and the maximum.
  EXPECT_EQ(s.points.front().payload_kg, 0.0);
  EXPECT_EQ(s.points.size(), 6u + 2u);
  for (size_t i = 1; i < s.points.size(); ++i) {
    EXPECT_LT(s.points[i].range_km, s.points[i - 1].range_km);
  }
}

TEST(PayloadRange, MaximumPayloadFliesTheShortestMission) {
  Fixture f;
  auto r = Request("paper", 2200.0);
  r.payloads_kg = {100.0};
  const auto s = RunPayloadRange(f.ports(), r);
  const auto* m = Corner(s, "max_payload");
  ASSERT_NE(m, nullptr);
  ASSERT_TRUE(m->converged) << m->reason;
  EXPECT_DOUBLE_EQ(m->payload_kg, s.max_payload_kg);
  // Its cruise leg is the shortest one: range = the climb and descent tracks + min_cruise_leg_m.
  const double kt = 1852.0 / 3600.0;
  EXPECT_NEAR(m->range_km * 1000.0,
              MinimumCruiseDistance_m(r, m->climb_speed_kt * kt, m->cruise_speed_kt * kt), 1e-3);
  // and it burns the fuel: F = MTOW - OW - payload.
  EXPECT_LE(std::abs(m->fuel_burn_kg + m->reserve_kg - m->fuel_kg) / m->fuel_kg, 1e-6);
}

TEST(PayloadRange, ReserveIsCarriedNotBurnt) {
  Fixture f;
  auto r = Request("paper", 2200.0);
  r.reserve_kg = 20.0;
  r.payloads_kg = {50.0};
  const auto s = RunPayloadRange(f.ports(), r);
  const auto& p = s.points.at(1);  // 0 (corner), 50, max payload
  ASSERT_DOUBLE_EQ(p.payload_kg, 50.0);
  ASSERT_TRUE(p.converged) << p.reason;
  EXPECT_NEAR(p.fuel_burn_kg, p.fuel_kg - 20.0, 1e-6 * p.fuel_kg);
  EXPECT_EQ(p.mission.reserve.kind, ReservePolicy::Kind::kFixed);
  EXPECT_DOUBLE_EQ(p.mission.reserve.value, 20.0);
  ExpectFuelHit(f, r, s);
}

TEST(PayloadRange, PayloadAboveTheMaximumIsAResultWithItsReason) {
  Fixture f;
  auto r = Request("paper", 2200.0);
  r.payloads_kg = {0.0};
  const double max_kg = RunPayloadRange(f.ports(), r).max_payload_kg;
  ASSERT_GT(max_kg, 0.0);
  r.payloads_kg = {max_kg + 1.0, 0.5 * (max_kg + 300.0)};  // both below MTOW - OW
  const auto s = RunPayloadRange(f.ports(), r);
  EXPECT_DOUBLE_EQ(s.max_payload_kg, max_kg);
  EXPECT_FALSE(s.converged);
  int above = 0;
  for (const auto& p : s.points) {
    if (p.payload_kg <= max_kg) {
      EXPECT_TRUE(p.converged) << p.reason;
      continue;
    }
    ++above;
    EXPECT_FALSE(p.converged);
    EXPECT_NE(p.reason.find("payload above the maximum"), std::string::npos) << p.reason;
  }
  EXPECT_EQ(above, 2);
}

TEST(PayloadRange, CruiseStepIsTheMissionsOwn) {
  Fixture f;
  auto r = Request("paper", 2200.0);
  r.payloads_kg = {0.0};
  r.cruise_time_step_s = 120.0;
  const auto s = RunPayloadRange(f.ports(), r);
  const auto& m = s.points.front().mission;
  double cruise_step = 0.0;
  for (const auto& t : m.tasks) {
    if (std::holds_alternative<CruiseTask>(t.data)) {
      cruise_step = t.time_step_s;
    } else {
      EXPECT_DOUBLE_EQ(t.time_step_s, 0.0) << t.label;
    }
  }
  ASSERT_GT(cruise_step, 0.0);
  // The cruise is cut into n equal segments of the mission's own cruise step, n within one of
  // the cruise time over the requested step (n is fixed at the secant's first iterate); every
  // other element at the mission's 5 s.
  std::vector<double> cruise;
  for (const auto& seg : SegmentMission(m).segments) {
    if (seg.kind == SegmentKind::kCruise) {
      cruise.push_back(seg.duration_s());
    } else {
      EXPECT_LE(seg.duration_s(), 5.0 + 1e-9);
    }
  }
  const int n = static_cast<int>(cruise.size());
  ASSERT_GT(n, 1);
  double cruise_s = 0.0;
  for (int i = 0; i < n; ++i) {
    cruise_s += cruise[static_cast<size_t>(i)];
    // Equal segments; the last one no sliver (it is short by the step's 1e-6 margin only).
    if (i + 1 < n) {
      EXPECT_NEAR(cruise[static_cast<size_t>(i)], cruise_step, 1e-9);
    } else {
      EXPECT_LE(cruise.back(), cruise_step + 1e-9);
      EXPECT_GT(cruise.back(), 0.5 * cruise_step);
    }
  }
  EXPECT_LE(std::abs(n - cruise_s / r.cruise_time_step_s), 1.0);
}

TEST(PayloadRange, BadRequestThrows) {
  Fixture f;
  auto r = Request("paper", 2200.0);
  r.payloads_kg = {-1.0};
  EXPECT_THROW(RunPayloadRange(f.ports(), r), ConfigError);
  r = Request("paper", 2600.0);  // OW above MTOW
  EXPECT_THROW(RunPayloadRange(f.ports(), r), ConfigError);
  r = Request("paper", 2200.0);
  EXPECT_THROW(RunPayloadRange({&f.trim, nullptr, nullptr}, r), ConfigError);
}

}  // namespace
}  // namespace hector::mission
