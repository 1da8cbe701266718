// Emissions benchmark (not a test): median wall time of one full reactor-chain evaluation of the
// shipped 250-C20B combustor (foca-approx calibration) at the methodology's design-point inlet
// state, from a cold start (every zone equilibrium from the CEA initial estimate) and warm-started
// from the previous reply's warm_start (the element potentials of each zone at a neighbouring
// state, fuel flow -2 %), plus the split: the four zone equilibria vs the NOx kinetics.
// Usage: hector-emissions-bench [repetitions]  (default 500). Numbers go to docs/benchmarks.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hector/emissions/combustor_loader.hpp"
#include "hector/emissions/reactor_chain.hpp"

namespace {

using namespace hector::emissions;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 500;
  const std::string dir = std::string(HECTOR_SOURCE_DIR) + "/data/combustors/";
  auto loaded = LoadCombustor(dir + "allison-250-c20b.textproto",
                              dir + "allison-250-c20b.foca-approx.calibration.textproto");
  if (!loaded.ok()) {
    for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
    return 1;
  }
  ReactorChain chain(*loaded.model);
  const double pr = 7.10;
  const ChainInlet in{pr * 101325.0, 288.15 * (1.0 + (std::pow(pr, 0.4 / 1.4) - 1.0) / 0.8),
                      1.56 * 0.88, 0.0342};
  ChainInlet prev = in;
  prev.fuel_kg_per_s *= 0.98;
  const auto start = chain.Evaluate(prev, ChainOptions{});
  if (!start.summary.converged()) return 1;
  ChainOptions off;
  off.kinetics.zeldovich = false;
  off.kinetics.n2o_route = false;
  std::vector<double> cold, warm, eq_only;
  std::vector<double> cold_it, warm_it;
  for (int r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    auto a = chain.Evaluate(in, ChainOptions{});
    auto t1 = std::chrono::steady_clock::now();
    auto b = chain.Evaluate(in, ChainOptions{}, start.warm_start);
    auto t2 = std::chrono::steady_clock::now();
    auto c = chain.Evaluate(in, off);
    auto t3 = std::chrono::steady_clock::now();
    if (!a.summary.converged() || !b.summary.converged() || !c.summary.converged()) return 1;
    cold.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    warm.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
    eq_only.push_back(std::chrono::duration<double, std::micro>(t3 - t2).count());
    cold_it.push_back(a.summary.iterations);
    warm_it.push_back(b.summary.iterations);
  }
  std::printf(
      "reactor chain, 250-C20B foca-approx, P3 %.0f Pa, T3 %.1f K, W3 %.4f kg/s, "
      "Wf %.4f kg/s, %d repetitions\n",
      in.p3_Pa, in.t3_K, in.w3_kg_per_s, in.fuel_kg_per_s, reps);
  std::printf("full chain, cold start      %8.1f us (median; %3.0f equilibrium iterations)\n",
              Median(cold), Median(cold_it));
  std::printf("full chain, warm start      %8.1f us (median; %3.0f equilibrium iterations)\n",
              Median(warm), Median(warm_it));
  std::printf("chain with kinetics off     %8.1f us (median; the 4 cold equilibria alone)\n",
              Median(eq_only));
  return 0;
}
