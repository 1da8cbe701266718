// Main and tail rotor of hector_trim_core.
//
// Main rotor: rigid blades with a centre spring (Padfield 2007, §3.2.1 and App. 4B: flap
// frequency ratio λβ² = 1 + Kβ / (Iβ Ω²) = 1.248 for the Bo 105), blade-element aerodynamics
// integrated numerically over radius (midpoint rule) and azimuth (uniform grid), with reversed
// flow (the local angle of attack is taken about the actual relative wind, so an element with
// the air arriving at its trailing edge gives a downward lift), linear twist, tip loss
// (Johnson, Helicopter Theory §4.1.3: no lift outboard of B = 1 - sqrt(2 CT)/Nb) and
// compressibility drag rise (Lock's fourth-power law, dcd = k (M - Mcr)^n, Mcr = Mdd -
// (0.1/80)^(1/3); Lock 1951, in Mason, "Transonic aerodynamics of airfoils"). Lift: Padfield's
// linear slope a0; profile drag cd = δ0 + δ2 CT² (Padfield App. 4B) plus the drag rise.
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
//   - Drees / Coleman: annular momentum dCT = 4 λi(r) sqrt(μ² + λ(r)²) r dr on the
//     azimuth-averaged blade thrust of each annulus (blade-element momentum theory, Leishman,
//     Principles of Helicopter Aerodynamics §3.2 extended with the Glauert mass flow), times the
//     skew gradient (1 + kx r cos ψ + ky r sin ψ): Drees (1949) kx = 4/3 (1 - cos χ - 1.8 μ²) /
//     sin χ, ky = -2μ; Coleman et al. (1945) kx = tan(χ/2), ky = 0; χ = atan(μ / λ) the wake skew
//     angle. The gradient is applied along the shaft x axis (the free stream in trimmed
//     coordinated flight, where the hub sideslip is negligible).
// Ground effect: Cheeseman & Bennett (1955), induced velocity scaled by
//   kG = 1 - (R / 4z)² / (1 + (μ / λi)²), z the hub height above the ground.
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
};

/// Midpoint cells over [0, 1]; the cell containing the tip-loss radius B is split in two.
void BuildElements(int n, double tip_loss_radius, std::vector<Element>* out) {
  out->clear();
  for (int i = 0; i < n; ++i) {
    const double lo = static_cast<double>(i) / n;
    const double hi = static_cast<double>(i + 1) / n;
    if (tip_loss_radius > lo && tip_loss_radius < hi) {
      out->push_back({0.5 * (lo + tip_loss_radius), tip_loss_radius - lo, true});
      out->push_back({0.5 * (tip_loss_radius + hi), hi - tip_loss_radius, false});
    } else {
      out->push_back({0.5 * (lo + hi), hi - lo, hi <= tip_loss_radius});
    }
  }
}

/// One pass over the disc at a given flap state and inflow distribution.
struct PassResult {
  std::array<double, 3> flap_residual{};  // harmonic balance: mean, cos, sin
  std::vector<double> annulus_dct_dr;     // azimuth-averaged dCT/d(r/R) per element
  std::array<double, 3> force_N{};
  std::array<double, 3> moment_N_m{};
  double torque_N_m = 0.0;
  double induced_torque_N_m = 0.0;
  double thrust_N = 0.0;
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
  std::vector<Element> elements;
  std::vector<double> cos_psi, sin_psi;
};

/// Compressibility drag rise (Lock's fourth-power law).
double DragRise(const MainRotorModel& r, double mach) {
  const double mcr = r.drag_divergence_mach - std::cbrt(0.1 / 80.0);
  if (mach <= mcr) return 0.0;
  return r.drag_rise_coefficient * std::pow(mach - mcr, r.drag_rise_exponent);
}

PassResult Pass(const Context& c, const std::array<double, 3>& beta,
                const std::vector<double>& lambda_i, double kx, double ky, double ground_factor,
                double ct_for_drag) {
  const auto& rotor = *c.rotor;
  const auto& in = *c.in;
  PassResult out;
  const std::size_t ne = c.elements.size();
  out.annulus_dct_dr.assign(ne, 0.0);
  const int npsi = static_cast<int>(c.cos_psi.size());
  const double nb = rotor.blade_count;
  const double q_scale = 0.5 * in.density_kg_per_m3 * c.tip_speed * c.tip_speed * rotor.chord_m;
  const double cd0 =
      rotor.profile_drag_delta0 + rotor.profile_drag_delta2 * ct_for_drag * ct_for_drag;
  std::array<double, 3> f{}, m{};
  double torque = 0.0, induced_torque = 0.0, thrust = 0.0;
  std::array<double, 3> res{};
  for (int j = 0; j < npsi; ++j) {
    const double cp = c.cos_psi[j], sp = c.sin_psi[j];
    const double b = beta[0] + beta[1] * cp + beta[2] * sp;
    const double db = -beta[1] * sp + beta[2] * cp;
    const double ddb = -beta[1] * cp - beta[2] * sp;
    const double theta_cyc = in.theta0_rad + in.theta1s_rad * sp + in.theta1c_rad * cp;
    const double ut0 = c.mu_x * sp + c.mu_y * cp;
    const double ur = c.mu_x * cp - c.mu_y * sp;
    const double cb = std::cos(b), sb = std::sin(b);
    double flap_moment = 0.0, fx = 0.0, fy = 0.0, fz = 0.0, tq = 0.0, itq = 0.0;
    for (std::size_t k = 0; k < ne; ++k) {
      const Element& e = c.elements[k];
      const double ut = e.r + ut0;
      const double li = lambda_i[k] * ground_factor * (1.0 + kx * e.r * cp + ky * e.r * sp);
      const double up = li - c.mu_z - e.r * (c.p_bar * sp + c.q_bar * cp) + e.r * db + b * ur;
      const double u2 = ut * ut + up * up;
      const double u = std::sqrt(u2);
      if (u < 1e-12) continue;
      double alpha = theta_cyc + rotor.twist_rad * e.r - std::atan2(up, ut);
      // Reversed flow: the aerofoil sees the wind from its trailing edge.
      while (alpha > 0.5 * kPi) alpha -= kPi;
      while (alpha < -0.5 * kPi) alpha += kPi;
      // Linear lift (Padfield) up to the stall angle; beyond it the lift falls to zero at
      // 90 deg as cos² (only elements next to the reversed-flow circle get there in trim).
      double cl = 0.0;
      if (e.lift) {
        const double aa = std::abs(alpha), as = rotor.stall_angle_rad;
        if (aa <= as) {
          cl = rotor.lift_curve_slope_per_rad * alpha;
        } else {
          const double c = std::cos(0.5 * kPi * (aa - as) / (0.5 * kPi - as));
          cl = std::copysign(rotor.lift_curve_slope_per_rad * as * c * c, alpha);
        }
      }
      double cd = cd0;
      if (c.options->compressibility) {
        cd += DragRise(rotor, u * c.tip_speed / in.speed_of_sound_m_per_s);
      }
      const double qd = q_scale * u2 * e.dr * c.radius;  // dynamic pressure x chord x span
      const double lift = qd * cl, drag = qd * cd;
      const double f_up = (lift * ut - drag * up) / u;
      const double f_back = (lift * up + drag * ut) / u;
      const double r_m = e.r * c.radius;
      flap_moment += f_up * r_m;
      fx += f_up * sb * cp - f_back * sp;
      fy += -f_up * sb * sp - f_back * cp;
      fz += -f_up * cb;
      tq += f_back * r_m;
      itq += (lift * up / u) * r_m;
      out.annulus_dct_dr[k] += f_up * cb / e.dr;
    }
    const double rhs = 2.0 * (c.p_bar * cp - c.q_bar * sp) + flap_moment * c.flap_scale;
    const double resid = ddb + c.lambda_beta2 * b - rhs;
    res[0] += resid;
    res[1] += 2.0 * resid * cp;
    res[2] += 2.0 * resid * sp;
    f[0] += fx;
    f[1] += fy;
    f[2] += fz;
    const double spring = rotor.hub_stiffness_N_m_per_rad * b;
    m[0] += -spring * sp;
    m[1] += -spring * cp;
    torque += tq;
    induced_torque += itq;
    thrust += -fz;
  }
  const double w = nb / npsi;  // Nb blades, azimuth average
  for (int i = 0; i < 3; ++i) {
    out.flap_residual[i] = res[i] / npsi;
    out.force_N[i] = f[i] * w;
  }
  out.moment_N_m = {m[0] * w, m[1] * w, torque * w};
  out.torque_N_m = torque * w;
  out.induced_torque_N_m = induced_torque * w;
  out.thrust_N = thrust * w;
  for (std::size_t k = 0; k < ne; ++k) {
    out.annulus_dct_dr[k] *= w * c.area_ct_scale;
  }
  return out;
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
  if (std::abs(det) < 1e-300) return false;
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

}  // namespace

MainRotorOutput EvaluateMainRotor(const MainRotorModel& rotor, const MainRotorInput& in,
                                  const RotorOptions& options) {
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
  const int npsi = std::max(options.azimuth_stations, 8);
  c.cos_psi.resize(npsi);
  c.sin_psi.resize(npsi);
  for (int j = 0; j < npsi; ++j) {
    const double psi = 2.0 * kPi * j / npsi;
    c.cos_psi[j] = std::cos(psi);
    c.sin_psi[j] = std::sin(psi);
  }
  const int nr = std::max(options.radial_stations, 4);
  const double mu = std::hypot(c.mu_x, c.mu_y);
  const bool uniform = options.inflow == InflowModel::kUniform;

  // Stateless start: hover-like inflow, no flap.
  double ct = 0.005;
  std::array<double, 3> beta{0.0, 0.0, 0.0};
  double lambda_u = SolveMomentum(0.5 * ct, mu, c.mu_z, 0.05);
  double tip_loss_radius = 1.0;
  BuildElements(nr, tip_loss_radius, &c.elements);
  std::vector<double> lambda_i(c.elements.size(), lambda_u);
  double kx = 0.0, ky = 0.0, kg = 1.0, chi = 0.0;
  std::array<std::array<double, 3>, 3> jac{};
  PassResult pass;
  MainRotorOutput out;
  constexpr double kRelax = 0.6;
  const double height = in.hub_height_above_ground_m;
  int it = 0;
  for (; it < 300; ++it) {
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
      if (options.inflow == InflowModel::kDrees) {
        const double s = std::sin(chi);
        kx = s > 1e-9 ? (4.0 / 3.0) * (1.0 - std::cos(chi) - 1.8 * mu * mu) / s : 0.0;
        ky = -2.0 * mu;
      } else {
        kx = std::tan(0.5 * chi);
        ky = 0.0;
      }
    }
    kg = 1.0;
    if (options.ground_effect && height > 0.0) {
      const double ratio = c.radius / (4.0 * height);
      const double vr = std::abs(lam_mean) > 1e-9 ? mu / lam_mean : 1e9;
      kg = 1.0 - ratio * ratio / (1.0 + vr * vr);
      kg = std::max(kg, 0.5);
    }
    pass = Pass(c, beta, lambda_i, kx, ky, kg, ct);
    if (it == 0) {
      // Flap Jacobian by finite differences at fixed inflow (chord Newton after that).
      for (int i = 0; i < 3; ++i) {
        auto bp = beta;
        bp[i] += 1e-5;
        const auto pp = Pass(c, bp, lambda_i, kx, ky, kg, ct);
        for (int r = 0; r < 3; ++r)
          jac[r][i] = (pp.flap_residual[r] - pass.flap_residual[r]) / 1e-5;
      }
    }
    std::array<double, 3> dbeta{};
    if (!Solve3(jac, pass.flap_residual, &dbeta)) break;
    double change = 0.0;
    for (int i = 0; i < 3; ++i) {
      beta[i] -= dbeta[i];
      change = std::max(change, std::abs(dbeta[i]));
    }
    // Inflow update from momentum on the current thrust.
    const double ct_new = pass.thrust_N * c.area_ct_scale;
    change = std::max(change, std::abs(ct_new - ct));
    ct = ct_new;
    if (uniform) {
      const double target = SolveMomentum(0.5 * ct, mu, c.mu_z, lambda_i[0]);
      const double nl = lambda_i[0] + kRelax * (target - lambda_i[0]);
      change = std::max(change, std::abs(nl - lambda_i[0]));
      std::fill(lambda_i.begin(), lambda_i.end(), nl);
    } else {
      for (std::size_t k = 0; k < c.elements.size(); ++k) {
        const double g = pass.annulus_dct_dr[k] / (4.0 * c.elements[k].r);
        const double target = SolveMomentum(g, mu, c.mu_z, lambda_i[k]);
        const double nl = lambda_i[k] + kRelax * (target - lambda_i[k]);
        change = std::max(change, std::abs(nl - lambda_i[k]));
        lambda_i[k] = nl;
      }
    }
    if (options.tip_loss) {
      const double b_new = 1.0 - std::sqrt(2.0 * std::abs(ct)) / rotor.blade_count;
      if (std::abs(b_new - tip_loss_radius) > 0.0) {
        change = std::max(change, std::abs(b_new - tip_loss_radius));
        tip_loss_radius = b_new;
        // Elements change: re-grid and carry the inflow over (same cell count ± 1).
        std::vector<Element> old = c.elements;
        std::vector<double> old_l = lambda_i;
        BuildElements(nr, tip_loss_radius, &c.elements);
        lambda_i.assign(c.elements.size(), 0.0);
        for (std::size_t k = 0; k < c.elements.size(); ++k) {
          std::size_t best = 0;
          for (std::size_t q = 1; q < old.size(); ++q) {
            if (std::abs(old[q].r - c.elements[k].r) < std::abs(old[best].r - c.elements[k].r))
              best = q;
          }
          lambda_i[k] = old_l[best];
        }
      }
    }
    if (change < 1e-13) break;
  }
  out.inner_iterations = it;
  pass = Pass(c, beta, lambda_i, kx, ky, kg, ct);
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
