#include "hector/engine/off_design.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "elements.hpp"
#include "hector/common/errors.hpp"
#include "hector/common/isa.hpp"

namespace hector::engine {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxUnknowns = 8;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Bounds of the unknowns: N1 fraction, R-lines, Wf fraction, turbine map PRs.
struct Bounds {
  std::array<double, kMaxUnknowns> lo{}, hi{}, max_step{};
};

Bounds MakeBounds(const EngineModel& m) {
  Bounds b;
  const int nc = static_cast<int>(m.definition.compressors.size());
  int k = 0;
  b.lo[k] = 0.25; b.hi[k] = 1.30; b.max_step[k] = 0.08; ++k;
  for (int i = 0; i < nc; ++i) {
    const auto& r = m.definition.compressors[i].map->x_values();
    const double span = r.back() - r.front();
    b.lo[k] = r.front() - 0.5 * span; b.hi[k] = r.back() + 0.5 * span;
    b.max_step[k] = 0.25 * span; ++k;
  }
  b.lo[k] = 0.02; b.hi[k] = 3.0; b.max_step[k] = 0.25; ++k;
  for (const auto* t : {&m.definition.gg_turbine, &m.definition.power_turbine}) {
    const auto& pr = t->map->x_values();
    const double span = pr.back() - pr.front();
    b.lo[k] = 1.0 + 1e-3; b.hi[k] = pr.back() + 0.5 * span; b.max_step[k] = 0.25 * span; ++k;
  }
  return b;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double Norm2(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return s;
}

// Dense LU with partial pivoting, in place; false when singular.
bool SolveLinear(int n, std::array<double, kMaxUnknowns * kMaxUnknowns>& a,
                 std::array<double, kMaxUnknowns>& b) {
  for (int c = 0; c < n; ++c) {
    int piv = c;
    for (int r = c + 1; r < n; ++r) {
      if (std::abs(a[r * n + c]) > std::abs(a[piv * n + c])) piv = r;
    }
    if (!(std::abs(a[piv * n + c]) > 1e-300)) return false;
    if (piv != c) {
      for (int k = 0; k < n; ++k) std::swap(a[c * n + k], a[piv * n + k]);
      std::swap(b[c], b[piv]);
    }
    for (int r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      for (int k = c; k < n; ++k) a[r * n + k] -= f * a[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < n; ++k) s -= a[r * n + k] * b[k];
    b[r] = s / a[r * n + r];
  }
  for (int r = 0; r < n; ++r) {
    if (!std::isfinite(b[r])) return false;
  }
  return true;
}

AmbientCondition Blend(const AmbientCondition& a, const AmbientCondition& b, double s) {
  return {a.altitude_m + s * (b.altitude_m - a.altitude_m), a.mach + s * (b.mach - a.mach),
          a.isa_dev_K + s * (b.isa_dev_K - a.isa_dev_K)};
}

struct NewtonOutcome {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;
  std::string message;
};

NewtonOutcome Newton(const EngineModel& m, const AmbientCondition& amb, double power_W,
                     double n2, const Options& o, const Clock::time_point deadline,
                     std::vector<double>& x, CycleState* state) {
  NewtonOutcome out;
  const int n = m.unknown_count();
  const Bounds b = MakeBounds(m);
  for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], b.lo[i], b.hi[i]);
  std::vector<double> f(n), fp(n), xt(n);
  if (!EvaluateResiduals(m, amb, power_W, x, &f, state, n2)) {
    out.message = "the starting point is outside the gas-model range";
    out.residual = std::numeric_limits<double>::infinity();
    return out;
  }
  // Jacobian: forward differences, then Broyden rank-1 updates while full Newton steps keep
  // reducing the residual well; a fresh finite-difference Jacobian after any damped step.
  std::array<double, kMaxUnknowns * kMaxUnknowns> jac{}, lu{};
  std::array<double, kMaxUnknowns> dx{};
  bool have_jacobian = false;
  for (int it = 0; it < o.max_iterations; ++it) {
    out.residual = MaxAbs(f);
    out.iterations = it;
    if (out.residual <= o.tolerance) {
      out.converged = true;
      out.message = "converged";
      if (state != nullptr && it > 0) EvaluateResiduals(m, amb, power_W, x, &f, state, n2);
      return out;
    }
    if (Clock::now() > deadline) {
      out.message = "wall-time cap reached";
      return out;
    }
    bool fresh = false;
    if (!have_jacobian) {
      // Forward-difference Jacobian (step inward from a bound).
      for (int j = 0; j < n; ++j) {
        xt = x;
        double h = 1e-6 * std::max(1.0, std::abs(x[j]));
        if (xt[j] + h > b.hi[j]) h = -h;
        xt[j] += h;
        if (!EvaluateResiduals(m, amb, power_W, xt, &fp, nullptr, n2)) {
          xt[j] = x[j] - h;
          h = -h;
          if (!EvaluateResiduals(m, amb, power_W, xt, &fp, nullptr, n2)) {
            out.message = "Jacobian evaluation leaves the gas-model range";
            return out;
          }
        }
        for (int i = 0; i < n; ++i) jac[i * n + j] = (fp[i] - f[i]) / h;
      }
      have_jacobian = true;
      fresh = true;
    }
    lu = jac;
    for (int i = 0; i < n; ++i) dx[i] = -f[i];
    if (!SolveLinear(n, lu, dx)) {
      if (!fresh) {
        have_jacobian = false;
        continue;
      }
      out.message = "singular Jacobian";
      return out;
    }
    // Damping: the largest step of each unknown is capped; then backtrack on ||F||.
    double alpha = 1.0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(dx[i]) * alpha > b.max_step[i]) alpha = b.max_step[i] / std::abs(dx[i]);
    }
    const bool full_step = alpha == 1.0;
    const double f0 = Norm2(f);
    bool accepted = false;
    int searches = 0;
    for (int ls = 0; ls < 8; ++ls) {
      searches = ls;
      for (int i = 0; i < n; ++i) xt[i] = std::clamp(x[i] + alpha * dx[i], b.lo[i], b.hi[i]);
      if (EvaluateResiduals(m, amb, power_W, xt, &fp, nullptr, n2) &&
          (Norm2(fp) < f0 * (1.0 - 1e-4 * alpha) || (ls == 7 && fresh))) {
        accepted = std::isfinite(Norm2(fp));
        break;
      }
      if (!fresh && ls >= 1) break;  // an updated Jacobian that needs damping: refresh it
      alpha *= 0.5;
    }
    if (!accepted) {
      if (!fresh) {
        have_jacobian = false;
        continue;
      }
      out.message = "line search found no valid step";
      return out;
    }
    const bool good = full_step && searches == 0 && Norm2(fp) < 0.25 * f0;
    if (good) {
      // Broyden: J += (y - J s) s^T / (s.s), s = x_new - x, y = f_new - f.
      std::array<double, kMaxUnknowns> sv{};
      double ss = 0.0;
      for (int i = 0; i < n; ++i) {
        sv[i] = xt[i] - x[i];
        ss += sv[i] * sv[i];
      }
      if (ss > 0.0) {
        for (int i = 0; i < n; ++i) {
          double js = 0.0;
          for (int k = 0; k < n; ++k) js += jac[i * n + k] * sv[k];
          const double r = (fp[i] - f[i] - js) / ss;
          for (int k = 0; k < n; ++k) jac[i * n + k] += r * sv[k];
        }
      }
    } else {
      have_jacobian = false;
    }
    x = xt;
    f = fp;
  }
  out.residual = MaxAbs(f);
  out.iterations = o.max_iterations;
  if (out.residual <= o.tolerance) {
    out.converged = true;
    out.message = "converged";
  } else {
    out.message = "no convergence in " + std::to_string(o.max_iterations) + " iterations";
  }
  // Recompute the state at the final iterate.
  if (state != nullptr) EvaluateResiduals(m, amb, power_W, x, &f, state, n2);
  return out;
}

}  // namespace

bool Options::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why != nullptr) *why = w;
    return false;
  };
  if (max_iterations < 1 || max_iterations > 10000) return fail("max_iterations in 1..10000");
  if (!(tolerance > 0.0 && tolerance < 1e-2)) return fail("0 < tolerance < 1e-2");
  // At most a minute: requests set it (v1::SolverOptions wall_time_cap_s), and the deadline is a
  // steady_clock time point — 5.6e23 s (found by tests/fuzz/requests_fuzz.cpp) overflowed its
  // nanosecond count, undefined behaviour, and a huge cap would hold the compute thread.
  if (!(max_wall_time_s > 0.0 && max_wall_time_s <= 60.0)) return fail("0 < max_wall_time_s <= 60");
  if (continuation_steps < 1 || continuation_steps > 1000) return fail("continuation_steps 1..1000");
  if (max_continuation_halvings < 0 || max_continuation_halvings > 20) {
    return fail("max_continuation_halvings 0..20");
  }
  return true;
}

std::string Summary::BriefReport() const {
  const char* s = status == Status::kConverged       ? "converged"
                  : status == Status::kNoConvergence ? "no convergence"
                                                     : "failure";
  return std::string(s) + " after " + std::to_string(iterations) + " iterations, residual " +
         Num(final_residual) + (message.empty() ? "" : ": " + message);
}

bool EvaluateResiduals(const EngineModel& m, const AmbientCondition& ambient, double power_W,
                       const std::vector<double>& x, std::vector<double>* residuals,
                       CycleState* state, double n2_fraction) {
  using namespace detail;
  const auto& d = m.definition;
  const auto& ref = m.references;
  const int nc = static_cast<int>(d.compressors.size());
  try {
    CycleState local;
    CycleState& s = state != nullptr ? *state : local;
    s = CycleState{};
    if (state != nullptr) s.components.reserve(nc + 2);
    const auto fs = Ambient(ambient);
    s.p_amb_Pa = fs.ps_Pa;
    s.t_amb_K = fs.ts_K;
    s.pt0_Pa = fs.pt_Pa;
    s.tt0_K = fs.tt_K;
    s.pt2_Pa = fs.pt_Pa * d.calibration.intake_recovery;
    s.tt2_K = fs.tt_K;
    s.n1_rpm = x[0] * d.n1_design_rpm;
    s.n2_rpm = n2_fraction * d.n2_design_rpm;
    std::array<double, 8> r{};
    int nr = 0;
    double t = s.tt2_K, pt = s.pt2_Pa, w = 0.0;
    // Handling bleed after the first compressor, scheduled on the relative corrected N1.
    const double n1_corrected = s.n1_rpm / std::sqrt(s.tt2_K / kRefT_K) / ref.n1_corrected_rpm;
    s.bleed_fraction = HandlingBleedFraction(d.handling_bleed, n1_corrected);
    for (int i = 0; i < nc; ++i) {
      const auto& c = d.compressors[i];
      const auto& sc = m.compressor_scalars[i];
      if (i > 0) pt *= 1.0 - d.interstage_duct_loss_fraction;
      const double theta = t / kRefT_K, delta = pt / kRefP_Pa;
      const double nc_rpm = s.n1_rpm / std::sqrt(theta);
      const double rline = x[1 + i];
      const auto mp = LookupCompressor(*c.map, nc_rpm / sc.speed, rline);
      const double wc = sc.flow * mp.wc;
      const double pr = 1.0 + sc.pr * (mp.pr - 1.0);
      const double eff = sc.eff * mp.eff;
      if (!(pr > 1.0 && eff > 0.05 && wc > 0.0)) return false;
      if (i == 0) {
        w = wc * delta / std::sqrt(theta);
        s.w2_kg_per_s = w;
      } else {
        const double wc_needed = w * std::sqrt(theta) / delta;
        r[nr++] = (wc - wc_needed) / ref.compressor_corrected_flow_kg_per_s[i];
      }
      const double t_out = CompressExit_K(t, pr, eff);
      s.compressor_work_W += w * (Enthalpy_J_per_kg(t_out, 0.0) - Enthalpy_J_per_kg(t, 0.0));
      if (state != nullptr) {
        ComponentOperatingPoint cp;
        cp.name = c.name;
        cp.corrected_speed = nc_rpm / ref.compressor_corrected_speed_rpm[i];
        cp.corrected_flow_kg_per_s = w * std::sqrt(theta) / delta;
        cp.pressure_ratio = pr;
        cp.efficiency = eff;
        cp.beta = rline;
        cp.out_of_map = mp.out_of_map;
        cp.speed_out_of_map = mp.speed_out_of_map;
        cp.past_surge_line = mp.past_surge_line;
        const double stall = c.map->rline_stall().value_or(c.map->x_values().front());
        const auto ms = LookupCompressor(*c.map, nc_rpm / sc.speed, stall);
        const double pr_s = 1.0 + sc.pr * (ms.pr - 1.0);
        const double wc_s = sc.flow * ms.wc;
        cp.surge_margin = (pr_s / wc_s) / (pr / cp.corrected_flow_kg_per_s) - 1.0;
        s.components.push_back(cp);
      }
      t = t_out;
      pt *= pr;
      if (i == 0 && s.bleed_fraction > 0.0) {
        // Dumped overboard: it leaves the cycle after the first compressor's work.
        s.w_bleed_kg_per_s = s.bleed_fraction * w;
        w -= s.w_bleed_kg_per_s;
      }
    }
    s.tt3_K = t;
    s.pt3_Pa = pt;
    s.opr = s.pt3_Pa / s.pt2_Pa;
    s.w_bypass_kg_per_s = d.calibration.bypass_fraction * w;
    s.w_liner_kg_per_s = w - s.w_bypass_kg_per_s;
    // Combustor.
    const double wf = x[1 + nc] * ref.fuel_flow_kg_per_s;
    s.fuel_flow_kg_per_s = wf;
    s.far4 = wf / s.w_liner_kg_per_s;
    if (!(s.far4 > 0.0 && s.far4 <= kGasFarMax)) return false;
    s.combustion_efficiency = CombustionEfficiency(
        d.combustor, LinerLoading(s.w_liner_kg_per_s, s.pt3_Pa, s.tt3_K), m.design_liner_loading);
    s.tt4_K = BurnerExit_K(s.tt3_K, s.far4, s.combustion_efficiency, d.combustor.lhv_J_per_kg);
    s.pt4_Pa = s.pt3_Pa * (1.0 - d.combustor.pressure_loss_fraction);
    const double w4 = s.w_liner_kg_per_s + wf;
    if (d.calibration.reentry == BypassReentry::kBeforeGgRotor && s.w_bypass_kg_per_s > 0.0) {
      Mix(w4, s.tt4_K, s.far4, s.w_bypass_kg_per_s, s.tt3_K, 0.0, &s.tt41_K, &s.far41);
      s.w41_kg_per_s = w4 + s.w_bypass_kg_per_s;
    } else {
      s.tt41_K = s.tt4_K;
      s.far41 = s.far4;
      s.w41_kg_per_s = w4;
    }
    // GG turbine.
    {
      const auto& sc = m.gg_turbine_scalars;
      const double theta = s.tt41_K / kRefT_K;
      const double np = s.n1_rpm / std::sqrt(theta);
      const double pr_map = x[2 + nc];
      const auto mp = LookupTurbine(*d.gg_turbine.map, np / sc.speed, pr_map, sc);
      const double pr = 1.0 + sc.pr * (pr_map - 1.0);
      const double eff = sc.eff * mp.eff;
      const double wp_needed = s.w41_kg_per_s * std::sqrt(theta) / (s.pt4_Pa / kRefP_Pa);
      r[nr++] = (sc.flow * mp.wp - wp_needed) / ref.gg_turbine_corrected_flow_kg_per_s;
      if (!(pr > 1.0 && eff > 0.05)) return false;
      s.tt45_K = ExpandExit_K(s.tt41_K, s.far41, pr, eff);
      s.gg_turbine_work_W = s.w41_kg_per_s * (Enthalpy_J_per_kg(s.tt41_K, s.far41) -
                                              Enthalpy_J_per_kg(s.tt45_K, s.far41));
      r[nr++] = (s.gg_turbine_work_W * d.gg_mechanical_efficiency - s.compressor_work_W) /
                ref.compressor_work_W;
      s.pt45_Pa = s.pt4_Pa / pr;
      if (state != nullptr) {
        ComponentOperatingPoint cp;
        cp.name = d.gg_turbine.name;
        cp.turbine = true;
        cp.corrected_speed = np / ref.gg_turbine_corrected_speed_rpm;
        cp.corrected_flow_kg_per_s = wp_needed;
        cp.pressure_ratio = pr;
        cp.efficiency = eff;
        cp.beta = pr_map;
        cp.surge_margin = std::numeric_limits<double>::quiet_NaN();
        cp.out_of_map = mp.out_of_map;
        s.components.push_back(cp);
      }
    }
    // Power turbine (after the duct and a possible re-entry).
    const double pt_in = s.pt45_Pa * (1.0 - d.inter_turbine_duct_loss_fraction);
    double t_pt = s.tt45_K, far_pt = s.far41;
    s.w45_kg_per_s = s.w41_kg_per_s;
    if (d.calibration.reentry == BypassReentry::kBeforePowerTurbine && s.w_bypass_kg_per_s > 0.0) {
      Mix(s.w41_kg_per_s, s.tt45_K, s.far41, s.w_bypass_kg_per_s, s.tt3_K, 0.0, &t_pt, &far_pt);
      s.w45_kg_per_s += s.w_bypass_kg_per_s;
    }
    s.far45 = far_pt;
    {
      const auto& sc = m.power_turbine_scalars;
      const double theta = t_pt / kRefT_K;
      const double np = s.n2_rpm / std::sqrt(theta);
      const double pr_map = x[3 + nc];
      const auto mp = LookupTurbine(*d.power_turbine.map, np / sc.speed, pr_map, sc);
      const double pr = 1.0 + sc.pr * (pr_map - 1.0);
      const double eff = sc.eff * mp.eff;
      const double wp_needed = s.w45_kg_per_s * std::sqrt(theta) / (pt_in / kRefP_Pa);
      r[nr++] = (sc.flow * mp.wp - wp_needed) / ref.pt_corrected_flow_kg_per_s;
      if (!(pr > 1.0 && eff > 0.05)) return false;
      s.tt5_K = ExpandExit_K(t_pt, far_pt, pr, eff);
      s.pt5_Pa = pt_in / pr;
      s.pt_work_W = s.w45_kg_per_s * (Enthalpy_J_per_kg(t_pt, far_pt) -
                                      Enthalpy_J_per_kg(s.tt5_K, far_pt));
      s.shaft_power_W = s.pt_work_W * d.gearbox_efficiency;
      if (state != nullptr) {
        ComponentOperatingPoint cp;
        cp.name = d.power_turbine.name;
        cp.turbine = true;
        cp.corrected_speed = np / ref.pt_corrected_speed_rpm;
        cp.corrected_flow_kg_per_s = wp_needed;
        cp.pressure_ratio = pr;
        cp.efficiency = eff;
        cp.beta = pr_map;
        cp.surge_margin = std::numeric_limits<double>::quiet_NaN();
        cp.out_of_map = mp.out_of_map;
        s.components.push_back(cp);
      }
    }
    // Exhaust through the design area to ambient static pressure.
    s.exhaust_flow_kg_per_s =
        m.exhaust_area_m2 * ExhaustMassFlux_kg_per_s_m2(s.pt5_Pa, s.tt5_K, far_pt, s.p_amb_Pa);
    r[nr++] = (s.exhaust_flow_kg_per_s - s.w45_kg_per_s) / ref.exhaust_flow_kg_per_s;
    r[nr++] = (s.shaft_power_W - power_W) / ref.shaft_power_W;
    if (residuals != nullptr) {
      residuals->assign(r.begin(), r.begin() + nr);
      for (double v : *residuals) {
        if (!std::isfinite(v)) return false;
      }
    }
    return true;
  } catch (const ModelError&) {
    return false;
  }
}

void AssessLimits(const EngineModel& m, EngineResult* res) {
  const auto& lim = m.definition.limits;
  const auto& s = res->state;
  res->flags = 0;
  res->reasons.clear();
  auto add = [&](std::uint32_t flag, const std::string& why) {
    res->flags |= flag;
    res->reasons += (res->reasons.empty() ? "" : "; ") + why;
  };
  const double inf = std::numeric_limits<double>::infinity();
  res->margins.t4_K = lim.t4_max_K > 0.0 ? lim.t4_max_K - s.tt4_K : inf;
  res->margins.tot_K = m.tot_limit_K - s.tt45_K;
  const double n1_pct = 100.0 * s.n1_rpm / m.definition.n1_design_rpm;
  res->margins.n1_pct = lim.n1_max_pct - n1_pct;
  const double omega = 2.0 * kPi * m.definition.output_shaft_rpm / 60.0 *
                       (s.n2_rpm / m.definition.n2_design_rpm);
  res->torque_N_m = omega > 0.0 ? s.shaft_power_W / omega : 0.0;
  res->margins.torque_N_m = lim.torque_max_N_m > 0.0 ? lim.torque_max_N_m - res->torque_N_m : inf;
  double sm_min = inf;
  std::string outside, past_surge;
  for (const auto& c : s.components) {
    if (!c.turbine) sm_min = std::min(sm_min, c.surge_margin);
    if (c.past_surge_line) {
      past_surge += (past_surge.empty() ? "" : ", ") + c.name + " at R-line " + Num(c.beta);
    }
    if (c.out_of_map) {
      const std::string axis =
          c.speed_out_of_map
              ? "corrected speed " + Num(c.corrected_speed) + " outside the speed lines"
              : std::string(c.turbine ? "map PR " : "R-line ") + Num(c.beta) + " outside the grid";
      outside += (outside.empty() ? "" : ", ") + c.name + " (" + axis + ")";
    }
  }
  res->margins.surge_margin = sm_min - lim.surge_margin_min;
  res->sfc_kg_per_J = s.shaft_power_W > 0.0 ? s.fuel_flow_kg_per_s / s.shaft_power_W : 0.0;
  if (res->margins.t4_K < 0.0) add(kFlagTetLimit, "TET " + Num(s.tt4_K) + " K above limit");
  if (res->margins.tot_K < 0.0) {
    add(kFlagTotLimit, "TOT " + Num(s.tt45_K) + " K above limit " + Num(m.tot_limit_K) + " K");
  }
  if (res->margins.n1_pct < 0.0) add(kFlagN1Limit, "N1 " + Num(n1_pct) + " % above limit");
  if (res->margins.torque_N_m < 0.0) {
    add(kFlagTorqueLimit, "torque " + Num(res->torque_N_m) + " N m above limit");
  }
  if (lim.surge_margin_min > 0.0 && res->margins.surge_margin < 0.0) {
    add(kFlagSurgeMargin, "surge margin " + Num(sm_min) + " below minimum");
  }
  if (!past_surge.empty()) {
    add(kFlagPastSurgeLine, "past the surge line (map extrapolated beyond it): " + past_surge);
  }
  if (!outside.empty()) add(kFlagMapExtrapolated, "outside its map (extrapolated): " + outside);
}

EngineResult SolveOffDesign(const EngineModel& m, const AmbientCondition& ambient,
                            double shaft_power_W, const Options& options,
                            const std::optional<std::vector<double>>& warm_start,
                            double n2_fraction) {
  std::string why;
  if (!options.IsValid(&why)) throw ModelError("engine off-design", "options", why, why);
  if (!std::isfinite(shaft_power_W) || !(n2_fraction > 0.2 && n2_fraction < 1.5) ||
      !std::isfinite(ambient.altitude_m) ||
      !std::isfinite(ambient.mach) || !std::isfinite(ambient.isa_dev_K)) {
    throw ModelError("engine off-design", "point", "non-finite", "finite power and ambient state");
  }
  const int n = m.unknown_count();
  if (warm_start && static_cast<int>(warm_start->size()) != n) {
    throw ModelError("engine off-design", "warm_start", std::to_string(warm_start->size()),
                     std::to_string(n) + " unknowns for this engine");
  }
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(options.max_wall_time_s));
  EngineResult res;
  std::vector<double> x = warm_start ? *warm_start : m.design_unknowns;
  auto outcome = Newton(m, ambient, shaft_power_W, n2_fraction, options, deadline, x, &res.state);
  int iterations = outcome.iterations;
  bool continued = false;
  if (!outcome.converged && Clock::now() < deadline) {
    // Continuation from the design point: power and ambient state blended in steps.
    continued = true;
    const AmbientCondition a0 = m.definition.design_ambient;
    const double p0 = m.references.shaft_power_W;
    std::vector<double> xc = m.design_unknowns;
    double s = 0.0;
    double ds = 1.0 / options.continuation_steps;
    int halvings = 0;
    while (s < 1.0 && Clock::now() < deadline) {
      const double s_next = std::min(1.0, s + ds);
      std::vector<double> xt = xc;
      auto step = Newton(m, Blend(a0, ambient, s_next), p0 + s_next * (shaft_power_W - p0),
                         1.0 + s_next * (n2_fraction - 1.0), options, deadline, xt, nullptr);
      iterations += step.iterations;
      if (step.converged) {
        xc = xt;
        s = s_next;
        outcome = step;
      } else {
        if (++halvings > options.max_continuation_halvings) {
          outcome = step;
          outcome.message = "continuation stalled at " + Num(100.0 * s) + " % of the way (" +
                            step.message + ")";
          break;
        }
        ds *= 0.5;
      }
    }
    x = xc;
    if (s >= 1.0) {
      outcome = Newton(m, ambient, shaft_power_W, n2_fraction, options, deadline, x, &res.state);
      iterations += outcome.iterations;
    } else {
      outcome.converged = false;
      EvaluateResiduals(m, ambient, shaft_power_W, x, nullptr, &res.state, n2_fraction);
    }
  }
  res.unknowns = x;
  res.summary.iterations = iterations;
  res.summary.final_residual = outcome.residual;
  res.summary.message = outcome.message;
  if (outcome.converged) {
    res.summary.status = Summary::Status::kConverged;
    if (continued) res.summary.message += " (through continuation from the design point)";
  } else {
    res.summary.status = outcome.message.find("range") != std::string::npos ||
                                 outcome.message.find("singular") != std::string::npos
                             ? Summary::Status::kFailure
                             : Summary::Status::kNoConvergence;
  }
  AssessLimits(m, &res);
  if (continued && res.converged()) res.flags |= kFlagContinuation;
  return res;
}

RatingLimits DefaultRatingLimits(const EngineModel& m) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto& lim = m.definition.limits;
  return {"default", m.tot_limit_K, lim.n1_max_pct > 0.0 ? lim.n1_max_pct : inf,
          lim.t4_max_K > 0.0 ? lim.t4_max_K : inf, lim.torque_max_N_m > 0.0 ? lim.torque_max_N_m : inf};
}

std::optional<RatingLimits> LimitsForRating(const EngineModel& m, const std::string& rating,
                                            std::string* why) {
  std::string names;
  for (const auto& r : m.definition.ratings) {
    if (r.name == rating) {
      auto l = DefaultRatingLimits(m);
      l.rating = r.name;
      // Relative rule (methodology §3.2): the rating keeps its distance below the red line.
      l.tot_K = m.tot_limit_relative ? m.tot_limit_K + (r.tot_max_K - m.definition.limits.tot_max_K)
                                     : r.tot_max_K;
      return l;
    }
    names += (names.empty() ? "" : ", ") + r.name;
  }
  if (why != nullptr) {
    *why = "engine " + m.definition.name + " has no rating '" + rating + "' (it has: " +
           (names.empty() ? "none" : names) + ")";
  }
  return std::nullopt;
}

PowerAvailable SolvePowerAvailable(const EngineModel& m, const AmbientCondition& ambient,
                                   const Options& options) {
  return SolvePowerAvailable(m, ambient, DefaultRatingLimits(m), options);
}

PowerAvailable SolvePowerAvailable(const EngineModel& m, const AmbientCondition& ambient,
                                   const RatingLimits& limits, const Options& options,
                                   const std::optional<std::vector<double>>& warm_start) {
  PowerAvailable out;
  const double tot_lim = limits.tot_K;
  const double n1_lim = limits.n1_pct;
  const double t4_lim = limits.t4_K;
  // Output-shaft torque at the governed N2: P / omega.
  const double omega = 2.0 * kPi * m.definition.output_shaft_rpm / 60.0;
  const double torque_lim = limits.torque_N_m;
  std::optional<std::vector<double>> warm = warm_start;
  // The wall-time cap bounds the whole search, not each of its up to ~50 off-design solves (a
  // fuzzed rating request with a tolerance of 2e-314 and a 0.1 s cap took 2.4 s per point): each
  // solve gets what is left, and none starts after the deadline.
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options.max_wall_time_s));
  bool out_of_time = false;
  // g(P) = the largest of the limit ratios minus one; increasing with power.
  auto g = [&](double p, EngineResult* r, std::string* which) {
    const double left_s = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left_s <= 0.0) {
      out_of_time = true;
      *r = EngineResult{};
      r->summary.status = Summary::Status::kNoConvergence;
      r->summary.message = "wall-time cap reached";
      return std::numeric_limits<double>::quiet_NaN();
    }
    Options capped = options;
    capped.max_wall_time_s = std::min(options.max_wall_time_s, left_s);
    *r = SolveOffDesign(m, ambient, p, capped, warm);
    if (!r->converged()) return std::numeric_limits<double>::quiet_NaN();
    warm = r->unknowns;
    const auto& s = r->state;
    const double n1_pct = 100.0 * s.n1_rpm / m.definition.n1_design_rpm;
    double v = s.tt45_K / tot_lim - 1.0;
    *which = "tot";
    if (n1_pct / n1_lim - 1.0 > v) { v = n1_pct / n1_lim - 1.0; *which = "n1"; }
    if (s.tt4_K / t4_lim - 1.0 > v) { v = s.tt4_K / t4_lim - 1.0; *which = "tet"; }
    const double torque = p / omega;
    if (torque / torque_lim - 1.0 > v) { v = torque / torque_lim - 1.0; *which = "torque"; }
    return v;
  };
  // A search that ends without its limit says so, and why when the cap cut it short.
  auto fail = [&](Summary::Status status, const std::string& message, int evals) {
    out.summary.status = status;
    out.summary.message = out_of_time ? "wall-time cap of " + Num(options.max_wall_time_s) +
                                            " s reached in the power-available search; " + message
                                      : message;
    out.summary.iterations = evals;
    return out;
  };
  double p_lo = 0.0, g_lo = -1.0;
  // First guess: the design power at the same corrected power, P delta sqrt(theta) (against the
  // design ambient): close to the limit at the design ambient, below it high and hot, so the
  // search starts where the solve converges and walks up warm-started.
  const auto amb = isa::AtGeometric(ambient.altitude_m, ambient.isa_dev_K);
  const auto design_amb = isa::AtGeometric(m.definition.design_ambient.altitude_m,
                                           m.definition.design_ambient.isa_dev_K);
  double p = m.references.shaft_power_W * (amb.pressure_Pa / design_amb.pressure_Pa) *
             std::sqrt(amb.temperature_K / design_amb.temperature_K);
  EngineResult r;
  std::string which;
  double gv = g(p, &r, &which);
  int evals = 1;
  // Find a bracket [p_lo, p_hi] with g(p_lo) < 0 <= g(p_hi).
  while (std::isfinite(gv) && gv < 0.0 && evals < 20) {
    p_lo = p; g_lo = gv;
    p *= 1.15;
    gv = g(p, &r, &which);
    ++evals;
  }
  double p_fail = 0.0;  // the lowest power found not to converge
  while ((!std::isfinite(gv) || gv >= 0.0) && evals < 20 && p > 1e3) {
    if (std::isfinite(gv)) break;
    p_fail = p;
    p *= 0.85;
    gv = g(p, &r, &which);
    ++evals;
  }
  if (!std::isfinite(gv)) {
    return fail(Summary::Status::kFailure, "no converged point to start from: " + r.summary.message, evals);
  }
  // Inside the limits below a power that does not converge: bisect between them for a converged
  // point at or past a limit (the limit lies below where the solve stops converging).
  if (gv < 0.0 && p_fail > 0.0) {
    double lo = p, hi = p_fail;
    p_lo = p, g_lo = gv;
    for (int it = 0; it < 30 && gv < 0.0; ++it) {
      const double mid = 0.5 * (lo + hi);
      EngineResult rm;
      std::string wm;
      const double gm = g(mid, &rm, &wm);
      ++evals;
      if (!std::isfinite(gm)) {
        hi = mid;
      } else if (gm < 0.0) {
        lo = mid, p_lo = mid, g_lo = gm;
      } else {
        p = mid, gv = gm, r = rm, which = wm;
      }
      if (hi - lo < 1e-6 * hi) break;
    }
    if (gv < 0.0) {
      return fail(Summary::Status::kNoConvergence, "the engine does not converge above " + Num(lo) +
                            " W, inside every limit there", evals);
    }
  }
  double p_hi = p, g_hi = gv;
  if (g_hi < 0.0) {
    return fail(Summary::Status::kNoConvergence, "no limit reached up to " + Num(p_hi) + " W", evals);
  }
  if (p_lo == 0.0) {
    // Search downwards for the lower end.
    p_lo = p_hi;
    double gl = g_hi;
    while (gl >= 0.0 && evals < 40) {
      p_lo *= 0.85;
      gl = g(p_lo, &r, &which);
      ++evals;
      if (!std::isfinite(gl)) break;
    }
    g_lo = gl;
    if (!std::isfinite(g_lo) || g_lo >= 0.0) {
      return fail(Summary::Status::kNoConvergence, "could not bracket the limit", evals);
    }
  }
  // Illinois regula falsi on g.
  int side = 0;
  double pm = p_hi, gm = g_hi;
  for (int it = 0; it < 40; ++it) {
    pm = p_hi - g_hi * (p_hi - p_lo) / (g_hi - g_lo);
    gm = g(pm, &r, &which);
    ++evals;
    if (!std::isfinite(gm)) break;
    if (std::abs(gm) < 1e-7) break;
    if (gm > 0.0) {
      p_hi = pm; g_hi = gm;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    } else {
      p_lo = pm; g_lo = gm;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    }
  }
  out.summary.iterations = evals;
  out.summary.final_residual = gm;
  if (std::isfinite(gm) && std::abs(gm) < 1e-6) {
    out.summary.status = Summary::Status::kConverged;
    out.summary.message = "limit " + which + " reached";
  } else {
    fail(Summary::Status::kNoConvergence, "regula falsi did not close on the limit", evals);
  }
  out.shaft_power_W = pm;
  out.limiting = which;
  out.point = r;
  return out;
}

}  // namespace hector::engine
