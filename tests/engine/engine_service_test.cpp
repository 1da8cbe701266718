// hector-engine over loopback DDS (domain 41): the service fetches the resolved engine by hash
// and returns exactly the numbers of `hector engine --in-process`; bad points and unknown models
// are answered with a status and the service keeps serving.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include "engine_msgsPubSubTypes.h"
#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "process.hpp"
#include "service_client.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

TEST(EngineService, ServiceEqualsInProcessBitForBit) {
  auto ns = UniqueNamespace("engine");
  auto service = SpawnService("hector-engine", ns);
  std::vector<std::string> cli = {BinPath("hector"), "engine", "--engine",
                                  SourcePath("data/engines/allison-250-c20b.textproto"),
                                  "--power-hp", "400,300,200,100,42", "--altitude-m", "1000",
                                  "--mach", "0.1", "--json", "--domain-id",
                                  std::to_string(TestDomain()), "--namespace", ns};
  auto via_service = RunCommand(cli, 60s);
  ASSERT_EQ(via_service.exit_code, 0) << via_service.err;
  cli.push_back("--in-process");
  auto in_process = RunCommand(cli, 60s);
  ASSERT_EQ(in_process.exit_code, 0) << in_process.err;
  EXPECT_EQ(via_service.out, in_process.out);  // the same request, the same core, bit for bit
  auto j = nlohmann::json::parse(via_service.out);
  ASSERT_EQ(j["points"].size(), 5u);
  const double powers[] = {400, 300, 200, 100, 42};
  for (std::size_t i = 0; i < 5; ++i) {
    const auto& p = j["points"][i];
    EXPECT_EQ(p["converged"], true) << p.dump();
    EXPECT_NEAR(p["shaft_power_hp"].get<double>(), powers[i], 1e-5 * powers[i]);
    EXPECT_NEAR(p["sfc_ug_per_J"].get<double>(),
                p["fuel_flow_kg_per_s"].get<double>() /
                    (p["shaft_power_hp"].get<double>() * 745.699872) * 1e9,
                1e-9 * p["sfc_ug_per_J"].get<double>());
    EXPECT_EQ(p["components"].size(), 4u);
  }
  service.Signal(SIGTERM);
  auto code = service.WaitFor(5s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

TEST(EngineService, BadPointsAndUnknownModelsAreAnsweredWithAStatus) {
  auto ns = UniqueNamespace("enginebad");
  auto service = SpawnService("hector-engine", ns);
  ServiceClient<v1::EngineRequest, v1::EngineRequestPubSubType,
                v1::EngineReply, v1::EngineReplyPubSubType>
      sc(ns, "engine", dds::topics::kEngineRequest, dds::topics::kEngineReply);
  auto& holder = sc.holder;
  auto& client = sc.client;
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));
  // A model that is not an engine document: kBadRequest for every point.
  v1::EngineRequest bad_model;
  bad_model.engine(holder.Add("engine", "junk", "# proto-message: hector.doc.Engine\nnot text"));
  bad_model.points().resize(1);
  bad_model.points()[0].shaft_power_W(1e5);
  auto r1 = client.Submit(bad_model).get();
  ASSERT_TRUE(r1.reply);
  EXPECT_EQ(r1.reply->status().code(), v1::kBadRequest);
  ASSERT_EQ(r1.reply->points().size(), 1u);
  EXPECT_EQ(r1.reply->points()[0].status().code(), v1::kBadRequest);
  // A model nobody holds: an error status, not a hang.
  v1::EngineRequest unknown;
  unknown.engine().kind("engine");
  unknown.engine().name("nobody");
  unknown.engine().sha256(std::string(64, 'a'));
  unknown.points().resize(1);
  unknown.points()[0].shaft_power_W(1e5);
  auto r2 = client.Submit(unknown).get();
  ASSERT_TRUE(r2.reply);
  EXPECT_NE(r2.reply->status().code(), v1::kOk);
  // The service keeps serving: a readiness ping.
  v1::EngineRequest ping;
  auto r3 = client.Submit(ping).get();
  ASSERT_TRUE(r3.reply);
  EXPECT_EQ(r3.reply->status().code(), v1::kOk);
  service.Signal(SIGTERM);
  auto code = service.WaitFor(5s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

}  // namespace
}  // namespace hector::test
