// hector-emissions over loopback DDS: the service fetches the resolved combustor model by hash and
// returns exactly the numbers of `hector emissions --in-process`; bad points, unknown models and
// requests without a model are answered with a status and the service keeps serving; a warm start
// from a reply converges again.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include "emissions_msgsPubSubTypes.h"
#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

const char* kCombustor = "data/combustors/allison-250-c20b.textproto";
const char* kCalibration = "data/combustors/allison-250-c20b.foca-approx.calibration.textproto";

TEST(EmissionsService, ServiceEqualsInProcessBitForBit) {
  auto ns = UniqueNamespace("emissions");
  auto dir = MakeTempDir();
  SpawnOptions so;
  so.stderr_path = dir + "/emissions.log";
  auto service = ChildProcess::Spawn(
      {BinPath("hector-emissions"), "--domain-id", std::to_string(TestDomain()), "--namespace", ns},
      so);
  std::vector<std::string> cli = {BinPath("hector"),
                                  "emissions",
                                  "--combustor",
                                  SourcePath(kCombustor),
                                  "--calibration",
                                  SourcePath(kCalibration),
                                  "--p3-Pa",
                                  "719407.5",
                                  "--t3-K",
                                  "558.5",
                                  "--w3-kg-per-s",
                                  "1.3728",
                                  "--fuel-kg-per-s",
                                  "0.0342",
                                  "--json",
                                  "--domain-id",
                                  std::to_string(TestDomain()),
                                  "--namespace",
                                  ns};
  auto via_service = RunCommand(cli, 60s);
  ASSERT_EQ(via_service.exit_code, 0) << via_service.err;
  cli.push_back("--in-process");
  auto in_process = RunCommand(cli, 60s);
  ASSERT_EQ(in_process.exit_code, 0) << in_process.err;
  EXPECT_EQ(via_service.out, in_process.out);  // the same request, the same core, bit for bit
  auto j = nlohmann::json::parse(via_service.out);
  EXPECT_EQ(j["converged"], true);
  EXPECT_GT(j["ei_nox_g_per_kg"].get<double>(), 0.0);
  EXPECT_FALSE(j.contains("ei_co_g_per_kg"));  // CO is not resolved
  ASSERT_EQ(j["zones"].size(), 4u);
  EXPECT_EQ(j["zones"][0]["name"], "flame_front");
  EXPECT_EQ(j["zones"][3]["name"], "dilution");
  EXPECT_DOUBLE_EQ(j["exit_T_K"].get<double>(), j["zones"][3]["T_K"].get<double>());
  service.Signal(SIGTERM);
  auto code = service.WaitFor(5s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

TEST(EmissionsService, BadPointsAndUnknownModelsAreAnsweredWithAStatus) {
  auto ns = UniqueNamespace("emissionsbad");
  auto dir = MakeTempDir();
  SpawnOptions so;
  so.stderr_path = dir + "/emissions.log";
  auto service = ChildProcess::Spawn(
      {BinPath("hector-emissions"), "--domain-id", std::to_string(TestDomain()), "--namespace", ns},
      so);
  dds::ParticipantOptions po;
  po.domain_id = TestDomain();
  po.namespace_name = ns;
  po.role = "cli";
  po.instance_id = "emissions-test-" + std::to_string(getpid());
  dds::Participant participant(po);
  dds::WorkQueue queue;
  dds::ModelHolder holder(participant, queue, po.instance_id);
  auto loaded = emissions::LoadCombustor(SourcePath(kCombustor), SourcePath(kCalibration));
  ASSERT_TRUE(loaded.ok());
  auto ref = holder.Add("combustor", "allison-250-c20b", loaded.resolved_text);
  EXPECT_EQ(ref.sha256(), loaded.sha256);
  dds::ClientOptions o;
  o.role = "emissions";
  o.request_topic = dds::topics::kEmissionsRequest;
  o.reply_topic = dds::topics::kEmissionsReply;
  o.timeout = 20s;
  dds::RequestClient<v1::EmissionsRequest, v1::EmissionsRequestPubSubType, v1::EmissionsReply,
                     v1::EmissionsReplyPubSubType>
      client(participant, o);
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));

  v1::EmissionsRequest req;
  req.combustor(ref);
  v1::EmissionsPointRequest good;
  good.p3_Pa(719407.5);
  good.t3_K(558.5);
  good.w3_kg_per_s(1.3728);
  good.fuel_flow_kg_per_s(0.0342);
  v1::EmissionsPointRequest bad = good;
  bad.w3_kg_per_s(-1.0);
  v1::EmissionsPointRequest rich = good;
  rich.fuel_flow_kg_per_s(0.07);
  req.points() = {good, bad, rich};
  auto r = client.Submit(req).get();
  ASSERT_TRUE(r.reply.has_value()) << r.status.message;
  ASSERT_EQ(r.reply->points().size(), 3u);
  EXPECT_EQ(r.reply->points()[0].status().code(), v1::kOk);
  EXPECT_TRUE(r.reply->points()[0].converged());
  EXPECT_EQ(r.reply->points()[1].status().code(), v1::kBadRequest);
  EXPECT_NE(r.reply->points()[1].status().message().find("w3_kg_per_s > 0"), std::string::npos);
  EXPECT_EQ(r.reply->points()[2].status().code(), v1::kInfeasible);
  EXPECT_EQ(r.status.code, StatusCode::kBadRequest) << r.status.message;

  auto unknown = req;
  unknown.combustor().sha256(std::string(64, 'a'));
  auto u = client.Submit(unknown).get();
  EXPECT_EQ(u.status.code, StatusCode::kUnknownModel) << u.status.message;

  auto none = req;
  none.combustor(v1::ModelRef());
  auto n = client.Submit(none).get();
  EXPECT_EQ(n.status.code, StatusCode::kBadRequest) << n.status.message;

  // Still serving, and a warm start from the previous answer converges in fewer iterations.
  auto warm = req;
  warm.points() = {good};
  warm.points()[0].warm_start(r.reply->points()[0].warm_start());
  auto w = client.Submit(warm).get();
  ASSERT_EQ(w.status.code, StatusCode::kOk) << w.status.message;
  EXPECT_LT(w.reply->points()[0].iterations(), r.reply->points()[0].iterations());
  EXPECT_NEAR(w.reply->points()[0].ei_nox_g_per_kg() / r.reply->points()[0].ei_nox_g_per_kg(), 1.0,
              1e-5);
  EXPECT_TRUE(service.running());
  queue.Stop();
}

}  // namespace
}  // namespace hector::test
