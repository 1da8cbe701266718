// Header and status conversion between the plain types and the v1 wire types.
#include <gtest/gtest.h>

#include "hector/dds/convert.hpp"

namespace hector {
namespace {

TEST(StatusConvert, EveryCodeRoundTripsAndKeepsItsName) {
  for (int i = 0; i < kStatusCodeCount; ++i) {
    auto code = static_cast<StatusCode>(i);
    EXPECT_EQ(dds::FromWire(dds::ToWire(code)), code) << ToString(code);
    // The wire enumerator has the same ordinal as the plain one (IDL order = C++ order).
    EXPECT_EQ(static_cast<int>(dds::ToWire(code)), i);
    auto parsed = StatusCodeFromString(ToString(code));
    ASSERT_TRUE(parsed.has_value());
    EXPECT_EQ(*parsed, code);
  }
  EXPECT_EQ(ToString(StatusCode::kNoConvergence), "kNoConvergence");
  EXPECT_FALSE(StatusCodeFromString("kBogus").has_value());
}

TEST(StatusConvert, UnknownWireCodeIsIncompatible) {
  EXPECT_EQ(dds::FromWire(static_cast<v1::StatusCode>(200)), StatusCode::kIncompatible);
}

TEST(StatusConvert, StatusRoundTrip) {
  Status s{StatusCode::kInfeasible, "power required 612 kW above available 514 kW"};
  auto w = dds::ToWire(s);
  EXPECT_EQ(w.code(), v1::kInfeasible);
  EXPECT_EQ(w.message(), s.message);
  EXPECT_EQ(dds::FromWire(w), s);
}

TEST(StatusConvert, HeadersRoundTripFieldByField) {
  RequestHeader h{"3f1c1f4e-0000-4000-8000-000000000001", "client-7", 123456789012ULL, 3,
                  "trim-vm-1-abc", 2500};
  auto w = dds::ToWire(h);
  EXPECT_EQ(w.run_id(), h.run_id);
  EXPECT_EQ(w.client_id(), h.client_id);
  EXPECT_EQ(w.request_id(), h.request_id);
  EXPECT_EQ(w.attempt(), h.attempt);
  EXPECT_EQ(w.target_instance(), h.target_instance);
  EXPECT_EQ(w.timeout_ms(), h.timeout_ms);
  EXPECT_EQ(dds::FromWire(w), h);

  ReplyHeader r{h, "trim-vm-1-abc"};
  auto rw = dds::ToWire(r);
  EXPECT_EQ(rw.server_instance(), "trim-vm-1-abc");
  EXPECT_EQ(rw.request().request_id(), h.request_id);
  EXPECT_EQ(dds::FromWire(rw), r);
}

TEST(BatchStatus, OkUnlessAPointFailedThenTheFirstWithACount) {
  BatchStatus all_ok("not solved");
  all_ok.Add({});
  all_ok.Add({});
  EXPECT_EQ(all_ok.Result(2), (Status{StatusCode::kOk, ""}));
  BatchStatus some("not trimmed");
  some.Add({});
  some.Add({StatusCode::kNoConvergence, "point 1: iteration cap"});
  some.Add({StatusCode::kBadRequest, "point 2: mass < 0"});
  const auto r = some.Result(3);
  EXPECT_EQ(r.code, StatusCode::kNoConvergence);
  EXPECT_EQ(r.message, "2 of 3 point(s) not trimmed; first: point 1: iteration cap");
}

TEST(StatusConvert, AddressedRequests) {
  RequestHeader h;
  EXPECT_TRUE(IsAddressedTo(h, "trim-a"));  // empty target: any replica
  h.target_instance = "trim-a";
  EXPECT_TRUE(IsAddressedTo(h, "trim-a"));
  EXPECT_FALSE(IsAddressedTo(h, "trim-b"));
}

}  // namespace
}  // namespace hector
