#include "hector/mission/payload_range.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>
#include <variant>

#include "hector/common/errors.hpp"
#include "hector/common/units.hpp"
#include "hector/mission/flight_path.hpp"
#include "hector/mission/geodesy.hpp"
#include "hector/mission/performance.hpp"
#include "hector/mission/segmenter.hpp"

namespace hector::mission {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string Num(double v, int precision = 6) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

/// Ports of one payload point: forward to the study's ports and count that point's own requests
/// and points, so a point's counters do not depend on the points in flight beside it.
class PointTrimPort final : public TrimPort {
 public:
  explicit PointTrimPort(TrimPort& inner) : inner_(inner) {}
  std::future<std::vector<TrimAnswer>> Submit(std::vector<TrimQuery> q) override {
    ++counters_.requests;
    counters_.points += q.size();
    return inner_.Submit(std::move(q));
  }
  PortCounters counters() const override { return counters_; }

 private:
  TrimPort& inner_;
  PortCounters counters_;
};

class PointEnginePort final : public EnginePort {
 public:
  explicit PointEnginePort(EnginePort& inner) : inner_(inner) {}
  std::future<std::vector<EngineAnswer>> Submit(std::vector<EngineQuery> q) override {
    ++counters_.requests;
    counters_.points += q.size();
    return inner_.Submit(std::move(q));
  }
  std::future<std::vector<RatingAnswer>> SubmitRating(std::vector<RatingQuery> q) override {
    ++counters_.requests;
    counters_.points += q.size();
    return inner_.SubmitRating(std::move(q));
  }
  PortCounters counters() const override { return counters_; }

 private:
  EnginePort& inner_;
  PortCounters counters_;
};

/// One pass of the mission loop at take-off fuel F (payload_range.hpp).
struct Pass {
  bool ok = false;     // the mission ran (converged or not); false: infeasible or failed
  std::string reason;  // why not ok
  double g_kg = 0.0;   // burn + reserve - F
  MissionResult result;
  Mission mission;
};

class Study {
 public:
  Study(const MissionPorts& ports, const PayloadRangeRequest& request,
        const std::function<void(const PayloadRangeProgress&)>& on_progress)
      : ports_(ports), req_(request), on_progress_(on_progress) {
    grid_ = req_.vbr_speed_grid_kt;
    if (grid_.empty()) {
      for (double v = 40.0; v <= 140.0 + 1e-9; v += 5.0) grid_.push_back(v);
    }
  }

  PayloadRange Run() {
    const auto t0 = Clock::now();
    const auto trim0 = ports_.trim->counters().points;
    const auto engine0 = ports_.engine->counters().points;
    PayloadRange out;
    out.mass_model = req_.mass_model;
    out.operating_mass_kg = req_.aircraft.operating_mass_kg;
    out.max_takeoff_mass_kg = req_.aircraft.max_takeoff_mass_kg;
    out.usable_fuel_kg = req_.aircraft.usable_fuel_kg;
    out.reserve_kg = req_.reserve_kg;
    const double ow = req_.aircraft.operating_mass_kg;
    const double mtow = req_.aircraft.max_takeoff_mass_kg;
    const double corner = mtow - ow - req_.aircraft.usable_fuel_kg;
    if (corner > 0.0) out.fuel_capacity_corner_payload_kg = corner;

    std::string max_reason;
    const std::optional<double> max_payload = MaxPayload(&max_reason);
    if (max_payload) out.max_payload_kg = *max_payload;

    // The payload list and the corners.
    std::vector<std::pair<double, std::string>> payloads;
    if (!req_.payloads_kg.empty()) {
      for (double p : req_.payloads_kg) payloads.emplace_back(p, "");
    } else if (max_payload) {
      if (req_.payload_step_kg > 0.0) {
        for (int i = 0;; ++i) {
          const double p = i * req_.payload_step_kg;
          if (p >= *max_payload) break;
          payloads.emplace_back(p, "");
        }
      } else {
        for (int i = 0; i <= 10; ++i) payloads.emplace_back(*max_payload * i / 10.0, "");
      }
    }
    payloads.emplace_back(0.0, "zero_payload");
    if (out.fuel_capacity_corner_payload_kg &&
        (!max_payload || *out.fuel_capacity_corner_payload_kg < *max_payload)) {
      payloads.emplace_back(*out.fuel_capacity_corner_payload_kg, "fuel_capacity");
    }
    if (max_payload) payloads.emplace_back(*max_payload, "max_payload");
    std::stable_sort(payloads.begin(), payloads.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    // One point per payload (1e-6 kg); a corner names the point it coincides with.
    std::vector<std::pair<double, std::string>> unique;
    for (const auto& p : payloads) {
      if (!unique.empty() && std::abs(unique.back().first - p.first) <= 1e-6) {
        if (!p.second.empty()) unique.back() = p;  // the corner's exact payload and name
        continue;
      }
      unique.push_back(p);
    }

    // The points are independent: `concurrency` workers take the next point, each with its own
    // chain of missions; results are stored by index, so they do not depend on the concurrency.
    point_count_ = static_cast<int>(unique.size());
    out.points.resize(unique.size());
    std::atomic<std::size_t> next{0};
    std::vector<std::exception_ptr> errors(unique.size());
    auto work = [&] {
      for (std::size_t i = next++; i < unique.size(); i = next++) {
        try {
          const auto& [payload, name] = unique[i];
          PayloadRangePoint pt = SolvePoint(payload);
          pt.corner = name;
          if (!pt.converged && name == "max_payload" && !max_reason.empty()) {
            pt.reason += "; maximum payload: " + max_reason;
          }
          out.points[i] = std::move(pt);
          std::lock_guard<std::mutex> lock(progress_mutex_);
          ++points_done_;
          ReportLocked(0, out.points[i].payload_kg, out.points[i].residual, true);
        } catch (...) {
          errors[i] = std::current_exception();
          next =
              unique.size();  // the first failure stops the study (a cancel, a throwing callback)
        }
      }
    };
    const std::size_t workers = std::min<std::size_t>(
        static_cast<std::size_t>(std::max(1, req_.concurrency)), unique.size());
    if (workers <= 1) {
      work();
    } else {
      std::vector<std::thread> pool;
      for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(work);
      for (auto& t : pool) t.join();
    }
    for (const auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    out.converged = !out.points.empty();
    int failed = 0;
    for (const auto& p : out.points) {
      if (p.converged) {
        out.max_range_km = std::max(out.max_range_km, p.range_km);
      } else {
        out.converged = false;
        ++failed;
      }
    }
    if (!max_payload) {
      out.converged = false;
      out.message = "maximum payload not found: " + max_reason + "; ";
    }
    out.message += std::to_string(out.points.size() - static_cast<size_t>(failed)) + " of " +
                   std::to_string(out.points.size()) + " points converged";
    out.missions = missions_;
    // Every evaluation of the study (the maximum-payload search included).
    out.trim_points = static_cast<int>(ports_.trim->counters().points - trim0);
    out.engine_points = static_cast<int>(ports_.engine->counters().points - engine0);
    out.wall_time_s = Seconds(t0, Clock::now());
    return out;
  }

 private:
  struct Speeds {
    SpeedOptimum vbr;     // cruise (value: specific range km/kg)
    double vbe_kt = 0.0;  // climb
  };

  void Report(int iteration, double payload, double residual, bool done = false) {
    std::lock_guard<std::mutex> lock(progress_mutex_);
    ReportLocked(iteration, payload, residual, done);
  }
  void ReportLocked(int iteration, double payload, double residual, bool done) const {
    if (!on_progress_) return;
    PayloadRangeProgress p;
    p.point_done = done;
    p.point = points_done_;
    p.point_count = point_count_;
    p.secant_iteration = iteration;
    p.payload_kg = payload;
    p.residual = residual;
    on_progress_(p);
  }

  static double Mps(double kt) { return kt * units::kMetresPerSecondPerKnot; }
  double MinimumDistance(const Speeds& v) const {
    return MinimumCruiseDistance_m(req_, Mps(v.vbe_kt), Mps(v.vbr.airspeed_kt));
  }

  double CruiseAltitudeMsl_m() const {
    return req_.origin.ground_elevation_m + req_.cruise_altitude_agl_m;
  }

  /// Vbr (and the specific range there) and Vbe at `gross_kg` from the performance curve.
  std::optional<Speeds> Vbr(const MissionPorts& ports, double gross_kg, std::string* why) {
    PerformanceCurveRequest r;
    r.gross_mass_kg = gross_kg;
    r.altitude_m = CruiseAltitudeMsl_m();
    r.isa_dev_K = req_.isa_deviation_K;
    r.speeds_kt = grid_;
    r.search_tolerance_kt = req_.vbr_search_tolerance_kt;
    PerformanceCurve c;
    try {
      c = EvaluatePerformanceCurve(*ports.trim, *ports.engine, req_.aircraft.engine_count, r);
    } catch (const std::exception& e) {
      *why = std::string("Vbr: the performance curve failed: ") + e.what();
      return std::nullopt;
    }
    if (!c.vbr || !(c.vbr->value > 0.0) || !c.vbe) {
      *why = "Vbr: no feasible level-flight point at " + Num(gross_kg) + " kg, " +
             Num(r.altitude_m) + " m";
      return std::nullopt;
    }
    return Speeds{*c.vbr, c.vbe->airspeed_kt};
  }

  /// Duration of the mission's cruise pieces (the cruise task's; 0 when it has none).
  static double CruiseDuration_s(const Mission& m) {
    int cruise = -1;
    for (size_t i = 0; i < m.tasks.size(); ++i) {
      if (std::holds_alternative<CruiseTask>(m.tasks[i].data)) cruise = static_cast<int>(i);
    }
    double t = 0.0;
    const FlightPath path = FlightPath::Build(m);
    for (const auto& piece : path.pieces()) {
      if (piece.task_index == cruise) t += piece.duration_s;
    }
    return t;
  }

  /// One pass. `cruise_segments` > 0: the cruise leg is cut into exactly that many equal
  /// segments (its step T / n, written into the mission), so the burn is a smooth function of the
  /// distance during a secant: with a fixed step a new, short segment appears whenever the
  /// cruise time crosses a multiple of the step, and the trapezoid's half-segment interpolation
  /// toward the descent rate jumps (~0.1 kg at 60 s). 0: the request's cruise step as it is.
  Pass RunPass(const MissionPorts& ports, double payload, double fuel, const Speeds& v,
               double distance_m, int cruise_segments = 0) {
    Pass p;
    char name[96];
    std::snprintf(name, sizeof name, "payload-range-%s-%gkg",
                  req_.mass_model.empty() ? "aircraft" : req_.mass_model.c_str(), payload);
    MissionProfile profile;
    try {
      p.mission = BuildPayloadRangeMission(req_, payload, Mps(v.vbe_kt), Mps(v.vbr.airspeed_kt),
                                           distance_m, name);
      if (cruise_segments > 0) {
        const double t = CruiseDuration_s(p.mission);
        for (auto& task : p.mission.tasks) {
          // n equal segments: the step a hair above T / n, so the segmenter's ceil gives n.
          if (std::holds_alternative<CruiseTask>(task.data) && t > 0.0) {
            task.time_step_s = t / cruise_segments * (1.0 + 1e-6);
          }
        }
      }
      profile = SegmentMission(p.mission);
    } catch (const std::exception& e) {
      p.reason = std::string("mission geometry: ") + e.what();
      return p;
    }
    MissionRunOptions o;
    o.schedule = Schedule::kSequential;
    o.tolerance = req_.tolerance;
    o.max_iterations = 1;  // the take-off fuel is the study's F (payload_range.hpp)
    o.initial_takeoff_fuel_kg = fuel;
    o.reserve = p.mission.reserve;
    o.aircraft = req_.aircraft;
    o.isa_deviation_K = req_.isa_deviation_K;
    o.evaluate_emissions = false;
    ++missions_;
    p.result = RunMission(p.mission.name, profile, ports, o);
    const auto& r = p.result;
    if (r.status == MissionStatus::kInfeasible || r.status == MissionStatus::kFailure ||
        r.status == MissionStatus::kCancelled || r.history.empty()) {
      p.reason = "mission " + std::string(MissionStatusName(r.status)) + ": " + r.message;
      if (r.infeasible && r.message.find(r.infeasible->reason) == std::string::npos) {
        p.reason += " (" + r.infeasible->reason + ")";
      }
      return p;
    }
    p.ok = true;
    p.g_kg = r.fuel_burn_kg + r.history.back().reserve_kg - fuel;
    return p;
  }

  /// The loop's own test (|residual| <= tolerance) on the side burn + reserve <= F, so the
  /// mission's fixed point is at or below F: re-run as an ordinary mission it stays inside the
  /// limit F stands for (MTOW or the tank).
  static bool Solved(const Pass& p) {
    return p.ok && p.result.status == MissionStatus::kConverged && p.g_kg <= 0.0;
  }
  /// The secant's target: burn + reserve = F (1 - tolerance / 2), the middle of that window.
  double Target_kg(double fuel) const { return -0.5 * req_.tolerance * fuel; }

  /// The maximum payload: the shortest mission at take-off mass MTOW burns all of F - reserve.
  /// A secant on payload on h(P) = burn_min(P) + reserve - F(P).
  std::optional<double> MaxPayload(std::string* why) {
    const auto& a = req_.aircraft;
    const double top = a.max_takeoff_mass_kg - a.operating_mass_kg - req_.reserve_kg;
    if (!(top > 0.0)) {
      *why = "OW + reserve >= MTOW";
      return std::nullopt;
    }
    // g(P) = burn + reserve - F of the shortest mission at payload P (kg); dg/dP is about 1.
    double scale = 1.0;   // burn + reserve of the last evaluation, for the relative test
    bool solved = false;  // the last evaluation is a solution (Solved)
    auto g = [&](double payload, bool* ok) {
      const double fuel = PayloadRangeFuel_kg(req_, payload);
      const double tom = a.operating_mass_kg + payload + fuel;
      const auto v = Vbr(ports_, tom - 0.5 * (fuel - req_.reserve_kg), why);
      if (!v) {
        *ok = false;
        return 0.0;
      }
      const Pass p = RunPass(ports_, payload, fuel, *v, MinimumDistance(*v));
      if (!p.ok) {
        *ok = false;
        *why = "shortest mission at payload " + Num(payload) + " kg: " + p.reason;
        return 0.0;
      }
      *ok = true;
      scale = p.result.fuel_burn_kg + p.result.history.back().reserve_kg;
      solved = Solved(p);
      return p.g_kg - Target_kg(fuel);
    };
    const double p_top = top * (1.0 - 1e-9);  // F > reserve
    double p0 = 0.9 * top;                    // 10 % of the mass margin as fuel
    bool ok = false;
    double g0 = g(p0, &ok);
    if (!ok) return std::nullopt;
    if (solved) return p0;
    double p1 = std::clamp(p0 - g0, 0.0, p_top);
    if (p1 == p0) p1 = std::max(0.0, p0 - 1.0);
    for (int it = 0; it < req_.max_secant_iterations; ++it) {
      const double g1 = g(p1, &ok);
      if (!ok) return std::nullopt;
      Report(it + 1, p1, g1 / scale);
      if (solved) return p1;
      if (p1 == 0.0 && g1 > 0.0) {
        *why = "even with zero payload the shortest mission burns " + Num(g1) +
               " kg more than the fuel";
        return std::nullopt;
      }
      const double slope = (g1 - g0) / (p1 - p0);
      if (!(slope > 0.0) || !std::isfinite(slope)) {
        *why = "the shortest mission's fuel excess does not rise with payload (slope " +
               Num(slope) + ")";
        return std::nullopt;
      }
      p0 = p1;
      g0 = g1;
      p1 = std::clamp(p1 - g1 / slope, 0.0, p_top);
    }
    *why = "the secant on payload did not reach " + Num(req_.tolerance) + " in " +
           std::to_string(req_.max_secant_iterations) + " iterations";
    return std::nullopt;
  }

  PayloadRangePoint SolvePoint(double payload) {
    const auto t0 = Clock::now();
    PointTrimPort trim(*ports_.trim);
    PointEnginePort engine(*ports_.engine);
    const MissionPorts ports{&trim, &engine, nullptr};
    PayloadRangePoint pt;
    pt.payload_kg = payload;
    pt.fuel_kg = PayloadRangeFuel_kg(req_, payload, &pt.limited_by);
    pt.takeoff_mass_kg = req_.aircraft.operating_mass_kg + payload + pt.fuel_kg;
    pt.reserve_kg = req_.reserve_kg;
    auto finish = [&]() {
      pt.trim_points = static_cast<int>(trim.counters().points);
      pt.engine_points = static_cast<int>(engine.counters().points);
      pt.wall_time_s = Seconds(t0, Clock::now());
      return pt;
    };
    if (!(pt.fuel_kg > req_.reserve_kg)) {
      pt.reason = "take-off fuel " + Num(pt.fuel_kg) + " kg is not above the reserve " +
                  Num(req_.reserve_kg) + " kg (payload beyond MTOW - OW - reserve)";
      return finish();
    }
    pt.mean_aum_kg = pt.takeoff_mass_kg - 0.5 * (pt.fuel_kg - req_.reserve_kg);
    std::string why;
    const auto vbr = Vbr(ports, pt.mean_aum_kg, &why);
    if (!vbr) {
      pt.reason = why;
      return finish();
    }
    pt.cruise_speed_kt = vbr->vbr.airspeed_kt;
    pt.climb_speed_kt = vbr->vbe_kt;
    const double d_min = MinimumDistance(*vbr);

    auto accept = [&](const Pass& p, int iterations) {
      pt.secant_iterations = iterations;
      pt.mission = p.mission;
      pt.residual = p.result.history.empty() ? 0.0 : p.result.history.back().residual;
      if (p.ok) {
        pt.range_km = p.result.range_km;
        pt.fuel_burn_kg = p.result.fuel_burn_kg;
        pt.time_s = p.result.time_s;
        pt.segments = static_cast<int>(p.result.segments.size());
      }
    };
    // Iterate 0: the shortest mission. It decides whether the payload can fly at all.
    Pass p0 = RunPass(ports, payload, pt.fuel_kg, *vbr, d_min);
    double d0 = d_min;
    Report(0, payload, p0.result.history.empty() ? 0.0 : p0.result.history.back().residual);
    if (!p0.ok) {
      accept(p0, 1);
      pt.reason = "shortest mission: " + p0.reason;
      return finish();
    }
    if (Solved(p0)) {
      accept(p0, 1);
      pt.converged = true;
      pt.reason = "the shortest mission burns the fuel: " + p0.result.message;
      return finish();
    }
    if (p0.g_kg > 0.0) {
      accept(p0, 1);
      pt.range_km = 0.0;
      pt.reason = "payload above the maximum: F - reserve = " + Num(pt.fuel_kg - req_.reserve_kg) +
                  " kg is less than the shortest mission's burn " + Num(p0.result.fuel_burn_kg) +
                  " kg";
      return finish();
    }
    // Iterate 1: the rest of the fuel at Vbr's specific range (km/kg), then the secant, with the
    // cruise cut into the segment count of iterate 1 (RunPass).
    double d1 = d_min + (Target_kg(pt.fuel_kg) - p0.g_kg) * vbr->vbr.value * 1000.0;
    int cruise_segments = 1;
    try {
      const double t = CruiseDuration_s(BuildPayloadRangeMission(
          req_, payload, Mps(vbr->vbe_kt), Mps(vbr->vbr.airspeed_kt), d1, "x"));
      cruise_segments =
          std::max(1, static_cast<int>(std::ceil(t / req_.cruise_time_step_s - 1e-9)));
    } catch (const std::exception&) {
      // The pass below reports the geometry error.
    }
    for (int it = 1; it <= req_.max_secant_iterations; ++it) {
      Pass p1 = RunPass(ports, payload, pt.fuel_kg, *vbr, d1, cruise_segments);
      Report(it, payload, p1.result.history.empty() ? 0.0 : p1.result.history.back().residual);
      if (!p1.ok) {
        accept(p1, it + 1);
        pt.reason = "secant iterate " + std::to_string(it) + " (cruise distance " + Num(d1) +
                    " m): " + p1.reason;
        return finish();
      }
      if (Solved(p1)) {
        accept(p1, it + 1);
        pt.converged = true;
        pt.reason = "burn + reserve = take-off fuel to " + Num(std::abs(pt.residual), 3) + " (" +
                    p1.result.message + ")";
        return finish();
      }
      const double slope = (p1.g_kg - p0.g_kg) / (d1 - d0);
      if (!(slope > 0.0) || !std::isfinite(slope)) {
        accept(p1, it + 1);
        pt.reason = "the fuel burn does not increase with the cruise distance (slope " +
                    Num(slope) + " kg/m)";
        return finish();
      }
      d0 = d1;
      p0 = std::move(p1);
      d1 = std::max(d_min, d1 - (p0.g_kg - Target_kg(pt.fuel_kg)) / slope);
      if (it == req_.max_secant_iterations) {
        accept(p0, it + 1);
        pt.reason = "the secant on cruise distance did not reach " + Num(req_.tolerance) + " in " +
                    std::to_string(req_.max_secant_iterations) + " iterations (residual " +
                    Num(pt.residual, 3) + ")";
      }
    }
    return finish();
  }

  MissionPorts ports_;
  const PayloadRangeRequest& req_;
  const std::function<void(const PayloadRangeProgress&)>& on_progress_;
  std::vector<double> grid_;
  std::atomic<int> missions_{0};
  std::mutex progress_mutex_;
  int points_done_ = 0;  // under progress_mutex_
  int point_count_ = 0;
};

}  // namespace

bool PayloadRangeRequest::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const auto& a = aircraft;
  if (!(a.operating_mass_kg > 0.0)) return fail("aircraft.operating_mass_kg > 0");
  if (!(a.max_takeoff_mass_kg > a.operating_mass_kg)) {
    return fail("aircraft.max_takeoff_mass_kg > operating_mass_kg");
  }
  if (!(a.usable_fuel_kg > 0.0)) return fail("aircraft.usable_fuel_kg > 0");
  if (a.engine_count < 1) return fail("aircraft.engine_count >= 1");
  for (double p : payloads_kg) {
    if (!(p >= 0.0) || !std::isfinite(p)) return fail("payloads_kg: every payload >= 0");
  }
  if (!(payload_step_kg >= 0.0)) return fail("payload_step_kg >= 0");
  if (!(cruise_altitude_agl_m > hover_height_agl_m)) {
    return fail("cruise_altitude_agl_m > hover_height_agl_m");
  }
  if (!(hover_height_agl_m > 0.0)) return fail("hover_height_agl_m > 0");
  if (!(reserve_kg >= 0.0)) return fail("reserve_kg >= 0");
  if (!(start_idle_s >= 0.0 && end_idle_s >= 0.0 && takeoff_hover_s >= 0.0 &&
        approach_hover_s >= 0.0 && landing_s >= 0.0)) {
    return fail("idle, hover and landing durations >= 0");
  }
  if (!(idle_power_fraction > 0.0 && idle_power_fraction <= 1.0)) {
    return fail("idle_power_fraction in (0, 1]");
  }
  if (!(time_step_s > 0.0) || !(cruise_time_step_s > 0.0)) {
    return fail("time_step_s > 0 and cruise_time_step_s > 0");
  }
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("tolerance in (0, 1)");
  if (max_secant_iterations < 1) return fail("max_secant_iterations >= 1");
  if (concurrency < 1 || concurrency > 256) return fail("concurrency in [1, 256]");
  if (!(min_cruise_leg_m > 0.0)) return fail("min_cruise_leg_m > 0");
  return true;
}

double PayloadRangeFuel_kg(const PayloadRangeRequest& r, double payload_kg,
                           std::string* limited_by) {
  const auto& a = r.aircraft;
  const double by_mass = a.max_takeoff_mass_kg - (a.operating_mass_kg + payload_kg);
  double fuel = std::min(a.usable_fuel_kg, by_mass);
  if (limited_by) *limited_by = a.usable_fuel_kg <= by_mass ? "fuel_capacity" : "mtow";
  // OW + payload + F must not exceed MTOW through rounding (the loop checks AUM > MTOW).
  while (fuel > 0.0 && a.operating_mass_kg + payload_kg + fuel > a.max_takeoff_mass_kg) {
    fuel = std::nextafter(fuel, 0.0);
  }
  return std::max(fuel, 0.0);
}

double MinimumCruiseDistance_m(const PayloadRangeRequest& r, double climb_v, double cruise_v) {
  auto horizontal = [](double v, double dh, double rate) {
    return std::sqrt(std::max(0.0, v * v - rate * rate)) * dh / rate;
  };
  const double dh = r.cruise_altitude_agl_m - r.hover_height_agl_m;
  return horizontal(climb_v, dh, r.defaults.climb_rate_m_per_s) +
         horizontal(cruise_v, dh, r.defaults.descent_rate_m_per_s) + r.min_cruise_leg_m;
}

Mission BuildPayloadRangeMission(const PayloadRangeRequest& r, double payload_kg, double climb_v,
                                 double v, double cruise_distance_m, const std::string& name) {
  Mission m;
  m.name = name;
  m.aircraft_path = r.aircraft_path;
  m.origin = r.origin;
  m.isa_deviation_K = r.isa_deviation_K;
  m.time_step_s = r.time_step_s;
  m.defaults = r.defaults;
  m.initial_payload_kg = payload_kg;
  m.reserve = {ReservePolicy::Kind::kFixed, r.reserve_kg};
  m.mass_model = r.mass_model;
  const auto end =
      SolveDirect({r.origin.latitude_deg, r.origin.longitude_deg}, r.course_deg, cruise_distance_m);
  const Waypoint destination{"destination", end.position.latitude_deg, end.position.longitude_deg,
                             r.origin.ground_elevation_m};
  auto add = [&m](std::string label, TaskData data, double dt = 0.0) {
    m.tasks.push_back({std::move(label), std::move(data), dt});
  };
  if (r.start_idle_s > 0.0)
    add("start-up idle", GroundIdleTask{r.start_idle_s, r.idle_power_fraction});
  add("lift-off", VerticalClimbTask{r.hover_height_agl_m, r.defaults.vertical_rate_m_per_s});
  if (r.takeoff_hover_s > 0.0) {
    add("take-off hover", HoverTask{r.takeoff_hover_s, r.hover_height_agl_m, true});
  }
  add("climb", ClimbingFlightTask{climb_v, r.cruise_altitude_agl_m, r.defaults.climb_rate_m_per_s});
  add("cruise", CruiseTask{destination, r.cruise_altitude_agl_m, v}, r.cruise_time_step_s);
  add("descent", DescentTask{v, r.hover_height_agl_m, r.defaults.descent_rate_m_per_s});
  if (r.approach_hover_s > 0.0) {
    add("approach hover", HoverTask{r.approach_hover_s, r.hover_height_agl_m, true});
  }
  add("landing", LandingTask{r.landing_s});
  if (r.end_idle_s > 0.0)
    add("shut-down idle", GroundIdleTask{r.end_idle_s, r.idle_power_fraction});
  return m;
}

PayloadRange RunPayloadRange(const MissionPorts& ports, const PayloadRangeRequest& request,
                             const std::function<void(const PayloadRangeProgress&)>& on_progress) {
  std::string why;
  if (!request.IsValid(&why)) throw ConfigError({}, "payload-range request", "", why);
  if (!ports.trim || !ports.engine) {
    throw ConfigError({}, "ports", "null", "the payload-range study needs trim and engine ports");
  }
  Study study(ports, request, on_progress);
  return study.Run();
}

}  // namespace hector::mission
