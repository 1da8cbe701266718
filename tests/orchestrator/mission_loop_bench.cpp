// Benchmark (run by hand, never a ctest): the mission loop's own cost — PATM and LEM segmented as
// shipped, both schedules, against synchronous analytic fake ports, so the time measured is the
// orchestrator core (segment wiring, fixed point, integration, emissions batching), not a model.
// usage: hector-mission-loop-bench [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fake_ports.hpp"
#include "hector/mission/mission_loader.hpp"
#include "hector/mission/mission_runner.hpp"
#include "hector/mission/report.hpp"
#include "hector/mission/segmenter.hpp"

int main(int argc, char** argv) {
  using namespace hector::mission;
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  std::printf("%-6s %-10s %8s %6s %10s %10s %12s %12s %12s\n", "mission", "schedule", "segments",
              "iters", "trim_pts", "engine_pts", "loop_ms", "json_ms", "csv_ms");
  for (const std::string name : {"patm", "lem"}) {
    auto loaded =
        LoadMission(std::string(HECTOR_SOURCE_DIR) + "/data/missions/" + name + ".textproto");
    if (!loaded.mission) {
      std::fprintf(stderr, "cannot load %s\n", name.c_str());
      return 1;
    }
    const auto profile = SegmentMission(*loaded.mission);
    for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
      MissionRunOptions o;
      o.schedule = schedule;
      o.aircraft.operating_mass_kg = 2200.0;
      o.aircraft.max_takeoff_mass_kg = 2500.0;
      o.aircraft.usable_fuel_kg = 456.0;
      o.aircraft.power_available_per_engine_W = 257e3;
      o.aircraft.design_power_per_engine_W = 313e3;
      std::vector<double> loop, json, csv;
      MissionResult r;
      for (int i = 0; i < reps; ++i) {
        testing::FakePorts fakes;
        const auto t0 = std::chrono::steady_clock::now();
        r = RunMission(name, profile, fakes.ports(), o);
        const auto t1 = std::chrono::steady_clock::now();
        const auto js = WriteJson(r);
        const auto t2 = std::chrono::steady_clock::now();
        const auto cs = WriteCsv(r);
        const auto t3 = std::chrono::steady_clock::now();
        loop.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        json.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        csv.push_back(std::chrono::duration<double, std::milli>(t3 - t2).count());
        if (js.empty() || cs.empty()) return 1;
      }
      auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      std::printf("%-6s %-10s %8zu %6d %10llu %10llu %12.3f %12.3f %12.3f\n", name.c_str(),
                  ScheduleName(schedule), profile.segments.size(), r.iterations,
                  static_cast<unsigned long long>(r.provenance.trim_counters.points),
                  static_cast<unsigned long long>(r.provenance.engine_counters.points),
                  median(loop), median(json), median(csv));
    }
  }
  return 0;
}
