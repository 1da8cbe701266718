// Main and tail rotor of hector_trim_core.
//
// Main rotor: rigid blades with a centre spring (Padfield 2007, §3.2.1 and App. 4B: flap
// frequency ratio λβ² = 1 + Kβ / (Iβ Ω²) = 1.248 for the Bo 105), blade-element aerodynamics
// integrated numerically over the aerodynamic span r0..R (midpoint rule; r0 the root cutout,
// MainRotorModel::root_cutout_fraction, no blade section inboard) and azimuth (uniform grid),
// with reversed flow (the local angle of attack is taken about the actual relative wind, so an
// element with the air arriving at its trailing edge gives a downward lift), linear twist, tip loss
// (Johnson, Helicopter Theory §4.1.3: no lift outboard of B = 1 - sqrt(2 CT)/Nb) and
// compressibility drag rise (Lock's fourth-power law, dcd = k (M - Mcr)^n, Mcr = Mdd -
// (0.1/80)^(1/3); Lock 1951, in Mason, "Transonic aerodynamics of airfoils"). Lift: Padfield's
// linear slope a0; profile drag cd = δ0 + δ2 CT² (Padfield App. 4B) plus the drag rise. Options
// (RotorOptions, default off, measured in docs/models/trim.md "Hover power"): Prandtl's tip-loss
// function F in the annular momentum instead of the effective radius, and the profile-drag polar
// per element, cd = δ0 + δ2 (σ cl / 6)².
// Periodic flap response by harmonic balance on the mean and first harmonics (β0, β1c, β1s) of
//   β'' + λβ² β = 2 (p̄ cos ψ - q̄ sin ψ) + M_aero(ψ) / (Iβ Ω²)
// (gyroscopic terms as in Padfield eq. 3.70; angular accelerations are zero in trim); the Lock
// number follows the local density because M_aero is computed from ρ directly. The aerodynamic
// flap moment is that of the lift-and-drag force normal to the blade.
// Hub loads: blade forces resolved into shaft axes (normal force tilted by the flap angle) and,
// for the centre spring, the spring moment -Kβ β (sin ψ, cos ψ) per blade plus the shaft torque
// (Padfield §3.2.1, eqs 3.95–3.101 in the limit e = 0). Blade inertia forces summed over the
// blades are neglected in the hub force (they cancel to first order for Nb >= 3).
// Inflow (positive down through the disc):
//   - uniform: Glauert, CT = 2 λi sqrt(μ² + λ²), λ = λi - μz (Glauert 1926);
//   - skewed: annular momentum dCT = 4 λi(r) sqrt(μ² + λ(r)²) r dr on the azimuth-averaged
//     blade thrust of each annulus (blade-element momentum theory, Leishman, Principles of
//     Helicopter Aerodynamics §3.2 extended with the Glauert mass flow), times the skew gradient
//     (1 + kx r cos ψ + ky r sin ψ), the law an input of the aircraft (MainRotorModel::
//     skew_gradient): Drees (1949) kx = 4/3 (1 - cos χ - 1.8 μ²) / sin χ, ky = -2μ; Coleman,
//     Feingold & Stempin (1945) kx = tan(χ/2), ky = 0; Pitt & Peters (1981, Vertica 5, steady
//     part of their dynamic-inflow model, from the Mangler–Squire actuator-disc pressure field)
//     kx = (15π/32) tan(χ/2), ky = 0 (as compared in Chen, NASA TM-102219, 1989); χ = atan(μ / λ)
//     the wake skew angle. The gradient is applied along the shaft x axis (the free stream in
//     trimmed coordinated flight, where the hub sideslip is negligible).
// Ground effect: Cheeseman & Bennett (1955), induced velocity scaled by
//   kG = 1 - (R / 4z)² / (1 + (μ / λi)²), z the hub height above the ground.
// Inner solution (β0, β1c, β1s and one λi per annulus, or the single uniform λi): Newton with the
// derivatives each pass also returns (an arrow matrix — dense flap block and borders, diagonal
// inflow block — solved by the Schur complement on the 3x3 flap block); each annulus's momentum
// balance is then solved exactly against its linearised blade-element thrust (robust where
// h = λ|λ|, an almost unloaded annulus in hover); CT and the tip-loss radius for the next pass
// are predicted from the same derivatives. From the stateless start 5–12 passes; from the state
// of a neighbouring evaluation of the same trim solve (RotorInnerState) 1–4.
#include "rotor.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hector::trim::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Element {
  double r = 0.0;    // r/R
  double dr = 0.0;   // d(r/R)
  bool lift = true;  // inboard of the tip-loss radius
  // Derived once per grid (Context::SetGrid): r R, ½ ρ (ΩR)² c dr R, θtw r.
  double r_m = 0.0;
  double q_span = 0.0;
  double twist = 0.0;
};

/// Midpoint cells over [r0, 1] (r0 the root cutout); the cell containing the tip-loss radius B
/// is split in two.
void BuildElements(int n, double tip_loss_radius, double root_cutout, std::vector<Element>* out) {
  out->clear();
  for (int i = 0; i < n; ++i) {
    const double lo = root_cutout + (1.0 - root_cutout) * static_cast<double>(i) / n;
    const double hi = root_cutout + (1.0 - root_cutout) * static_cast<double>(i + 1) / n;
    if (tip_loss_radius > lo && tip_loss_radius < hi) {
      out->push_back({0.5 * (lo + tip_loss_radius), tip_loss_radius - lo, true});
      out->push_back({0.5 * (tip_loss_radius + hi), hi - tip_loss_radius, false});
    } else {
      out->push_back({0.5 * (lo + hi), hi - lo, hi <= tip_loss_radius});
    }
  }
}

/// One pass over the disc at a given flap state and inflow distribution: the loads, the flap
/// harmonic-balance residual, the annulus thrust, and their derivatives with respect to the inner
/// unknowns (β0, β1c, β1s and the annulus inflow λi,k) for the inner Newton iteration.
struct PassResult {
  std::array<double, 3> flap_residual{};  // harmonic balance: mean, cos, sin
  std::vector<double> annulus_dct_dr;     // azimuth-averaged dCT/d(r/R) per element
  std::array<double, 3> force_N{};
  std::array<double, 3> moment_N_m{};
  double torque_N_m = 0.0;
  double induced_torque_N_m = 0.0;
  double thrust_N = 0.0;
  // Derivatives (exact for the linear/stall lift law; the drag's Mach dependence on the inflow
  // and the cos β / sin β factors of the flap moment are left out: they only slow the Newton).
  std::array<std::array<double, 3>, 3> dflap_dbeta{};  // d flap_residual[h] / d beta[i]
  std::vector<std::array<double, 3>> dflap_dlambda;    // [k][h]: d flap_residual[h] / d λi,k
  std::vector<std::array<double, 3>> dannulus_dbeta;   // [k][i]: d annulus_dct_dr[k] / d beta[i]
  std::vector<double> dannulus_dlambda;                // [k]: d annulus_dct_dr[k] / d λi,k
};

/// Per-azimuth quantities of a pass (workspace, sized to the azimuth grid).
struct AzimuthRow {
  double cp, sp, b, db, ddb, theta, ut0, ur, cb, sb, wx, up0, up1, cp_ur, sp_ur;
  double flap_moment, dfm_dup, dfm_dup_r, f_up, f_back;  // sums over the elements
};

struct Context {
  const MainRotorModel* rotor = nullptr;
  const MainRotorInput* in = nullptr;
  const RotorOptions* options = nullptr;
  double omega = 0.0, radius = 0.0, tip_speed = 0.0;
  double mu_x = 0.0, mu_y = 0.0, mu_z = 0.0, p_bar = 0.0, q_bar = 0.0;
  double lambda_beta2 = 1.0;
  double flap_scale = 0.0;     // 1 / (Iβ Ω²)
  double area_ct_scale = 0.0;  // 1 / (ρ π R² (ΩR)²)
  double q_scale = 0.0;        // ½ ρ (ΩR)² c
  double mach_scale = 0.0;     // ΩR / a
  double critical_mach = 0.0;  // Mcr of the drag-rise law
  std::vector<Element> elements;
  std::vector<double> cos_psi, sin_psi;
  mutable std::vector<AzimuthRow> rows;  // Pass workspace

  void SetGrid(double tip_loss_radius) {
    BuildElements(std::max(options->radial_stations, 4), tip_loss_radius,
                  rotor->root_cutout_fraction, &elements);
    for (Element& e : elements) {
      e.r_m = e.r * radius;
      e.q_span = q_scale * e.dr * radius;
      e.twist = rotor->twist_rad * e.r;
    }
  }
};

/// atan(x) to 1 ulp of libm (checked against std::atan on 2e7 points over 1e-6..1e6: max
/// relative difference 2.2e-16), at a third of the cost: S. L. Moshier, Cephes Math Library
/// (atan.c): reduction to |t| <= 0.66 and a (4,5) rational approximation in t².
inline double Atan(double x) {
  constexpr double kT3P8 = 2.41421356237309504880;  // tan(3π/8)
  constexpr double kMoreBits = 6.123233995736765886130e-17;
  const double ax = std::abs(x);
  double y = 0.0, t = ax, extra = 0.0;
  if (ax > kT3P8) {
    y = 0.5 * kPi;
    t = -1.0 / ax;
    extra = kMoreBits;
  } else if (ax > 0.66) {
    y = 0.25 * kPi;
    t = (ax - 1.0) / (ax + 1.0);
    extra = 0.5 * kMoreBits;
  }
  const double z = t * t;
  const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
                     7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
                   6.485021904942025371773e1;
  const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
                     4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
                   1.945506571482613964425e2;
  return std::copysign(y + (t * (z * p / q) + t + extra), x);
}

/// Compressibility drag rise (Lock's fourth-power law) above Mcr = Mdd - (0.1/80)^(1/3).
double DragRise(const Context& c, double mach) {
  if (mach <= c.critical_mach) return 0.0;
  const double d = mach - c.critical_mach;
  if (c.rotor->drag_rise_exponent == 4.0) {  // Lock's law, the usual case: two products, not pow
    const double d2 = d * d;
    return c.rotor->drag_rise_coefficient * (d2 * d2);
  }
  return c.rotor->drag_rise_coefficient * std::pow(d, c.rotor->drag_rise_exponent);
}

void Pass(const Context& c, const std::array<double, 3>& beta, const std::vector<double>& lambda_i,
          double kx, double ky, double ground_factor, double ct_for_drag, PassResult* out_ptr) {
  const auto& rotor = *c.rotor;
  PassResult& out = *out_ptr;
  const std::size_t ne = c.elements.size();
  out.annulus_dct_dr.resize(ne);
  out.dannulus_dlambda.resize(ne);
  out.dflap_dlambda.resize(ne);
  out.dannulus_dbeta.resize(ne);
  const int npsi = static_cast<int>(c.cos_psi.size());
  const double nb = rotor.blade_count;
  const bool sectional_drag = c.options->profile_drag_model == ProfileDragModel::kSectionLift;
  const double cd0 = sectional_drag ? rotor.profile_drag_delta0
                                    : rotor.profile_drag_delta0 +
                                          rotor.profile_drag_delta2 * ct_for_drag * ct_for_drag;
  // Sectional form: cd = δ0 + δ2 (σ cl / 6)².
  const double sigma = nb * rotor.chord_m / (kPi * rotor.radius_m);
  const double cd_cl2 = sectional_drag ? rotor.profile_drag_delta2 * sigma * sigma / 36.0 : 0.0;
  const double a0 = rotor.lift_curve_slope_per_rad, as = rotor.stall_angle_rad;
  const double stall_k = 0.5 * kPi / (0.5 * kPi - as);
  const bool compressibility = c.options->compressibility;
  // Azimuth-only terms first; the element loop runs radius outside, azimuth inside, so the
  // per-annulus sums stay in registers.
  auto& rows = c.rows;
  rows.resize(npsi);
  for (int j = 0; j < npsi; ++j) {
    AzimuthRow& w = rows[j];
    w.cp = c.cos_psi[j];
    w.sp = c.sin_psi[j];
    w.b = beta[0] + beta[1] * w.cp + beta[2] * w.sp;
    w.db = -beta[1] * w.sp + beta[2] * w.cp;
    w.ddb = -beta[1] * w.cp - beta[2] * w.sp;
    w.theta = c.in->theta0_rad + c.in->theta1s_rad * w.sp + c.in->theta1c_rad * w.cp;
    w.ut0 = c.mu_x * w.sp + c.mu_y * w.cp;
    w.ur = c.mu_x * w.cp - c.mu_y * w.sp;
    w.cp_ur = w.cp * w.ur;
    w.sp_ur = w.sp * w.ur;
    w.cb = std::cos(w.b);
    w.sb = std::sin(w.b);
    w.wx = kx * w.cp + ky * w.sp;  // skew gradient per unit r/R
    // up = λi,k kG (1 + wx r) + up0 + up1 r
    w.up0 = -c.mu_z + w.b * w.ur;
    w.up1 = -(c.p_bar * w.sp + c.q_bar * w.cp) + w.db;
    w.flap_moment = w.dfm_dup = w.dfm_dup_r = w.f_up = w.f_back = 0.0;
  }
  double torque = 0.0, induced_torque = 0.0;
  for (std::size_t k = 0; k < ne; ++k) {
    const Element& e = c.elements[k];
    const double r = e.r, lam = lambda_i[k], q = e.q_span, r_m = e.r_m;
    double ann = 0.0, dann = 0.0, dab0 = 0.0, dab1 = 0.0, dab2 = 0.0;
    double dfb0 = 0.0, dfb1 = 0.0, dfb2 = 0.0, tq = 0.0, itq = 0.0;
    for (int j = 0; j < npsi; ++j) {
      AzimuthRow& w = rows[j];
      const double ut = r + w.ut0;
      const double dli = ground_factor * (1.0 + w.wx * r);  // d(local λi) / d λi,k
      const double up = lam * dli + w.up0 + w.up1 * r;
      const double u2 = ut * ut + up * up;
      if (u2 < 1e-24) continue;
      const double u = std::sqrt(u2);
      const double inv_u = 1.0 / u;
      // Inflow angle atan(up/ut), taken modulo π below: the same angle of attack as
      // atan2(up, ut) (ut = 0 gives ±π/2; up = ut = 0 was skipped).
      double alpha = w.theta + e.twist - Atan(up / ut);
      // Reversed flow: the aerofoil sees the wind from its trailing edge.
      while (alpha > 0.5 * kPi) alpha -= kPi;
      while (alpha < -0.5 * kPi) alpha += kPi;
      // Linear lift (Padfield) up to the stall angle; beyond it the lift falls to zero at
      // 90 deg as cos² (only elements next to the reversed-flow circle get there in trim).
      double cl = 0.0, dcl = 0.0;  // dcl = d cl / d alpha
      if (e.lift) {
        const double aa = std::abs(alpha);
        if (aa <= as) {
          cl = a0 * alpha;
          dcl = a0;
        } else {
          const double x = stall_k * (aa - as);
          const double co = std::cos(x);
          cl = std::copysign(a0 * as * co * co, alpha);
          dcl = -2.0 * a0 * as * co * std::sin(x) * stall_k;
        }
      }
      double cd = cd0 + cd_cl2 * cl * cl;
      if (compressibility) cd += DragRise(c, u * c.mach_scale);
      // Force normal to the blade: f_up = Q u (cl ut - cd up); in-plane (drag side) f_back.
      const double normal = cl * ut - cd * up;
      const double f_up = q * u * normal;
      const double f_back = q * u * (cl * up + cd * ut);
      // d f_up / d up (d alpha / d up = -ut / u²).
      const double dfu = q * (up * inv_u * normal + u * (-dcl * ut * ut * (inv_u * inv_u) - cd));
      w.f_up += f_up;
      w.f_back += f_back;
      w.flap_moment += f_up * r_m;
      w.dfm_dup += dfu * r_m;
      w.dfm_dup_r += dfu * r_m * r;
      tq += f_back;
      itq += q * u * cl * up;
      ann += f_up * w.cb;
      const double dn = dfu * w.cb;  // d(normal force along the shaft) / d up
      dann += dn * dli;
      const double fs = f_up * w.sb;
      // d up / d β = (ur, cp ur - r sp, sp ur + r cp)
      dab0 += dn * w.ur - fs;
      dab1 += dn * (w.cp_ur - r * w.sp) - fs * w.cp;
      dab2 += dn * (w.sp_ur + r * w.cp) - fs * w.sp;
      const double dfl = dfu * dli;
      dfb0 += dfl;
      dfb1 += dfl * w.cp;
      dfb2 += dfl * w.sp;
    }
    const double inv_dr = 1.0 / e.dr;
    out.annulus_dct_dr[k] = ann * inv_dr;
    out.dannulus_dlambda[k] = dann * inv_dr;
    out.dannulus_dbeta[k] = {dab0 * inv_dr, dab1 * inv_dr, dab2 * inv_dr};
    // Flap residual: d/d λi,k of -flap_scale × flap moment, on the three harmonics.
    const double fl = -c.flap_scale * r_m;
    out.dflap_dlambda[k] = {fl * dfb0, 2.0 * fl * dfb1, 2.0 * fl * dfb2};
    torque += tq * r_m;
    induced_torque += itq * r_m;
  }
  std::array<double, 3> f{}, m{};
  double thrust = 0.0;
  std::array<double, 3> res{};
  std::array<std::array<double, 3>, 3> dres{};
  for (int j = 0; j < npsi; ++j) {
    const AzimuthRow& w = rows[j];
    const double rhs = 2.0 * (c.p_bar * w.cp - c.q_bar * w.sp) + w.flap_moment * c.flap_scale;
    const double resid = w.ddb + c.lambda_beta2 * w.b - rhs;
    res[0] += resid;
    res[1] += 2.0 * resid * w.cp;
    res[2] += 2.0 * resid * w.sp;
    // d resid / d beta_i at this azimuth: d up/d β = (ur, cp ur - r sp, sp ur + r cp).
    const std::array<double, 3> dr_db{
        c.lambda_beta2 - c.flap_scale * w.dfm_dup * w.ur,
        -w.cp + c.lambda_beta2 * w.cp -
            c.flap_scale * (w.cp * w.ur * w.dfm_dup - w.sp * w.dfm_dup_r),
        -w.sp + c.lambda_beta2 * w.sp -
            c.flap_scale * (w.sp * w.ur * w.dfm_dup + w.cp * w.dfm_dup_r)};
    for (int i = 0; i < 3; ++i) {
      dres[0][i] += dr_db[i];
      dres[1][i] += 2.0 * dr_db[i] * w.cp;
      dres[2][i] += 2.0 * dr_db[i] * w.sp;
    }
    f[0] += w.f_up * w.sb * w.cp - w.f_back * w.sp;
    f[1] += -w.f_up * w.sb * w.sp - w.f_back * w.cp;
    f[2] += -w.f_up * w.cb;
    thrust += w.f_up * w.cb;
    const double spring = rotor.hub_stiffness_N_m_per_rad * w.b;
    m[0] += -spring * w.sp;
    m[1] += -spring * w.cp;
  }
  const double wb = nb / npsi;  // Nb blades, azimuth average
  for (int i = 0; i < 3; ++i) {
    out.flap_residual[i] = res[i] / npsi;
    out.force_N[i] = f[i] * wb;
    for (int h = 0; h < 3; ++h) out.dflap_dbeta[h][i] = dres[h][i] / npsi;
  }
  out.moment_N_m = {m[0] * wb, m[1] * wb, torque * wb};
  out.torque_N_m = torque * wb;
  out.induced_torque_N_m = induced_torque * wb;
  out.thrust_N = thrust * wb;
  const double ws = wb * c.area_ct_scale;
  for (std::size_t k = 0; k < ne; ++k) {
    out.annulus_dct_dr[k] *= ws;
    out.dannulus_dlambda[k] *= ws;
    for (int i = 0; i < 3; ++i) {
      out.dannulus_dbeta[k][i] *= ws;
      out.dflap_dlambda[k][i] /= npsi;
    }
  }
}

/// Solves a sqrt(mu² + (a - mu_z)²) = g for a (a scalar Newton from `a0`).
double SolveMomentum(double g, double mu, double mu_z, double a0) {
  double a = a0;
  for (int it = 0; it < 50; ++it) {
    const double lam = a - mu_z;
    const double s = std::sqrt(mu * mu + lam * lam);
    const double h = a * s - g;
    const double dh = s + a * lam / std::max(s, 1e-12);
    if (std::abs(dh) < 1e-14) break;
    double step = h / dh;
    step = std::clamp(step, -0.05, 0.05);
    a -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return a;
}

bool Solve3(const std::array<std::array<double, 3>, 3>& a, const std::array<double, 3>& b,
            std::array<double, 3>* x) {
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  if (!(std::abs(det) > 1e-300)) return false;
  for (int col = 0; col < 3; ++col) {
    auto m = a;
    for (int r = 0; r < 3; ++r) m[r][col] = b[r];
    (*x)[col] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) /
                det;
  }
  return true;
}

bool SameInput(const MainRotorInput& a, const MainRotorInput& b) {
  return a.hub_velocity_m_per_s == b.hub_velocity_m_per_s &&
         a.hub_rates_rad_per_s == b.hub_rates_rad_per_s && a.theta0_rad == b.theta0_rad &&
         a.theta1s_rad == b.theta1s_rad && a.theta1c_rad == b.theta1c_rad &&
         a.density_kg_per_m3 == b.density_kg_per_m3 &&
         a.speed_of_sound_m_per_s == b.speed_of_sound_m_per_s &&
         a.hub_height_above_ground_m == b.hub_height_above_ground_m;
}

/// Diagonal d/dλi of an annulus balance h(λi) - g(λi), h' > 0: exact unless the blade-element
/// slope g' has the unusual sign (a stalled root element) and brings it below h'/4, where it is
/// held so the step stays bounded and monotone.
double GuardedDiagonal(double dh, double dg) { return std::max(dh - dg, 0.25 * dh); }

/// Momentum side of the annulus equation, h(a) = a sqrt(mu² + (a - mu_z)²), and dh/da.
void Momentum(double a, double mu, double mu_z, double* h, double* dh) {
  const double lam = a - mu_z;
  const double s = std::sqrt(mu * mu + lam * lam);
  *h = a * s;
  *dh = s + a * lam / std::max(s, 1e-12);
}

}  // namespace

MainRotorOutput EvaluateMainRotor(const MainRotorModel& rotor, const MainRotorInput& in,
                                  const RotorOptions& options, RotorInnerState* state) {
  Context c;
  c.rotor = &rotor;
  c.in = &in;
  c.options = &options;
  c.omega = rotor.rotor_speed_rad_per_s;
  c.radius = rotor.radius_m;
  c.tip_speed = c.omega * c.radius;
  c.mu_x = in.hub_velocity_m_per_s[0] / c.tip_speed;
  c.mu_y = in.hub_velocity_m_per_s[1] / c.tip_speed;
  c.mu_z = in.hub_velocity_m_per_s[2] / c.tip_speed;
  c.p_bar = in.hub_rates_rad_per_s[0] / c.omega;
  c.q_bar = in.hub_rates_rad_per_s[1] / c.omega;
  c.lambda_beta2 =
      1.0 + rotor.hub_stiffness_N_m_per_rad / (rotor.flap_inertia_kg_m2 * c.omega * c.omega);
  c.flap_scale = 1.0 / (rotor.flap_inertia_kg_m2 * c.omega * c.omega);
  c.area_ct_scale =
      1.0 / (in.density_kg_per_m3 * kPi * c.radius * c.radius * c.tip_speed * c.tip_speed);
  c.q_scale = 0.5 * in.density_kg_per_m3 * c.tip_speed * c.tip_speed * rotor.chord_m;
  c.mach_scale = c.tip_speed / in.speed_of_sound_m_per_s;
  c.critical_mach = rotor.drag_divergence_mach - std::cbrt(0.1 / 80.0);
  const int npsi = std::max(options.azimuth_stations, 8);
  c.cos_psi.resize(npsi);
  c.sin_psi.resize(npsi);
  for (int j = 0; j < npsi; ++j) {
    const double psi = 2.0 * kPi * j / npsi;
    c.cos_psi[j] = std::cos(psi);
    c.sin_psi[j] = std::sin(psi);
  }
  const double mu = std::hypot(c.mu_x, c.mu_y);
  const bool uniform = options.inflow == InflowModel::kUniform;

  // Start: the caller's inner state (a neighbouring evaluation of the same trim solve), else the
  // stateless hover-like start (no flap, momentum inflow at CT = 0.005).
  double ct = 0.005;
  std::array<double, 3> beta{0.0, 0.0, 0.0};
  double tip_loss_radius = 1.0;
  std::vector<double> lambda_i;
  const bool warm = state != nullptr && state->valid;
  if (warm && state->has_output && SameInput(state->input, in)) return state->output;
  const double tolerance = state != nullptr ? state->tolerance : kInnerTolerance;
  if (warm) {
    ct = state->ct;
    beta = state->beta;
    tip_loss_radius = state->tip_loss_radius;
  }
  c.SetGrid(tip_loss_radius);
  if (warm && state->lambda_i.size() == c.elements.size()) {
    lambda_i = state->lambda_i;
  } else {
    lambda_i.assign(c.elements.size(), SolveMomentum(0.5 * ct, mu, c.mu_z, 0.05));
  }
  double kx = 0.0, ky = 0.0, kg = 1.0, chi = 0.0;
  PassResult pass;
  MainRotorOutput out;
  const double height = in.hub_height_above_ground_m;
  // Inner iteration: Newton on the flap harmonics and the annulus inflows together, with the
  // Jacobian of the pass (an arrow matrix: dense 3x3 flap block, flap/inflow borders, diagonal
  // inflow block — each annulus's momentum balance involves only its own inflow), solved by the
  // Schur complement on the flap block. The skew and ground-effect factors, the CT of the profile
  // drag and the tip-loss radius are lagged by one pass (fixed-point on those).
  // Prandtl's tip-loss function on the annular momentum (annular inflow only): the blade lifts
  // to the tip (no effective-radius cut) and F, from the current inflow, is lagged by a pass.
  const bool prandtl =
      options.tip_loss && !uniform && options.tip_loss_model == TipLossModel::kPrandtl;
  const bool effective_radius = options.tip_loss && !prandtl;
  if (prandtl && tip_loss_radius != 1.0) {
    tip_loss_radius = 1.0;
    c.SetGrid(tip_loss_radius);
    if (lambda_i.size() != c.elements.size()) {
      lambda_i.assign(c.elements.size(), SolveMomentum(0.5 * ct, mu, c.mu_z, 0.05));
    }
  }
  const std::size_t max_unknowns = c.elements.size() + 1;
  std::vector<double> tip_f(max_unknowns, 1.0);
  std::vector<double> d_inv(max_unknowns), ra(max_unknowns), h_mom(max_unknowns),
      dh_mom(max_unknowns), step_lambda(max_unknowns);
  std::vector<std::array<double, 3>> cb_border(max_unknowns), bb_border(max_unknowns);
  int it = 0;
  for (; it < kRotorInnerIterationCap; ++it) {
    // Inflow-dependent factors from the current state.
    double lam_mean = 0.0, dsum = 0.0;
    for (std::size_t k = 0; k < c.elements.size(); ++k) {
      lam_mean += lambda_i[k] * 2.0 * c.elements[k].r * c.elements[k].dr;
      dsum += 2.0 * c.elements[k].r * c.elements[k].dr;
    }
    lam_mean /= dsum;
    const double lam_total = lam_mean - c.mu_z;
    chi = std::atan2(mu, std::abs(lam_total));
    if (!uniform) {
      switch (rotor.skew_gradient) {
        case SkewGradient::kDrees: {
          const double s = std::sin(chi);
          kx = s > 1e-9 ? (4.0 / 3.0) * (1.0 - std::cos(chi) - 1.8 * mu * mu) / s : 0.0;
          ky = -2.0 * mu;
          break;
        }
        case SkewGradient::kColeman:
          kx = std::tan(0.5 * chi);
          ky = 0.0;
          break;
        case SkewGradient::kPittPeters:
          kx = (15.0 * kPi / 32.0) * std::tan(0.5 * chi);
          ky = 0.0;
          break;
      }
    }
    kg = 1.0;
    if (options.ground_effect && height > 0.0) {
      const double ratio = c.radius / (4.0 * height);
      const double vr = std::abs(lam_mean) > 1e-9 ? mu / lam_mean : 1e9;
      kg = 1.0 - ratio * ratio / (1.0 + vr * vr);
      kg = std::max(kg, 0.5);
    }
    if (prandtl) {
      for (std::size_t k = 0; k < c.elements.size(); ++k) {
        // f = (Nb/2)(1 - r)/(r φ) with φ = λ/r: (Nb/2)(1 - r)/λ.
        const double lam = std::max(std::abs(lambda_i[k] * kg - c.mu_z), 1e-4);
        const double f = 0.5 * rotor.blade_count * (1.0 - c.elements[k].r) / lam;
        tip_f[k] = (2.0 / kPi) * std::acos(std::exp(-f));
      }
    }
    Pass(c, beta, lambda_i, kx, ky, kg, ct, &pass);

    // Inflow unknowns: one per annulus, or the single uniform λi.
    const std::size_t ne = c.elements.size();
    const std::size_t nl = uniform ? 1 : ne;
    // Schur complement of the inflow block: flap block minus border x diagonal^-1 x border.
    std::array<std::array<double, 3>, 3> schur = pass.dflap_dbeta;
    std::array<double, 3> rhs{-pass.flap_residual[0], -pass.flap_residual[1],
                              -pass.flap_residual[2]};
    if (uniform) {
      double h = 0.0, dh = 0.0;
      Momentum(lambda_i[0], mu, c.mu_z, &h, &dh);
      double g = 0.0, dg = 0.0;
      std::array<double, 3> cbk{}, bbk{};
      for (std::size_t k = 0; k < ne; ++k) {
        const double w = 0.5 * c.elements[k].dr;
        g += w * pass.annulus_dct_dr[k];
        dg += w * pass.dannulus_dlambda[k];
        for (int i = 0; i < 3; ++i) {
          cbk[i] -= w * pass.dannulus_dbeta[k][i];
          bbk[i] += pass.dflap_dlambda[k][i];
        }
      }
      ra[0] = h - g;
      h_mom[0] = h;
      dh_mom[0] = dh;
      d_inv[0] = 1.0 / GuardedDiagonal(dh, dg);
      cb_border[0] = cbk;
      bb_border[0] = bbk;
    } else {
      for (std::size_t k = 0; k < ne; ++k) {
        double h = 0.0, dh = 0.0;
        Momentum(lambda_i[k], mu, c.mu_z, &h, &dh);
        h *= tip_f[k];
        dh *= tip_f[k];
        const double s = 1.0 / (4.0 * c.elements[k].r);
        ra[k] = h - pass.annulus_dct_dr[k] * s;
        h_mom[k] = h;
        dh_mom[k] = dh;
        d_inv[k] = 1.0 / GuardedDiagonal(dh, pass.dannulus_dlambda[k] * s);
        for (int i = 0; i < 3; ++i) {
          cb_border[k][i] = -pass.dannulus_dbeta[k][i] * s;
          bb_border[k][i] = pass.dflap_dlambda[k][i];
        }
      }
    }
    for (std::size_t k = 0; k < nl; ++k) {
      for (int h = 0; h < 3; ++h) {
        const double bd = bb_border[k][h] * d_inv[k];
        rhs[h] += bd * ra[k];
        for (int i = 0; i < 3; ++i) schur[h][i] -= bd * cb_border[k][i];
      }
    }
    std::array<double, 3> dbeta{};
    if (!Solve3(schur, rhs, &dbeta)) break;
    double change = 0.0;
    for (int i = 0; i < 3; ++i) {
      dbeta[i] = std::clamp(dbeta[i], -0.1, 0.1);
      beta[i] += dbeta[i];
      change = std::max(change, std::abs(dbeta[i]));
    }
    for (std::size_t k = 0; k < nl; ++k) {
      // With the flap step known, the annulus balance h(a) = g0 + g' (a - a0) + dg/dβ · dβ
      // (blade element linearised, momentum exact) is solved by a scalar Newton: robust where
      // h ≈ a |a| (hover, an annulus carrying almost no thrust), where the linear step crawls.
      const double a0 = lambda_i[uniform ? 0 : k];
      double g_lin = h_mom[k] - ra[k];  // g0
      for (int i = 0; i < 3; ++i) g_lin -= cb_border[k][i] * dbeta[i];
      const double g_slope = dh_mom[k] - 1.0 / d_inv[k];  // g' (guarded as the diagonal)
      double a = a0;
      for (int n = 0; n < 30; ++n) {
        double h = 0.0, dh = 0.0;
        Momentum(a, mu, c.mu_z, &h, &dh);
        h *= tip_f[k];
        dh *= tip_f[k];
        const double fa = h - g_lin - g_slope * (a - a0);
        const double dfa = dh - g_slope;
        if (!(dfa > 0.0)) break;
        const double st = std::clamp(fa / dfa, -0.05, 0.05);
        a -= st;
        if (std::abs(st) < 1e-16) break;
      }
      const double dl = std::clamp(a - a0, -0.05, 0.05);
      change = std::max(change, std::abs(dl));
      if (uniform) {
        const double v = lambda_i[0] + dl;
        std::fill(lambda_i.begin(), lambda_i.end(), v);
      } else {
        lambda_i[k] += dl;
      }
      step_lambda[k] = dl;
    }
    // CT after this step, from the pass's derivatives (the pass's own thrust is one step
    // behind: used as it is, the CT of the profile drag and the tip-loss radius would lag the
    // flap and inflow by a pass and the iteration would only converge linearly, ratio ~0.3).
    double ct_new = pass.thrust_N * c.area_ct_scale;
    for (std::size_t k = 0; k < ne; ++k) {
      double d = pass.dannulus_dlambda[k] * step_lambda[uniform ? 0 : k];
      for (int i = 0; i < 3; ++i) d += pass.dannulus_dbeta[k][i] * dbeta[i];
      ct_new += d * c.elements[k].dr;
    }
    change = std::max(change, std::abs(ct_new - ct));
    ct = ct_new;
    if (effective_radius) {
      // Tip-loss radius from that CT; the step is divided by 1 - dB/dB_old with dCT/dB ≈ the
      // dCT/dr jump at B (lifting minus non-lifting side of the cut cell).
      const double target = 1.0 - std::sqrt(2.0 * std::abs(ct)) / rotor.blade_count;
      double slope = 0.0;
      if (ct > 0.0) {
        std::size_t kl = 0;
        while (kl + 1 < ne && c.elements[kl + 1].lift) ++kl;
        const double jump =
            pass.annulus_dct_dr[kl] - (kl + 1 < ne ? pass.annulus_dct_dr[kl + 1] : 0.0);
        slope = -jump / (rotor.blade_count * std::sqrt(2.0 * ct));
      }
      double b_new = target;
      if (std::abs(slope) < 0.5) {
        b_new = tip_loss_radius + (target - tip_loss_radius) / (1.0 - slope);
      }
      if (b_new != tip_loss_radius) {
        change = std::max(change, std::abs(b_new - tip_loss_radius));
        tip_loss_radius = b_new;
        // Elements change: re-grid and carry the inflow over (same cell count ± 1).
        const std::vector<Element> old = c.elements;
        const std::vector<double> old_l = lambda_i;
        c.SetGrid(tip_loss_radius);
        lambda_i.assign(c.elements.size(), 0.0);
        // Nearest old element of each new one (the first of equals). Both grids increase in r, so
        // the distance is V-shaped along the old grid and its minimum moves outward with r: one
        // merge-like pass, not a scan of the old grid per element.
        std::size_t best = 0;
        for (std::size_t k = 0; k < c.elements.size(); ++k) {
          const double r = c.elements[k].r;
          while (best + 1 < old.size() && std::abs(old[best + 1].r - r) < std::abs(old[best].r - r)) ++best;
          lambda_i[k] = old_l[best];
        }
      }
    }
    if (change < tolerance) break;
  }
  // The loads are those of the last pass: its state differs from the final one by less than
  // the tolerance.
  out.inner_iterations = it;
  out.force_N = pass.force_N;
  out.moment_N_m = pass.moment_N_m;
  out.power_W = pass.torque_N_m * c.omega;
  out.induced_power_W = pass.induced_torque_N_m * c.omega;
  out.thrust_N = pass.thrust_N;
  out.thrust_coefficient = pass.thrust_N * c.area_ct_scale;
  double lam_mean = 0.0, dsum = 0.0;
  for (std::size_t k = 0; k < c.elements.size(); ++k) {
    lam_mean += lambda_i[k] * 2.0 * c.elements[k].r * c.elements[k].dr;
    dsum += 2.0 * c.elements[k].r * c.elements[k].dr;
  }
  out.mean_inflow_ratio = lam_mean / dsum * kg - c.mu_z;
  out.advance_ratio = mu;
  out.advancing_tip_mach = (1.0 + mu) * c.tip_speed / in.speed_of_sound_m_per_s;
  out.wake_skew_rad = chi;
  out.flap_rad = beta;
  const double lam_ideal = SolveMomentum(0.5 * out.thrust_coefficient, mu, c.mu_z, 0.05);
  out.ideal_induced_power_W = out.thrust_N * lam_ideal * c.tip_speed;
  if (state != nullptr) {
    state->valid = true;
    state->has_output = true;
    state->input = in;
    state->output = out;
    state->beta = beta;
    state->ct = ct;
    state->tip_loss_radius = tip_loss_radius;
    state->lambda_i = lambda_i;
  }
  return out;
}

TailRotorOutput EvaluateTailRotor(const TailRotorModel& rotor, double theta0_rad,
                                  double normal_velocity_m_per_s, double inplane_speed_m_per_s,
                                  double density_kg_per_m3, bool tip_loss) {
  // Closed-form uniform-inflow blade element (Bramwell; Padfield eq. 3.131 family):
  //   CT = (σ a / 2) [θ0 (1/3 + μ²/2) + θtw (1/4 + μ²/4) - λ / 2],  λ = λi + V_n / (ΩR),
  //   λi = CT / (2 sqrt(μ² + λ²)),  CP = CT λ + (σ δ / 8)(1 + 4.65 μ²),  δ = δ0 + δ2 CT².
  // Teetering rotor: no coning, so δ3 (pitch–flap coupling) acts only on the 1/rev teeter,
  // whose in-plane force contribution is neglected in trim.
  TailRotorOutput out;
  const double tip = rotor.rotor_speed_rad_per_s * rotor.radius_m;
  const double mu = inplane_speed_m_per_s / tip;
  const double vn = normal_velocity_m_per_s / tip;
  const double k = 0.5 * rotor.solidity * rotor.lift_curve_slope_per_rad;
  // Tip loss as on the main rotor (Johnson §4.1.3): lift only inboard of B = 1 - sqrt(2 CT)/Nb,
  // which turns the radial integrals r², r³, r into B³/3, B⁴/4, B²/2 (μ terms B, B²).
  double b = 1.0;
  double li = 0.05;
  for (int outer = 0; outer < (tip_loss ? 30 : 1); ++outer) {
    const double b2 = b * b, b3 = b2 * b;
    const double ct_theta = k * (theta0_rad * (b3 / 3.0 + 0.5 * mu * mu * b) +
                                 rotor.twist_rad * (0.25 * b3 * b + 0.25 * mu * mu * b2));
    // g(λi) = CT(λi) - 2 λi sqrt(μ² + λ²) = 0, Newton.
    for (int it = 0; it < 60; ++it) {
      const double lam = li + vn;
      const double ct = ct_theta - 0.5 * k * lam * b2;
      const double s = std::sqrt(mu * mu + lam * lam);
      const double g = ct - 2.0 * li * s;
      const double dg = -0.5 * k * b2 - 2.0 * s - 2.0 * li * lam / std::max(s, 1e-12);
      const double step = std::clamp(g / dg, -0.05, 0.05);
      li -= step;
      if (std::abs(step) < 1e-15) break;
    }
    const double b_new =
        1.0 - std::sqrt(2.0 * std::abs(ct_theta - 0.5 * k * (li + vn) * b2)) / rotor.blade_count;
    if (std::abs(b_new - b) < 1e-15) break;
    b = b_new;
  }
  const double lam = li + vn;
  const double ct =
      k * (theta0_rad * (b * b * b / 3.0 + 0.5 * mu * mu * b) +
           rotor.twist_rad * (0.25 * b * b * b * b + 0.25 * mu * mu * b * b) - 0.5 * lam * b * b);
  const double delta = rotor.profile_drag_delta0 + rotor.profile_drag_delta2 * ct * ct;
  const double cp = ct * lam + rotor.solidity * delta / 8.0 * (1.0 + 4.65 * mu * mu);
  const double area = kPi * rotor.radius_m * rotor.radius_m;
  out.thrust_coefficient = ct;
  out.inflow_ratio = lam;
  out.thrust_N = ct * density_kg_per_m3 * area * tip * tip;
  out.power_W = cp * density_kg_per_m3 * area * tip * tip * tip;
  return out;
}

}  // namespace hector::trim::detail
