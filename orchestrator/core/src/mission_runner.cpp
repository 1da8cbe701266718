#include "hector/mission/mission_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "hector/common/errors.hpp"
#include "hector/common/foca.hpp"
#include "hector/common/units.hpp"
#include "hector/mission/level_flight.hpp"

namespace hector::mission {

const char* ScheduleName(Schedule schedule) {
  return schedule == Schedule::kParallel ? "parallel" : "sequential";
}

Schedule ParseSchedule(const std::string& name) {
  if (name == "sequential") return Schedule::kSequential;
  if (name == "parallel") return Schedule::kParallel;
  throw ConfigError({}, "schedule", name, "sequential | parallel");
}

const char* MissionStatusName(MissionStatus status) {
  switch (status) {
    case MissionStatus::kConverged:
      return "converged";
    case MissionStatus::kNoConvergence:
      return "not_converged";
    case MissionStatus::kInfeasible:
      return "infeasible";
    case MissionStatus::kCancelled:
      return "cancelled";
    case MissionStatus::kFailure:
      return "failure";
  }
  return "failure";
}

const char* StageName(MissionProgress::Stage stage) {
  switch (stage) {
    case MissionProgress::Stage::kFlight:
      return "flight";
    case MissionProgress::Stage::kEmissions:
      return "emissions";
    case MissionProgress::Stage::kMean:
      return "mean";
    case MissionProgress::Stage::kDone:
      return "done";
  }
  return "flight";
}

double ReservePolicy::Reserve_kg(double fuel_burn_kg, double time_s) const {
  switch (kind) {
    case Kind::kFixed:
      return value;
    case Kind::kTime:
      return time_s > 0.0 ? value * fuel_burn_kg / time_s : 0.0;
    case Kind::kFraction:
      return value * fuel_burn_kg;
  }
  return 0.0;
}

std::string ReservePolicy::Describe() const {
  std::ostringstream s;
  switch (kind) {
    case Kind::kFixed:
      s << "fixed " << value << " kg";
      break;
    case Kind::kTime:
      s << "time " << value << " s";
      break;
    case Kind::kFraction:
      s << "fraction " << value;
      break;
  }
  return s.str();
}

bool MissionRunOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("tolerance in (0, 1)");
  if (max_iterations < 1) return fail("max_iterations >= 1");
  if (batch_points < 1) return fail("batch_points >= 1");
  if (evaluate_emissions && calibrations.empty()) return fail("at least one calibration");
  if (!(reserve.value >= 0.0)) return fail("reserve value >= 0");
  if (reserve.kind == ReservePolicy::Kind::kFraction && reserve.value > 1.0) {
    return fail("reserve fraction <= 1");
  }
  const auto& a = aircraft;
  if (a.engine_count < 1) return fail("aircraft.engine_count >= 1");
  if (!(a.operating_mass_kg > 0.0)) return fail("aircraft.operating_mass_kg > 0");
  if (!(a.max_takeoff_mass_kg > 0.0)) return fail("aircraft.max_takeoff_mass_kg > 0");
  if (!(a.usable_fuel_kg > 0.0)) return fail("aircraft.usable_fuel_kg > 0");
  if (!(a.power_available_per_engine_W > 0.0)) {
    return fail("aircraft.power_available_per_engine_W > 0");
  }
  if (!(a.design_power_per_engine_W > 0.0)) return fail("aircraft.design_power_per_engine_W > 0");
  if (!(foca_guess_power_fraction > 0.0 && foca_guess_power_fraction <= 1.0)) {
    return fail("foca_guess_power_fraction in (0, 1]");
  }
  if (initial_takeoff_fuel_kg && !(*initial_takeoff_fuel_kg >= 0.0)) {
    return fail("initial_takeoff_fuel_kg >= 0");
  }
  return true;
}

TrimQuery MakeTrimQuery(const Segment& segment, double gross_mass_kg, double isa_deviation_K,
                        std::vector<double> warm_start) {
  TrimQuery q;
  // The trim takes the true airspeed along the flight path. A vertical climb or descent has no
  // horizontal airspeed: its path speed is the climb rate (flight-path angle ±90 deg).
  q.airspeed_m_per_s = segment.airspeed_m_per_s < std::abs(segment.climb_rate_m_per_s)
                           ? std::hypot(segment.airspeed_m_per_s, segment.climb_rate_m_per_s)
                           : segment.airspeed_m_per_s;
  q.climb_rate_m_per_s = segment.climb_rate_m_per_s;
  q.turn_rate_rad_per_s = segment.turn_rate_deg_per_s * units::kRadPerDeg;
  q.altitude_m = segment.altitude_msl_m;
  q.isa_dev_K = isa_deviation_K;
  q.gross_mass_kg = gross_mass_kg;
  q.height_agl_m = segment.altitude_agl_m;
  q.warm_start = std::move(warm_start);
  return q;
}

EngineQuery MakeEngineQuery(const Segment& segment, double shaft_power_W, double isa_deviation_K,
                            std::vector<double> warm_start) {
  EngineQuery q;
  q.shaft_power_W = shaft_power_W;
  q.altitude_m = segment.altitude_msl_m;
  q.mach = segment.intake_mach;
  q.isa_dev_K = isa_deviation_K;
  q.warm_start = std::move(warm_start);
  return q;
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double Midpoint(const Segment& s) { return 0.5 * (s.t_start_s + s.t_end_s); }

bool IsIdle(const Segment& s) { return s.kind == SegmentKind::kGroundIdle; }

/// The trapezoid of mission_runner.hpp on midpoint samples: per-segment halves (left: segment
/// start to midpoint, right: midpoint to end) of the piecewise-linear interpolant.
struct Integral {
  std::vector<double> at_mid;       // cumulative at each midpoint
  std::vector<double> per_segment;  // the integral over each segment [t_start, t_end]
  double total = 0.0;
};

Integral Integrate(const std::vector<Segment>& segs, const std::vector<double>& r) {
  const size_t n = segs.size();
  Integral out;
  out.at_mid.resize(n);
  out.per_segment.resize(n);
  // Interpolant value at the start boundary of segment k.
  auto boundary = [&](size_t k) {
    if (k == 0) return r[0];
    if (k == n) return r[n - 1];
    const double ta = Midpoint(segs[k - 1]);
    const double tb = Midpoint(segs[k]);
    const double w = tb > ta ? (segs[k].t_start_s - ta) / (tb - ta) : 0.5;
    return r[k - 1] + (r[k] - r[k - 1]) * w;
  };
  double sum = 0.0;
  double v_start = boundary(0);
  for (size_t k = 0; k < n; ++k) {
    const double tau = Midpoint(segs[k]);
    const double v_end = boundary(k + 1);
    const double left = 0.5 * (v_start + r[k]) * (tau - segs[k].t_start_s);
    const double right = 0.5 * (r[k] + v_end) * (segs[k].t_end_s - tau);
    sum += left;
    out.at_mid[k] = sum;
    sum += right;
    out.per_segment[k] = left + right;
    v_start = v_end;
  }
  out.total = sum;
  return out;
}

/// Fuel burnt before the start of segment k from the rates of segments < k (mission_runner.hpp).
/// `cum_mid_prev` is the cumulative fuel at the previous midpoint.
double BurntBefore(const std::vector<Segment>& segs, const std::vector<double>& r, size_t k,
                   double cum_mid_prev) {
  if (k == 0) return 0.0;
  return cum_mid_prev + r[k - 1] * (segs[k].t_start_s - Midpoint(segs[k - 1]));
}

/// Cumulative at midpoints computed incrementally (sequential schedule: r known up to k).
double CumulativeAtMid(const std::vector<Segment>& segs, const std::vector<double>& r, size_t k,
                       double cum_mid_prev) {
  if (k == 0) return r[0] * (Midpoint(segs[0]) - segs[0].t_start_s);
  return cum_mid_prev + 0.5 * (r[k - 1] + r[k]) * (Midpoint(segs[k]) - Midpoint(segs[k - 1]));
}

/// State of one segment in one fuel iteration.
struct SegState {
  bool trimmed = false;    // trim answer present (or idle)
  bool evaluated = false;  // engine answer present
  double aum_kg = 0.0;
  double per_engine_power_W = 0.0;
  double available_per_engine_W = 0.0;
  TrimAnswer trim;
  EngineAnswer engine;
  double fuel_rate_kg_per_s = 0.0;  // all engines
};

class Runner {
 public:
  Runner(const std::string& name, const MissionProfile& profile, const MissionPorts& ports,
         const MissionRunOptions& options)
      : profile_(profile),
        segs_(profile.segments),
        ports_(ports),
        opt_(options),
        single_pass_(options.max_iterations == 1),
        schedule_(single_pass_ ? Schedule::kSequential : options.schedule) {
    result_.mission = name;
    n_ = segs_.size();
    engines_ = opt_.aircraft.engine_count;
    foca_max_hp_ = (opt_.aircraft.foca_max_power_per_engine_W > 0.0
                        ? opt_.aircraft.foca_max_power_per_engine_W
                        : opt_.aircraft.design_power_per_engine_W) /
                   units::kWattsPerHorsepower;
  }

  MissionResult Run() {
    const auto t0 = Clock::now();
    result_.time_s = profile_.time_s;
    result_.range_km = profile_.range_m / 1000.0;
    result_.engine_count = engines_;
    result_.reserve_policy = opt_.reserve.Describe();
    result_.provenance.schedule = ScheduleName(schedule_);
    result_.provenance.tolerance = opt_.tolerance;
    if (n_ == 0) {
      result_.status = MissionStatus::kFailure;
      result_.message = "the mission has no segments";
    } else {
      RunAll();
    }
    const auto t1 = Clock::now();
    result_.provenance.wall_time_s = Seconds(t0, t1);
    result_.provenance.trim_counters = ports_.trim->counters();
    result_.provenance.engine_counters = ports_.engine->counters();
    if (ports_.emissions) result_.provenance.emissions_counters = ports_.emissions->counters();
    if (opt_.on_progress) {
      MissionProgress p;
      p.stage = MissionProgress::Stage::kDone;
      p.iteration = result_.iterations;
      p.segment = static_cast<int>(n_) - 1;
      p.segment_count = static_cast<int>(n_);
      p.fraction = 1.0;
      p.last_residual = result_.history.empty() ? 0.0 : result_.history.back().residual;
      opt_.on_progress(p);
    }
    return std::move(result_);
  }

 private:
  // ------------------------------------------------------------------ helpers
  bool Cancelled() const { return opt_.cancel && opt_.cancel->load(); }

  double IdlePowerPerEngine(const Segment& s) const {
    return s.idle_power_fraction * opt_.aircraft.design_power_per_engine_W / engines_;
  }

  /// Fuel-flow guess of all engines from the FOCA closed form (methodology §0 step 5).
  std::vector<double> FocaGuessRates() const {
    std::vector<double> r(n_);
    for (size_t k = 0; k < n_; ++k) {
      const double p_W = IsIdle(segs_[k]) ? IdlePowerPerEngine(segs_[k])
                                          : opt_.foca_guess_power_fraction * foca_max_hp_ *
                                                units::kWattsPerHorsepower;
      r[k] = engines_ * foca::FuelFlow_kg_per_s(p_W / units::kWattsPerHorsepower, foca_max_hp_);
    }
    return r;
  }

  void Progress(MissionProgress::Stage stage, int iteration, size_t segment, size_t done,
                size_t count) {
    if (!opt_.on_progress) return;
    MissionProgress p;
    p.stage = stage;
    p.iteration = iteration;
    p.segment = static_cast<int>(segment);
    p.segment_count = static_cast<int>(n_);
    p.fraction = count > 0 ? static_cast<double>(done) / static_cast<double>(count) : 1.0;
    p.last_residual = result_.history.empty() ? 0.0 : result_.history.back().residual;
    opt_.on_progress(p);
  }

  void SetInfeasible(int segment, int iteration, std::string what, std::string reason,
                     double margin, std::string unit) {
    Infeasibility inf;
    inf.segment = segment;
    inf.iteration = iteration;
    if (segment >= 0 && static_cast<size_t>(segment) < n_) {
      inf.task_label = segs_[static_cast<size_t>(segment)].task_label;
    }
    inf.what = std::move(what);
    inf.reason = std::move(reason);
    inf.margin = margin;
    inf.margin_unit = std::move(unit);
    result_.infeasible = std::move(inf);
  }

  /// Power bookkeeping once the trim answer (or idle) is known.
  void ApplyTrim(size_t k, SegState& st) {
    const auto& s = segs_[k];
    double avail = opt_.aircraft.power_available_per_engine_W;
    if (IsIdle(s)) {
      st.per_engine_power_W = IdlePowerPerEngine(s);
    } else {
      const auto& t = st.trim;
      st.per_engine_power_W = PerEnginePower_W(t, engines_);
      if (t.power_available_W > 0.0) avail = std::min(avail, t.power_available_W / engines_);
    }
    st.available_per_engine_W = avail;
    st.trimmed = true;
  }

  /// Checks a trim answer; returns false (and sets the infeasibility) if the run must stop.
  bool CheckTrim(size_t k, const SegState& st, int iteration) {
    if (IsIdle(segs_[k])) return true;
    const auto& t = st.trim;
    if (!t.ok) {
      SetInfeasible(static_cast<int>(k), iteration, "trim_failed",
                    "trim failed at AUM " + Num(st.aum_kg) + " kg: " + t.message, 0.0, "");
      return false;
    }
    if (!t.converged) {
      SetInfeasible(static_cast<int>(k), iteration, "trim_no_convergence",
                    "trim did not converge at AUM " + Num(st.aum_kg) + " kg after " +
                        std::to_string(t.iterations) + " iterations: " + t.message,
                    0.0, "");
      return false;
    }
    return true;
  }

  bool CheckEngine(size_t k, const SegState& st, int iteration) {
    const auto& e = st.engine;
    if (e.ok && e.converged) return true;
    const double margin = st.available_per_engine_W - st.per_engine_power_W;
    if (margin < 0.0) {
      SetInfeasible(static_cast<int>(k), iteration, "power_above_available",
                    "power required per engine " + Num(st.per_engine_power_W) +
                        " W above available " + Num(st.available_per_engine_W) +
                        " W; engine: " + e.message,
                    margin, "W");
    } else {
      SetInfeasible(
          static_cast<int>(k), iteration, e.ok ? "engine_no_convergence" : "engine_failed",
          "engine point at " + Num(st.per_engine_power_W) + " W per engine " +
              (e.ok ? "did not converge after " + std::to_string(e.iterations) + " iterations: "
                    : "failed: ") +
              e.message,
          margin, "W");
    }
    return false;
  }

  static std::string Num(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
  }

  void PortFailure(int segment, int iteration, const std::string& port, const std::string& what) {
    SetInfeasible(segment, iteration, "port_failure", port + " port: " + what, 0.0, "");
    port_failure_ = true;
  }

  double Aum(size_t k, double takeoff_fuel_kg, double burnt_kg) const {
    return opt_.aircraft.operating_mass_kg + segs_[k].payload_kg + takeoff_fuel_kg - burnt_kg;
  }

  // ---------------------------------------------------------------- idle engine points
  /// An idle segment's engine point (idle power at its altitude and Mach, the run's ISA
  /// deviation) depends on neither the all-up mass nor any other segment: it is requested once
  /// per run, in batches submitted before iteration 1's first trim (they compute while the
  /// schedule waits on its trims), and every iteration reads the same answer. Segments whose
  /// queries are equal (the same airfield) share one request: a request determines its answer,
  /// and a cold idle point costs ~20 engine iterations (PATM: 143 idle segments, a few distinct
  /// points). Engine points of idle segments are therefore counted in iteration 1 only.
  bool SubmitIdle(int iteration) {
    if (idle_submitted_) return true;
    idle_submitted_ = true;
    std::vector<EngineQuery> unique;
    for (size_t k = 0; k < n_; ++k) {
      if (!IsIdle(segs_[k])) continue;
      EngineQuery q =
          MakeEngineQuery(segs_[k], IdlePowerPerEngine(segs_[k]), opt_.isa_deviation_K, {});
      size_t u = 0;
      while (u < unique.size() &&
             !(unique[u].shaft_power_W == q.shaft_power_W && unique[u].altitude_m == q.altitude_m &&
               unique[u].mach == q.mach && unique[u].isa_dev_K == q.isa_dev_K)) {
        ++u;
      }
      if (u == unique.size()) unique.push_back(q);
      idle_point_of_[k] = u;
    }
    const size_t batch = static_cast<size_t>(opt_.batch_points);
    for (size_t i = 0; i < unique.size(); i += batch) {
      IdleBatch b;
      std::vector<EngineQuery> q(
          unique.begin() + static_cast<std::ptrdiff_t>(i),
          unique.begin() + static_cast<std::ptrdiff_t>(std::min(unique.size(), i + batch)));
      b.count = q.size();
      engine_points_ += static_cast<int>(q.size());
      try {
        b.fut = ports_.engine->Submit(std::move(q));
      } catch (const std::exception& e) {
        PortFailure(static_cast<int>(FirstIdleSegmentOf(i)), iteration, "engine", e.what());
        return false;
      }
      idle_pending_.push_back(std::move(b));
    }
    return true;
  }

  size_t FirstIdleSegmentOf(size_t point) const {
    for (const auto& [k, u] : idle_point_of_) {
      if (u == point) return k;
    }
    return 0;
  }

  /// The engine answer of idle segment `k` (waiting for its batch); nullptr after a port failure
  /// (reported, naming the segment).
  const EngineAnswer* IdleAnswer(size_t k, int iteration) {
    const auto pk = idle_point_of_.find(k);
    if (pk == idle_point_of_.end()) {
      PortFailure(static_cast<int>(k), iteration, "engine",
                  "no idle engine request for the segment");
      return nullptr;
    }
    const size_t u = pk->second;
    while (u >= idle_answers_.size()) {
      if (idle_pending_.empty()) {
        PortFailure(static_cast<int>(k), iteration, "engine",
                    "no idle engine request for the segment");
        return nullptr;
      }
      IdleBatch b = std::move(idle_pending_.front());
      idle_pending_.erase(idle_pending_.begin());
      std::vector<EngineAnswer> a;
      try {
        a = b.fut.get();
      } catch (const std::exception& e) {
        PortFailure(static_cast<int>(k), iteration, "engine", e.what());
        return nullptr;
      }
      if (a.size() != b.count) {
        PortFailure(static_cast<int>(k), iteration, "engine", "answer count");
        return nullptr;
      }
      for (auto& x : a) idle_answers_.push_back(std::move(x));
    }
    return &idle_answers_[u];
  }

  /// The one answer of a one-point request into `out`; false after a port failure (reported,
  /// naming segment `k`).
  template <class Answer>
  bool TakeOne(std::future<std::vector<Answer>>& fut, size_t k, int iteration, const char* port,
               Answer& out) {
    std::vector<Answer> a;
    try {
      a = fut.get();
    } catch (const std::exception& e) {
      PortFailure(static_cast<int>(k), iteration, port, e.what());
      return false;
    }
    if (a.size() != 1) {
      PortFailure(static_cast<int>(k), iteration, port, "expected 1 answer");
      return false;
    }
    out = std::move(a[0]);
    return true;
  }

  // ---------------------------------------------------------------- schedules
  /// Sequential (Gauss–Seidel in time; mission_runner.hpp). Returns false if the run stopped.
  ///
  /// The mass one segment behind (unless the run has one iteration): per segment k, the mass from
  /// this iteration's rates of segments < k - 1 and a prediction of r_{k-1} (held in r[k - 1]
  /// until its engine answer replaces it); trim k submitted (warm start: trim k - 1); engine
  /// k - 1 awaited and checked while trim k computes; trim k awaited and checked; engine k
  /// submitted (warm start: engine k - 1). The engine round trip is off the critical path; the
  /// checks stay in segment order. Strict (max_iterations 1): engine k - 1 awaited first.
  bool IterateSequential(int iteration, double takeoff_fuel_kg,
                         const std::vector<double>& prev_rates, std::vector<SegState>& st) {
    // A run of one iteration (the payload-range study's passes) is its own result: strict.
    const bool lag = !single_pass_;
    std::vector<double> r = prev_rates;  // r[k - 1] predicted until engine k - 1 is in
    std::vector<double> trim_ws;
    std::vector<double> engine_ws;
    double cum_exact = 0.0;  // F(tau_j), j the last segment whose engine answer is in
    if (!SubmitIdle(iteration)) return false;
    struct Pending {
      size_t k = 0;
      bool active = false;
      std::future<std::vector<EngineAnswer>> fut;  // invalid for an idle segment
    } pending;
    // Awaits, checks and records the pending engine point; false if the run stops.
    auto finish_engine = [&]() -> bool {
      if (!pending.active) return true;
      pending.active = false;
      const size_t k = pending.k;
      auto& s = st[k];
      if (IsIdle(segs_[k])) {
        const EngineAnswer* idle = IdleAnswer(k, iteration);
        if (idle == nullptr) return false;
        s.engine = *idle;
      } else if (!TakeOne(pending.fut, k, iteration, "engine", s.engine)) {
        return false;
      }
      s.evaluated = true;
      if (!CheckEngine(k, s, iteration)) return Stop(k);
      if (!IsIdle(segs_[k])) engine_ws = s.engine.warm_start;
      s.fuel_rate_kg_per_s = engines_ * s.engine.fuel_flow_kg_per_s;
      r[k] = s.fuel_rate_kg_per_s;
      cum_exact = CumulativeAtMid(segs_, r, k, cum_exact);
      if (opt_.on_segment) {
        SegmentRecord rec = FlightRecord(k, s);
        rec.cumulative_fuel_kg = cum_exact;
        opt_.on_segment(iteration, rec);
      }
      Progress(MissionProgress::Stage::kFlight, iteration, k, k + 1, n_);
      return true;
    };
    // A trim in flight when the run stops is awaited (its answer unused) so no request outlives
    // the iteration.
    auto abandon = [](std::future<std::vector<TrimAnswer>>& fut) {
      if (!fut.valid()) return;
      try {
        fut.get();
      } catch (const std::exception&) {
      }
    };
    for (size_t k = 0; k < n_; ++k) {
      if (Cancelled()) {
        if (!finish_engine()) return false;
        return Cancel(k);
      }
      if (!lag && !finish_engine()) return false;
      auto& s = st[k];
      s = SegState{};
      // Engine k - 1 still pending: r[k - 1] is its prediction, the previous iteration's (in r
      // since the start), in iteration 1 the rate of segment k - 2 (the FOCA guess for k = 1).
      if (pending.active && iteration == 1 && k >= 2) r[k - 1] = r[k - 2];
      // F(tau_{k-1}): exact when engine k - 1 is in, else with the predicted r[k - 1].
      const double cum_mid_prev =
          pending.active ? CumulativeAtMid(segs_, r, k - 1, cum_exact) : cum_exact;
      s.aum_kg = Aum(k, takeoff_fuel_kg, BurntBefore(segs_, r, k, cum_mid_prev));
      std::future<std::vector<TrimAnswer>> trim_fut;
      if (!IsIdle(segs_[k])) {
        try {
          trim_fut = ports_.trim->Submit(
              {MakeTrimQuery(segs_[k], s.aum_kg, opt_.isa_deviation_K, trim_ws)});
        } catch (const std::exception& e) {
          if (!finish_engine()) return false;
          PortFailure(static_cast<int>(k), iteration, "trim", e.what());
          return false;
        }
        ++trim_points_;
      }
      if (!finish_engine()) {
        abandon(trim_fut);
        return false;
      }
      if (!IsIdle(segs_[k]) && !TakeOne(trim_fut, k, iteration, "trim", s.trim)) return false;
      ApplyTrim(k, s);
      if (!CheckTrim(k, s, iteration)) return Stop(k);
      if (!IsIdle(segs_[k])) trim_ws = s.trim.warm_start;
      if (Cancelled()) return Cancel(k);
      pending = Pending{};
      pending.k = k;
      pending.active = true;
      if (!IsIdle(segs_[k])) {
        try {
          pending.fut = ports_.engine->Submit(
              {MakeEngineQuery(segs_[k], s.per_engine_power_W, opt_.isa_deviation_K, engine_ws)});
        } catch (const std::exception& ex) {
          PortFailure(static_cast<int>(k), iteration, "engine", ex.what());
          return false;
        }
        ++engine_points_;
      }
    }
    return finish_engine();
  }

  /// Parallel (Jacobi): AUM from the previous iteration's rates, every request of the iteration
  /// submitted before any reply is awaited (engine requests of a trim batch follow its reply).
  bool IterateParallel(int iteration, double takeoff_fuel_kg, const std::vector<double>& prev_rates,
                       const std::vector<SegState>& prev, std::vector<SegState>& st) {
    const Integral prev_int = Integrate(segs_, prev_rates);
    for (size_t k = 0; k < n_; ++k) {
      st[k] = SegState{};
      const double burnt = BurntBefore(segs_, prev_rates, k, k > 0 ? prev_int.at_mid[k - 1] : 0.0);
      st[k].aum_kg = Aum(k, takeoff_fuel_kg, burnt);
    }
    const size_t batch = static_cast<size_t>(opt_.batch_points);
    // Trim batches (flight segments in segment order).
    std::vector<size_t> flight;
    std::vector<size_t> idle;
    for (size_t k = 0; k < n_; ++k) (IsIdle(segs_[k]) ? idle : flight).push_back(k);
    struct TrimBatch {
      std::vector<size_t> seg;
      std::future<std::vector<TrimAnswer>> fut;
    };
    struct EngineBatch {
      std::vector<size_t> seg;
      std::future<std::vector<EngineAnswer>> fut;
    };
    std::vector<TrimBatch> tb;
    std::vector<EngineBatch> eb;
    auto engine_query = [&](size_t k) {
      std::vector<double> ws = prev.empty() ? std::vector<double>{} : prev[k].engine.warm_start;
      return MakeEngineQuery(segs_[k], st[k].per_engine_power_W, opt_.isa_deviation_K,
                             std::move(ws));
    };
    auto submit_engine = [&](std::vector<size_t> ks) -> bool {
      std::vector<EngineQuery> q;
      q.reserve(ks.size());
      for (size_t k : ks) q.push_back(engine_query(k));
      engine_points_ += static_cast<int>(q.size());
      const int first = static_cast<int>(ks.empty() ? 0 : ks.front());
      try {
        auto fut = ports_.engine->Submit(std::move(q));
        eb.push_back({std::move(ks), std::move(fut)});
      } catch (const std::exception& e) {
        PortFailure(first, iteration, "engine", e.what());
        return false;
      }
      return true;
    };
    bool ok = true;
    for (size_t i = 0; i < flight.size() && ok; i += batch) {
      if (Cancelled()) break;
      TrimBatch b;
      std::vector<TrimQuery> q;
      for (size_t j = i; j < std::min(flight.size(), i + batch); ++j) {
        const size_t k = flight[j];
        std::vector<double> ws = prev.empty() ? std::vector<double>{} : prev[k].trim.warm_start;
        q.push_back(MakeTrimQuery(segs_[k], st[k].aum_kg, opt_.isa_deviation_K, std::move(ws)));
        b.seg.push_back(k);
      }
      trim_points_ += static_cast<int>(q.size());
      try {
        b.fut = ports_.trim->Submit(std::move(q));
      } catch (const std::exception& e) {
        PortFailure(static_cast<int>(b.seg.front()), iteration, "trim", e.what());
        ok = false;
        break;
      }
      tb.push_back(std::move(b));
    }
    // Idle engine points need no trim: submitted once per run, before the first trims wait.
    if (ok) ok = SubmitIdle(iteration);
    // Trim replies in submission order; each completed batch releases its engine batch.
    size_t done = 0;
    for (auto& b : tb) {
      std::vector<TrimAnswer> a;
      try {
        a = b.fut.get();
      } catch (const std::exception& e) {
        if (ok) PortFailure(static_cast<int>(b.seg.front()), iteration, "trim", e.what());
        ok = false;
        continue;
      }
      if (a.size() != b.seg.size()) {
        if (ok) PortFailure(static_cast<int>(b.seg.front()), iteration, "trim", "answer count");
        ok = false;
        continue;
      }
      std::vector<size_t> release;
      for (size_t j = 0; j < a.size(); ++j) {
        const size_t k = b.seg[j];
        st[k].trim = std::move(a[j]);
        ApplyTrim(k, st[k]);
        if (st[k].trim.ok && st[k].trim.converged) release.push_back(k);
      }
      if (ok && !release.empty() && !Cancelled()) ok = submit_engine(std::move(release));
    }
    // The idle answers first (submitted first; a port failure names the earliest segment).
    for (size_t k : idle) {
      if (!ok) break;
      ApplyTrim(k, st[k]);
      const EngineAnswer* a = IdleAnswer(k, iteration);
      if (a == nullptr) {
        ok = false;
        break;
      }
      st[k].engine = *a;
      st[k].evaluated = true;
      ++done;
    }
    for (auto& b : eb) {
      std::vector<EngineAnswer> a;
      try {
        a = b.fut.get();
      } catch (const std::exception& e) {
        if (ok) PortFailure(static_cast<int>(b.seg.front()), iteration, "engine", e.what());
        ok = false;
        continue;
      }
      if (a.size() != b.seg.size()) {
        if (ok) PortFailure(static_cast<int>(b.seg.front()), iteration, "engine", "answer count");
        ok = false;
        continue;
      }
      for (size_t j = 0; j < a.size(); ++j) {
        st[b.seg[j]].engine = std::move(a[j]);
        st[b.seg[j]].evaluated = true;
      }
      done += a.size();
      Progress(MissionProgress::Stage::kFlight, iteration, b.seg.back(), done, n_);
    }
    if (port_failure_) return false;
    // First failure in segment order (deterministic whatever the reply order).
    for (size_t k = 0; k < n_; ++k) {
      if (!st[k].trimmed) {
        if (Cancelled()) return Cancel(k);
        continue;
      }
      if (!CheckTrim(k, st[k], iteration)) return Stop(k);
      if (!st[k].evaluated) {
        if (Cancelled()) return Cancel(k);
        continue;
      }
      if (!CheckEngine(k, st[k], iteration)) return Stop(k);
      st[k].fuel_rate_kg_per_s = engines_ * st[k].engine.fuel_flow_kg_per_s;
    }
    if (Cancelled()) return Cancel(n_);
    if (opt_.on_segment) {
      std::vector<double> r(n_);
      for (size_t k = 0; k < n_; ++k) r[k] = st[k].fuel_rate_kg_per_s;
      const Integral in = Integrate(segs_, r);
      for (size_t k = 0; k < n_; ++k) {
        SegmentRecord rec = FlightRecord(k, st[k]);
        rec.cumulative_fuel_kg = in.at_mid[k];
        opt_.on_segment(iteration, rec);
      }
    }
    return true;
  }

  bool Stop(size_t k) {
    stopped_at_ = static_cast<int>(k);
    return false;
  }
  bool Cancel(size_t k) {
    cancelled_ = true;
    stopped_at_ = static_cast<int>(k) - 1;
    return false;
  }

  // ------------------------------------------------------------------ records
  SegmentRecord FlightRecord(size_t k, const SegState& st) const {
    const Segment& s = segs_[k];
    SegmentRecord r;
    r.index = s.index;
    r.task_index = s.task_index;
    r.task_label = s.task_label;
    r.kind = std::string(SegmentKindName(s.kind));
    r.idle = IsIdle(s);
    r.t_start_s = s.t_start_s;
    r.t_end_s = s.t_end_s;
    r.time_s = Midpoint(s);
    r.duration_s = s.duration_s();
    r.latitude_deg = s.position.latitude_deg;
    r.longitude_deg = s.position.longitude_deg;
    r.altitude_agl_m = s.altitude_agl_m;
    r.altitude_msl_m = s.altitude_msl_m;
    r.airspeed_m_per_s = s.airspeed_m_per_s;
    r.ground_speed_m_per_s = s.ground_speed_m_per_s;
    r.climb_rate_m_per_s = s.climb_rate_m_per_s;
    r.turn_rate_deg_per_s = s.turn_rate_deg_per_s;
    r.heading_deg = s.heading_deg;
    r.distance_m = s.distance_m;
    r.mach = s.intake_mach;
    r.ambient_pressure_Pa = s.pressure_Pa;
    r.ambient_temperature_K = s.temperature_K;
    r.payload_kg = s.payload_kg;
    r.aum_kg = st.aum_kg;
    const auto& t = st.trim;
    r.trim_converged = r.idle ? false : t.converged;
    r.trim_iterations = t.iterations;
    r.trim_flags = t.flags;
    r.theta0_rad = t.theta0_rad;
    r.theta1s_rad = t.theta1s_rad;
    r.theta1c_rad = t.theta1c_rad;
    r.theta0_tail_rad = t.theta0_tail_rad;
    r.pitch_rad = t.pitch_rad;
    r.roll_rad = t.roll_rad;
    r.total_power_W = r.idle ? engines_ * st.per_engine_power_W : t.total_power_W;
    r.main_rotor_power_W = t.main_rotor_power_W;
    r.tail_rotor_power_W = t.tail_rotor_power_W;
    r.engine_power_W = st.per_engine_power_W;
    r.power_available_W = st.available_per_engine_W;
    r.power_margin_W = st.available_per_engine_W - st.per_engine_power_W;
    r.power_margin_total_W = engines_ * r.power_margin_W;
    const auto& e = st.engine;
    r.engine_converged = e.converged;
    r.engine_iterations = e.iterations;
    r.engine_flags = e.flags;
    r.fuel_flow_kg_per_s = e.fuel_flow_kg_per_s;
    r.total_fuel_flow_kg_per_s = engines_ * e.fuel_flow_kg_per_s;
    r.sfc_kg_per_J = e.sfc_kg_per_J;
    r.tet_K = e.t4_K;
    r.tot_K = e.tot_K;
    r.opr = e.opr;
    r.p3_Pa = e.p3_Pa;
    r.t3_K = e.t3_K;
    r.w3_kg_per_s = e.w3_kg_per_s;
    r.n1_pct = e.n1_pct;
    return r;
  }

  // ---------------------------------------------------------------- main flow
  void RunAll() {
    const auto t_flight = Clock::now();
    const std::vector<double> guess_rates = FocaGuessRates();
    const double guess_burn = Integrate(segs_, guess_rates).total;
    double takeoff_fuel = opt_.initial_takeoff_fuel_kg
                              ? *opt_.initial_takeoff_fuel_kg
                              : guess_burn + opt_.reserve.Reserve_kg(guess_burn, profile_.time_s);
    std::vector<SegState> prev;
    std::vector<double> prev_rates = guess_rates;
    std::vector<SegState> st(n_);
    double used_takeoff_fuel = takeoff_fuel;  // of the trajectory in `st`
    bool converged = false;
    bool stopped = false;
    int iteration = 0;
    for (iteration = 1; iteration <= opt_.max_iterations; ++iteration) {
      if (!std::isfinite(takeoff_fuel) || takeoff_fuel < 0.0) {
        result_.status = MissionStatus::kFailure;
        result_.message = "take-off fuel diverged to " + Num(takeoff_fuel) + " kg";
        stopped = true;
        break;
      }
      trim_points_ = 0;
      engine_points_ = 0;
      used_takeoff_fuel = takeoff_fuel;
      const bool ok = schedule_ == Schedule::kSequential
                          ? IterateSequential(iteration, takeoff_fuel, prev_rates, st)
                          : IterateParallel(iteration, takeoff_fuel, prev_rates, prev, st);
      result_.iterations = iteration;
      if (!ok) {
        stopped = true;
        break;
      }
      std::vector<double> r(n_);
      for (size_t k = 0; k < n_; ++k) r[k] = st[k].fuel_rate_kg_per_s;
      const double burn = Integrate(segs_, r).total;
      const double reserve = opt_.reserve.Reserve_kg(burn, profile_.time_s);
      FuelIteration it;
      it.iteration = iteration;
      it.takeoff_fuel_kg = takeoff_fuel;
      it.fuel_burn_kg = burn;
      it.reserve_kg = reserve;
      it.residual = (burn + reserve - takeoff_fuel) / (burn + reserve);
      it.trim_points = trim_points_;
      it.engine_points = engine_points_;
      result_.history.push_back(it);
      // A first iteration's masses came from predicted rates (the FOCA guess; the sequential
      // schedule's r_{k-2}), unless the run has that one iteration (the strict order): it closes
      // the fixed point only in a one-iteration run, else one more iteration follows.
      if (std::abs(it.residual) <= opt_.tolerance && (iteration > 1 || single_pass_)) {
        converged = true;
        break;
      }
      takeoff_fuel = burn + reserve;
      prev_rates = std::move(r);
      prev = st;
    }
    if (iteration > opt_.max_iterations) iteration = opt_.max_iterations;
    result_.converged = converged;
    result_.takeoff_fuel_kg = used_takeoff_fuel;
    result_.takeoff_mass_kg =
        opt_.aircraft.operating_mass_kg + segs_[0].payload_kg + used_takeoff_fuel;
    result_.provenance.stage_wall_time_s["flight"] = Seconds(t_flight, Clock::now());

    // Records of the last iteration (partial when it stopped).
    const size_t count = stopped ? static_cast<size_t>(std::max(stopped_at_ + 1, 0)) : n_;
    std::vector<double> r(n_, 0.0);
    for (size_t k = 0; k < count; ++k) r[k] = st[k].fuel_rate_kg_per_s;
    result_.segments.reserve(count);
    for (size_t k = 0; k < count; ++k) result_.segments.push_back(FlightRecord(k, st[k]));

    if (stopped) {
      FillPartialTotals(count, r);
      if (cancelled_) {
        result_.status = MissionStatus::kCancelled;
        result_.message = "cancelled in iteration " + std::to_string(result_.iterations);
      } else if (port_failure_) {
        result_.status = MissionStatus::kFailure;
        result_.message = result_.infeasible ? result_.infeasible->reason : "port failure";
      } else if (result_.infeasible) {
        result_.status = MissionStatus::kInfeasible;
        result_.message = "infeasible at segment " + std::to_string(result_.infeasible->segment) +
                          ": " + result_.infeasible->what;
        if (!result_.infeasible->reason.empty())
          result_.message += " (" + result_.infeasible->reason + ")";
      }
      return;
    }

    const Integral fuel = Integrate(segs_, r);
    result_.fuel_burn_kg = fuel.total;
    result_.reserve_kg = opt_.reserve.Reserve_kg(fuel.total, profile_.time_s);
    for (size_t k = 0; k < n_; ++k) result_.segments[k].cumulative_fuel_kg = fuel.at_mid[k];
    CheckLimits(st, iteration);

    if (opt_.evaluate_emissions) {
      const auto t_em = Clock::now();
      const bool emissions_ok = Emissions(iteration);
      result_.provenance.stage_wall_time_s["emissions"] = Seconds(t_em, Clock::now());
      if (cancelled_) {
        result_.status = MissionStatus::kCancelled;
        result_.message = "cancelled during the emissions stage";
        return;
      }
      const auto t_mean = Clock::now();
      if (emissions_ok) Means(st, iteration);
      result_.provenance.stage_wall_time_s["mean"] = Seconds(t_mean, Clock::now());
    }
    Idle(st, fuel);

    if (port_failure_) {
      result_.status = MissionStatus::kFailure;
      result_.message = result_.infeasible ? result_.infeasible->reason : "port failure";
    } else if (cancelled_) {
      result_.status = MissionStatus::kCancelled;
      result_.message = "cancelled";
    } else if (result_.infeasible) {
      result_.status = MissionStatus::kInfeasible;
      result_.message = "infeasible at segment " + std::to_string(result_.infeasible->segment) +
                        ": " + result_.infeasible->what + " (" + result_.infeasible->reason + ")";
    } else if (converged) {
      result_.status = MissionStatus::kConverged;
      result_.message = "converged in " + std::to_string(result_.iterations) +
                        " iterations, residual " + Num(result_.history.back().residual);
    } else {
      result_.status = MissionStatus::kNoConvergence;
      result_.message = "take-off fuel not converged after " + std::to_string(result_.iterations) +
                        " iterations, residual " + Num(result_.history.back().residual);
    }
    if (opt_.on_segment) {
      for (const auto& rec : result_.segments) opt_.on_segment(result_.iterations, rec);
    }
  }

  void FillPartialTotals(size_t count, const std::vector<double>& r) {
    if (count == 0) return;
    std::vector<Segment> part(segs_.begin(), segs_.begin() + static_cast<long>(count));
    std::vector<double> rp(r.begin(), r.begin() + static_cast<long>(count));
    const Integral in = Integrate(part, rp);
    result_.fuel_burn_kg = in.total;
    for (size_t k = 0; k < count; ++k) result_.segments[k].cumulative_fuel_kg = in.at_mid[k];
  }

  /// Mass and power limits on the final trajectory (they depend on the assumed take-off fuel,
  /// physical only at the fixed point). The first offending segment is reported; at a tie the
  /// mass checks come first. The fixed point determines the take-off fuel only to its accuracy:
  /// stopped at |B + R - T_n| <= tol (B + R), the iterate is within tol T / (1 - dB/dT) of the
  /// fixed point, <= 2 tol T for dB/dT <= 1/2 (a mission's burn grows far slower than its take-off
  /// fuel). A mass limit counts as exceeded beyond that slack, so a mission planned to take off at
  /// exactly MTOW or with full tanks (a payload-range point) is not made infeasible by where the
  /// iteration happened to stop.
  void CheckLimits(const std::vector<SegState>& st, int iteration) {
    if (result_.infeasible) return;
    const auto& a = opt_.aircraft;
    const double slack_kg = 2.0 * opt_.tolerance * result_.takeoff_fuel_kg;
    if (result_.takeoff_fuel_kg > a.usable_fuel_kg + slack_kg) {
      SetInfeasible(0, iteration, "fuel_above_usable",
                    "take-off fuel " + Num(result_.takeoff_fuel_kg) + " kg above usable " +
                        Num(a.usable_fuel_kg) + " kg",
                    a.usable_fuel_kg - result_.takeoff_fuel_kg, "kg");
      return;
    }
    for (size_t k = 0; k < n_; ++k) {
      if (st[k].aum_kg > a.max_takeoff_mass_kg + slack_kg) {
        SetInfeasible(
            static_cast<int>(k), iteration, "aum_above_mtow",
            "AUM " + Num(st[k].aum_kg) + " kg above MTOW " + Num(a.max_takeoff_mass_kg) + " kg",
            a.max_takeoff_mass_kg - st[k].aum_kg, "kg");
        return;
      }
      const double margin = st[k].available_per_engine_W - st[k].per_engine_power_W;
      if (margin < 0.0) {
        SetInfeasible(static_cast<int>(k), iteration, "power_above_available",
                      "power required per engine " + Num(st[k].per_engine_power_W) +
                          " W above available " + Num(st[k].available_per_engine_W) + " W",
                      margin, "W");
        return;
      }
    }
  }

  /// Emissions on the converged trajectory: every segment x calibration, batched, all requests
  /// submitted before any is awaited. Returns false on failure.
  bool Emissions(int iteration) {
    const auto& cals = opt_.calibrations;
    const size_t total = n_ * cals.size();
    const size_t batch = static_cast<size_t>(opt_.batch_points);
    struct Batch {
      size_t first;
      size_t count;
      std::future<std::vector<EmissionsAnswer>> fut;
    };
    std::vector<Batch> batches;
    for (size_t i = 0; i < total; i += batch) {
      if (Cancelled()) {
        cancelled_ = true;
        break;
      }
      std::vector<EmissionsQuery> q;
      const size_t m = std::min(batch, total - i);
      for (size_t j = i; j < i + m; ++j) {
        const auto& rec = result_.segments[j / cals.size()];
        EmissionsQuery e;
        e.p3_Pa = rec.p3_Pa;
        e.t3_K = rec.t3_K;
        e.w3_kg_per_s = rec.w3_kg_per_s;
        e.fuel_flow_kg_per_s = rec.fuel_flow_kg_per_s;
        e.calibration = cals[j % cals.size()];
        q.push_back(std::move(e));
      }
      try {
        batches.push_back({i, m, ports_.emissions->Submit(std::move(q))});
      } catch (const std::exception& ex) {
        PortFailure(static_cast<int>(i / cals.size()), iteration, "emissions", ex.what());
        break;
      }
    }
    std::vector<EmissionsAnswer> answers(total);
    std::vector<bool> have(total, false);
    size_t done = 0;
    for (auto& b : batches) {
      std::vector<EmissionsAnswer> a;
      try {
        a = b.fut.get();
      } catch (const std::exception& ex) {
        if (!port_failure_) {
          PortFailure(static_cast<int>(b.first / cals.size()), iteration, "emissions", ex.what());
        }
        continue;
      }
      if (a.size() != b.count) {
        if (!port_failure_) {
          PortFailure(static_cast<int>(b.first / cals.size()), iteration, "emissions",
                      "answer count");
        }
        continue;
      }
      for (size_t j = 0; j < b.count; ++j) {
        answers[b.first + j] = std::move(a[j]);
        have[b.first + j] = true;
      }
      done += b.count;
      Progress(MissionProgress::Stage::kEmissions, iteration,
               std::min(n_ - 1, (b.first + b.count - 1) / cals.size()), done, total);
    }
    if (port_failure_ || cancelled_) return false;
    bool ok = true;
    for (size_t j = 0; j < total; ++j) {
      const auto& a = answers[j];
      if (!have[j] || !a.ok || !a.converged) {
        if (!result_.infeasible) {
          SetInfeasible(static_cast<int>(j / cals.size()), iteration,
                        a.ok ? "emissions_no_convergence" : "emissions_failed",
                        "calibration " + cals[j % cals.size()] + ": " + a.message, 0.0, "");
        }
        ok = false;
      }
    }
    // Rates and totals (segment order).
    std::vector<double> co2(n_), h2o(n_);
    std::map<std::string, std::vector<double>> nox;
    for (const auto& c : cals) nox[c].assign(n_, 0.0);
    for (size_t k = 0; k < n_; ++k) {
      auto& rec = result_.segments[k];
      for (size_t c = 0; c < cals.size(); ++c) {
        const auto& a = answers[k * cals.size() + c];
        rec.ei_nox_g_per_kg[cals[c]] = a.ei_nox_g_per_kg;
        rec.exit_T_K[cals[c]] = a.exit_T_K;
        const double rate = a.ei_nox_g_per_kg * 1e-3 * rec.total_fuel_flow_kg_per_s;
        rec.nox_rate_kg_per_s[cals[c]] = rate;
        nox[cals[c]][k] = rate;
        if (c == 0) {
          rec.ei_co2_g_per_kg = a.ei_co2_g_per_kg;
          rec.ei_h2o_g_per_kg = a.ei_h2o_g_per_kg;
          rec.co2_rate_kg_per_s = a.ei_co2_g_per_kg * 1e-3 * rec.total_fuel_flow_kg_per_s;
          rec.h2o_rate_kg_per_s = a.ei_h2o_g_per_kg * 1e-3 * rec.total_fuel_flow_kg_per_s;
          co2[k] = rec.co2_rate_kg_per_s;
          h2o[k] = rec.h2o_rate_kg_per_s;
        }
      }
    }
    const Integral ic = Integrate(segs_, co2);
    const Integral ih = Integrate(segs_, h2o);
    result_.co2_kg = ic.total;
    result_.h2o_kg = ih.total;
    for (size_t k = 0; k < n_; ++k) {
      result_.segments[k].cumulative_co2_kg = ic.at_mid[k];
      result_.segments[k].cumulative_h2o_kg = ih.at_mid[k];
    }
    for (const auto& c : cals) {
      const Integral in = Integrate(segs_, nox[c]);
      result_.nox_kg[c] = in.total;
      for (size_t k = 0; k < n_; ++k) result_.segments[k].cumulative_nox_kg[c] = in.at_mid[k];
    }
    return ok;
  }

  /// Mean quantities and the FOCA comparison (methodology §5).
  void Means(const std::vector<SegState>& st, int iteration) {
    const double T = profile_.time_s;
    if (!(T > 0.0)) return;
    double p = 0.0, alt = 0.0, mach = 0.0;
    for (size_t k = 0; k < n_; ++k) {
      const double d = segs_[k].duration_s();
      p += st[k].per_engine_power_W * d;
      alt += segs_[k].altitude_msl_m * d;
      mach += segs_[k].intake_mach * d;
    }
    p /= T;
    alt /= T;
    mach /= T;
    result_.p_mean_hp = p / units::kWattsPerHorsepower;
    result_.mean_altitude_m = alt;
    result_.mean_mach = mach;
    // Warm start from the segment whose power is nearest P_mean (first in order at a tie).
    size_t nearest = 0;
    for (size_t k = 1; k < n_; ++k) {
      if (std::abs(st[k].per_engine_power_W - p) < std::abs(st[nearest].per_engine_power_W - p)) {
        nearest = k;
      }
    }
    EngineQuery q;
    q.shaft_power_W = p;
    q.altitude_m = alt;
    q.mach = mach;
    q.isa_dev_K = opt_.isa_deviation_K;
    q.warm_start = st[nearest].engine.warm_start;
    EngineAnswer e;
    try {
      auto a = ports_.engine->Submit({q}).get();
      if (a.size() != 1) throw std::runtime_error("expected 1 answer");
      e = std::move(a[0]);
    } catch (const std::exception& ex) {
      PortFailure(-1, iteration, "engine (mean point)", ex.what());
      return;
    }
    Progress(MissionProgress::Stage::kMean, iteration, n_ - 1, 1, 2);
    if (!e.ok || !e.converged) {
      result_.message += " mean engine point failed: " + e.message;
      return;
    }
    result_.wf_mean_kg_per_s = e.fuel_flow_kg_per_s;
    std::vector<EmissionsQuery> eq;
    for (const auto& c : opt_.calibrations) {
      EmissionsQuery x;
      x.p3_Pa = e.p3_Pa;
      x.t3_K = e.t3_K;
      x.w3_kg_per_s = e.w3_kg_per_s;
      x.fuel_flow_kg_per_s = e.fuel_flow_kg_per_s;
      x.calibration = c;
      eq.push_back(std::move(x));
    }
    std::vector<EmissionsAnswer> ea;
    try {
      ea = ports_.emissions->Submit(std::move(eq)).get();
      if (ea.size() != opt_.calibrations.size()) throw std::runtime_error("answer count");
    } catch (const std::exception& ex) {
      PortFailure(-1, iteration, "emissions (mean point)", ex.what());
      return;
    }
    Progress(MissionProgress::Stage::kMean, iteration, n_ - 1, 2, 2);
    auto& f = result_.foca;
    const double engines = engines_;
    f.fuel_burn_kg = T * result_.wf_mean_kg_per_s * engines;
    for (size_t c = 0; c < opt_.calibrations.size(); ++c) {
      const auto& name = opt_.calibrations[c];
      result_.ei_nox_mean_g_per_kg[name] = ea[c].ei_nox_g_per_kg;
      f.nox_kg[name] = f.fuel_burn_kg * ea[c].ei_nox_g_per_kg * 1e-3;
      const double integrated = result_.nox_kg[name];
      f.re_nox_pct[name] =
          integrated > 0.0 ? 100.0 * (f.nox_kg[name] - integrated) / integrated : 0.0;
    }
    const double p_hp = result_.p_mean_hp;
    const double ei_foca = foca::EiNox_g_per_kg(p_hp);
    result_.ei_nox_mean_g_per_kg["foca"] = ei_foca;
    f.foca_fuel_flow_kg_per_s = foca::FuelFlow_kg_per_s(p_hp, foca_max_hp_);
    f.foca_fuel_burn_kg = T * f.foca_fuel_flow_kg_per_s * engines;
    f.nox_kg["foca"] = f.foca_fuel_burn_kg * ei_foca * 1e-3;
    const double burn = result_.fuel_burn_kg;
    f.re_fuel_burn_pct = burn > 0.0 ? 100.0 * (f.fuel_burn_kg - burn) / burn : 0.0;
    f.re_foca_fuel_burn_pct = burn > 0.0 ? 100.0 * (f.foca_fuel_burn_kg - burn) / burn : 0.0;
    const double first = result_.nox_kg[opt_.calibrations.front()];
    f.re_nox_pct["foca"] = first > 0.0 ? 100.0 * (f.nox_kg["foca"] - first) / first : 0.0;
  }

  /// Idle time, fuel (the integral over idle segments) and time-weighted idle SFC.
  void Idle(const std::vector<SegState>& st, const Integral& fuel) {
    double t = 0.0, sfc = 0.0, f = 0.0;
    for (size_t k = 0; k < n_; ++k) {
      if (!IsIdle(segs_[k])) continue;
      const double d = segs_[k].duration_s();
      t += d;
      sfc += st[k].engine.sfc_kg_per_J * d;
      f += fuel.per_segment[k];
    }
    result_.idle_time_s = t;
    result_.idle_fuel_kg = f;
    result_.idle_sfc_kg_per_J = t > 0.0 ? sfc / t : 0.0;
  }

  const MissionProfile& profile_;
  const std::vector<Segment>& segs_;
  MissionPorts ports_;
  const MissionRunOptions& opt_;
  /// max_iterations 1: the run's one iteration is its result (payload-range passes, the sweep's
  /// take-off fuel axis), so its masses must come from its own rates.
  const bool single_pass_;
  /// opt_.schedule; a single pass is the strict sequential order whatever the schedule (the
  /// parallel schedule's masses would be the FOCA guess's).
  const Schedule schedule_;
  MissionResult result_;
  size_t n_ = 0;
  int engines_ = 2;
  double foca_max_hp_ = 0.0;
  int trim_points_ = 0;
  int engine_points_ = 0;
  struct IdleBatch {
    size_t count = 0;  // distinct idle points it carries (batches arrive in order of their points)
    std::future<std::vector<EngineAnswer>> fut;
  };
  bool idle_submitted_ = false;
  std::map<size_t, size_t> idle_point_of_;  // idle segment -> its distinct idle point (SubmitIdle)
  std::vector<IdleBatch> idle_pending_;     // in order of their points
  std::vector<EngineAnswer> idle_answers_;  // distinct idle point -> its answer, as they arrive
  int stopped_at_ = -1;
  bool cancelled_ = false;
  bool port_failure_ = false;
};

}  // namespace

MissionResult RunMission(const std::string& mission_name, const MissionProfile& profile,
                         const MissionPorts& ports, const MissionRunOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw ConfigError({}, "mission run options", "", why);
  }
  if (!ports.trim || !ports.engine || (options.evaluate_emissions && !ports.emissions)) {
    throw ConfigError({}, "ports", "null",
                      "trim and engine ports are required, and the emissions port unless "
                      "evaluate_emissions is false");
  }
  Runner runner(mission_name, profile, ports, options);
  return runner.Run();
}

}  // namespace hector::mission
