// FormatMissionDocument is the inverse of the mission loader: PATM and LEM (every task kind they
// use, the loiter racetrack included) written and read back give the same mission, bit for bit
// in the segmented profile; a task's own time step and the mass model survive the round trip.
#include "hector/mission/mission_writer.hpp"

#include <gtest/gtest.h>

#include "hector/common/errors.hpp"
#include "hector/mission/mission_loader.hpp"
#include "hector/mission/segmenter.hpp"
#include "process.hpp"

namespace hector::mission {
namespace {

Mission Load(const std::string& path) {
  auto m = LoadMission(path);
  std::string dump;
  for (const auto& d : m.diagnostics) dump += d.ToString() + "\n";
  EXPECT_TRUE(m.mission.has_value()) << dump;
  return m.mission.value_or(Mission{});
}

void ExpectSameProfile(const Mission& a, const Mission& b) {
  const auto pa = SegmentMission(a);
  const auto pb = SegmentMission(b);
  ASSERT_EQ(pa.segments.size(), pb.segments.size());
  EXPECT_EQ(pa.time_s, pb.time_s);
  EXPECT_EQ(pa.range_m, pb.range_m);
  for (size_t i = 0; i < pa.segments.size(); ++i) {
    const auto& x = pa.segments[i];
    const auto& y = pb.segments[i];
    EXPECT_EQ(x.t_start_s, y.t_start_s) << i;
    EXPECT_EQ(x.position.latitude_deg, y.position.latitude_deg) << i;
    EXPECT_EQ(x.position.longitude_deg, y.position.longitude_deg) << i;
    EXPECT_EQ(x.altitude_msl_m, y.altitude_msl_m) << i;
    EXPECT_EQ(x.airspeed_m_per_s, y.airspeed_m_per_s) << i;
    EXPECT_EQ(x.payload_kg, y.payload_kg) << i;
    EXPECT_EQ(x.task_label, y.task_label) << i;
  }
}

TEST(MissionWriter, ReferenceMissionsRoundTrip) {
  for (const char* rel : {"data/missions/patm.textproto", "data/missions/lem.textproto"}) {
    const std::string path = test::SourcePath(rel);
    Mission m = Load(path);
    MissionDocumentInfo info;
    info.aircraft = "../aircraft/bo105.textproto";
    info.provenance = {{"round-trip test", "written by FormatMissionDocument"}};
    const std::string text = FormatMissionDocument(m, info);
    ASSERT_EQ(text.rfind("# proto-message: hector.doc.Mission\n", 0), 0u);
    // Read back as a document beside the original (the aircraft path is relative to it).
    auto back = ParseMission(path, text);
    std::string dump;
    for (const auto& d : back.diagnostics) dump += d.ToString() + "\n";
    ASSERT_TRUE(back.mission.has_value()) << rel << "\n" << dump;
    EXPECT_EQ(back.mission->name, m.name);
    EXPECT_EQ(back.mission->tasks.size(), m.tasks.size());
    EXPECT_EQ(back.mission->reserve.Describe(), m.reserve.Describe());
    ExpectSameProfile(m, *back.mission);
  }
}

TEST(MissionWriter, TaskStepAndMassModelRoundTrip) {
  const std::string path = test::SourcePath("data/missions/patm.textproto");
  Mission m = Load(path);
  m.mass_model = "flight-manual";
  for (auto& t : m.tasks) {
    if (std::holds_alternative<CruiseTask>(t.data)) t.time_step_s = 37.5;
  }
  MissionDocumentInfo info;
  info.aircraft = "../aircraft/bo105.textproto";
  info.provenance = {{"round-trip test", ""}};
  auto back = ParseMission(path, FormatMissionDocument(m, info));
  ASSERT_TRUE(back.mission.has_value());
  EXPECT_EQ(back.mission->mass_model, "flight-manual");
  int cruise = 0;
  for (const auto& t : back.mission->tasks) {
    if (!std::holds_alternative<CruiseTask>(t.data)) continue;
    ++cruise;
    EXPECT_EQ(t.time_step_s, 37.5);
  }
  EXPECT_EQ(cruise, 3);
  ExpectSameProfile(m, *back.mission);
  // Cruise segments are cut at 37.5 s, the rest at the mission's 5 s.
  for (const auto& s : SegmentMission(*back.mission).segments) {
    EXPECT_LE(s.duration_s(), (s.kind == SegmentKind::kCruise ? 37.5 : 5.0) + 1e-9);
  }
}

TEST(MissionWriter, RejectsANameTheHeaderRulesReject) {
  Mission m;
  m.name = "Not A Name";
  EXPECT_THROW(FormatMissionDocument(m, {}), ConfigError);
}

}  // namespace
}  // namespace hector::mission
