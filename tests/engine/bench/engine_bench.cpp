// Benchmark (run by hand, not a ctest): median wall time of one off-design point of the
// 250-C20B, warm-started (from the converged point 2 % lower in power, as from the previous
// mission segment) and cold (from the design point, continuation when needed), default Options,
// at powers from 95 % to 15 % of the design power, SLS and 1500 m ISA+20.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "hector/engine/engine_loader.hpp"
#include "hector/engine/off_design.hpp"

using namespace hector::engine;
using Clock = std::chrono::steady_clock;

namespace {
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 20;
  auto loaded = LoadEngineModel(HECTOR_C20B_FILE);
  if (!loaded.engine) {
    for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
    return 1;
  }
  const auto& m = *loaded.engine;
  std::vector<double> cold_us, warm_us;
  double cold_it = 0, warm_it = 0;
  int n = 0, failures = 0;
  for (int k = 0; k < repeats; ++k) {
    for (AmbientCondition a : {AmbientCondition{0, 0, 0}, AmbientCondition{1500, 0.15, 20}}) {
      for (double f : {0.95, 0.8, 0.6, 0.4, 0.25, 0.15}) {
        const double p = f * m.references.shaft_power_W;
        const auto prev = SolveOffDesign(m, a, 0.98 * p);
        auto t0 = Clock::now();
        const auto cold = SolveOffDesign(m, a, p);
        auto t1 = Clock::now();
        const auto warm = SolveOffDesign(m, a, p, {}, prev.unknowns);
        auto t2 = Clock::now();
        if (!cold.converged() || !warm.converged()) ++failures;
        cold_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        warm_us.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
        cold_it += cold.summary.iterations;
        warm_it += warm.summary.iterations;
        ++n;
      }
    }
  }
  std::printf("hector-engine-bench: %d points x %d repeats (250-C20B, default Options)\n", n / repeats,
              repeats);
  std::printf("  warm start: median %.1f us, mean %.2f Newton iterations\n", Median(warm_us),
              warm_it / n);
  std::printf("  cold start: median %.1f us, mean %.2f Newton iterations\n", Median(cold_us),
              cold_it / n);
  std::printf("  unconverged: %d\n", failures);
  return failures == 0 ? 0 : 1;
}
