// Issue 17, bad-input table: every request type and every model command, fed NaN, ±Inf, negative,
// zero, huge, empty and wrong-kind values, answers each with a kBadRequest point (service
// adapters, the code hector-trim / -engine / -emissions and `--in-process` run) or exit 1 or 2
// (CLI) with a message naming the field, the value and the rule — never a crash, never a
// converged point with a non-finite number.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "emissions_wire.hpp"
#include "engine_wire.hpp"
#include "equilibrium_wire.hpp"
#include "hector/common/input_check.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "process.hpp"
#include "trim_wire.hpp"

namespace hector::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadValue {
  double value;
  const char* text;  // as the message prints it
};

// The values every numeric field is tried with; a field whose rule admits one of them (0 for an
// altitude, -1 for an ISA deviation) lists it in `valid` and it is skipped.
const std::vector<BadValue>& BadValues() {
  static const std::vector<BadValue> v = {{kNaN, "nan"},  {kInf, "inf"},      {-kInf, "-inf"},
                                          {-1.0, "-1"},   {-1e9, "-1000000000"}, {0.0, "0"},
                                          {1e308, "1e+308"}};
  return v;
}

struct Field {
  const char* name;
  std::vector<double> valid;  // bad values this field accepts
};

bool Admits(const Field& f, double v) {
  for (double ok : f.valid) {
    if (ok == v) return true;
  }
  return false;
}

// The point's status must be kBadRequest with "points[0].<field>: value <v> violates: <rule>".
void ExpectBadRequest(const v1::Status& s, const std::string& field, const std::string& value,
                      const std::string& context) {
  EXPECT_EQ(s.code(), v1::kBadRequest) << context << ": " << s.message();
  const std::string expected = "points[0]." + field + ": value " + value + " violates: ";
  EXPECT_NE(s.message().find(expected), std::string::npos)
      << context << ": expected '" << expected << "…' in: " << s.message();
  EXPECT_EQ(s.message().find("point 0: point"), std::string::npos) << s.message();
}

TEST(BadInput, TrimRequestEveryFieldAndValue) {
  auto loaded = trim::LoadAircraftModel(SourcePath("data/aircraft/bo105.textproto"));
  ASSERT_TRUE(loaded.aircraft);
  const std::vector<Field> fields = {
      {"airspeed_m_per_s", {0.0}},  {"altitude_m", {0.0, -1.0}},     {"isa_dev_K", {0.0, -1.0}},
      {"gross_mass_kg", {}},        {"climb_rate_m_per_s", {0.0, -1.0}},   {"turn_rate_rad_per_s", {0.0, -1.0}},
      {"height_agl_m", {0.0, -1.0, -1e9}}};
  auto set = [](v1::TrimPointRequest& p, const std::string& f, double v) {
    if (f == "airspeed_m_per_s") p.airspeed_m_per_s(v);
    if (f == "altitude_m") p.altitude_m(v);
    if (f == "isa_dev_K") p.isa_dev_K(v);
    if (f == "gross_mass_kg") p.gross_mass_kg(v);
    if (f == "climb_rate_m_per_s") p.climb_rate_m_per_s(v);
    if (f == "turn_rate_rad_per_s") p.turn_rate_rad_per_s(v);
    if (f == "height_agl_m") p.height_agl_m(v);
  };
  for (const auto& f : fields) {
    for (const auto& bad : BadValues()) {
      if (Admits(f, bad.value)) continue;
      v1::TrimRequest request;
      request.inflow(v1::kInflowSkewed);
      v1::TrimPointRequest p;
      p.airspeed_m_per_s(30.0);
      p.gross_mass_kg(2200.0);
      p.height_agl_m(-1.0);
      set(p, f.name, bad.value);
      request.points().push_back(p);
      v1::TrimReply reply;
      const Status status = trim::SolveTrimBatch(*loaded.aircraft, request, reply);
      ASSERT_EQ(reply.points().size(), 1u);
      EXPECT_EQ(status.code, StatusCode::kBadRequest);
      ExpectBadRequest(reply.points()[0].status(), f.name, bad.text,
                       std::string("trim ") + f.name + "=" + bad.text);
      EXPECT_FALSE(reply.points()[0].converged());
    }
  }
  // Wrong kind: a warm start that is not the six controls of a trim result.
  v1::TrimRequest request;
  v1::TrimPointRequest p;
  p.airspeed_m_per_s(30.0);
  p.gross_mass_kg(2200.0);
  p.height_agl_m(-1.0);
  p.warm_start({1.0, 2.0});
  request.points().push_back(p);
  v1::TrimReply reply;
  trim::SolveTrimBatch(*loaded.aircraft, request, reply);
  ExpectBadRequest(reply.points()[0].status(), "warm_start", "2 values", "trim warm_start");
  // Duplicated points are each answered, identically.
  request.points()[0].warm_start({});
  request.points().push_back(request.points()[0]);
  trim::SolveTrimBatch(*loaded.aircraft, request, reply);
  ASSERT_EQ(reply.points().size(), 2u);
  EXPECT_TRUE(reply.points()[0].converged());
  EXPECT_EQ(reply.points()[0].total_power_W(), reply.points()[1].total_power_W());
}

TEST(BadInput, EngineRequestsEveryFieldAndValue) {
  auto loaded = engine::LoadEngineModel(SourcePath("data/engines/allison-250-c20b.textproto"));
  ASSERT_TRUE(loaded.engine);
  const std::vector<Field> fields = {{"shaft_power_W", {}},
                                     {"altitude_m", {0.0, -1.0}},
                                     {"mach", {0.0}},
                                     {"isa_dev_K", {0.0, -1.0}}};
  for (const auto& f : fields) {
    for (const auto& bad : BadValues()) {
      if (Admits(f, bad.value)) continue;
      const std::string field = f.name;
      v1::EnginePointRequest p;
      p.shaft_power_W(150e3);
      if (field == "shaft_power_W") p.shaft_power_W(bad.value);
      if (field == "altitude_m") p.altitude_m(bad.value);
      if (field == "mach") p.mach(bad.value);
      if (field == "isa_dev_K") p.isa_dev_K(bad.value);
      v1::EngineRequest request;
      request.points().push_back(p);
      v1::EngineReply reply;
      engine::SolveEngineBatch(*loaded.engine, request, reply);
      ASSERT_EQ(reply.points().size(), 1u);
      ExpectBadRequest(reply.points()[0].status(), field, bad.text, "engine " + field);
      EXPECT_FALSE(reply.points()[0].converged());
      if (field == "shaft_power_W") continue;  // a rating request has no power
      v1::EngineRatingPoint r;
      r.rating("take-off");
      r.altitude_m(field == "altitude_m" ? bad.value : 0.0);
      r.mach(field == "mach" ? bad.value : 0.0);
      r.isa_dev_K(field == "isa_dev_K" ? bad.value : 0.0);
      v1::EngineRatingRequest rating;
      rating.points().push_back(r);
      v1::EngineRatingReply rating_reply;
      engine::SolveRatingBatch(*loaded.engine, rating, rating_reply);
      ExpectBadRequest(rating_reply.points()[0].status(), field, bad.text, "rating " + field);
    }
  }
  v1::EngineRatingPoint r;
  r.rating("");
  v1::EngineRatingRequest rating;
  rating.points().push_back(r);
  v1::EngineRatingReply rating_reply;
  engine::SolveRatingBatch(*loaded.engine, rating, rating_reply);
  ExpectBadRequest(rating_reply.points()[0].status(), "rating", "\"\"", "rating name");
  v1::EnginePointRequest p;
  p.shaft_power_W(150e3);
  p.warm_start({1.0});
  v1::EngineRequest request;
  request.points().push_back(p);
  v1::EngineReply reply;
  engine::SolveEngineBatch(*loaded.engine, request, reply);
  ExpectBadRequest(reply.points()[0].status(), "warm_start", "1 values", "engine warm_start");
}

TEST(BadInput, EmissionsRequestEveryFieldAndValue) {
  auto loaded = emissions::LoadCombustor(SourcePath("data/combustors/allison-250-c20b.textproto"));
  ASSERT_TRUE(loaded.model);
  const std::vector<std::string> fields = {"p3_Pa", "t3_K", "w3_kg_per_s", "fuel_flow_kg_per_s"};
  std::vector<BadValue> values = BadValues();
  values.push_back({16.0, "16"});  // a combustor at 16 Pa
  for (const auto& field : fields) {
    for (const auto& bad : values) {
      if (field != "p3_Pa" && bad.value == 16.0) continue;
      v1::EmissionsPointRequest p;
      p.p3_Pa(field == "p3_Pa" ? bad.value : 5.0e5);
      p.t3_K(field == "t3_K" ? bad.value : 500.0);
      p.w3_kg_per_s(field == "w3_kg_per_s" ? bad.value : 1.0);
      p.fuel_flow_kg_per_s(field == "fuel_flow_kg_per_s" ? bad.value : 0.02);
      v1::EmissionsRequest request;
      request.points().push_back(p);
      v1::EmissionsReply reply;
      emissions::SolveEmissionsBatch(*loaded.model, request, reply);
      ASSERT_EQ(reply.points().size(), 1u);
      ExpectBadRequest(reply.points()[0].status(), field, bad.text, "emissions " + field);
      EXPECT_FALSE(reply.points()[0].converged());
    }
  }
}

TEST(BadInput, EquilibriumRequestEveryFieldAndValue) {
  const auto db = emissions::ThermoDatabase::Load(SourcePath("data/thermo/nasa9_cea_subset.inp"));
  const std::vector<std::string> fields = {"phi", "t_in_K", "p_atm", "t_K"};
  for (const auto& field : fields) {
    for (const auto& bad : BadValues()) {
      v1::EquilibriumPointRequest p;
      p.problem(field == "t_K" ? v1::kProblemTP : v1::kProblemHP);
      p.fuel("Jet-A(g)");
      p.phi(field == "phi" ? bad.value : 0.5);
      p.t_in_K(field == "t_in_K" ? bad.value : 600.0);
      p.p_atm(field == "p_atm" ? bad.value : 10.0);
      p.t_K(field == "t_K" ? bad.value : 0.0);
      v1::EquilibriumRequest request;
      request.points().push_back(p);
      v1::EquilibriumReply reply;
      emissions::SolveEquilibriumBatch(db, request, reply);
      ASSERT_EQ(reply.points().size(), 1u);
      ExpectBadRequest(reply.points()[0].status(), field, bad.text, "equilibrium " + field);
      EXPECT_FALSE(reply.points()[0].converged());
    }
  }
  v1::EquilibriumPointRequest p;
  p.problem(v1::kProblemHP);
  p.phi(0.5);
  p.t_in_K(600.0);
  p.p_atm(10.0);
  v1::EquilibriumRequest request;
  request.points().push_back(p);
  v1::EquilibriumReply reply;
  emissions::SolveEquilibriumBatch(db, request, reply);
  ExpectBadRequest(reply.points()[0].status(), "fuel", "\"\"", "equilibrium fuel");
}

// Fuzz finding (tests/fuzz/crashes/requests/timeout-equilibrium-9175040-iterations): solver caps
// are bounded, so no request holds the service's compute thread for long; 0 keeps the defaults.
TEST(BadInput, EmissionsAndEquilibriumSolverCapsAreBounded) {
  const auto db = emissions::ThermoDatabase::Load(SourcePath("data/thermo/nasa9_cea_subset.inp"));
  auto combustor = emissions::LoadCombustor(SourcePath("data/combustors/allison-250-c20b.textproto"));
  ASSERT_TRUE(combustor.model);
  struct Caps {
    std::uint32_t max_iterations;
    double tolerance;
    const char* field;  // the violated one, or nullptr
    const char* value;
  };
  const std::vector<Caps> cases = {{9175040u, 2.05e-289, "max_iterations", "9175040"},
                                   {1001u, 0.0, "max_iterations", "1001"},
                                   {0u, 1e-13, "tolerance", "1e-13"},
                                   {0u, kNaN, "tolerance", "nan"},
                                   {0u, -1.0, "tolerance", "-1"},
                                   {1000u, 1e-12, nullptr, nullptr},
                                   {0u, 0.0, nullptr, nullptr}};
  for (const auto& c : cases) {
    const std::string context = "max_iterations " + std::to_string(c.max_iterations);
    v1::EquilibriumPointRequest p;
    p.problem(v1::kProblemHP);
    p.fuel("Jet-A(g)");
    p.phi(0.5);
    p.t_in_K(600.0);
    p.p_atm(10.0);
    v1::EquilibriumRequest request;
    request.options().max_iterations(c.max_iterations);
    request.options().tolerance(c.tolerance);
    request.points().push_back(p);
    v1::EquilibriumReply reply;
    emissions::SolveEquilibriumBatch(db, request, reply);
    ASSERT_EQ(reply.points().size(), 1u);
    v1::EmissionsPointRequest e;
    e.p3_Pa(5.0e5);
    e.t3_K(500.0);
    e.w3_kg_per_s(1.0);
    e.fuel_flow_kg_per_s(0.02);
    v1::EmissionsRequest erequest;
    erequest.options(request.options());
    erequest.points().push_back(e);
    v1::EmissionsReply ereply;
    emissions::SolveEmissionsBatch(*combustor.model, erequest, ereply);
    ASSERT_EQ(ereply.points().size(), 1u);
    if (c.field == nullptr) {
      EXPECT_TRUE(reply.points()[0].converged()) << context << ": " << reply.points()[0].status().message();
      EXPECT_TRUE(ereply.points()[0].converged()) << context << ": " << ereply.points()[0].status().message();
      continue;
    }
    const std::string expected = std::string("options.") + c.field + ": value " + c.value + " violates: ";
    for (const auto* s : {&reply.points()[0].status(), &ereply.points()[0].status()}) {
      EXPECT_EQ(s->code(), v1::kBadRequest) << context;
      EXPECT_NE(s->message().find(expected), std::string::npos) << "expected '" << expected << "' in: " << s->message();
    }
  }
}

// Fuzz finding (tests/fuzz/crashes/requests/ubsan-engine-wall-time-5.6e23-s): the trim and engine
// caps are bounded too; a wall time of 5.6e23 s overflowed the engine's deadline (UB).
// Found by fuzzing (tests/fuzz/crashes/requests/slow-rating-search-past-its-wall-time-cap): a
// rating point runs up to ~50 off-design solves, and the request's wall-time cap bounded each one,
// not the point — a tolerance no solve can meet (2e-314) and a 0.1 s cap took 2.4 s per point
// under ASan. The cap now bounds the whole search, and the answer says the cap stopped it.
TEST(BadInput, ARatingPointStopsAtTheRequestsWallTimeCap) {
  auto engine = engine::LoadEngineModel(SourcePath("data/engines/allison-250-c20b.textproto"));
  ASSERT_TRUE(engine.engine);
  v1::EngineRatingRequest request;
  request.options().tolerance(1e-300);
  request.options().wall_time_cap_s(0.1);
  v1::EngineRatingPoint r;
  r.rating("take-off");
  request.points().push_back(r);
  v1::EngineRatingReply reply;
  engine::SolveRatingBatch(*engine.engine, request, reply);
  ASSERT_EQ(reply.points().size(), 1u);
  const auto& p = reply.points()[0];
  EXPECT_NE(p.status().code(), v1::kOk);
  EXPECT_NE(p.status().message().find("wall-time cap of 0.1 s reached in the power-available search"),
            std::string::npos)
      << p.status().message();
  // The point's own wall time (the reply carries it) is the cap, not a multiple of it; the slack
  // is one off-design Newton iteration past the deadline and the machine's load.
  EXPECT_LT(p.point().summary().wall_time_s(), 0.1 + 0.5) << p.status().message();
}

TEST(BadInput, TrimAndEngineSolverCapsAreBounded) {
  auto aircraft = trim::LoadAircraftModel(SourcePath("data/aircraft/bo105.textproto"));
  auto engine = engine::LoadEngineModel(SourcePath("data/engines/allison-250-c20b.textproto"));
  ASSERT_TRUE(aircraft.aircraft);
  ASSERT_TRUE(engine.engine);
  struct Caps {
    std::uint32_t max_iterations;
    double wall_time_cap_s;
    const char* rule;  // in the message, or nullptr for a valid request
  };
  const std::vector<Caps> cases = {{0u, 5.6295e23, "0 < max_wall_time_s <= 60"},
                                   {0u, 61.0, "0 < max_wall_time_s <= 60"},
                                   {10001u, 0.0, "max_iterations in 1..10000"},
                                   {4294967295u, 0.0, "max_iterations in 1..10000"},
                                   {0u, 60.0, nullptr}};
  for (const auto& c : cases) {
    const std::string context = "max_iterations " + std::to_string(c.max_iterations) + " wall " +
                                std::to_string(c.wall_time_cap_s);
    v1::TrimRequest trim_request;
    trim_request.options().max_iterations(c.max_iterations);
    trim_request.options().wall_time_cap_s(c.wall_time_cap_s);
    v1::TrimPointRequest t;
    t.airspeed_m_per_s(30.0);
    t.gross_mass_kg(2200.0);
    t.height_agl_m(-1.0);
    trim_request.points().push_back(t);
    v1::TrimReply trim_reply;
    trim::SolveTrimBatch(*aircraft.aircraft, trim_request, trim_reply);
    v1::EngineRequest engine_request;
    engine_request.options(trim_request.options());
    v1::EnginePointRequest e;
    e.shaft_power_W(150e3);
    engine_request.points().push_back(e);
    v1::EngineReply engine_reply;
    engine::SolveEngineBatch(*engine.engine, engine_request, engine_reply);
    ASSERT_EQ(trim_reply.points().size(), 1u);
    ASSERT_EQ(engine_reply.points().size(), 1u);
    const auto& ts = trim_reply.points()[0].status();
    const auto& es = engine_reply.points()[0].status();
    if (c.rule == nullptr) {
      EXPECT_TRUE(trim_reply.points()[0].converged()) << context << ": " << ts.message();
      EXPECT_TRUE(engine_reply.points()[0].converged()) << context << ": " << es.message();
      continue;
    }
    for (const auto* s : {&ts, &es}) {
      EXPECT_EQ(s->code(), v1::kBadRequest) << context;
      EXPECT_NE(s->message().find(c.rule), std::string::npos) << context << ": " << s->message();
    }
  }
}

TEST(BadInput, OneFormatterAndNonFiniteOutputsAreFailures) {
  InputCheck check(PointPath(2));
  EXPECT_FALSE(check.InRange("altitude_m", kNaN, -500.0, 20000.0));  // NaN fails every range
  EXPECT_FALSE(check.PositiveUpTo("gross_mass_kg", -kInf, 1e5));
  EXPECT_TRUE(check.InRange("mach", 0.3, 0.0, 0.6));
  ASSERT_EQ(check.all().size(), 2u);
  EXPECT_EQ(check.first(), "points[2].altitude_m: value nan violates: -500 <= altitude_m <= 20000");
  EXPECT_EQ(check.all()[1], "points[2].gross_mass_kg: value -inf violates: 0 < gross_mass_kg <= 100000");
  EXPECT_EQ(NonFiniteOutput("points[0]", {{"total_power_W", 1.0}, {"theta0_rad", kNaN}}),
            "points[0].theta0_rad = nan is not finite (model failure)");
  EXPECT_EQ(NonFiniteOutput("points[0]", {{"total_power_W", 1.0}}), "");
}

// --- the commands, in-process (no DDS participant) ------------------------------------------

struct CommandCase {
  std::vector<std::string> base;  // a valid command without the flag under test
  std::string flag;
  std::vector<std::string> values;
};

TEST(BadInput, CommandsRefuseEveryBadFlagValueWithFieldValueAndRule) {
  const std::string aircraft = SourcePath("data/aircraft/bo105.textproto");
  const std::string engine_doc = SourcePath("data/engines/allison-250-c20b.textproto");
  const std::string combustor = SourcePath("data/combustors/allison-250-c20b.textproto");
  const std::vector<std::string> bad = {"nan", "inf", "-inf", "", "abc", "1e999", "12x"};
  const std::vector<std::string> trim = {"trim", "--aircraft", aircraft, "--in-process"};
  const std::vector<std::string> engine = {"engine", "--engine", engine_doc, "--in-process"};
  const std::vector<std::string> emissions = {"emissions", "--combustor", combustor, "--in-process",
                                              "--p3-Pa", "5e5", "--t3-K", "500", "--w3-kg-per-s",
                                              "1", "--fuel-kg-per-s", "0.02"};
  const std::vector<std::string> equilibrium = {"equilibrium", "--in-process", "--problem", "hp", "--fuel", "Jet-A(g)",
                                                "--phi", "0.5", "--t-in-K", "600", "--p-atm", "10"};
  auto with = [](std::vector<std::string> v, std::initializer_list<std::string> more) {
    v.insert(v.end(), more);
    return v;
  };
  std::vector<CommandCase> cases = {
      {with(trim, {}), "--speed-kt", bad},
      {with(trim, {"--speed-kt", "60"}), "--gross-kg", with(bad, {"-5", "0", "1e308"})},
      {with(trim, {"--speed-kt", "60"}), "--altitude-m", with(bad, {"-1e9", "1e308"})},
      {with(trim, {"--speed-kt", "60"}), "--isa-dev-K", with(bad, {"-300"})},
      {with(trim, {"--speed-kt", "60"}), "--climb-m-per-s", with(bad, {"100"})},
      {with(trim, {"--speed-kt", "60"}), "--turn-deg-per-s", with(bad, {"1e308"})},
      {with(trim, {}), "--speed-kt", {"-10", "1e308"}},
      {with(engine, {}), "--power-hp", with(bad, {"-5", "0", "1e9"})},
      {with(engine, {"--power-hp", "200"}), "--altitude-m", with(bad, {"1e308"})},
      {with(engine, {"--power-hp", "200"}), "--mach", with(bad, {"-0.1", "5"})},
      {with(engine, {"--power-hp", "200"}), "--isa-dev-K", with(bad, {"-300"})},
  };
  cases.push_back({emissions, "--p3-Pa", with(bad, {"-5", "0", "16", "1e308"})});  // 16 Pa
  cases.push_back({emissions, "--t3-K", with(bad, {"-5", "0", "16", "1e308"})});
  for (const std::string flag : {"--w3-kg-per-s", "--fuel-kg-per-s"}) {
    cases.push_back({emissions, flag, with(bad, {"-5", "0", "1e308"})});
  }
  for (const std::string flag : {"--phi", "--t-in-K", "--p-atm"}) {
    cases.push_back({equilibrium, flag, with(bad, {"-5", "0", "1e308"})});
  }
  for (const auto& c : cases) {
    for (const auto& value : c.values) {
      // The base without its own value of the flag (a flag given twice is a different error).
      std::vector<std::string> argv = {BinPath("hector")};
      for (std::size_t k = 0; k < c.base.size(); ++k) {
        if (c.base[k] == c.flag) {
          ++k;
          continue;
        }
        argv.push_back(c.base[k]);
      }
      argv.push_back(c.flag);
      argv.push_back(value);
      const auto r = RunCommand(argv, std::chrono::seconds(60));
      const std::string what = c.base[0] + " " + c.flag + " '" + value + "'";
      ASSERT_FALSE(r.timed_out) << what;
      EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << what << ": exit " << r.exit_code
                                                        << "\n" << r.err;
      EXPECT_NE(r.err.find("violates: "), std::string::npos) << what << ":\n" << r.err;
      EXPECT_NE(r.err.find("value "), std::string::npos) << what << ":\n" << r.err;
      EXPECT_EQ(r.out.find("nan"), std::string::npos) << what << ":\n" << r.out;
      EXPECT_EQ(r.err.find("point 0: point"), std::string::npos) << what << ":\n" << r.err;
    }
  }
}

}  // namespace
}  // namespace hector::test
