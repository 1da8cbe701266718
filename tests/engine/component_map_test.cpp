// pyCycle-format component maps (data/engine-maps/): loading, bilinear interpolation at
// alpha slice 0, out-of-map flags and errors on malformed files.
#include "hector/engine/component_map.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hector/common/errors.hpp"

namespace hector::engine {
namespace {

const std::filesystem::path kMaps = std::filesystem::path(HECTOR_SOURCE_DIR) / "data/engine-maps";

nlohmann::json ReadJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The ConfigError message for `text` parsed as file "bad.json" (empty if it parses).
std::string ParseError(const std::string& text) {
  try {
    ComponentMap::Parse(text, "bad.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ComponentMap, LoadsAxi5Compressor) {
  const ComponentMap m = ComponentMap::Load(kMaps / "axi5.json");
  EXPECT_EQ(m.name(), "AXI5");
  EXPECT_EQ(m.kind(), MapKind::kCompressor);
  EXPECT_EQ(m.alpha(), 0.0);
  EXPECT_EQ(m.speed_field(), "NcMap");
  EXPECT_EQ(m.x_field(), "RlineMap");
  EXPECT_EQ(m.speeds().size(), 10U);
  EXPECT_EQ(m.x_values().size(), 9U);
  ASSERT_TRUE(m.rline_stall().has_value());
  EXPECT_EQ(*m.rline_stall(), 1.0);
  EXPECT_TRUE(m.HasTable("WcMap") && m.HasTable("effMap") && m.HasTable("PRmap"));
  // The file's design point: Nc 1.0, R-line 2.0 → PR 5.2, Wc 30.0 lbm/s.
  EXPECT_EQ(m.Interpolate("PRmap", 1.0, 2.0).value, 5.2);
  EXPECT_EQ(m.Interpolate("WcMap", 1.0, 2.0).value, 30.0);
}

TEST(ComponentMap, LoadsHpt1269Turbine) {
  const ComponentMap m = ComponentMap::Load(kMaps / "hpt1269.json");
  EXPECT_EQ(m.name(), "HPT1269");
  EXPECT_EQ(m.kind(), MapKind::kTurbine);
  EXPECT_EQ(m.alpha(), 1.0);
  EXPECT_EQ(m.speed_field(), "NpMap");
  EXPECT_EQ(m.x_field(), "PRmap");
  EXPECT_EQ(m.speeds().size(), 6U);
  EXPECT_EQ(m.x_values().size(), 20U);
  EXPECT_TRUE(m.HasTable("WpMap") && m.HasTable("effMap"));
  EXPECT_FALSE(m.HasTable("PRmap"));
  EXPECT_FALSE(m.rline_stall().has_value());
}

// Every grid node of every table returns the file's value exactly (alpha slice 0), read here
// independently with nlohmann-json.
TEST(ComponentMap, InterpolationReturnsGridValuesAtNodes) {
  for (const char* f : {"axi5.json", "hpt1269.json"}) {
    const ComponentMap m = ComponentMap::Load(kMaps / f);
    const nlohmann::json doc = ReadJson(kMaps / f);
    for (const std::string& table : m.table_names()) {
      for (std::size_t i = 0; i < m.speeds().size(); ++i) {
        for (std::size_t j = 0; j < m.x_values().size(); ++j) {
          const double expected = doc[table][0][i][j].get<double>();
          const MapLookup r = m.Interpolate(table, m.speeds()[i], m.x_values()[j]);
          EXPECT_EQ(r.value, expected) << f << " " << table << " " << i << " " << j;
          EXPECT_FALSE(r.out_of_map());
          EXPECT_EQ(m.Node(table, i, j), expected);
        }
      }
    }
  }
}

TEST(ComponentMap, InterpolationIsBilinearBetweenNodes) {
  const ComponentMap m = ComponentMap::Load(kMaps / "axi5.json");
  const auto& s = m.speeds();
  const auto& x = m.x_values();
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    for (std::size_t j = 0; j + 1 < x.size(); ++j) {
      for (double u : {0.25, 0.5, 0.8}) {
        for (double v : {0.1, 0.5, 0.7}) {
          const double f00 = m.Node("effMap", i, j);
          const double f01 = m.Node("effMap", i, j + 1);
          const double f10 = m.Node("effMap", i + 1, j);
          const double f11 = m.Node("effMap", i + 1, j + 1);
          const double expected =
              (1 - u) * (1 - v) * f00 + (1 - u) * v * f01 + u * (1 - v) * f10 + u * v * f11;
          const MapLookup r =
              m.Interpolate("effMap", s[i] + u * (s[i + 1] - s[i]), x[j] + v * (x[j + 1] - x[j]));
          // Same formula, other association of the products: agreement to a few ulps of ~1.
          EXPECT_NEAR(r.value, expected, 1e-14) << i << " " << j << " " << u << " " << v;
          EXPECT_FALSE(r.out_of_map());
        }
      }
    }
  }
}

TEST(ComponentMap, OutOfMapIsFlaggedPerAxis) {
  const ComponentMap c = ComponentMap::Load(kMaps / "axi5.json");
  const MapLookup low_speed = c.Interpolate("WcMap", 0.3, 2.0);
  EXPECT_TRUE(low_speed.out_of_map());
  EXPECT_TRUE(low_speed.speed_out_of_map);
  EXPECT_FALSE(low_speed.x_out_of_map);
  const MapLookup high_rline = c.Interpolate("WcMap", 1.0, 2.7);
  EXPECT_TRUE(high_rline.x_out_of_map);
  EXPECT_FALSE(high_rline.speed_out_of_map);
  const ComponentMap t = ComponentMap::Load(kMaps / "hpt1269.json");
  const MapLookup low_pr = t.Interpolate("effMap", 100.0, 2.5);
  EXPECT_TRUE(low_pr.x_out_of_map);
  EXPECT_FALSE(t.Interpolate("effMap", 110.0, 8.0).out_of_map());  // the far corner is inside
  EXPECT_TRUE(t.Interpolate("effMap", 110.0001, 8.0).speed_out_of_map);
}

TEST(ComponentMap, UnknownTableIsAModelError) {
  const ComponentMap c = ComponentMap::Load(kMaps / "axi5.json");
  EXPECT_THROW(c.Interpolate("WpMap", 1.0, 2.0), ModelError);
}

constexpr const char* kGood = R"({
  "name": "T", "kind": "compressor", "alphaMap": [0.0],
  "NcMap": [0.5, 1.0], "RlineMap": [1.0, 2.0, 3.0],
  "WcMap":  [[[1, 2, 3], [4, 5, 6]]],
  "effMap": [[[0.7, 0.8, 0.7], [0.75, 0.85, 0.75]]],
  "PRmap":  [[[1.5, 1.4, 1.3], [2.5, 2.4, 2.3]]]
})";

TEST(ComponentMap, SmallValidFixtureParses) {
  const ComponentMap m = ComponentMap::Parse(kGood, "good.json");
  EXPECT_EQ(m.Interpolate("WcMap", 0.75, 1.5).value, 3.0);  // mean of 1, 2, 4, 5
}

TEST(ComponentMap, MalformedMapErrorsNameFileAndField) {
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
  };
  const std::string good = kGood;
  struct Case {
    std::string text;
    std::string field;
  };
  const Case cases[] = {
      {"{\"name\": \"T\", ", "(document)"},                     // syntax
      {replace(good, "\"name\": \"T\", ", ""), "name"},         // missing
      {replace(good, "\"compressor\"", "\"fan\""), "kind"},     // bad enum
      {replace(good, "[0.5, 1.0]", "[1.0, 0.5]"), "NcMap[1]"},  // not increasing
      {replace(good, "[0.5, 1.0]", "[0.5]"), "NcMap"},          // too short
      {replace(good, "\"RlineMap\": [1.0, 2.0, 3.0]", "\"RlineMap\": [1.0, \"2\", 3.0]"),
       "RlineMap[1]"},                                                                      // type
      {replace(good, "[[[1, 2, 3], [4, 5, 6]]]", "[[[1, 2, 3], [4, 5]]]"), "WcMap[0][1]"},  // shape
      {replace(good, "[[[1, 2, 3], [4, 5, 6]]]", "[[[1, 2, 3]]]"), "WcMap[0]"},
      {replace(good, "[[[1.5, 1.4, 1.3], [2.5, 2.4, 2.3]]]",
               "[[[1.5, 1.4, 1.3], [2.5, null, 2.3]]]"),
       "PRmap[0][1][1]"},
      {replace(good, ",\n  \"PRmap\":  [[[1.5, 1.4, 1.3], [2.5, 2.4, 2.3]]]", ""), "PRmap"},
  };
  for (const Case& c : cases) {
    const std::string msg = ParseError(c.text);
    ASSERT_FALSE(msg.empty()) << c.field;
    EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.field), std::string::npos) << "expected field " << c.field << ": " << msg;
  }
}

TEST(ComponentMap, MissingFileErrorNamesFile) {
  try {
    ComponentMap::Load(kMaps / "no-such-map.json");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-map.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hector::engine
