// The payload-range study as a study kind (issue 14 item 4):
//  - the result codec loses nothing: every field of PayloadRange and of its points, each set to
//    its own value (odd doubles among them), and each point's mission document come back
//    bit-identical, the optional fuel-capacity corner set and unset;
//  - the study document: the shipped studies load with their defaults, every violation of a bad
//    one is located (file:line:col: field: value X violates: rule), `hector validate` knows it;
//  - a small study on the real Bo 105 models in-process through RunStudy does not depend on the
//    concurrency (1 vs 4 workers: bit-identical after the round trip), and its mission documents
//    load as missions.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <limits>

#include "hector/mission/mission_loader.hpp"
#include "hector/mission/study_loader.hpp"
#include "mission_job.hpp"
#include "process.hpp"
#include "study_job.hpp"

namespace hector::job {
namespace {

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

struct Values {
  int k = 0;
  double D() {
    ++k;
    switch (k % 7) {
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
  }
  int I() { return ++k; }
  std::string S() { return "s" + std::to_string(++k); }
};

mission::PayloadRange EveryFieldSet(bool corner, Values& v) {
  mission::PayloadRange r;
  r.mass_model = v.S();
  r.operating_mass_kg = v.D();
  r.max_takeoff_mass_kg = v.D();
  r.usable_fuel_kg = v.D();
  r.reserve_kg = v.D();
  for (int i = 0; i < 3; ++i) {
    mission::PayloadRangePoint p;
    p.payload_kg = v.D();
    p.fuel_kg = v.D();
    p.takeoff_mass_kg = v.D();
    p.range_km = v.D();
    p.cruise_speed_kt = v.D();
    p.climb_speed_kt = v.D();
    p.fuel_burn_kg = v.D();
    p.reserve_kg = v.D();
    p.time_s = v.D();
    p.limited_by = v.S();
    p.corner = v.S();
    p.converged = i % 2 == 0;
    p.reason = v.S();
    p.secant_iterations = v.I();
    p.residual = v.D();
    p.mean_aum_kg = v.D();
    p.segments = v.I();
    p.trim_points = v.I();
    p.engine_points = v.I();
    p.wall_time_s = v.D();
    p.mission.name = v.S();
    r.points.push_back(p);
  }
  r.max_payload_kg = v.D();
  r.max_range_km = v.D();
  if (corner) r.fuel_capacity_corner_payload_kg = v.D();
  r.converged = true;
  r.message = v.S();
  r.wall_time_s = v.D();
  r.missions = v.I();
  r.trim_points = v.I();
  r.engine_points = v.I();
  return r;
}

#define EXPECT_BITS(a, b) EXPECT_EQ(Bits(a), Bits(b)) << #a

void ExpectSame(const mission::PayloadRange& a, const mission::PayloadRange& b,
                bool wall_times = true) {
  EXPECT_EQ(a.mass_model, b.mass_model);
  EXPECT_BITS(a.operating_mass_kg, b.operating_mass_kg);
  EXPECT_BITS(a.max_takeoff_mass_kg, b.max_takeoff_mass_kg);
  EXPECT_BITS(a.usable_fuel_kg, b.usable_fuel_kg);
  EXPECT_BITS(a.reserve_kg, b.reserve_kg);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const auto& p = a.points[i];
    const auto& q = b.points[i];
    EXPECT_BITS(p.payload_kg, q.payload_kg);
    EXPECT_BITS(p.fuel_kg, q.fuel_kg);
    EXPECT_BITS(p.takeoff_mass_kg, q.takeoff_mass_kg);
    EXPECT_BITS(p.range_km, q.range_km);
    EXPECT_BITS(p.cruise_speed_kt, q.cruise_speed_kt);
    EXPECT_BITS(p.climb_speed_kt, q.climb_speed_kt);
    EXPECT_BITS(p.fuel_burn_kg, q.fuel_burn_kg);
    EXPECT_BITS(p.reserve_kg, q.reserve_kg);
    EXPECT_BITS(p.time_s, q.time_s);
    EXPECT_EQ(p.limited_by, q.limited_by);
    EXPECT_EQ(p.corner, q.corner);
    EXPECT_EQ(p.converged, q.converged);
    EXPECT_EQ(p.reason, q.reason);
    EXPECT_EQ(p.secant_iterations, q.secant_iterations);
    EXPECT_BITS(p.residual, q.residual);
    EXPECT_BITS(p.mean_aum_kg, q.mean_aum_kg);
    EXPECT_EQ(p.segments, q.segments);
    EXPECT_EQ(p.trim_points, q.trim_points);
    EXPECT_EQ(p.engine_points, q.engine_points);
    if (wall_times) {
      EXPECT_BITS(p.wall_time_s, q.wall_time_s);
    }
    EXPECT_EQ(p.mission.name, q.mission.name);
  }
  EXPECT_BITS(a.max_payload_kg, b.max_payload_kg);
  EXPECT_BITS(a.max_range_km, b.max_range_km);
  ASSERT_EQ(a.fuel_capacity_corner_payload_kg.has_value(),
            b.fuel_capacity_corner_payload_kg.has_value());
  if (a.fuel_capacity_corner_payload_kg) {
    EXPECT_BITS(*a.fuel_capacity_corner_payload_kg, *b.fuel_capacity_corner_payload_kg);
  }
  EXPECT_EQ(a.converged, b.converged);
  EXPECT_EQ(a.message, b.message);
  if (wall_times) {
    EXPECT_BITS(a.wall_time_s, b.wall_time_s);
  }
  EXPECT_EQ(a.missions, b.missions);
  EXPECT_EQ(a.trim_points, b.trim_points);
  EXPECT_EQ(a.engine_points, b.engine_points);
}

TEST(PayloadRangeStudyCodec, EveryFieldComesBackBitIdentical) {
  for (bool corner : {true, false}) {
    Values v;
    StudyResult r;
    r.kind = kPayloadRangeStudyKind;
    r.name = "every-field";
    r.payload_range = EveryFieldSet(corner, v);
    r.mission_documents = {"# proto-message: hector.doc.Mission\nheader { name: \"a\" }\n", "",
                           v.S()};
    r.provenance.strings["services"] = "dds";
    const auto back = ParseStudyResult(SerializeStudyResult(r));
    EXPECT_EQ(back.kind, r.kind);
    EXPECT_EQ(back.name, r.name);
    EXPECT_FALSE(back.performance.has_value());
    ASSERT_TRUE(back.payload_range.has_value());
    ExpectSame(*r.payload_range, *back.payload_range);
    EXPECT_EQ(back.mission_documents, r.mission_documents);
    EXPECT_EQ(back.provenance.strings, r.provenance.strings);
  }
}

TEST(PayloadRangeStudyCodec, DocumentsMustMatchThePoints) {
  Values v;
  StudyResult r;
  r.kind = kPayloadRangeStudyKind;
  r.payload_range = EveryFieldSet(false, v);
  r.mission_documents = {"only one"};
  EXPECT_THROW(SerializeStudyResult(r), std::logic_error);
}

// ------------------------------------------------------------------------------ the document
std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(PayloadRangeStudyDocument, TheShippedStudiesLoad) {
  for (const std::string model : {"paper", "flight-manual"}) {
    const auto path = test::SourcePath("data/studies/bo105-payload-range-" + model + ".textproto");
    const auto loaded = mission::LoadPayloadRangeStudy(path);
    ASSERT_TRUE(loaded.study.has_value()) << path;
    EXPECT_EQ(loaded.study->name, "bo105-payload-range-" + model);
    EXPECT_EQ(loaded.study->mass_model, model);
    EXPECT_EQ(loaded.study->aircraft_path, test::SourcePath("data/aircraft/bo105.textproto"));
    EXPECT_TRUE(loaded.study->payloads_kg.empty());  // 11 from 0 to the maximum payload
    EXPECT_EQ(loaded.study->cruise_altitude_m, 200.0);
    EXPECT_EQ(loaded.study->cruise_time_step_s, 120.0);
    EXPECT_EQ(loaded.study->concurrency, 8);
    const auto r = test::RunCommand({test::BinPath("hector"), "validate", path});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("ok (hector.doc.PayloadRangeStudy)"), std::string::npos) << r.out;
  }
}

TEST(PayloadRangeStudyDocument, DefaultsApply) {
  const auto dir = test::MakeTempDir();
  const auto path = Write(dir, "min.textproto",
                          "# proto-message: hector.doc.PayloadRangeStudy\n"
                          "header { kind: \"payload-range-study\" name: \"min\" version: 1 }\n"
                          "aircraft: \"" +
                              test::SourcePath("data/aircraft/bo105.textproto") + "\"\n");
  const auto loaded = mission::LoadPayloadRangeStudy(path);
  ASSERT_TRUE(loaded.study.has_value());
  EXPECT_EQ(loaded.study->mass_model, "paper");
  EXPECT_EQ(loaded.study->cruise_altitude_m, 200.0);
  EXPECT_EQ(loaded.study->reserve_kg, 0.0);
  EXPECT_EQ(loaded.study->cruise_time_step_s, 120.0);
  EXPECT_EQ(loaded.study->concurrency, 8);
}

const char* kBad =
    "# proto-message: hector.doc.PayloadRangeStudy\n"          // 1
    "header { kind: \"mission\" name: \"bad\" version: 1 }\n"  // 2
    "aircraft: \"%AIRCRAFT%\"\n"                               // 3
    "mass_model: \"brochure\"\n"                               // 4
    "payloads_kg: [0, -5]\n"                                   // 5
    "payload_step_kg: 50\n"                                    // 6
    "cruise_altitude_m: 2\n"                                   // 7
    "reserve_kg: -1\n"                                         // 8
    "cruise_time_step_s: 900\n"                                // 9
    "concurrency: 1000\n";                                     // 10

TEST(PayloadRangeStudyDocument, EveryViolationIsLocated) {
  const auto dir = test::MakeTempDir();
  std::string text = kBad;
  text.replace(text.find("%AIRCRAFT%"), 10, test::SourcePath("data/aircraft/bo105.textproto"));
  const auto path = Write(dir, "bad.textproto", text);
  const auto loaded = mission::LoadPayloadRangeStudy(path);
  EXPECT_FALSE(loaded.study.has_value());
  std::vector<std::string> got;
  for (const auto& d : loaded.diagnostics) got.push_back(d.ToString());
  const std::vector<std::string> want = {
      path +
          ":2:10: header.kind: value \"mission\" violates: kind must be \"payload-range-study\" "
          "for this document type",
      path +
          ":4:1: mass_model: value \"brochure\" violates: a mass model of the aircraft (paper | "
          "flight-manual; \"\" = paper)",
      path + ":5:1: payloads_kg[1]: value -5 violates: 0 <= payloads_kg <= 100000",
      path +
          ":6:1: payload_step_kg: value 50 violates: payload_step_kg is 0 when payloads_kg lists "
          "the payloads (one or the other)",
      path +
          ":7:1: cruise_altitude_m: value 2 violates: 3 < cruise_altitude_m <= 6000 (above the 3 m "
          "hover height; 0 = 200)",
      path + ":8:1: reserve_kg: value -1 violates: 0 <= reserve_kg <= 10000",
      path + ":9:1: cruise_time_step_s: value 900 violates: 0 <= cruise_time_step_s <= 600",
      path + ":10:1: concurrency: value 1000 violates: 0 <= concurrency <= 256",
  };
  for (const auto& w : want) {
    EXPECT_NE(std::find(got.begin(), got.end(), w), got.end()) << "missing: " << w << "\ngot:\n"
                                                               << ::testing::PrintToString(got);
  }
  EXPECT_EQ(got.size(), want.size()) << ::testing::PrintToString(got);
  // `hector validate` and `hector payload-range --study` report them before any model runs.
  auto r = test::RunCommand({test::BinPath("hector"), "validate", path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(path + ":10:1: concurrency: value 1000 violates"), std::string::npos)
      << r.err;
  r = test::RunCommand({test::BinPath("hector"), "payload-range", "--study", path, "--in-process"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(path + ":7:1: cruise_altitude_m: value 2 violates"), std::string::npos)
      << r.err;
  r = test::RunCommand({test::BinPath("hector"), "payload-range", "--study", path, "--reserve-kg",
                        "5", "--in-process"});
  EXPECT_EQ(r.exit_code, 2) << r.err;  // --study excludes the flags that define a study
}

// ------------------------------------------------------------------- a real study, in-process
StudyResult RunSmallStudy(int concurrency, LoadedStudy* loaded_out = nullptr) {
  const std::string text =
      "# proto-message: hector.doc.PayloadRangeStudy\n"
      "header { kind: \"payload-range-study\" name: \"codec\" version: 1 provenance { source: "
      "\"test\" } }\n"
      "aircraft: \"" +
      test::SourcePath("data/aircraft/bo105.textproto") +
      "\"\n"
      "mass_model: \"flight-manual\"\n"
      "payloads_kg: [150]\n"
      "cruise_time_step_s: 600\n"
      "concurrency: " +
      std::to_string(concurrency) + "\n";
  const auto bundle = BuildStudyBundle("<flags>", text, "run-codec");
  const auto study = LoadStudy(bundle);
  if (loaded_out) *loaded_out = study;
  auto trim = MakeInProcessTrimPort(study.aircraft, study.aircraft_ref);
  auto engine = MakeInProcessEnginePort(study.engine, study.engine_ref);
  return RunStudy(study, {trim.get(), engine.get(), nullptr});
}

TEST(PayloadRangeStudyRun, DoesNotDependOnConcurrencyAndRoundTrips) {
  LoadedStudy loaded;
  const auto serial = RunSmallStudy(1, &loaded);
  ASSERT_TRUE(serial.payload_range.has_value());
  const auto& s = *serial.payload_range;
  // 150 kg, the zero-payload, fuel-capacity and maximum-payload corners.
  ASSERT_EQ(s.points.size(), 4u) << s.message;
  EXPECT_TRUE(s.converged) << s.message;
  EXPECT_TRUE(s.fuel_capacity_corner_payload_kg.has_value());
  ASSERT_EQ(serial.mission_documents.size(), s.points.size());
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    EXPECT_GT(s.points[i].range_km, 0.0);
    EXPECT_GT(s.points[i].trim_points, 0);
    // The point's mission document loads as a mission with the point's payload.
    const auto m = mission::ParseMission(loaded.aircraft_ref.name() + ".point.textproto",
                                         serial.mission_documents[i]);
    ASSERT_TRUE(m.mission.has_value()) << serial.mission_documents[i].substr(0, 400);
    EXPECT_EQ(m.mission->initial_payload_kg, s.points[i].payload_kg);
    EXPECT_EQ(m.mission->mass_model, "flight-manual");
  }
  const auto back = ParseStudyResult(SerializeStudyResult(serial));
  ExpectSame(s, *back.payload_range);
  EXPECT_EQ(back.mission_documents, serial.mission_documents);

  const auto parallel = RunSmallStudy(4);
  ASSERT_TRUE(parallel.payload_range.has_value());
  // Everything computed (wall times aside) and every mission document is the same to the bit.
  ExpectSame(s, *parallel.payload_range, /*wall_times=*/false);
  EXPECT_EQ(parallel.mission_documents, serial.mission_documents);
  // Four workers had several points in flight together.
  EXPECT_GT(parallel.provenance.trim_counters.max_in_flight, 1u);
}

}  // namespace
}  // namespace hector::job
