// Benchmark (run by hand, not a ctest): median wall time of one cold and one warm-started Bo 105
// trim (full model, default Options) at several speeds. Warm start = the converged controls of
// the point 5 kt slower (as from the previous mission segment).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "hector/trim/aircraft_loader.hpp"
#include "hector/trim/trim.hpp"
#include "hector/common/units.hpp"

using namespace hector::trim;

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 20;
  auto loaded = LoadAircraftModel(HECTOR_BO105_FILE);
  if (!loaded.aircraft) return 1;
  const auto& a = *loaded.aircraft;
  Options o;
  std::vector<double> cold_ms, warm_ms;
  int cold_it = 0, warm_it = 0, n = 0;
  for (int k = 0; k < repeats; ++k) {
    for (double kt : {0.0, 30.0, 60.0, 90.0}) {
      FlightCondition fc;
      fc.gross_mass_kg = 2200.0;
      fc.airspeed_m_per_s = kt * hector::units::kMetresPerSecondPerKnot;
      FlightCondition prev = fc;
      prev.airspeed_m_per_s = std::max(0.0, kt - 5.0) * hector::units::kMetresPerSecondPerKnot;
      const auto start = Trim(a, prev, o).controls;
      auto t0 = std::chrono::steady_clock::now();
      const auto c = Trim(a, fc, o);
      auto t1 = std::chrono::steady_clock::now();
      const auto w = Trim(a, fc, o, start);
      auto t2 = std::chrono::steady_clock::now();
      cold_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      warm_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      cold_it += c.summary.iterations;
      warm_it += w.summary.iterations;
      ++n;
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "trim (Bo 105, %d trims each): cold median %.2f ms (%.1f iterations), warm median "
      "%.2f ms (%.1f iterations)\n",
      n, median(cold_ms), static_cast<double>(cold_it) / n, median(warm_ms),
      static_cast<double>(warm_it) / n);
  return 0;
}
