#include "hector/mission/performance.hpp"

#include <atomic>
#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "hector/common/isa.hpp"
#include "hector/common/units.hpp"

namespace hector::mission {

namespace {

FlightPointQuery Query(const PerformanceCurveRequest& r, double airspeed_kt) {
  FlightPointQuery q;
  q.airspeed_m_per_s = airspeed_kt * units::kMetresPerSecondPerKnot;
  q.altitude_m = r.altitude_m;
  q.isa_dev_K = r.isa_dev_K;
  q.gross_mass_kg = r.gross_mass_kg;
  q.height_agl_m = -1.0;  // out of ground effect
  return q;
}

void FindMaxLevelSpeed(TrimPort& trim, EnginePort& engine, int engine_count, PerformanceCurve& c);
void FindMaxRateOfClimb(TrimPort& trim, EnginePort& engine, int engine_count, PerformanceCurve& c);

}  // namespace

PerformancePoint ToPerformancePoint(const FlightPointAnswer& a, double airspeed_kt) {
  PerformancePoint p;
  p.airspeed_kt = airspeed_kt;
  p.flags = a.trim.flags;
  p.total_power_kW = a.trim.total_power_W / 1e3;
  p.engine_power_hp = a.per_engine_power_W / units::kWattsPerHorsepower;
  if (!a.ok) {
    p.reason = a.message;
    return p;
  }
  p.fuel_flow_kg_per_h = a.fuel_flow_kg_per_s * 3600.0;
  p.specific_range_km_per_kg =
      p.fuel_flow_kg_per_h > 0.0 ? airspeed_kt * units::kMetresPerSecondPerKnot * 3.6 / p.fuel_flow_kg_per_h
                                 : 0.0;
  if (a.trim.flags != 0) {
    p.reason = a.trim.message.empty() ? DescribeTrimFlags(a.trim.flags) : a.trim.message;
    return p;
  }
  if (a.trim.power_margin_W < 0.0) {
    p.reason = "power required above power available by " + std::to_string(-a.trim.power_margin_W / 1e3) + " kW";
    return p;
  }
  p.feasible = true;
  return p;
}

GoldenResult GoldenMaximum(const std::function<std::optional<double>(double)>& f, double lo, double hi,
                           double tolerance, int max_evaluations) {
  GoldenResult r;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  auto eval = [&](double x) {
    ++r.evaluations;
    const auto v = f(x);
    return v ? *v : -std::numeric_limits<double>::infinity();
  };
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = eval(x1), f2 = eval(x2);
  while (hi - lo > tolerance && r.evaluations < max_evaluations) {
    if (f1 >= f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = eval(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = eval(x2);
    }
  }
  r.x = f1 >= f2 ? x1 : x2;
  r.value = std::max(f1, f2);
  r.ok = std::isfinite(r.value);
  return r;
}

PerformanceCurve EvaluatePerformanceCurve(TrimPort& trim, EnginePort& engine, int engine_count,
                                          const PerformanceCurveRequest& request) {
  PerformanceCurve c;
  c.request = request;
  std::vector<FlightPointQuery> grid;
  for (double kt : request.speeds_kt) grid.push_back(Query(request, kt));
  const auto answers = EvaluateFlightPoints(trim, engine, engine_count, grid);
  for (std::size_t i = 0; i < answers.size(); ++i) {
    c.points.push_back(ToPerformancePoint(answers[i], request.speeds_kt[i]));
  }
  // One point at a time for the searches: each is a real trim + engine evaluation.
  auto point = [&](double kt) {
    const auto a = EvaluateFlightPoints(trim, engine, engine_count, {Query(request, kt)});
    return ToPerformancePoint(a.at(0), kt);
  };
  // The best feasible grid point of `score` and the bracket of its feasible neighbours.
  auto optimise = [&](const std::function<double(const PerformancePoint&)>& score)
      -> std::optional<SpeedOptimum> {
    int best = -1;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      if (!c.points[i].feasible) continue;
      if (best < 0 || score(c.points[i]) > score(c.points[static_cast<std::size_t>(best)])) {
        best = static_cast<int>(i);
      }
    }
    if (best < 0) return std::nullopt;
    const auto b = static_cast<std::size_t>(best);
    const bool left = b > 0 && c.points[b - 1].feasible;
    const bool right = b + 1 < c.points.size() && c.points[b + 1].feasible;
    SpeedOptimum o;
    o.airspeed_kt = c.points[b].airspeed_kt;
    o.value = score(c.points[b]);
    double lo_kt = left ? c.points[b - 1].airspeed_kt : 0.0;
    double hi_kt = right ? c.points[b + 1].airspeed_kt : 0.0;
    int extra = 0;
    // Best at the grid's last speed (not at an infeasible neighbour): step on beyond the grid by
    // the grid step while the score still improves, so the search has a bracket.
    if (left && !right && b + 1 == c.points.size() && c.points.size() > 1) {
      const double step = c.points[b].airspeed_kt - c.points[b - 1].airspeed_kt;
      double at = c.points[b].airspeed_kt, best_score = o.value;
      for (int k = 1; k <= 10 && at + step <= request.max_speed_search_limit_kt; ++k) {
        const auto p = point(at + step);
        ++extra;
        if (!p.feasible) break;
        if (score(p) <= best_score) {  // the bracket: [at - step, at + step]
          lo_kt = at - step;
          hi_kt = at + step;
          break;
        }
        at += step;
        best_score = score(p);
        o.airspeed_kt = at;
        o.value = best_score;
      }
    }
    if (!(hi_kt > lo_kt && lo_kt > 0.0)) {
      o.at_grid_edge = true;  // no bracket: the best point evaluated is the answer, flagged
      o.evaluations = extra;
      return o;
    }
    const auto g = GoldenMaximum(
        [&](double kt) -> std::optional<double> {
          const auto p = point(kt);
          if (!p.feasible) return std::nullopt;
          return score(p);
        },
        lo_kt, hi_kt, request.search_tolerance_kt, request.max_search_evaluations);
    o.evaluations = g.evaluations + extra;
    if (g.ok && g.value >= o.value) {
      o.airspeed_kt = g.x;
      o.value = g.value;
    }
    return o;
  };
  c.vbe = optimise([](const PerformancePoint& p) { return -p.fuel_flow_kg_per_h; });
  if (c.vbe) c.vbe->value = -c.vbe->value;
  c.vbr = optimise([](const PerformancePoint& p) { return p.specific_range_km_per_kg; });
  // Hover out of ground effect.
  const auto h = EvaluateFlightPoints(trim, engine, engine_count, {Query(request, 0.0)});
  const auto hp = ToPerformancePoint(h.at(0), 0.0);
  // A flagged hover (e.g. power above available) keeps its value with the reason.
  if (h.at(0).ok) c.hover_fuel_flow_kg_per_h = hp.fuel_flow_kg_per_h;
  c.hover_reason = hp.reason;
  if (request.power_limits) {
    FindMaxLevelSpeed(trim, engine, engine_count, c);
    if (c.vbe) {
      FindMaxRateOfClimb(trim, engine, engine_count, c);
    } else {
      c.rate_of_climb_reason = "no Vbe";
    }
  }
  return c;
}

std::vector<RatedPower> RatePower(EnginePort& engine, int engine_count, double transmission_per_engine_W,
                                  std::vector<RatingQuery> queries) {
  const auto answers = engine.SubmitRating(queries).get();
  std::vector<RatedPower> out(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    auto& o = out[i];
    if (i >= answers.size()) {
      o.power.message = "engine " + queries[i].rating + " rating: no answer";
      continue;
    }
    const auto& a = answers[i];
    if (!a.ok) {
      o.power.message = "engine " + queries[i].rating + " rating: " + a.message;
      continue;
    }
    double per_engine = a.shaft_power_W;
    o.power.limited_by = "engine:" + a.limiting;
    if (transmission_per_engine_W > 0.0 && transmission_per_engine_W <= per_engine) {
      per_engine = transmission_per_engine_W;
      o.power.limited_by = "transmission";
    }
    o.power.ok = true;
    o.power.total_W = engine_count * per_engine;
    o.warm_start = a.point.warm_start;
  }
  return out;
}

PowerAvailable EvaluatePowerAvailable(EnginePort& engine, int engine_count, const std::string& rating,
                                      double transmission_per_engine_W, double altitude_m,
                                      double mach, double isa_dev_K,
                                      const std::vector<double>& warm_start) {
  RatingQuery q;
  q.rating = rating;
  q.altitude_m = altitude_m;
  q.mach = mach;
  q.isa_dev_K = isa_dev_K;
  q.warm_start = warm_start;
  return RatePower(engine, engine_count, transmission_per_engine_W, {q}).at(0).power;
}

namespace {

/// One level-flight point with its maximum-continuous power available (the trim's own
/// power-above-available flag is ignored: the study compares with its own power available).
struct PowerPoint {
  bool ok = false;       // trimmed and power available known
  bool above_vne = false;
  std::string reason;
  double required_W = 0.0;
  double excess_W = 0.0;
  std::string limited_by;
};

PowerPoint EvaluatePowerPoint(TrimPort& trim, EnginePort& engine, int engine_count,
                              const PerformanceCurveRequest& r, double kt,
                              std::vector<double>* warm_start) {
  PowerPoint p;
  const auto a = EvaluateFlightPoints(trim, engine, engine_count, {Query(r, kt)}).at(0);
  if (!a.trim.ok || !a.trim.converged) {
    p.reason = a.message.empty() ? a.trim.message : a.message;
    return p;
  }
  p.above_vne = (a.trim.flags & trim_flags::kAboveVne) != 0u;
  // Any other limit flag but the trim's own power check (the study compares with its own power
  // available) makes the point unusable: e.g. above MTOW.
  const std::uint32_t other = a.trim.flags & ~(trim_flags::kAboveVne | trim_flags::kPowerAboveAvailable);
  if (other != 0u) {
    p.reason = DescribeTrimFlags(a.trim.flags);
    return p;
  }
  RatingQuery rq;
  rq.rating = "max-continuous";
  rq.altitude_m = r.altitude_m;
  rq.mach = a.mach;
  rq.isa_dev_K = r.isa_dev_K;
  rq.warm_start = *warm_start;
  const auto rated = RatePower(engine, engine_count, r.transmission_mcp_per_engine_W, {rq}).at(0);
  const auto& pa = rated.power;
  if (!pa.ok) {
    p.reason = pa.message;
    return p;
  }
  // The first rating of the search warm-starts every later one (a fixed rule).
  if (warm_start->empty()) *warm_start = rated.warm_start;
  p.ok = true;
  p.required_W = a.trim.total_power_W;
  p.excess_W = pa.total_W - p.required_W;
  p.limited_by = pa.limited_by;
  return p;
}

/// Maximum level speed at maximum continuous power: from the fastest grid point with power to
/// spare, step up until the power runs out (or VNE, or the trim fails), then bisect.
void FindMaxLevelSpeed(TrimPort& trim, EnginePort& engine, int engine_count, PerformanceCurve& c) {
  const auto& r = c.request;
  std::vector<double> warm;
  auto eval = [&](double kt) { return EvaluatePowerPoint(trim, engine, engine_count, r, kt, &warm); };
  // The fastest grid speed that trims inside VNE with power to spare.
  double lo = -1.0;
  PowerPoint plo;
  std::string why_not;  // of the slowest grid point tried
  for (auto it = c.points.rbegin(); it != c.points.rend(); ++it) {
    const auto p = eval(it->airspeed_kt);
    if (p.ok && !p.above_vne && p.excess_W >= 0.0) {
      lo = it->airspeed_kt;
      plo = p;
      break;
    }
    why_not = !p.ok ? p.reason : p.above_vne ? "above VNE" : "power required above maximum continuous (" + p.limited_by + ")";
  }
  if (lo < 0.0) {
    c.max_speed_reason = "no grid speed trims inside VNE with power to spare at maximum continuous power (at " +
                         std::to_string(c.points.empty() ? 0.0 : c.points.front().airspeed_kt) + " kt: " + why_not + ")";
    c.max_speed_limited_by = "power";
    return;
  }
  const double step = c.points.size() > 1 ? c.points[1].airspeed_kt - c.points[0].airspeed_kt : 5.0;
  double hi = lo;
  PowerPoint phi;
  for (;;) {
    hi = std::min(hi + step, r.max_speed_search_limit_kt);
    phi = eval(hi);
    if (!phi.ok || phi.above_vne || phi.excess_W < 0.0) break;
    lo = hi;
    plo = phi;
    if (hi >= r.max_speed_search_limit_kt) {
      c.max_speed_kt = lo;
      c.max_speed_limited_by = "search-bound";
      c.max_speed_reason = "power to spare at the search limit";
      return;
    }
  }
  // Bisect on "trims inside VNE with power to spare".
  while (hi - lo > r.search_tolerance_kt) {
    const double mid = 0.5 * (lo + hi);
    const auto p = eval(mid);
    if (p.ok && !p.above_vne && p.excess_W >= 0.0) {
      lo = mid;
      plo = p;
    } else {
      hi = mid;
      phi = p;
    }
  }
  c.max_speed_kt = lo;
  if (!phi.ok) {
    c.max_speed_limited_by = "trim";
    c.max_speed_reason = phi.reason;
  } else if (phi.above_vne) {
    c.max_speed_limited_by = "vne";
  } else {
    c.max_speed_limited_by = phi.limited_by;
  }
}

/// Maximum rate of climb at Vbe: the climb rate at which the trimmed power required equals the
/// maximum-continuous power available (secant from the energy estimate excess / (m g)).
void FindMaxRateOfClimb(TrimPort& trim, EnginePort& engine, int engine_count, PerformanceCurve& c) {
  const auto& r = c.request;
  const double kt = c.vbe->airspeed_kt;
  const auto level = EvaluateFlightPoints(trim, engine, engine_count, {Query(r, kt)}).at(0);
  if (!level.trim.ok || !level.trim.converged) {
    c.rate_of_climb_reason = "level flight at Vbe does not trim: " + level.message;
    return;
  }
  const auto pa = EvaluatePowerAvailable(engine, engine_count, "max-continuous",
                                         r.transmission_mcp_per_engine_W, r.altitude_m, level.mach,
                                         r.isa_dev_K);
  c.mcp_at_vbe = pa;
  if (!pa.ok) {
    c.rate_of_climb_reason = pa.message;
    return;
  }
  const double excess = pa.total_W - level.trim.total_power_W;
  if (excess <= 0.0) {
    c.max_rate_of_climb_m_per_s = 0.0;
    c.rate_of_climb_reason = "no excess power at Vbe";
    return;
  }
  const double v_m_per_s = kt * units::kMetresPerSecondPerKnot;
  // g(Vc) = required(Vc) - available; g(0) < 0.
  auto g = [&](double vc) -> std::optional<double> {
    auto q = Query(r, kt);
    q.climb_rate_m_per_s = vc;
    const auto a = EvaluateFlightPoints(trim, engine, engine_count, {q}).at(0);
    if (!a.trim.ok || !a.trim.converged) return std::nullopt;
    return a.trim.total_power_W - pa.total_W;
  };
  double x0 = 0.0, g0 = -excess;
  double x1 = std::min(excess / (r.gross_mass_kg * isa::kGravity_m_per_s2), 0.9 * v_m_per_s);
  auto g1o = g(x1);
  if (!g1o) {
    c.rate_of_climb_reason = "the climb at the energy estimate does not trim";
    return;
  }
  double g1 = *g1o;
  for (int it = 0; it < 30 && std::abs(x1 - x0) > r.climb_tolerance_m_per_s; ++it) {
    if (g1 == g0) break;
    double x2 = x1 - g1 * (x1 - x0) / (g1 - g0);
    x2 = std::clamp(x2, 0.0, 0.95 * v_m_per_s);
    const auto g2 = g(x2);
    if (!g2) {
      c.rate_of_climb_reason = "a climb iterate does not trim";
      return;
    }
    x0 = x1, g0 = g1, x1 = x2, g1 = *g2;
  }
  if (std::abs(x1 - x0) > r.climb_tolerance_m_per_s) {
    c.rate_of_climb_reason = "the climb-rate secant did not converge";
    return;
  }
  c.max_rate_of_climb_m_per_s = x1;
}

/// f(h) = power available - scale x power required to hover, at one altitude.
struct CeilingSample {
  bool ok = false;  // trimmed and rated
  double f_W = 0.0;
  std::string bound;   // what bounds the power available there
  std::string reason;  // why not ok
};

/// The highest altitude with f >= 0: the first sign change (or failure) on the grid brackets it,
/// then Illinois regula falsi (bisection where the upper end does not trim) with `refine`.
CeilingValue SolveCeiling(const std::vector<double>& grid_m, const std::vector<CeilingSample>& grid,
                          const std::function<CeilingSample(double, std::size_t)>& refine,
                          const HoverCeilingRequest& r) {
  CeilingValue out;
  out.evaluations = static_cast<int>(grid.size());
  if (!grid[0].ok) {
    out.reason = "hover at " + std::to_string(grid_m[0]) + " m: " + grid[0].reason;
    return out;
  }
  if (grid[0].f_W < 0.0) {
    out.reason = "power required to hover at sea level is above the power available by " +
                 std::to_string(-grid[0].f_W / 1e3) + " kW (" + grid[0].bound + ")";
    out.limited_by = grid[0].bound;
    return out;
  }
  std::size_t i = 0;
  while (i + 1 < grid.size() && grid[i + 1].ok && grid[i + 1].f_W >= 0.0) ++i;
  if (i + 1 == grid.size()) {
    out.altitude_m = grid_m[i];
    out.limited_by = "search-bound";
    out.reason = "hovers at the search bound";
    return out;
  }
  double a = grid_m[i], b = grid_m[i + 1];
  CeilingSample sa = grid[i], sb = grid[i + 1];
  auto eval = [&](double h) {
    ++out.evaluations;
    return refine(h, i);
  };
  // Where the hover fails (rotor stall, no rating) the aircraft cannot hover: bisect to an upper
  // end that evaluates.
  while (!sb.ok && b - a > r.tolerance_m && out.evaluations < r.max_evaluations) {
    const double m = 0.5 * (a + b);
    const auto sm = eval(m);
    if (sm.ok && sm.f_W >= 0.0) {
      a = m, sa = sm;
    } else {
      b = m, sb = sm;
    }
  }
  if (!sb.ok) {
    out.altitude_m = a;
    out.limited_by = "trim";
    out.reason = "hover does not evaluate above " + std::to_string(a) + " m: " + sb.reason;
    return out;
  }
  double fa = sa.f_W, fb = sb.f_W;
  int side = 0;
  while (b - a > r.tolerance_m && out.evaluations < r.max_evaluations) {
    double m = b - fb * (b - a) / (fb - fa);
    m = std::clamp(m, a + 0.25 * r.tolerance_m, b - 0.25 * r.tolerance_m);
    const auto sm = eval(m);
    if (!sm.ok || sm.f_W < 0.0) {
      b = m;
      if (sm.ok) fb = sm.f_W;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = m, sa = sm, fa = sm.f_W;
      if (side == 1) fb *= 0.5;
      side = 1;
      if (sm.f_W < 1.0) break;  // within 1 W of the power available
    }
  }
  if (b - a > r.tolerance_m && !(sa.f_W < 1.0)) {
    out.reason = "the ceiling search did not converge in " + std::to_string(out.evaluations) +
                 " evaluations";
    return out;
  }
  out.altitude_m = a;
  out.limited_by = sa.bound;
  return out;
}

}  // namespace

HoverCeiling EvaluateHoverCeiling(TrimPort& trim, EnginePort& engine,
                                  const PerformanceStudyRequest& study,
                                  const HoverCeilingRequest& request) {
  HoverCeiling c;
  c.request = request;
  std::vector<double> grid_m;
  for (double h = 0.0; h < request.max_altitude_m + 1e-9; h += request.grid_step_m) grid_m.push_back(h);
  if (grid_m.back() < request.max_altitude_m) grid_m.push_back(request.max_altitude_m);
  // Take-off power available (static: Mach 0) up the grid, each altitude warm-started from the one
  // below (a fixed rule: the same request gives the same answer whatever else runs).
  std::vector<RatedPower> rated;
  for (double h : grid_m) {
    RatingQuery q;
    q.rating = "take-off";
    q.altitude_m = h;
    q.isa_dev_K = request.isa_dev_K;
    if (!rated.empty()) q.warm_start = rated.back().warm_start;
    rated.push_back(RatePower(engine, study.engine_count, study.transmission_takeoff_per_engine_W, {q}).at(0));
    if (!rated.back().power.ok) rated.back().warm_start.clear();
  }
  auto hover_query = [&](double h, double skid_height_m) {
    FlightPointQuery q;
    q.altitude_m = h;
    q.isa_dev_K = request.isa_dev_K;
    q.gross_mass_kg = request.gross_mass_kg;
    q.height_agl_m = skid_height_m;
    return q;
  };
  auto sample = [](const FlightPointAnswer& a, const PowerAvailable& pa, double scale) {
    CeilingSample s;
    if (!a.trim.ok || !a.trim.converged) {
      s.reason = a.message;
      return s;
    }
    if ((a.trim.flags & ~trim_flags::kPowerAboveAvailable) != 0u) {  // e.g. above MTOW
      s.reason = DescribeTrimFlags(a.trim.flags);
      return s;
    }
    if (!pa.ok) {
      s.reason = pa.message;
      return s;
    }
    s.ok = true;
    s.f_W = pa.total_W - scale * a.trim.total_power_W;
    s.bound = pa.limited_by;
    return s;
  };
  for (bool ige : {false, true}) {
    const double skid = ige ? request.ige_skid_height_m : -1.0;
    std::vector<FlightPointQuery> q;
    for (double h : grid_m) q.push_back(hover_query(h, skid));
    const auto trims = TrimFlightPoints(trim, study.engine_count, q);
    for (double scale : {1.0, 0.95, 1.05}) {
      std::vector<CeilingSample> grid;
      for (std::size_t i = 0; i < grid_m.size(); ++i) grid.push_back(sample(trims[i], rated[i].power, scale));
      auto refine = [&](double h, std::size_t below) {
        const auto t = TrimFlightPoints(trim, study.engine_count, {hover_query(h, skid)}).at(0);
        const auto pa = EvaluatePowerAvailable(engine, study.engine_count, "take-off",
                                               study.transmission_takeoff_per_engine_W, h, 0.0,
                                               request.isa_dev_K, rated[below].warm_start);
        return sample(t, pa, scale);
      };
      auto value = SolveCeiling(grid_m, grid, refine, request);
      auto& slot = scale == 1.0    ? (ige ? c.ige : c.oge)
                   : scale < 1.0 ? (ige ? c.ige_power_minus5 : c.oge_power_minus5)
                                 : (ige ? c.ige_power_plus5 : c.oge_power_plus5);
      slot = std::move(value);
    }
  }
  c.limited_by = c.oge.limited_by;
  return c;
}

PerformanceStudy RunPerformanceStudy(TrimPort& trim, EnginePort& engine,
                                     const PerformanceStudyRequest& request,
                                     const StudyProgress& progress) {
  PerformanceStudy study;
  study.request = request;
  for (double h : request.altitudes_m) {
    for (double m : request.gross_masses_kg) {
      PerformanceCurve c;
      c.request.gross_mass_kg = m;
      c.request.altitude_m = h;
      c.request.isa_dev_K = request.isa_dev_K;
      c.request.speeds_kt = request.speeds_kt;
      c.request.power_limits = true;
      c.request.transmission_mcp_per_engine_W = request.transmission_mcp_per_engine_W;
      study.curves.push_back(std::move(c));
    }
  }
  for (double d : request.ceiling_isa_devs_K) {
    for (double m : request.gross_masses_kg) {
      HoverCeiling c;
      c.request.gross_mass_kg = m;
      c.request.isa_dev_K = d;
      c.request.ige_skid_height_m = request.ige_skid_height_m;
      study.ceilings.push_back(std::move(c));
    }
  }
  // Tasks: each curve, then each ceiling. Every task writes only its own slot, so the result does
  // not depend on the order in which the workers take them.
  const int total = static_cast<int>(study.curves.size() + study.ceilings.size());
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto task = [&](int i) {
    if (i < static_cast<int>(study.curves.size())) {
      auto& c = study.curves[static_cast<std::size_t>(i)];
      c = EvaluatePerformanceCurve(trim, engine, request.engine_count, c.request);
    } else {
      auto& c = study.ceilings[static_cast<std::size_t>(i) - study.curves.size()];
      c = EvaluateHoverCeiling(trim, engine, request, c.request);
    }
  };
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int i = next++; i < total; i = next++) {
      try {
        task(i);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      const int d = ++done;
      if (progress) {
        try {
          std::lock_guard lock(progress_mutex);
          progress(d, total);
        } catch (...) {  // a callback that throws (e.g. to cancel) ends the study with it
          std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          next = total;  // no further tasks
        }
      }
    }
  };
  const int workers = std::max(1, std::min(request.concurrency, total));
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return study;
}

}  // namespace hector::mission
