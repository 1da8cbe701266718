// hector-trim over loopback DDS: the service fetches the aircraft by hash and returns exactly the
// numbers of `hector trim --in-process`; bad points and unknown models are answered with a status
// and the service keeps serving.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "process.hpp"
#include "service_client.hpp"
#include "trim_msgsPubSubTypes.h"
#include "hector/common/units.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

TEST(TrimService, ServiceEqualsInProcessBitForBit) {
  auto ns = UniqueNamespace("trim");
  auto service = SpawnService("hector-trim", ns);
  std::vector<std::string> cli = {BinPath("hector"), "trim", "--aircraft",
                                  SourcePath("data/aircraft/bo105.textproto"), "--speed-kt",
                                  "0,30,60,90", "--json", "--domain-id",
                                  std::to_string(TestDomain()), "--namespace", ns};
  auto via_service = RunCommand(cli, 60s);
  ASSERT_EQ(via_service.exit_code, 0) << via_service.err;
  cli.push_back("--in-process");
  auto in_process = RunCommand(cli, 60s);
  ASSERT_EQ(in_process.exit_code, 0) << in_process.err;
  EXPECT_EQ(via_service.out, in_process.out);  // the same request, the same core, bit for bit
  auto j = nlohmann::json::parse(via_service.out);
  ASSERT_EQ(j["points"].size(), 4u);
  for (const auto& p : j["points"]) {
    EXPECT_EQ(p["converged"], true) << p.dump();
    EXPECT_NEAR(p["engine_power_hp"].get<double>() * units::kWattsPerHorsepower * 2.0,
                p["total_power_kW"].get<double>() * 1e3, 1e-6);  // two engines share equally
  }
  service.Signal(SIGTERM);
  auto code = service.WaitFor(5s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

TEST(TrimService, BadPointsAndUnknownModelsAreAnsweredWithAStatus) {
  auto ns = UniqueNamespace("trimbad");
  auto service = SpawnService("hector-trim", ns);
  ServiceClient<v1::TrimRequest, v1::TrimRequestPubSubType,
                v1::TrimReply, v1::TrimReplyPubSubType>
      sc(ns, "trim", dds::topics::kTrimRequest, dds::topics::kTrimReply);
  auto& holder = sc.holder;
  auto& client = sc.client;
  std::ifstream in(SourcePath("data/aircraft/bo105.textproto"));
  std::stringstream text;
  text << in.rdbuf();
  auto ref = holder.Add("aircraft", "bo105", text.str());
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));

  v1::TrimRequest req;
  req.aircraft(ref);
  req.inflow(v1::kInflowSkewed);
  v1::TrimPointRequest good;
  good.airspeed_m_per_s(30.0);
  good.gross_mass_kg(2200.0);
  good.height_agl_m(-1.0);
  v1::TrimPointRequest bad = good;
  bad.gross_mass_kg(-5.0);
  req.points() = {good, bad};
  auto r = client.Submit(req).get();
  ASSERT_TRUE(r.reply.has_value()) << r.status.message;
  ASSERT_EQ(r.reply->points().size(), 2u);
  EXPECT_EQ(r.reply->points()[0].status().code(), v1::kOk);
  EXPECT_TRUE(r.reply->points()[0].converged());
  EXPECT_EQ(r.reply->points()[1].status().code(), v1::kBadRequest);
  EXPECT_NE(r.reply->points()[1].status().message().find("points[1].gross_mass_kg: value -5 violates: 0 < gross_mass_kg"), std::string::npos);
  EXPECT_EQ(r.status.code, StatusCode::kBadRequest) << r.status.message;

  auto unknown = req;
  unknown.aircraft().sha256(std::string(64, 'a'));
  auto u = client.Submit(unknown).get();
  EXPECT_EQ(u.status.code, StatusCode::kUnknownModel) << u.status.message;

  // Still serving, and a warm start from the previous answer converges again.
  auto warm = req;
  warm.points() = {good};
  warm.points()[0].warm_start(r.reply->points()[0].warm_start());
  auto w = client.Submit(warm).get();
  ASSERT_EQ(w.status.code, StatusCode::kOk) << w.status.message;
  EXPECT_LE(w.reply->points()[0].iterations(), r.reply->points()[0].iterations());
  EXPECT_TRUE(service.running());
}

}  // namespace
}  // namespace hector::test
