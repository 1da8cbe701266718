// The one result writer (issue 8): JSON keys of the result document, every value one number, CSV
// one row per segment with the JSON segment fields, plots through gnuplot, the text summary.
#include "hector/mission/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "fake_ports.hpp"
#include "hector/common/errors.hpp"
#include "hector/mission/mission_runner.hpp"

namespace hector::mission {
namespace {

using Json = nlohmann::json;

MissionProfile Profile(double pickup_kg = 0.0) {
  MissionProfile p;
  struct P {
    SegmentKind kind;
    double d, v, payload, climb;
  };
  const std::vector<P> pieces{{SegmentKind::kGroundIdle, 30.0, 0.0, 0.0, 0.0},
                              {SegmentKind::kVerticalClimb, 12.0, 0.0, 0.0, 1.5},
                              {SegmentKind::kClimb, 40.0, 40.0, 0.0, 5.0},
                              {SegmentKind::kCruise, 120.0, 60.0, 0.0, 0.0},
                              {SegmentKind::kHover, 20.0, 0.0, pickup_kg, 0.0},
                              {SegmentKind::kGroundIdle, 10.0, 0.0, pickup_kg, 0.0}};
  double t = 0.0;
  int task = 0;
  for (const auto& x : pieces) {
    for (double s = 0.0; s < x.d - 1e-9; s += 5.0) {
      Segment g;
      g.index = static_cast<int>(p.segments.size());
      g.task_index = task;
      g.task_label = std::string(SegmentKindName(x.kind)) + "-" + std::to_string(task);
      g.kind = x.kind;
      g.t_start_s = t + s;
      g.t_end_s = t + std::min(s + 5.0, x.d);
      g.airspeed_m_per_s = x.v;
      g.climb_rate_m_per_s = x.climb;
      g.altitude_agl_m = x.kind == SegmentKind::kGroundIdle ? 0.0 : 50.0;
      g.altitude_msl_m = g.altitude_agl_m + 400.0;
      g.intake_mach = x.v / 340.0;
      g.payload_kg = x.payload;
      g.idle_power_fraction = x.kind == SegmentKind::kGroundIdle ? 0.2 : 0.0;
      p.segments.push_back(g);
    }
    t += x.d;
    ++task;
  }
  p.time_s = t;
  p.range_m = 9600.0;
  return p;
}

MissionRunOptions Options() {
  MissionRunOptions o;
  o.aircraft.operating_mass_kg = 2200.0;
  o.aircraft.max_takeoff_mass_kg = 2500.0;
  o.aircraft.usable_fuel_kg = 456.0;
  o.aircraft.power_available_per_engine_W = 257e3;
  o.aircraft.design_power_per_engine_W = 313e3;
  return o;
}

MissionResult RunFake(double pickup_kg = 0.0) {
  testing::FakePorts fakes;
  auto r = RunMission("report-test", Profile(pickup_kg), fakes.ports(), Options());
  r.provenance.models["aircraft"] = "bo105 sha256:0123";
  r.provenance.strings["version"] = "test";
  r.provenance.services.push_back({"trim", "in-process", 3, 40});
  return r;
}

/// Every leaf is a number, except the named string fields; `path` for the failure message.
void ExpectNumbers(const Json& j, const std::string& path, const std::set<std::string>& strings,
                   int* leaves) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      std::string child = path;
      child += '.';
      child += k;
      ExpectNumbers(v, child, strings, leaves);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) ExpectNumbers(j[i], path + "[]", strings, leaves);
  } else {
    ++*leaves;
    const std::string key = path.substr(path.rfind('.') + 1);
    if (path == ".infeasible") {
      EXPECT_TRUE(j.is_null()) << path;  // the one null: a feasible mission
    } else if (strings.count(key)) {
      EXPECT_TRUE(j.is_string()) << path;
    } else if (key == "converged") {
      EXPECT_TRUE(j.is_boolean()) << path;
    } else {
      EXPECT_TRUE(j.is_number()) << path << " = " << j.dump();  // NaN would be null
    }
  }
}

TEST(MissionReport, JsonHasEveryKeyOfTheResultDocumentAndOnlyNumbers) {
  const auto r = RunFake();
  ASSERT_EQ(r.status, MissionStatus::kConverged) << r.message;
  const Json j = Json::parse(WriteJson(r));
  for (const char* key :
       {"mission", "converged", "iterations", "time_s", "range_km", "fuel_burn_kg", "co2_kg",
        "h2o_kg", "nox_kg", "takeoff_fuel_kg", "reserve_kg", "p_mean_hp", "wf_mean_kg_per_s",
        "ei_nox_mean_g_per_kg", "foca", "infeasible", "segments", "provenance"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* c : {"foca-approx", "foca-lower", "foca-upper"}) {
    EXPECT_TRUE(j["nox_kg"].contains(c)) << c;
    EXPECT_TRUE(j["ei_nox_mean_g_per_kg"].contains(c)) << c;
    EXPECT_TRUE(j["foca"]["nox_kg"].contains(c)) << c;
    EXPECT_TRUE(j["foca"]["re_nox_pct"].contains(c)) << c;
  }
  EXPECT_TRUE(j["ei_nox_mean_g_per_kg"].contains("foca"));
  for (const char* key : {"fuel_burn_kg", "nox_kg", "re_fuel_burn_pct", "re_nox_pct"}) {
    EXPECT_TRUE(j["foca"].contains(key)) << key;
  }
  EXPECT_TRUE(j["infeasible"].is_null());
  EXPECT_EQ(j["mission"], "report-test");
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["segments"].size(), r.segments.size());
  EXPECT_DOUBLE_EQ(j["fuel_burn_kg"].get<double>(), r.fuel_burn_kg);
  EXPECT_EQ(j["provenance"]["schedule"], "sequential");
  EXPECT_EQ(j["provenance"]["models"]["aircraft"], "bo105 sha256:0123");
  EXPECT_EQ(j["provenance"]["services"][0]["requests"], 3);
  EXPECT_GT(j["provenance"]["ports"]["trim"]["requests"].get<double>(), 0.0);
  // The §6 time-history fields of a segment.
  const auto& s = j["segments"][0];
  for (const char* key : {"time_s",
                          "latitude_deg",
                          "altitude_agl_m",
                          "airspeed_m_per_s",
                          "climb_rate_m_per_s",
                          "aum_kg",
                          "theta0_rad",
                          "pitch_rad",
                          "total_power_W",
                          "engine_power_W",
                          "power_margin_W",
                          "fuel_flow_kg_per_s",
                          "sfc_kg_per_J",
                          "tet_K",
                          "opr",
                          "p3_Pa",
                          "t3_K",
                          "w3_kg_per_s",
                          "n1_pct",
                          "ei_nox_g_per_kg",
                          "nox_rate_kg_per_s",
                          "co2_rate_kg_per_s",
                          "cumulative_fuel_kg",
                          "cumulative_nox_kg",
                          "trim_flags",
                          "engine_flags"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  int leaves = 0;
  ExpectNumbers(j, "",
                {"mission", "status", "message", "reserve_policy", "task_label", "kind", "schedule",
                 "aircraft", "version", "service", "instance_id"},
                &leaves);
  EXPECT_GT(leaves, 100);
}

TEST(MissionReport, JsonReadsBackExactly) {
  for (double pickup : {0.0, 400.0}) {
    const auto r = RunFake(pickup);
    const std::string text = WriteJson(r);
    const auto back = ResultFromJson(Json::parse(text));
    EXPECT_EQ(WriteJson(back), text);
    EXPECT_EQ(WriteCsv(back), WriteCsv(r));
    EXPECT_EQ(back.fuel_burn_kg, r.fuel_burn_kg);
    EXPECT_EQ(back.segments.size(), r.segments.size());
    EXPECT_EQ(back.infeasible.has_value(), r.infeasible.has_value());
  }
  Json broken = ResultToJson(RunFake());
  broken.erase("fuel_burn_kg");
  try {
    ResultFromJson(broken);
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("fuel_burn_kg"), std::string::npos) << e.what();
  }
}

TEST(MissionReport, InfeasibleIsAnObjectWithSegmentAndReason) {
  const auto r = RunFake(400.0);  // AUM above MTOW after the pick-up
  ASSERT_TRUE(r.infeasible);
  const Json j = ResultToJson(r);
  ASSERT_TRUE(j["infeasible"].is_object());
  EXPECT_EQ(j["infeasible"]["segment"], r.infeasible->segment);
  EXPECT_EQ(j["infeasible"]["what"], "aum_above_mtow");
  EXPECT_TRUE(j["infeasible"]["reason"].is_string());
  EXPECT_TRUE(j["infeasible"]["margin"].is_number());
  EXPECT_EQ(j["status"], "infeasible");
}

TEST(MissionReport, CsvHasOneRowPerSegmentWithTheJsonFields) {
  const auto r = RunFake();
  const std::string csv = WriteCsv(r);
  std::istringstream in(csv);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), r.segments.size() + 1);
  auto count = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const auto cols = CsvColumns(r);
  EXPECT_EQ(count(lines[0]), static_cast<long>(cols.size()));
  for (size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(count(lines[i]), count(lines[0])) << i;
  // The same field names as the JSON segments (maps flattened as name.calibration).
  const Json seg = ResultToJson(r)["segments"][0];
  size_t json_leaves = 0;
  for (const auto& [k, v] : seg.items()) json_leaves += v.is_object() ? v.size() : 1;
  EXPECT_EQ(cols.size(), json_leaves);
  for (const auto& c : cols) {
    const auto dot = c.find('.');
    if (dot == std::string::npos) {
      EXPECT_TRUE(seg.contains(c)) << c;
    } else {
      EXPECT_TRUE(seg[c.substr(0, dot)].contains(c.substr(dot + 1))) << c;
    }
  }
  EXPECT_EQ(lines[0].rfind("task_label,kind,index", 0), 0u);
}

TEST(MissionReport, PlotsNeedGnuplotAndSayHowToInstallIt) {
  const auto r = RunFake();
  PlotOptions o;
  o.gnuplot = "hector-no-such-gnuplot";
  try {
    WritePlots(r, std::filesystem::temp_directory_path() / "hector-plots-none", o);
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
}

TEST(MissionReport, PlotsAreWrittenWithGnuplot) {
  // gnuplot is a dependency of the project (deploy/install-deps.sh installs gnuplot-nox before
  // `make test`): missing, the test fails rather than skips.
  ASSERT_FALSE(FindGnuplot().empty()) << "gnuplot not installed (deploy/install-deps.sh installs gnuplot-nox)";
  const auto r = RunFake();
  const auto dir =
      std::filesystem::temp_directory_path() / ("hector-plots-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  for (const std::string format : {"svg", "png"}) {
    PlotOptions o;
    o.format = format;
    const auto images = WritePlots(r, dir, o);
    ASSERT_EQ(images.size(), 6u);
    for (const auto& p : images) {
      EXPECT_TRUE(std::filesystem::exists(p)) << p;
      EXPECT_GT(std::filesystem::file_size(p), 500u) << p;
      EXPECT_EQ(p.extension(), "." + format);
    }
  }
  std::ifstream svg(dir / "p3_nox_climb.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("<svg"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(MissionReport, SummaryListsTheTablesFields) {
  const auto r = RunFake();
  const std::string s = FormatSummary(r);
  for (const char* key :
       {"time", "range", "fuel burn", "CO2", "H2O", "NOx (foca-approx)", "NOx (foca-lower)",
        "NOx (foca-upper)", "P_mean", "Wf_mean", "EI_NOx(P_mean) foca", "relative error",
        "fuel iterations", "in-process"}) {
    EXPECT_NE(s.find(key), std::string::npos) << key << "\n" << s;
  }
}

TEST(MissionReport, PerformancePlotsAreWrittenWithGnuplot) {
  ASSERT_FALSE(FindGnuplot().empty()) << "gnuplot not installed (deploy/install-deps.sh installs gnuplot-nox)";
  PerformanceCurve c;
  c.request.gross_mass_kg = 2300;
  for (double v : {40.0, 60.0, 80.0}) {
    PerformancePoint p;
    p.airspeed_kt = v;
    p.fuel_flow_kg_per_h = 100 + (v - 60) * (v - 60) / 20;
    p.specific_range_km_per_kg = v * 1.852 / p.fuel_flow_kg_per_h;
    p.feasible = true;
    c.points.push_back(p);
  }
  c.vbe = SpeedOptimum{60.0, 100.0, 3, false};
  c.vbr = SpeedOptimum{80.0, 80 * 1.852 / 120.0, 3, false};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hector-performance-plots-" + std::to_string(::getpid()));
  const auto images = WritePerformancePlots({c}, dir);
  ASSERT_EQ(images.size(), 2u);
  for (const auto& p : images) EXPECT_GT(std::filesystem::file_size(p), 0u) << p;
  EXPECT_TRUE(std::filesystem::exists(dir / "performance_curves.dat"));
  std::filesystem::remove_all(dir);
}

// The hover-ceiling plot: one block per ISA deviation with every mass, the +-5 % bars, NaN where a
// ceiling has no value (too heavy to hover at sea level), and the image written by gnuplot.
TEST(MissionReport, HoverCeilingPlotHasOneBlockPerIsaDeviation) {
  std::vector<HoverCeiling> ceilings;
  for (double d : {0.0, 20.0}) {
    for (double m : {2000.0, 2500.0}) {
      HoverCeiling c;
      c.request.gross_mass_kg = m;
      c.request.isa_dev_K = d;
      if (!(d == 20.0 && m == 2500.0)) {
        c.oge.altitude_m = 5000.0 - m - 30 * d;
        c.ige.altitude_m = *c.oge.altitude_m + 700.0;
        c.oge_power_minus5.altitude_m = *c.oge.altitude_m + 400.0;
        c.oge_power_plus5.altitude_m = *c.oge.altitude_m - 400.0;
      }
      ceilings.push_back(c);
    }
  }
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hector-ceiling-plot-" + std::to_string(::getpid()));
  const auto image = WriteCeilingPlot(ceilings, dir);
  EXPECT_GT(std::filesystem::file_size(image), 0u) << image;
  std::ifstream in(dir / "hover_ceiling.dat");
  std::stringstream text;
  text << in.rdbuf();
  const auto s = text.str();
  EXPECT_NE(s.find("# ISA +0 K\n2000 3000 3400 2600 3700\n2500 2500 2900 2100 3200\n"), std::string::npos) << s;
  EXPECT_NE(s.find("# ISA +20 K\n2000 2400 2800 2000 3100\n2500 NaN NaN NaN NaN\n"), std::string::npos) << s;
  std::filesystem::remove_all(dir);
}

// The published comparison (methodology §6) printed under the summary: labelled, only the
// published quantities, relative differences for totals and absolute ones for percentages.
TEST(MissionReport, ComparisonTableIsLabelledAndListsOnlyPublishedQuantities) {
  const auto r = RunFake();
  PublishedComparison c;
  c.label = "HECTOR";
  c.source = "Goulos et al. 2015";
  c.fuel_burn_kg = r.fuel_burn_kg * 0.5;  // hector = 2 x published: +100.0 %
  c.re_fuel_burn_pct = r.foca.re_fuel_burn_pct - 1.0;  // absolute difference +1.00
  c.idle_time_fraction = 0.41;
  const std::string s = FormatComparison(r, c);
  EXPECT_EQ(s.rfind("HECTOR (Goulos et al. 2015): comparison only, never a calibration target", 0), 0u) << s;
  EXPECT_NE(s.find("fuel burn [kg]"), std::string::npos) << s;
  EXPECT_NE(s.find("+100.0 %"), std::string::npos) << s;
  EXPECT_NE(s.find("RE fuel burn (simplified) [%]"), std::string::npos) << s;
  EXPECT_NE(s.find("+1.00"), std::string::npos) << s;
  EXPECT_NE(s.find("idle share of mission time"), std::string::npos) << s;
  // Not published: not printed.
  EXPECT_EQ(s.find("CO2"), std::string::npos) << s;
  EXPECT_EQ(s.find("P_mean"), std::string::npos) << s;
}

}  // namespace
}  // namespace hector::mission
