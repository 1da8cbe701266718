// The single airframe calibration (methodology §2.1): Δf such that the model's total shaft
// power matches the flight-test total shaft power at 80-105 kt (least squares on the relative
// error; bisection on its derivative sign, power rising monotonically with Δf). Run by hand:
//   build/bin/hector-trim-calibrate
// and write the printed value into data/aircraft/bo105.textproto (drag_area_calibration).
#include <cmath>
#include <cstdio>

#include "bo105_data.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "hector/trim/trim.hpp"
#include "hector/common/units.hpp"

using namespace hector::trim;

int main() {
  auto loaded = LoadAircraftModel(HECTOR_BO105_FILE);
  if (!loaded.aircraft) {
    for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
    return 1;
  }
  AircraftModel a = *loaded.aircraft;
  std::vector<validation::DataPoint> points;
  for (const auto& p : validation::ReadSeries(HECTOR_BO105_TRIM_CSV, "flight_test", "power_kW")) {
    if (p.airspeed_kt >= 80.0 && p.airspeed_kt <= 105.0) points.push_back(p);
  }
  if (points.empty()) return 1;
  Options o;
  // Gradient of sum (P/Pft - 1)^2 with respect to Δf has the sign of sum (P/Pft - 1) P'/Pft,
  // P' > 0: bisection on g(Δf) = sum (P/Pft - 1) / Pft.
  auto g = [&](double df) {
    a.delta_drag_area_m2 = df;
    double s = 0.0;
    for (const auto& p : points) {
      FlightCondition fc;
      fc.airspeed_m_per_s = p.airspeed_kt * hector::units::kMetresPerSecondPerKnot;
      fc.gross_mass_kg = 2200.0;
      const auto r = Trim(a, fc, o);
      s += (r.power.total_W / 1e3 / p.value - 1.0) / p.value;
    }
    return s;
  };
  double lo = 0.0, hi = 3.0;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0.0 ? hi : lo) = mid;
  }
  std::printf("points used:");
  for (const auto& p : points) std::printf(" %.1f kt %.1f kW;", p.airspeed_kt, p.value);
  std::printf("\ndelta_drag_area_m2: %.3f\n", 0.5 * (lo + hi));
  return 0;
}
