// Document errors name file, line and column; semantic errors name the field path, the value and
// the rule, and every violation is reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "hector/config/document.hpp"
#include "hector/proto/mission.pb.h"

namespace hector::config {
namespace {

std::string Fixture(const std::string& name) {
  return std::string(HECTOR_SOURCE_DIR) + "/tests/data/docs/" + name;
}

std::string Dump(const Diagnostics& ds) {
  std::string s;
  for (const auto& d : ds) s += d.ToString() + "\n";
  return s;
}

const Diagnostic* Find(const Diagnostics& ds, const std::string& field) {
  auto it = std::find_if(ds.begin(), ds.end(), [&](const Diagnostic& d) { return d.field == field; });
  return it == ds.end() ? nullptr : &*it;
}

TEST(ConfigErrors, ValidMissionLoads) {
  auto doc = LoadDocument(Fixture("good_mission.textproto"));
  EXPECT_TRUE(doc.ok()) << Dump(doc.diagnostics);
  EXPECT_EQ(doc.type_name, "hector.doc.Mission");
  const auto& m = dynamic_cast<const doc::Mission&>(*doc.message);
  EXPECT_EQ(m.tasks_size(), 4);
  EXPECT_DOUBLE_EQ(m.tasks(2).cruise().airspeed_m_per_s(), 60.0);
}

TEST(ConfigErrors, SyntaxErrorNamesLineAndColumn) {
  auto doc = LoadDocument(Fixture("syntax_error.textproto"));
  ASSERT_FALSE(doc.ok());
  ASSERT_EQ(doc.diagnostics.size(), 1u) << Dump(doc.diagnostics);
  const auto& d = doc.diagnostics[0];
  EXPECT_EQ(d.where.file, Fixture("syntax_error.textproto"));
  // `aircraft "x"` on line 9: the parser expects ':' (or '{') after a scalar field name; the
  // column is 1-based (protobuf reports 0-based, fastdds-notes #21).
  EXPECT_EQ(d.where.line, 9);
  EXPECT_EQ(d.where.column, 10);
  EXPECT_EQ(d.ToString().rfind(Fixture("syntax_error.textproto") + ":9:10: ", 0), 0u) << d.ToString();
}

TEST(ConfigErrors, EverySemanticViolationIsReportedWithFieldValueAndRule) {
  auto doc = LoadDocument(Fixture("semantic_errors.textproto"));
  ASSERT_FALSE(doc.ok());
  const auto& ds = doc.diagnostics;
  struct Expect {
    std::string field;
    int line;
    std::string value;
    std::string rule;
  };
  const std::vector<Expect> expected = {
      {"header.kind", 3, "\"aircraft\"", "kind must be \"mission\""},
      {"header.name", 4, "\"Bad Name\"", "[a-z0-9][a-z0-9._-]*"},
      {"header.version", 5, "0", "version >= 1"},
      {"ambient.isa_deviation_K", 8, "75", "-60 <= isa_deviation_K <= 60"},
      {"time_step_s", 9, "-5", "0 <= time_step_s <= 60"},
      {"origin.latitude_deg", 10, "95", "-90 <= latitude_deg <= 90"},
      {"tasks[0].ground_idle.duration_s", 11, "0", "duration_s > 0"},
      {"tasks[1].cruise.airspeed_m_per_s", 16, "-60", "0.1 <= airspeed_m_per_s <= 100"},
      {"tasks[2].element", 19, "", "must set exactly one of"},
      // The aircraft document is resolved relative to the mission file and must load.
      {"aircraft", 7, "\"bo105.textproto\"", "an aircraft document"},
  };
  for (const auto& e : expected) {
    const auto* d = Find(ds, e.field);
    ASSERT_NE(d, nullptr) << "no diagnostic for " << e.field << "\n" << Dump(ds);
    EXPECT_EQ(d->where.line, e.line) << d->ToString();
    EXPECT_GT(d->where.column, 0) << d->ToString();
    if (!e.value.empty()) {
      EXPECT_NE(d->message.find("value " + e.value), std::string::npos) << d->ToString();
    }
    EXPECT_NE(d->message.find(e.rule), std::string::npos) << d->ToString();
  }
  EXPECT_EQ(ds.size(), expected.size()) << Dump(ds);
}

TEST(ConfigErrors, MissingTypeLineIsAnErrorAndTypeFlagOverrides) {
  auto doc = LoadDocument(Fixture("no_type_line.textproto"));
  ASSERT_FALSE(doc.ok());
  ASSERT_EQ(doc.diagnostics.size(), 1u);
  EXPECT_EQ(doc.diagnostics[0].field, "proto-message");
  EXPECT_NE(doc.diagnostics[0].message.find("hector.doc.Mission"), std::string::npos);

  auto typed = LoadDocument(Fixture("no_type_line.textproto"), std::string("Mission"));
  EXPECT_EQ(typed.type_name, "hector.doc.Mission");
  // Parsed, then the semantic checks run: an empty mission lacks aircraft, origin and tasks.
  EXPECT_NE(Find(typed.diagnostics, "aircraft"), nullptr) << Dump(typed.diagnostics);
  EXPECT_NE(Find(typed.diagnostics, "origin"), nullptr);
  EXPECT_NE(Find(typed.diagnostics, "tasks"), nullptr);
}

TEST(ConfigErrors, UnknownTypeAndUnreadableFile) {
  auto doc = ParseDocument("x.textproto", "# proto-message: hector.doc.Nope\n");
  ASSERT_EQ(doc.diagnostics.size(), 1u);
  EXPECT_NE(doc.diagnostics[0].message.find("hector.doc.Nope"), std::string::npos);
  auto missing = LoadDocument("/nonexistent/m.textproto");
  ASSERT_EQ(missing.diagnostics.size(), 1u);
  EXPECT_NE(missing.diagnostics[0].ToString().find("/nonexistent/m.textproto"), std::string::npos);
}

TEST(ConfigErrors, ProtoMessageLine) {
  EXPECT_EQ(ProtoMessageLine("# proto-message: hector.doc.Mission\nx: 1\n"), "hector.doc.Mission");
  EXPECT_EQ(ProtoMessageLine("# comment\n#   proto-message:   Mission  \n"), "hector.doc.Mission");
  EXPECT_EQ(ProtoMessageLine("x: 1\n# proto-message: Mission\n"), "");
}

}  // namespace
}  // namespace hector::config
