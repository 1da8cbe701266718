// The sweep study kind (issue 15 item 1): the document and its located errors (unknown axis,
// duplicate axis, values and grid, a bad grid, too many points, a value whose mission does not
// validate) in the loader and in `hector validate`; the result codec bit-identical; a 3-point
// sweep in-process equals the same three missions, written as documents by hand and each run
// alone by RunMission; a checkpoint's stored points are not recomputed and the table equals the
// full run bit for bit; a cancel before the start throws "cancelled" and runs nothing; the
// take-off fuel axis; the writers.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "hector/common/units.hpp"
#include "hector/config/document.hpp"
#include "hector/config/sweep.hpp"
#include "hector/mission/study_loader.hpp"
#include "hector/proto/mission.pb.h"
#include "mission_job.hpp"
#include "process.hpp"
#include "study_job.hpp"
#include "sweep_writer.hpp"

namespace hector::job {
namespace {

using test::SourcePath;

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string Patm() { return SourcePath("data/missions/patm.textproto"); }

std::string SweepText(const std::string& name, const std::string& axes, int concurrency = 0) {
  return "# proto-message: hector.doc.SweepStudy\n"
         "header { kind: \"sweep-study\" name: \"" +
         name +
         "\" version: 1 }\n"
         "mission: \"" +
         Patm() + "\"\n" + axes +
         (concurrency > 0 ? "concurrency: " + std::to_string(concurrency) + "\n" : "");
}

std::vector<std::string> Errors(const config::Diagnostics& d) {
  std::vector<std::string> out;
  for (const auto& x : d) {
    if (x.severity == config::Diagnostic::Severity::kError) out.push_back(x.ToString());
  }
  return out;
}

bool HasError(const std::vector<std::string>& errors, const std::string& text) {
  for (const auto& e : errors) {
    if (e.find(text) != std::string::npos) return true;
  }
  return false;
}

// ------------------------------------------------------------------------------- the document
TEST(SweepDocument, TheShippedSweepLoads) {
  const auto loaded = mission::LoadSweepStudy(SourcePath("data/studies/patm-sweep.textproto"));
  ASSERT_TRUE(loaded.study.has_value())
      << (loaded.diagnostics.empty() ? "" : loaded.diagnostics[0].ToString());
  const auto& s = *loaded.study;
  EXPECT_EQ(s.name, "patm-sweep");
  EXPECT_EQ(s.mission_path, Patm());
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].name, "payload_kg");
  EXPECT_EQ(s.axes[0].values, (std::vector<double>{0, 40, 80}));
  EXPECT_EQ(s.axes[1].name, "isa_dev_K");
  EXPECT_EQ(s.axes[1].values, (std::vector<double>{-10, 0, 10, 20}));  // the grid, max included
  EXPECT_EQ(s.point_count, 12u);
  EXPECT_EQ(s.concurrency, 8);
  // Cartesian product in axis order, the last axis fastest.
  EXPECT_EQ(mission::SweepPointValues(s, 0), (std::vector<double>{0, -10}));
  EXPECT_EQ(mission::SweepPointValues(s, 1), (std::vector<double>{0, 0}));
  EXPECT_EQ(mission::SweepPointValues(s, 4), (std::vector<double>{40, -10}));
  EXPECT_EQ(mission::SweepPointValues(s, 11), (std::vector<double>{80, 20}));
}

const char* kBadAxes =
    "axes { name: \"payload\" values: [1] }\n"                                    // 4
    "axes { name: \"isa_dev_K\" values: [0, 70] }\n"                              // 5
    "axes { name: \"isa_dev_K\" values: [5] }\n"                                  // 6
    "axes { name: \"reserve_kg\" values: [1] grid { min: 0 step: 1 max: 2 } }\n"  // 7
    "axes { name: \"altitude_offset_m\" grid { min: 0 step: 0 max: 100 } }\n"     // 8
    "axes { name: \"cruise_airspeed_kt\" grid { min: 100 step: 10 max: 90 } }\n"  // 9
    "axes { name: \"takeoff_fuel_kg\" values: [70] }\n";                          // 10

TEST(SweepDocument, EveryViolationIsReportedAtItsPlace) {
  const auto dir = test::MakeTempDir();
  const auto path = Write(dir, "bad.textproto", SweepText("bad", kBadAxes, 300));
  const auto loaded = mission::LoadSweepStudy(path);
  EXPECT_FALSE(loaded.study.has_value());
  const auto e = Errors(loaded.diagnostics);
  EXPECT_TRUE(HasError(
      e, path + ":4:8: axes[0].name: value \"payload\" violates: an axis name (payload_kg, "
                "takeoff_fuel_kg, reserve_kg, isa_dev_K, altitude_offset_m, cruise_airspeed_kt)"));
  EXPECT_TRUE(
      HasError(e, path + ":5:26: axes[1].values[1]: value 70 violates: -60 <= isa_dev_K <= 60"));
  EXPECT_TRUE(HasError(
      e, path + ":6:8: axes[2].name: value \"isa_dev_K\" violates: each axis at most once"));
  EXPECT_TRUE(
      HasError(e, path + ":7:39: axes[3].grid: value values and grid violates: an axis gives its "
                         "values either as `values` or as `grid { min step max }`, not both"));
  EXPECT_TRUE(HasError(e, path + ":8:48: axes[4].grid.step: value 0 violates: step > 0"));
  EXPECT_TRUE(HasError(e, path + ":9:60: axes[5].grid.max: value 90 violates: max >= min"));
  EXPECT_TRUE(HasError(e, "axes: value takeoff_fuel_kg and reserve_kg violates: not both"));
  EXPECT_TRUE(HasError(e, "concurrency: value 300 violates: 0 <= concurrency <= 256"));
  EXPECT_EQ(e.size(), 8u);
  for (const auto& x : e) EXPECT_EQ(x.rfind(path + ":", 0), 0u) << x;
}

TEST(SweepDocument, TooManyPointsAndAValueWhoseMissionDoesNotValidate) {
  const auto dir = test::MakeTempDir();
  const auto path =
      Write(dir, "many.textproto",
            SweepText("many",
                      "axes { name: \"payload_kg\" grid { min: 0 step: 1 max: 99 } }\n"
                      "axes { name: \"isa_dev_K\" grid { min: -50 step: 1 max: 50 } }\n"
                      "axes { name: \"cruise_airspeed_kt\" values: [200, 100] }\n"));
  const auto e = Errors(mission::LoadSweepStudy(path).diagnostics);
  EXPECT_TRUE(HasError(e, path + ":4:1: axes: value 20200 points violates: at most 10000 points"));
  // 200 kt is beyond the mission's own airspeed rule: the point's mission would not validate.
  EXPECT_TRUE(HasError(
      e, path + ":6:35: axes[2].values[0]: value 200 violates: the mission " + Patm() +
             " with cruise_airspeed_kt = 200 validates (tasks[4].cruise.airspeed_m_per_s:"));
  EXPECT_EQ(e.size(), 2u);

  // A grid of more than 1000 values, and no axes at all.
  const auto grid = Write(
      dir, "grid.textproto",
      SweepText("grid", "axes { name: \"payload_kg\" grid { min: 0 step: 0.01 max: 20 } }\n"));
  EXPECT_TRUE(
      HasError(Errors(mission::LoadSweepStudy(grid).diagnostics),
               "axes[0].grid.step: value 0.01 violates: at most 1000 values from min to max"));
  const auto none = Write(dir, "none.textproto", SweepText("none", ""));
  EXPECT_TRUE(HasError(Errors(mission::LoadSweepStudy(none).diagnostics),
                       "axes: value 0 axes violates: a sweep has at least one axis"));
  // An axis that cannot apply to the mission: PATM has cruise elements, a hover-only one has none.
  const auto hover =
      Write(dir, "hover.textproto",
            "# proto-message: hector.doc.Mission\n"
            "header { kind: \"mission\" name: \"hover\" version: 1 }\n"
            "aircraft: \"" +
                SourcePath("data/aircraft/bo105.textproto") +
                "\"\n"
                "origin { name: \"o\" latitude_deg: 52 longitude_deg: 9 ground_elevation_m: 0 }\n"
                "tasks { label: \"idle\" ground_idle { duration_s: 60 } }\n");
  const auto no_cruise = Write(dir, "no-cruise.textproto",
                               "# proto-message: hector.doc.SweepStudy\n"
                               "header { kind: \"sweep-study\" name: \"no-cruise\" version: 1 }\n"
                               "mission: \"" +
                                   hover +
                                   "\"\n"
                                   "axes { name: \"cruise_airspeed_kt\" values: [100] }\n");
  EXPECT_TRUE(HasError(
      Errors(mission::LoadSweepStudy(no_cruise).diagnostics),
      "axes[0].name: value \"cruise_airspeed_kt\" violates: the mission has no cruise element"));
}

TEST(SweepDocument, HectorValidateReportsTheSameErrors) {
  const auto dir = test::MakeTempDir();
  const auto bad = Write(dir, "bad.textproto", SweepText("bad", kBadAxes, 300));
  const auto r = test::RunCommand({test::BinPath("hector"), "validate", bad});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(bad + ":4:8: axes[0].name: value \"payload\" violates: an axis name"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(bad + ":8:48: axes[4].grid.step: value 0 violates: step > 0"),
            std::string::npos);
  const auto good = test::RunCommand(
      {test::BinPath("hector"), "validate", SourcePath("data/studies/patm-sweep.textproto")});
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_NE(good.out.find("ok (hector.doc.SweepStudy)"), std::string::npos) << good.out;
}

TEST(SweepDocument, WhatEachAxisChangesInTheMission) {
  auto loaded = config::LoadDocument(Patm());
  ASSERT_TRUE(loaded.ok());
  const auto& base = dynamic_cast<const doc::Mission&>(*loaded.message);
  using E = doc::TaskElement::ElementCase;
  doc::Mission m = base;
  ASSERT_FALSE(config::ApplySweepAxis(m, "altitude_offset_m", 100.0).has_value());
  for (int i = 0; i < m.tasks_size(); ++i) {
    const auto& a = base.tasks(i);
    const auto& b = m.tasks(i);
    SCOPED_TRACE(a.label());
    switch (a.element_case()) {
      case E::kClimbingFlight:
        EXPECT_EQ(b.climbing_flight().target_altitude_agl_m(),
                  a.climbing_flight().target_altitude_agl_m() + 100.0);
        break;
      case E::kCruise:
        EXPECT_EQ(b.cruise().altitude_agl_m(), a.cruise().altitude_agl_m() + 100.0);
        EXPECT_EQ(b.cruise().airspeed_m_per_s(), a.cruise().airspeed_m_per_s());
        break;
      default:  // descents to the 3 m hover, hovers, vertical climbs: as written
        EXPECT_EQ(b.SerializeAsString(), a.SerializeAsString());
    }
  }
  m = base;
  ASSERT_FALSE(config::ApplySweepAxis(m, "cruise_airspeed_kt", 100.0).has_value());
  int cruises = 0;
  for (int i = 0; i < m.tasks_size(); ++i) {
    if (m.tasks(i).element_case() != E::kCruise) {
      EXPECT_EQ(m.tasks(i).SerializeAsString(), base.tasks(i).SerializeAsString());
      continue;
    }
    ++cruises;
    EXPECT_EQ(m.tasks(i).cruise().airspeed_m_per_s(), 100.0 * units::kMetresPerSecondPerKnot);
  }
  EXPECT_EQ(cruises, 3);
  m = base;
  ASSERT_FALSE(config::ApplySweepAxis(m, "payload_kg", 55.0).has_value());
  ASSERT_FALSE(config::ApplySweepAxis(m, "isa_dev_K", -7.0).has_value());
  ASSERT_FALSE(config::ApplySweepAxis(m, "reserve_kg", 12.0).has_value());
  ASSERT_FALSE(config::ApplySweepAxis(m, "takeoff_fuel_kg", 70.0).has_value());  // a run option
  EXPECT_EQ(m.initial_payload_kg(), 55.0);
  EXPECT_EQ(m.ambient().isa_deviation_k(), -7.0);
  EXPECT_EQ(m.reserve().fixed_kg(), 12.0);
  m.set_initial_payload_kg(base.initial_payload_kg());
  m.mutable_ambient()->set_isa_deviation_k(base.ambient().isa_deviation_k());
  m.mutable_reserve()->set_fixed_kg(base.reserve().fixed_kg());
  EXPECT_EQ(m.SerializeAsString(), base.SerializeAsString());
  EXPECT_EQ(config::ApplySweepAxis(m, "payload", 1.0).value_or(""),
            "an axis name (payload_kg, takeoff_fuel_kg, reserve_kg, isa_dev_K, altitude_offset_m, "
            "cruise_airspeed_kt)");
}

// ---------------------------------------------------------------------------------- the codec
TEST(SweepCodec, RoundTripIsBitIdentical) {
  StudyResult r;
  r.kind = kSweepStudyKind;
  r.name = "codec";
  r.provenance.strings["study"] = "codec";
  r.provenance.numbers["points"] = 2;
  SweepResult s;
  s.mission = "patm";
  s.axes = {"payload_kg", "isa_dev_K"};
  int k = 0;
  auto d = [&k]() {
    ++k;
    switch (k % 5) {
      case 0:
        return -0.0;
      case 1:
        return std::numeric_limits<double>::denorm_min() * k;
      case 2:
        return std::bit_cast<double>(0x7ff8000000000000ull | static_cast<std::uint64_t>(k));
      case 3:
        return 1e300 * k;
      default:
        return std::nextafter(k / 3.0, 1e9);
    }
  };
  for (std::uint64_t i = 0; i < 2; ++i) {
    SweepPointResult p;
    p.index = i + 7;
    p.values = {d(), d()};
    p.status = i == 0 ? "converged" : "infeasible";
    p.reason = i == 0 ? "" : "aum_above_mtow";
    p.iterations = static_cast<int>(i) + 3;
    p.fuel_burn_kg = d();
    p.takeoff_fuel_kg = d();
    p.reserve_kg = d();
    p.takeoff_mass_kg = d();
    p.time_s = d();
    p.range_km = d();
    p.co2_kg = d();
    p.h2o_kg = d();
    p.nox_kg = {{"foca-approx", d()}, {"foca-lower", d()}};
    p.p_mean_hp = d();
    p.wf_mean_kg_per_s = d();
    s.points.push_back(p);
  }
  r.sweep = s;
  const auto back = ParseStudyResult(SerializeStudyResult(r));
  EXPECT_EQ(back.kind, r.kind);
  EXPECT_EQ(back.name, r.name);
  ASSERT_TRUE(back.sweep.has_value());
  EXPECT_FALSE(back.performance.has_value());
  EXPECT_FALSE(back.payload_range.has_value());
  const auto& b = *back.sweep;
  EXPECT_EQ(b.mission, s.mission);
  EXPECT_EQ(b.axes, s.axes);
  ASSERT_EQ(b.points.size(), s.points.size());
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const auto& x = s.points[i];
    const auto& y = b.points[i];
    EXPECT_EQ(x.index, y.index);
    ASSERT_EQ(x.values.size(), y.values.size());
    for (std::size_t j = 0; j < x.values.size(); ++j)
      EXPECT_EQ(Bits(x.values[j]), Bits(y.values[j]));
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.reason, y.reason);
    EXPECT_EQ(x.iterations, y.iterations);
    for (auto [u, v] : {std::pair{x.fuel_burn_kg, y.fuel_burn_kg},
                        {x.takeoff_fuel_kg, y.takeoff_fuel_kg},
                        {x.reserve_kg, y.reserve_kg},
                        {x.takeoff_mass_kg, y.takeoff_mass_kg},
                        {x.time_s, y.time_s},
                        {x.range_km, y.range_km},
                        {x.co2_kg, y.co2_kg},
                        {x.h2o_kg, y.h2o_kg},
                        {x.p_mean_hp, y.p_mean_hp},
                        {x.wf_mean_kg_per_s, y.wf_mean_kg_per_s}}) {
      EXPECT_EQ(Bits(u), Bits(v));
    }
    ASSERT_EQ(x.nox_kg.size(), y.nox_kg.size());
    for (const auto& [key, v] : x.nox_kg) EXPECT_EQ(Bits(v), Bits(y.nox_kg.at(key))) << key;
  }
  EXPECT_EQ(back.provenance.numbers.at("points"), 2.0);
}

// ------------------------------------------------------------------------------ running sweeps
/// In-process ports on a loaded study (trim, engine, emissions), as `hector sweep --in-process`.
struct Ports {
  explicit Ports(const LoadedStudy& s)
      : trim(MakeInProcessTrimPort(s.aircraft, s.aircraft_ref)),
        engine(MakeInProcessEnginePort(s.engine, s.engine_ref)),
        emissions(MakeInProcessEmissionsPort(s.combustors, s.combustor_refs)) {}
  mission::MissionPorts ports() const { return {trim.get(), engine.get(), emissions.get()}; }
  std::unique_ptr<ports::InProcessTrimPort> trim;
  std::unique_ptr<ports::InProcessEnginePort> engine;
  std::unique_ptr<ports::InProcessEmissionsPort> emissions;
};

// Three points: payloads 0, 30 and 60 kg, every cruise at 100 kt.
const char* kThreeAxes =
    "axes { name: \"payload_kg\" values: [0, 30, 60] }\n"
    "axes { name: \"cruise_airspeed_kt\" values: [100] }\n";

LoadedStudy LoadThree(const std::string& dir, int concurrency) {
  const auto path = Write(dir, "three.textproto", SweepText("three", kThreeAxes, concurrency));
  return LoadStudy(BuildStudyBundleFromFile(path, std::string("run-three")));
}

/// Records every Completed point; returns the stored bytes of the points in `stored`.
class FakeCheckpoint final : public StudyCheckpoint {
 public:
  std::map<std::uint64_t, std::string> stored;
  std::optional<std::string> Stored(std::uint64_t index) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++asked;
    const auto it = stored.find(index);
    if (it == stored.end()) return std::nullopt;
    return it->second;
  }
  void Completed(const StudyPoint& point) override {
    std::lock_guard<std::mutex> lock(mutex_);
    completed[point.index] = point;
  }
  int asked = 0;
  std::map<std::uint64_t, StudyPoint> completed;

 private:
  std::mutex mutex_;
};

void ExpectSameTable(const SweepResult& a, const SweepResult& b) {
  EXPECT_EQ(a.mission, b.mission);
  EXPECT_EQ(a.axes, b.axes);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto& x = a.points[i];
    const auto& y = b.points[i];
    SCOPED_TRACE("point " + std::to_string(i));
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.values, y.values);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.reason, y.reason);
    EXPECT_EQ(x.iterations, y.iterations);
    EXPECT_EQ(Bits(x.fuel_burn_kg), Bits(y.fuel_burn_kg));
    EXPECT_EQ(Bits(x.takeoff_fuel_kg), Bits(y.takeoff_fuel_kg));
    EXPECT_EQ(Bits(x.reserve_kg), Bits(y.reserve_kg));
    EXPECT_EQ(Bits(x.takeoff_mass_kg), Bits(y.takeoff_mass_kg));
    EXPECT_EQ(Bits(x.time_s), Bits(y.time_s));
    EXPECT_EQ(Bits(x.range_km), Bits(y.range_km));
    EXPECT_EQ(Bits(x.co2_kg), Bits(y.co2_kg));
    EXPECT_EQ(Bits(x.h2o_kg), Bits(y.h2o_kg));
    EXPECT_EQ(x.nox_kg, y.nox_kg);
    EXPECT_EQ(Bits(x.p_mean_hp), Bits(y.p_mean_hp));
    EXPECT_EQ(Bits(x.wf_mean_kg_per_s), Bits(y.wf_mean_kg_per_s));
  }
}

/// The PATM document with the initial payload and every cruise airspeed replaced, written by
/// hand (text edits, not the sweep's own code), its aircraft path made absolute.
std::string HandWrittenPoint(const std::string& dir, double payload_kg, double cruise_kt) {
  std::string text = ReadAll(Patm());
  text = std::regex_replace(
      text, std::regex("initial_payload_kg: 0\n"),
      "initial_payload_kg: " + std::to_string(static_cast<int>(payload_kg)) + "\n");
  text = std::regex_replace(text, std::regex("aircraft: \"../aircraft/bo105.textproto\""),
                            "aircraft: \"" + SourcePath("data/aircraft/bo105.textproto") + "\"");
  char speed[64];
  std::snprintf(speed, sizeof speed, "%.17g", cruise_kt * units::kMetresPerSecondPerKnot);
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" cruise {") != std::string::npos) {
      line = std::regex_replace(line, std::regex("airspeed_m_per_s: [0-9.]+"),
                                std::string("airspeed_m_per_s: ") + speed);
    }
    out += line + "\n";
  }
  return Write(dir, "point-" + std::to_string(static_cast<int>(payload_kg)) + ".textproto", out);
}

TEST(SweepRun, ThreePointsEqualTheSameMissionsRunAlone) {
  const auto dir = test::MakeTempDir();
  const auto study = LoadThree(dir, 3);
  EXPECT_TRUE(study.needs_emissions);
  EXPECT_EQ(study.task_count, 3);
  EXPECT_EQ(study.combustor_refs.size(), 3u);
  Ports ports(study);
  FakeCheckpoint checkpoint;
  std::vector<std::pair<int, int>> progress;
  std::mutex mutex;
  const auto result = RunStudy(
      study, ports.ports(),
      [&](int done, int total) {
        std::lock_guard<std::mutex> lock(mutex);
        progress.emplace_back(done, total);
      },
      nullptr, &checkpoint);
  ASSERT_TRUE(result.sweep.has_value());
  const auto& s = *result.sweep;
  EXPECT_EQ(s.axes, (std::vector<std::string>{"payload_kg", "cruise_airspeed_kt"}));
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(progress.size(), 3u);
  EXPECT_EQ(progress.back(), std::make_pair(3, 3));
  EXPECT_EQ(checkpoint.completed.size(), 3u);
  EXPECT_EQ(result.provenance.models.count("combustor.foca-approx"), 1u);

  for (std::size_t i = 0; i < 3; ++i) {
    const double payload = 30.0 * static_cast<double>(i);
    SCOPED_TRACE("payload " + std::to_string(payload));
    const auto& p = s.points[i];
    EXPECT_EQ(p.index, i);
    EXPECT_EQ(p.values, (std::vector<double>{payload, 100.0}));
    // The same mission, written by hand and run alone as `hector run --in-process` runs it.
    auto job = LoadJob(BuildBundle(HandWrittenPoint(dir, payload, 100.0), RunSettings{}));
    auto alone_ports = MakeInProcessPorts(job);
    const auto alone =
        mission::RunMission(job.mission.name, job.profile, alone_ports.ports(), job.options);
    ASSERT_EQ(alone.status, mission::MissionStatus::kConverged) << alone.message;
    EXPECT_EQ(p.status, "converged");
    EXPECT_EQ(p.reason, "");
    EXPECT_EQ(p.iterations, alone.iterations);
    EXPECT_EQ(Bits(p.fuel_burn_kg), Bits(alone.fuel_burn_kg));
    EXPECT_EQ(Bits(p.takeoff_fuel_kg), Bits(alone.takeoff_fuel_kg));
    EXPECT_EQ(Bits(p.takeoff_mass_kg), Bits(alone.takeoff_mass_kg));
    EXPECT_EQ(Bits(p.time_s), Bits(alone.time_s));
    EXPECT_EQ(Bits(p.range_km), Bits(alone.range_km));
    EXPECT_EQ(Bits(p.co2_kg), Bits(alone.co2_kg));
    EXPECT_EQ(Bits(p.h2o_kg), Bits(alone.h2o_kg));
    EXPECT_EQ(p.nox_kg, alone.nox_kg);
    EXPECT_EQ(p.nox_kg.size(), 3u);
    EXPECT_EQ(Bits(p.p_mean_hp), Bits(alone.p_mean_hp));
    EXPECT_EQ(Bits(p.wf_mean_kg_per_s), Bits(alone.wf_mean_kg_per_s));
    // The checkpoint got the point's full mission result: the same mission, segment by segment.
    const auto& c = checkpoint.completed.at(i);
    EXPECT_EQ(c.label, "payload_kg=" + std::to_string(static_cast<int>(payload)) +
                           " cruise_airspeed_kt=100");
    EXPECT_EQ(c.status, "converged");
    EXPECT_EQ(Bits(c.fuel_burn_kg), Bits(alone.fuel_burn_kg));
    const auto full = ParseResult(c.result);
    ASSERT_EQ(full.segments.size(), alone.segments.size());
    for (std::size_t k = 0; k < full.segments.size(); ++k) {
      ASSERT_EQ(Bits(full.segments[k].cumulative_fuel_kg),
                Bits(alone.segments[k].cumulative_fuel_kg))
          << k;
    }
  }
  // More payload, more fuel; 100 kt is not PATM's 60/50 m/s.
  EXPECT_LT(s.points[0].fuel_burn_kg, s.points[1].fuel_burn_kg);
  EXPECT_LT(s.points[1].fuel_burn_kg, s.points[2].fuel_burn_kg);

  // The table does not depend on the concurrency.
  const auto serial = LoadThree(dir, 1);
  Ports serial_ports(serial);
  ExpectSameTable(*RunStudy(serial, serial_ports.ports()).sweep, s);

  // The writers.
  const auto json = nlohmann::json::parse(WriteSweepJson(result));
  ASSERT_EQ(json.at("points").size(), 3u);
  EXPECT_EQ(json["points"][1]["payload_kg"].get<double>(), 30.0);
  EXPECT_EQ(json["points"][1]["cruise_airspeed_kt"].get<double>(), 100.0);
  EXPECT_EQ(json["points"][1]["fuel_burn_kg"].get<double>(), s.points[1].fuel_burn_kg);
  EXPECT_EQ(json["points"][1]["nox_kg"]["foca-approx"].get<double>(),
            s.points[1].nox_kg.at("foca-approx"));
  EXPECT_EQ(json["points"][1]["status"], "converged");
  EXPECT_EQ(json["provenance"]["study_kind"], "sweep-study");
  EXPECT_EQ(json["provenance"]["mission"], Patm());
  EXPECT_EQ(json["provenance"]["points"].get<double>(), 3.0);
  const auto csv = WriteSweepCsv(result);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_EQ(csv.rfind("index,payload_kg,cruise_airspeed_kt,status,", 0), 0u) << csv;
  EXPECT_NE(WriteSweepSummary(result).find("3 of 3 converged"), std::string::npos);
  StudyResult other;
  other.kind = kPerformanceStudyKind;
  EXPECT_THROW(WriteSweepJson(other), std::invalid_argument);
}

TEST(SweepRun, StoredPointsAreNotRecomputedAndTheTableEqualsTheFullRun) {
  const auto dir = test::MakeTempDir();
  const auto study = LoadThree(dir, 2);
  Ports full_ports(study);
  FakeCheckpoint full;
  const auto reference = RunStudy(study, full_ports.ports(), {}, nullptr, &full);
  ASSERT_EQ(full.completed.size(), 3u);
  const auto full_trim = full_ports.trim->counters().requests;

  // A run interrupted after points 0 and 1: their results come from the store.
  Ports ports(study);
  FakeCheckpoint resumed;
  resumed.stored[0] = full.completed.at(0).result;
  resumed.stored[1] = full.completed.at(1).result;
  const auto result = RunStudy(study, ports.ports(), {}, nullptr, &resumed);
  EXPECT_EQ(resumed.asked, 3);
  ASSERT_EQ(resumed.completed.size(), 1u);  // only point 2 was computed
  EXPECT_EQ(resumed.completed.count(2), 1u);
  // The same mission result (the bytes differ in provenance: wall times, map order).
  const auto again = ParseResult(resumed.completed.at(2).result);
  const auto first = ParseResult(full.completed.at(2).result);
  EXPECT_EQ(Bits(again.fuel_burn_kg), Bits(first.fuel_burn_kg));
  EXPECT_EQ(again.nox_kg, first.nox_kg);
  EXPECT_EQ(again.segments.size(), first.segments.size());
  // Point 2 alone: about a third of the full run's trim requests.
  EXPECT_GT(ports.trim->counters().requests, 0u);
  EXPECT_LT(ports.trim->counters().requests, full_trim / 2);
  EXPECT_EQ(result.provenance.numbers.at("points_from_checkpoint"), 2.0);
  ExpectSameTable(*result.sweep, *reference.sweep);

  // Every point stored: nothing runs.
  Ports idle(study);
  FakeCheckpoint all;
  for (const auto& [i, p] : full.completed) all.stored[i] = p.result;
  const auto restored = RunStudy(study, idle.ports(), {}, nullptr, &all);
  EXPECT_EQ(idle.trim->counters().requests, 0u);
  EXPECT_TRUE(all.completed.empty());
  ExpectSameTable(*restored.sweep, *reference.sweep);
}

TEST(SweepRun, CancelBeforeTheStartThrowsCancelledAndRunsNothing) {
  const auto dir = test::MakeTempDir();
  const auto study = LoadThree(dir, 2);
  Ports ports(study);
  FakeCheckpoint checkpoint;
  std::atomic<bool> cancel{true};
  try {
    RunStudy(study, ports.ports(), {}, &cancel, &checkpoint);
    FAIL() << "RunStudy returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cancelled");
  }
  EXPECT_EQ(ports.trim->counters().requests, 0u);
  EXPECT_EQ(checkpoint.asked, 0);
  EXPECT_TRUE(checkpoint.completed.empty());
}

TEST(SweepRun, TheTakeoffFuelAxisFliesTheMissionAtThatFuel) {
  const auto dir = test::MakeTempDir();
  const auto path =
      Write(dir, "fuel.textproto",
            SweepText("fuel", "axes { name: \"takeoff_fuel_kg\" values: [80, 40] }\n", 2));
  const auto study = LoadStudy(BuildStudyBundleFromFile(path, std::string("run-fuel")));
  Ports ports(study);
  FakeCheckpoint checkpoint;
  const auto result = RunStudy(study, ports.ports(), {}, nullptr, &checkpoint);
  const auto& s = *result.sweep;
  ASSERT_EQ(s.points.size(), 2u);
  // 80 kg: the PATM burns ~62 kg; the rest is the landing reserve, the loop's fixed point closed.
  const auto& a = s.points[0];
  EXPECT_EQ(a.status, "converged") << a.reason;
  EXPECT_EQ(a.takeoff_fuel_kg, 80.0);
  EXPECT_NEAR(a.reserve_kg, 80.0 - a.fuel_burn_kg, 1e-9);
  EXPECT_GT(a.fuel_burn_kg, 61.5);  // heavier than the PATM's own 61.49 kg take-off fuel
  EXPECT_LT(a.fuel_burn_kg, 63.0);
  EXPECT_GT(a.nox_kg.at("foca-approx"), 0.0);
  // 40 kg: not enough for the mission.
  const auto& b = s.points[1];
  EXPECT_EQ(b.status, "infeasible");
  EXPECT_NE(b.reason.find("take-off fuel 40 kg is below the mission's burn"), std::string::npos)
      << b.reason;
  EXPECT_EQ(checkpoint.completed.at(1).status, "infeasible");
  // The axis shares its name with a total: the writers keep both.
  const auto json = nlohmann::json::parse(WriteSweepJson(result));
  EXPECT_EQ(json["points"][1]["values"]["takeoff_fuel_kg"].get<double>(), 40.0);
  EXPECT_EQ(json["points"][0]["takeoff_fuel_kg"].get<double>(), a.takeoff_fuel_kg);
  EXPECT_EQ(WriteSweepCsv(result).rfind("index,axis_takeoff_fuel_kg,status,", 0), 0u);
}

}  // namespace
}  // namespace hector::job
