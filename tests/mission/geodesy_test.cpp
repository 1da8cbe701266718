// WGS 84 geodesics against lines of Karney's GeodTest set (tests/data/geodesic/SOURCE.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "hector/mission/geodesy.hpp"

namespace hector::mission {
namespace {

struct Line {
  double lat1, lon1, azi1, lat2, lon2, azi2, s12;
};

std::vector<Line> ReadSample() {
  std::ifstream in(std::string(HECTOR_SOURCE_DIR) + "/tests/data/geodesic/geodtest_sample.dat");
  std::vector<Line> out;
  for (std::string l; std::getline(in, l);) {
    std::istringstream s(l);
    Line x{};
    double a12 = 0, m12 = 0, S12 = 0;
    if (s >> x.lat1 >> x.lon1 >> x.azi1 >> x.lat2 >> x.lon2 >> x.azi2 >> x.s12 >> a12 >> m12 >> S12) {
      out.push_back(x);
    }
  }
  return out;
}

TEST(Geodesy, InverseMatchesGeodTest) {
  auto lines = ReadSample();
  ASSERT_EQ(lines.size(), 8u);
  for (const auto& x : lines) {
    auto r = SolveInverse({x.lat1, x.lon1}, {x.lat2, x.lon2});
    EXPECT_NEAR(r.distance_m, x.s12, 1e-6) << x.lat1 << " " << x.lon1;
    EXPECT_NEAR(AngleDifference_deg(x.azi1, r.initial_azimuth_deg), 0.0, 1e-9);
    EXPECT_NEAR(AngleDifference_deg(x.azi2, r.final_azimuth_deg), 0.0, 1e-9);
  }
}

TEST(Geodesy, DirectAndIntermediatePositionsMatchGeodTest) {
  for (const auto& x : ReadSample()) {
    auto r = SolveDirect({x.lat1, x.lon1}, x.azi1, x.s12);
    EXPECT_NEAR(r.position.latitude_deg, x.lat2, 1e-9);
    EXPECT_NEAR(AngleDifference_deg(x.lon2, r.position.longitude_deg), 0.0, 1e-9);
    EXPECT_NEAR(AngleDifference_deg(x.azi2, r.azimuth_deg), 0.0, 1e-9);
    // An intermediate point lies on the geodesic: distances from both ends add up to s12.
    auto mid = SolveDirect({x.lat1, x.lon1}, x.azi1, 0.3 * x.s12);
    EXPECT_NEAR(SolveInverse({x.lat1, x.lon1}, mid.position).distance_m, 0.3 * x.s12, 1e-6);
    EXPECT_NEAR(SolveInverse(mid.position, {x.lat2, x.lon2}).distance_m, 0.7 * x.s12, 1e-6);
  }
}

TEST(Geodesy, AngleHelpers) {
  EXPECT_DOUBLE_EQ(AngleDifference_deg(350.0, 10.0), 20.0);
  EXPECT_DOUBLE_EQ(AngleDifference_deg(10.0, 350.0), -20.0);
  EXPECT_DOUBLE_EQ(AngleDifference_deg(0.0, 180.0), 180.0);
  EXPECT_DOUBLE_EQ(NormalizeAzimuth_deg(-90.0), 270.0);
  EXPECT_DOUBLE_EQ(NormalizeAzimuth_deg(720.0), 0.0);
}

}  // namespace
}  // namespace hector::mission
