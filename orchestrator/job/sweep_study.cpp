// The sweep study kind (issue 15 item 1): the base mission at every point of the axes' cartesian
// product. A point applies its axis values to the base mission document (config::ApplySweepAxis:
// the same function the validator checked every value with), loads it as LoadJob loads a
// mission (detail::LoadJobMission: the bundle's run options, the point mission's reserve policy,
// ISA deviation and mass model) and runs mission::RunMission on the study's ports. The
// takeoff_fuel_kg axis has no document field: the point flies the mission at that take-off fuel
// (one loop pass, RunMission's initial_takeoff_fuel_kg), then once more with the fuel it did not
// burn as a fixed reserve, so the loop's own fixed-point test closes at that take-off fuel.
#include "sweep_study.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>

#include "hector/config/checker.hpp"
#include "hector/config/document.hpp"
#include "hector/config/sweep.hpp"
#include "hector/mission/mission_loader.hpp"

namespace hector::job {

std::string SweepPointLabel(const std::vector<std::string>& axes,
                            const std::vector<double>& values) {
  std::string out;
  for (std::size_t k = 0; k < axes.size() && k < values.size(); ++k) {
    out += (k == 0 ? "" : " ") + axes[k] + "=" + config::FormatValue(values[k]);
  }
  return out;
}

namespace detail {

namespace {

mission::SweepStudyDefinition ParseSweep(const std::string& name, const std::string& text) {
  auto loaded = mission::ParseSweepStudy(name, text);
  if (!loaded.study) Fail("study " + name + " does not load", loaded.diagnostics);
  return *loaded.study;
}

SweepPointResult Row(std::uint64_t index, const std::vector<double>& values,
                     const mission::MissionResult& r) {
  SweepPointResult p;
  p.index = index;
  p.values = values;
  p.status = mission::MissionStatusName(r.status);
  p.reason = r.status == mission::MissionStatus::kConverged ? "" : r.message;
  p.iterations = r.iterations;
  p.fuel_burn_kg = r.fuel_burn_kg;
  p.takeoff_fuel_kg = r.takeoff_fuel_kg;
  p.reserve_kg = r.reserve_kg;
  p.takeoff_mass_kg = r.takeoff_mass_kg;
  p.time_s = r.time_s;
  p.range_km = r.range_km;
  p.co2_kg = r.co2_kg;
  p.h2o_kg = r.h2o_kg;
  p.nox_kg = r.nox_kg;
  p.p_mean_hp = r.p_mean_hp;
  p.wf_mean_kg_per_s = r.wf_mean_kg_per_s;
  return p;
}

}  // namespace

std::string SweepMissionOf(const std::string& name, const std::string& text) {
  return ParseSweep(name, text).mission_path;
}

std::string SweepAircraftOf(const std::string& name, const std::string& text) {
  const auto path = SweepMissionOf(name, text);
  auto m = mission::LoadMission(path);
  if (!m.mission) Fail("mission " + path + " does not load", m.diagnostics);
  return m.mission->aircraft_path;
}

void LoadSweep(const doc::MissionBundle& bundle, const BundledModels& models, LoadedStudy& study) {
  const auto& s = bundle.study();
  auto plan = std::make_shared<SweepPlan>();
  plan->definition = ParseSweep(s.name(), s.text());
  if (plan->definition.mission_path != bundle.mission_name()) {
    throw std::runtime_error("study " + s.name() + " names the mission " +
                             plan->definition.mission_path + " but the bundle carries " +
                             bundle.mission_name());
  }
  // The base mission and the combustors, exactly as a mission job loads them.
  const auto base = LoadJob(bundle);
  study.combustors = base.combustors;
  study.combustor_refs = base.combustor_refs;
  study.documents = base.documents;
  study.name = plan->definition.name;
  auto mdoc = config::ParseDocument(bundle.mission_name(), bundle.mission_text());
  const auto* m = dynamic_cast<const doc::Mission*>(mdoc.message.get());
  if (!mdoc.ok() || m == nullptr)
    Fail("mission " + bundle.mission_name() + " does not load", mdoc.diagnostics);
  plan->base = *m;
  plan->mission_name = bundle.mission_name();
  plan->run_options = bundle.options();
  plan->models = models;
  plan->aircraft_name = bundle.aircraft().name();
  plan->aircraft_text = bundle.aircraft().text();
  plan->calibrations = base.options.calibrations;
  plan->combustor_refs = base.combustor_refs;
  for (std::size_t k = 0; k < plan->definition.axes.size(); ++k) {
    if (plan->definition.axes[k].name == config::kSweepTakeoffFuelAxis)
      plan->takeoff_fuel_axis = static_cast<int>(k);
  }
  study.task_count = static_cast<int>(plan->definition.point_count);
  study.sweep = std::move(plan);
}

mission::MissionResult RunSweepPoint(const SweepPlan& plan, const std::vector<double>& values,
                                     const mission::MissionPorts& ports,
                                     const std::atomic<bool>* cancel) {
  std::vector<std::string> axes;
  for (const auto& a : plan.definition.axes) axes.push_back(a.name);
  const std::string label = SweepPointLabel(axes, values);
  mission::MissionResult r;
  try {
    doc::Mission m = plan.base;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      if (const auto why = config::ApplySweepAxis(m, axes[k], values[k])) {
        throw std::runtime_error("axis " + axes[k] + " violates: " + *why);
      }
    }
    LoadedJob job;
    {
      config::ScopedDocumentOverlay overlay(
          std::map<std::string, std::string>{{plan.aircraft_name, plan.aircraft_text}});
      LoadJobMission(plan.mission_name, config::MissionDocumentText(m), plan.run_options,
                     plan.models, plan.calibrations, job);
    }
    job.aircraft_ref = plan.models.aircraft_ref;
    job.engine_ref = plan.models.engine_ref;
    job.combustor_refs = plan.combustor_refs;
    auto options = job.options;
    options.cancel = cancel;
    if (plan.takeoff_fuel_axis >= 0) {
      // Take-off fuel F fixed: one pass at F gives the burn B; the mission is then flown at F with
      // the reserve F - B, which the loop's fixed point closes on in its first iteration.
      const double fuel = values[static_cast<std::size_t>(plan.takeoff_fuel_axis)];
      auto pass = options;
      pass.initial_takeoff_fuel_kg = fuel;
      pass.max_iterations = 1;
      pass.evaluate_emissions = false;
      auto first = mission::RunMission(job.mission.name, job.profile, ports, pass);
      const bool flown = first.status == mission::MissionStatus::kConverged ||
                         first.status == mission::MissionStatus::kNoConvergence;
      if (!flown || first.history.empty()) {
        r = std::move(first);
      } else if (first.history.back().fuel_burn_kg > fuel) {
        r = std::move(first);
        r.status = mission::MissionStatus::kInfeasible;
        r.converged = false;
        r.message =
            "take-off fuel " + config::FormatValue(fuel) + " kg is below the mission's burn " +
            config::FormatValue(r.history.back().fuel_burn_kg) + " kg at that take-off fuel";
      } else {
        auto fixed = options;
        fixed.initial_takeoff_fuel_kg = fuel;
        fixed.max_iterations = 1;
        fixed.reserve = {mission::ReservePolicy::Kind::kFixed,
                         fuel - first.history.back().fuel_burn_kg};
        r = mission::RunMission(job.mission.name, job.profile, ports, fixed);
      }
    } else {
      r = mission::RunMission(job.mission.name, job.profile, ports, options);
    }
    FillModelProvenance(job, r);
  } catch (const std::exception& e) {
    r = mission::MissionResult{};
    r.mission = plan.base.header().name();
    r.status = mission::MissionStatus::kFailure;
    r.message = std::string("sweep point ") + label + ": " + e.what();
  }
  r.provenance.strings["sweep_point"] = label;
  return r;
}

void RunSweep(const LoadedStudy& study, const mission::MissionPorts& ports,
              const StudyProgressFn& progress, const std::atomic<bool>* cancel,
              StudyCheckpoint* checkpoint, StudyResult& result) {
  const SweepPlan& plan = *study.sweep;
  const std::uint64_t n = plan.definition.point_count;
  SweepResult sweep;
  sweep.mission = plan.base.header().name();
  for (const auto& a : plan.definition.axes) sweep.axes.push_back(a.name);
  sweep.points.resize(n);
  std::vector<char> done_flags(n, 0);

  std::atomic<std::uint64_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // progress, the first error, the counters
  int done = 0;
  std::uint64_t restored = 0;
  std::exception_ptr error;
  auto stopped = [&] { return stop.load() || (cancel != nullptr && cancel->load()); };
  auto worker = [&] {
    for (;;) {
      if (stopped()) return;  // no new point once cancelled
      const std::uint64_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        const auto values = mission::SweepPointValues(plan.definition, i);
        std::optional<std::string> stored;
        if (checkpoint != nullptr) stored = checkpoint->Stored(i);
        mission::MissionResult r =
            stored ? ParseResult(*stored) : RunSweepPoint(plan, values, ports, cancel);
        if (!stored && (r.status == mission::MissionStatus::kCancelled || stopped())) return;
        sweep.points[i] = Row(i, values, r);
        done_flags[i] = 1;
        if (!stored && checkpoint != nullptr) {
          checkpoint->Completed({i, SweepPointLabel(sweep.axes, values),
                                 mission::MissionStatusName(r.status), r.fuel_burn_kg,
                                 SerializeResult(r)});
        }
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (stored) ++restored;
        if (progress) progress(done, static_cast<int>(n));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  const auto threads = static_cast<std::size_t>(std::min<std::uint64_t>(
      static_cast<std::uint64_t>(std::max(1, plan.definition.concurrency)), n));
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (cancel != nullptr && cancel->load()) return;  // RunStudy throws "cancelled"
  for (std::uint64_t i = 0; i < n; ++i) {
    if (done_flags[i] == 0)
      throw std::logic_error("sweep: point " + std::to_string(i) + " was not run");
  }
  result.sweep = std::move(sweep);
  result.provenance.numbers["points"] = static_cast<double>(n);
  result.provenance.numbers["points_from_checkpoint"] = static_cast<double>(restored);
  result.provenance.numbers["concurrency"] = static_cast<double>(plan.definition.concurrency);
  result.provenance.strings["mission"] = plan.mission_name;
  result.provenance.strings["schedule"] =
      plan.run_options.schedule().empty() ? "sequential" : plan.run_options.schedule();
  result.provenance.tolerance =
      plan.run_options.tolerance() > 0.0 ? plan.run_options.tolerance() : 1.0e-4;
}

}  // namespace detail
}  // namespace hector::job
