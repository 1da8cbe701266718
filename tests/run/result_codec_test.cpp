// The protobuf result codec (hector.doc.MissionResultMsg) loses nothing: a real mission result
// (the short test mission on the in-process cores) serialized and parsed back writes the same
// JSON document, byte for byte.
#include <gtest/gtest.h>

#include "hector/mission/report.hpp"
#include "mission_job.hpp"
#include "process.hpp"

namespace hector::job {
namespace {

TEST(ResultCodec, RoundTripOfARealMissionWritesTheSameJson) {
  RunSettings settings;
  auto bundle = BuildBundle(test::SourcePath("tests/run/data/short.textproto"), settings);
  auto job = LoadJob(bundle);
  auto ports = MakeInProcessPorts(job);
  auto result = mission::RunMission(job.mission.name, job.profile, ports.ports(), job.options);
  FillModelProvenance(job, result);
  result.provenance.strings["services"] = "in-process";
  result.provenance.services.push_back({"trim", "in-process", 3, 4});
  ASSERT_TRUE(result.converged) << result.message;
  ASSERT_FALSE(result.segments.empty());
  const std::string bytes = SerializeResult(result);
  const auto back = ParseResult(bytes);
  EXPECT_EQ(mission::WriteJson(back), mission::WriteJson(result));
  EXPECT_THROW(ParseResult("not a result"), std::runtime_error);
}

TEST(ResultCodec, BundleCarriesEveryDocumentWithItsHash) {
  RunSettings settings;
  settings.schedule = "parallel";
  auto bundle = BuildBundle(test::SourcePath("data/missions/patm.textproto"), settings);
  EXPECT_FALSE(bundle.mission_text().empty());
  EXPECT_EQ(bundle.aircraft().kind(), "aircraft");
  EXPECT_EQ(bundle.engine().kind(), "engine");
  ASSERT_EQ(bundle.combustors_size(), 3);
  std::set<std::string> labels;
  for (const auto& c : bundle.combustors()) labels.insert(c.label());
  EXPECT_EQ(labels, (std::set<std::string>{"foca-approx", "foca-lower", "foca-upper"}));
  auto job = LoadJob(bundle);
  EXPECT_EQ(job.options.schedule, mission::Schedule::kParallel);
  EXPECT_EQ(job.documents.size(), 5u);
  // A tampered document is refused by hash.
  bundle.mutable_engine()->mutable_text()->append(" ");
  EXPECT_THROW(LoadJob(bundle), std::runtime_error);
}

}  // namespace
}  // namespace hector::job
