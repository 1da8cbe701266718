// Airframe, trim equations and Newton solver of hector_trim_core (methodology §2.1).
//
// Airframe: Padfield (2007, §3.3 and App. 4B) fuselage cubic fits in incidence / sideslip at the
// reference speed, scaled by the dynamic-pressure ratio (ρ V²) / (ρ0 Vref²), valid to
// `max_fit_angle_rad` (clamped beyond), plus the calibrated drag area Δf as a drag ½ ρ V Δf
// along the free stream (methodology §2.1); horizontal stabiliser and fin as linear lifting
// surfaces with the setting added to the local flow angle (Padfield §3.3: α_tp = α_0tp +
// atan(w/u); fin β_fn = α_0fn + atan(v/u)), their lift normal to the local flow; main-rotor wash
// on the empennage neglected. Hover download: a downward force `download_fraction` × T on the
// fuselage, fading linearly to zero as the wake skew angle reaches `download_clear_skew_rad`.
// Intake momentum drag (methodology §2.1, only with the engine's ram credit): n ṁ V along the
// free stream at the CG, ṁ the intake mass flow per engine from the aircraft document.
// Trim equations (body axes at the CG, Padfield §4.2): Σ F + m g = m ω × V and
// Σ M = ω × (I ω), with ω = turn rate × (earth vertical in body axes) and V the body velocity
// at zero sideslip whose flight-path angle is the requested one.
#include "hector/trim/trim.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "hector/common/vne.hpp"
#include "hector/common/isa.hpp"
#include "rotor.hpp"
#include "hector/common/units.hpp"

namespace hector::trim {

namespace {

using Vec3 = std::array<double, 3>;
using units::kDegPerRad;

Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 Scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double Cubic(const CubicFit& c, double x) { return c[0] + x * (c[1] + x * (c[2] + x * c[3])); }

/// Angle of attack at zero sideslip for the requested flight-path angle: solves
/// sin γ = cos α sin Θ - sin α cos Φ cos Θ (Etkin; Padfield eq. 4.xx with β = 0) on the branch
/// α ≈ Θ - γ.
double AngleOfAttack(double pitch, double roll, double gamma) {
  const double a = std::sin(pitch);
  const double b = std::cos(roll) * std::cos(pitch);
  const double n = std::hypot(a, b);
  const double d = std::atan2(b, a);
  const double c = std::clamp(std::sin(gamma) / n, -1.0, 1.0);
  return std::acos(c) - d;
}

Vec3 HubPosition(const AircraftModel& ac) {
  return {-ac.main_rotor.hub_aft_of_cg_m, 0.0, -ac.main_rotor.hub_above_cg_m};
}

}  // namespace

bool Options::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  // Upper bounds because requests set these (v1::SolverOptions) and the service has one compute
  // thread: an unbounded cap with an unreachable tolerance would hold it for as long as asked.
  if (max_iterations < 1 || max_iterations > 10000) return fail("max_iterations in 1..10000");
  if (!(max_wall_time_s > 0.0 && max_wall_time_s <= 60.0)) return fail("0 < max_wall_time_s <= 60");
  if (!(tolerance > 0.0)) return fail("tolerance > 0");
  if (!(fd_step_rad > 0.0 && fd_step_rad < 1e-2)) return fail("0 < fd_step_rad < 1e-2");
  if (rotor.radial_stations < 4 || rotor.azimuth_stations < 8) {
    return fail("radial_stations >= 4 and azimuth_stations >= 8");
  }
  return true;
}

std::string Summary::BriefReport() const {
  std::ostringstream s;
  s << (status == Status::kConverged       ? "converged"
        : status == Status::kNoConvergence ? "no convergence"
                                           : "failure")
    << " after " << iterations << " iterations, residual " << final_residual;
  if (!message.empty()) s << ": " << message;
  return s.str();
}

namespace {

Evaluation EvaluateImpl(const AircraftModel& ac, const FlightCondition& fc, const Controls& x,
                        const RotorOptions& ropt, detail::RotorInnerState* inner) {
  Evaluation ev;
  const double m = fc.gross_mass_kg;
  const double g = isa::kGravity_m_per_s2;
  const double rho = fc.density_kg_per_m3;
  const double th = x.pitch_rad, ph = x.roll_rad;
  // Earth vertical (down) in body axes: gravity direction and turn-rate axis.
  const Vec3 down{-std::sin(th), std::sin(ph) * std::cos(th), std::cos(ph) * std::cos(th)};
  ev.gravity_N = Scale(down, m * g);
  const Vec3 omega = Scale(down, fc.turn_rate_rad_per_s);
  ev.body_rates_rad_per_s = omega;
  const double alpha = AngleOfAttack(th, ph, fc.flight_path_angle_rad);
  const double v = fc.airspeed_m_per_s;
  const Vec3 vel{v * std::cos(alpha), 0.0, v * std::sin(alpha)};
  ev.body_velocity_m_per_s = vel;
  ev.angle_of_attack_rad = alpha;

  // ---- Main rotor (shaft axes: tilted forward by the shaft tilt).
  const auto& mr = ac.main_rotor;
  const double gs = mr.shaft_tilt_forward_rad;
  const Vec3 xh{std::cos(gs), 0.0, std::sin(gs)}, yh{0.0, 1.0, 0.0},
      zh{-std::sin(gs), 0.0, std::cos(gs)};
  const Vec3 hub = HubPosition(ac);
  const Vec3 vhub = Add(vel, Cross(omega, hub));
  const double dir = mr.clockwise_seen_from_above ? -1.0 : 1.0;  // mirror to canonical
  detail::MainRotorInput in;
  in.hub_velocity_m_per_s = {Dot(xh, vhub), dir * Dot(yh, vhub), Dot(zh, vhub)};
  in.hub_rates_rad_per_s = {dir * Dot(xh, omega), Dot(yh, omega), dir * Dot(zh, omega)};
  in.theta0_rad = x.theta0_rad;
  in.theta1s_rad = x.theta1s_rad;
  in.theta1c_rad = dir * x.theta1c_rad;
  in.density_kg_per_m3 = rho;
  in.speed_of_sound_m_per_s = fc.speed_of_sound_m_per_s;
  in.hub_height_above_ground_m = fc.height_agl_m + mr.hub_height_above_skids_m;
  const auto ro = detail::EvaluateMainRotor(mr, in, ropt, inner);
  const Vec3 fs{ro.force_N[0], dir * ro.force_N[1], ro.force_N[2]};
  const Vec3 ms{dir * ro.moment_N_m[0], ro.moment_N_m[1], dir * ro.moment_N_m[2]};
  auto to_body = [&](const Vec3& s) {
    return Add(Add(Scale(xh, s[0]), Scale(yh, s[1])), Scale(zh, s[2]));
  };
  ev.main_rotor = {to_body(fs), to_body(ms), hub};
  ev.main_rotor_power_W = ro.power_W;
  ev.main_rotor_thrust_N = ro.thrust_N;
  ev.thrust_coefficient = ro.thrust_coefficient;
  ev.inflow_ratio = ro.mean_inflow_ratio;
  ev.advance_ratio = ro.advance_ratio;
  ev.advancing_tip_mach = ro.advancing_tip_mach;
  ev.flap_rad = {ro.flap_rad[0], ro.flap_rad[1], dir * ro.flap_rad[2]};
  ev.induced_power_W = ro.induced_power_W;
  ev.ideal_induced_power_W = ro.ideal_induced_power_W;
  ev.rotor_inner_iterations = ro.inner_iterations;

  // ---- Hover download on the fuselage (below the hub).
  if (ropt.download && mr.download_fraction > 0.0) {
    const double fade = std::max(0.0, 1.0 - ro.wake_skew_rad / mr.download_clear_skew_rad);
    ev.download = {Scale(down, 0.0), {0.0, 0.0, 0.0}, {hub[0], 0.0, 0.0}};
    ev.download.force_N = to_body({0.0, 0.0, mr.download_fraction * ro.thrust_N * fade});
  } else {
    ev.download.point_m = {hub[0], 0.0, 0.0};
  }

  // ---- Tail rotor: thrust along ±y body.
  const auto& tr = ac.tail_rotor;
  const double side = tr.thrust_to_port ? -1.0 : 1.0;
  const Vec3 trp{hub[0] - tr.aft_of_hub_m, 0.0, -tr.above_cg_m};
  const Vec3 vtr = Add(vel, Cross(omega, trp));
  const auto to = detail::EvaluateTailRotor(tr, x.theta0_tail_rad, side * vtr[1],
                                            std::hypot(vtr[0], vtr[2]), rho, ropt.tip_loss);
  ev.tail_rotor = {{0.0, side * to.thrust_N, 0.0}, {0.0, 0.0, 0.0}, trp};
  ev.tail_rotor_power_W = to.power_W;

  // ---- Fuselage (at the CG).
  const double speed = std::sqrt(Dot(vel, vel));
  ev.fuselage.point_m = {0.0, 0.0, 0.0};
  if (speed > 1e-9) {
    const auto& f = ac.fuselage;
    const double lim = f.max_fit_angle_rad;
    const double af = std::clamp(std::atan2(vel[2], vel[0]), -lim, lim);
    const double bf = std::clamp(std::asin(std::clamp(vel[1] / speed, -1.0, 1.0)), -lim, lim);
    const double qr =
        (rho * speed * speed) /
        (isa::kSeaLevelDensity_kg_per_m3 * f.reference_speed_m_per_s * f.reference_speed_m_per_s);
    Vec3 ff{Cubic(f.x_force_N, af) * qr, Cubic(f.y_force_N, bf) * qr, Cubic(f.z_force_N, af) * qr};
    // Δf: drag along the free stream.
    ff = Add(ff, Scale(vel, -0.5 * rho * speed * ac.delta_drag_area_m2));
    ev.fuselage.force_N = ff;
    ev.fuselage.moment_N_m = {0.0, Cubic(f.pitch_moment_N_m, af) * qr,
                              Cubic(f.yaw_moment_N_m, bf) * qr};
  }

  // ---- Horizontal stabiliser.
  {
    const auto& s = ac.horizontal_stabiliser;
    const Vec3 p{hub[0] - s.aft_of_hub_m, 0.0, -s.above_cg_m};
    const Vec3 vt = Add(vel, Cross(omega, p));
    const double vxz = std::hypot(vt[0], vt[2]);
    ev.stabiliser.point_m = p;
    if (vxz > 1e-9) {
      const double a = s.zero_lift_angle_rad + std::atan2(vt[2], vt[0]);
      const double lift = 0.5 * rho * vxz * vxz * s.area_m2 * s.lift_curve_slope_per_rad * a;
      ev.stabiliser.force_N = {lift * vt[2] / vxz, 0.0, -lift * vt[0] / vxz};
    }
  }
  // ---- Fin.
  {
    const auto& s = ac.fin;
    const Vec3 p{hub[0] - s.aft_of_hub_m, 0.0, -s.above_cg_m};
    const Vec3 vt = Add(vel, Cross(omega, p));
    const double vxy = std::hypot(vt[0], vt[1]);
    ev.fin.point_m = p;
    if (vxy > 1e-9) {
      const double b = s.zero_lift_angle_rad + std::atan2(vt[1], vt[0]);
      const double side_force = -0.5 * rho * vxy * vxy * s.area_m2 * s.lift_curve_slope_per_rad * b;
      ev.fin.force_N = {-side_force * vt[1] / vxy, side_force * vt[0] / vxy, 0.0};
    }
  }

  // ---- Intake momentum drag (with the engine's ram credit): the captured air, ṁ per engine,
  // is brought from the free-stream velocity to rest relative to the aircraft: -n ṁ V along
  // the free stream, at the CG (the intake lies close above it; its moment is neglected).
  ev.intake_momentum.point_m = {0.0, 0.0, 0.0};
  if (ac.power.intake_momentum_drag) {
    const double mdot =
        std::max(ac.power.engine_count, 0) * ac.power.intake_mass_flow_per_engine_kg_per_s;
    ev.intake_momentum.force_N = Scale(vel, -mdot);
  }

  // ---- Equations of steady motion.
  Vec3 force = ev.gravity_N, moment{0.0, 0.0, 0.0};
  for (const Load* l : {&ev.main_rotor, &ev.tail_rotor, &ev.fuselage, &ev.stabiliser, &ev.fin,
                        &ev.download, &ev.intake_momentum}) {
    force = Add(force, l->force_N);
    moment = Add(moment, Add(l->moment_N_m, Cross(l->point_m, l->force_N)));
  }
  const Vec3 inertial = Scale(Cross(omega, vel), m);
  const Vec3 iw{ac.ixx_kg_m2 * omega[0] - ac.ixz_kg_m2 * omega[2], ac.iyy_kg_m2 * omega[1],
                ac.izz_kg_m2 * omega[2] - ac.ixz_kg_m2 * omega[0]};
  const Vec3 gyro = Cross(omega, iw);
  const double fscale = m * g, mscale = m * g * mr.radius_m;
  for (int i = 0; i < 3; ++i) {
    ev.residual[i] = (force[i] - inertial[i]) / fscale;
    ev.residual[3 + i] = (moment[i] - gyro[i]) / mscale;
  }
  return ev;
}

constexpr double kColumnInnerTolerance = 1e-9;

/// The inner (flap + inflow) tolerance of a trial step taken from an iterate whose residual is
/// `rn`: an inexact Newton iteration (Dembo, Eisenstat & Steihaug 1982). A step from far away
/// needs the residual it lands on only to a small fraction of the residual it left (1e-4: the
/// sufficient-decrease test and Broyden's differences see an error four orders below the
/// change), so its inner iteration stops earlier (at most 1e-7). An iterate that converges on an
/// inner solve looser than 1 % of the trim tolerance is evaluated again at kInnerTolerance
/// before it is accepted.
double StepInnerTolerance(double rn) {
  return std::clamp(1e-4 * rn, detail::kInnerTolerance, 1e-7);
}

/// Forward-difference Jacobian at `x` whose residual `r0` and inner rotor state `base` are known:
/// each column's rotor iteration starts from `base` (6 evaluations instead of 7, and few inner
/// passes each).
Eigen::Matrix<double, 6, 6> ForwardJacobian(const AircraftModel& ac, const FlightCondition& fc,
                                            const std::array<double, 6>& x,
                                            const std::array<double, 6>& r0,
                                            const detail::RotorInnerState& base,
                                            const RotorOptions& ropt, double h) {
  Eigen::Matrix<double, 6, 6> j;
  detail::RotorInnerState work;
  for (int c = 0; c < 6; ++c) {
    auto xp = x;
    xp[c] += h;
    work = base;
    // A column needs the inner solution to ~1e-4 of the step only (the iterate itself keeps
    // kInnerTolerance: the final residual and the Broyden differences come from it).
    work.tolerance = kColumnInnerTolerance;
    const auto rp = EvaluateImpl(ac, fc, Controls::FromArray(xp), ropt, &work).residual;
    for (int r = 0; r < 6; ++r) j(r, c) = (rp[r] - r0[r]) / h;
  }
  return j;
}

}  // namespace

Evaluation Evaluate(const AircraftModel& ac, const FlightCondition& fc, const Controls& x,
                    const RotorOptions& ropt) {
  return EvaluateImpl(ac, fc, x, ropt, nullptr);
}

PowerBudget ComputePowerBudget(const AircraftModel& ac, double main_rotor_W, double tail_rotor_W) {
  // Tail drive loss on the tail-rotor power, transmission loss on all transmitted power,
  // accessories on top (methodology §2.1).
  PowerBudget p;
  const auto& b = ac.power;
  p.main_rotor_W = main_rotor_W;
  p.tail_rotor_W = tail_rotor_W;
  p.tail_drive_loss_W =
      tail_rotor_W * b.tail_drive_loss_fraction / (1.0 - b.tail_drive_loss_fraction);
  const double transmitted = main_rotor_W + tail_rotor_W + p.tail_drive_loss_W;
  p.transmission_loss_W =
      transmitted * b.transmission_loss_fraction / (1.0 - b.transmission_loss_fraction);
  p.accessories_W = b.accessory_power_W;
  p.total_W = transmitted + p.transmission_loss_W + p.accessories_W;
  p.per_engine_W = p.total_W / std::max(b.engine_count, 1);
  p.available_W = b.power_available_per_engine_W * b.engine_count;
  p.margin_W = p.available_W - p.total_W;
  return p;
}

std::array<std::array<double, 6>, 6> Jacobian(const AircraftModel& ac, const FlightCondition& fc,
                                              const Controls& x, const RotorOptions& ropt, double h,
                                              bool central) {
  std::array<std::array<double, 6>, 6> j{};
  const auto x0 = x.AsArray();
  const auto r0 = central ? std::array<double, 6>{} : Evaluate(ac, fc, x, ropt).residual;
  for (int c = 0; c < 6; ++c) {
    auto xp = x0;
    xp[c] += h;
    const auto rp = Evaluate(ac, fc, Controls::FromArray(xp), ropt).residual;
    if (central) {
      auto xm = x0;
      xm[c] -= h;
      const auto rm = Evaluate(ac, fc, Controls::FromArray(xm), ropt).residual;
      for (int r = 0; r < 6; ++r) j[r][c] = (rp[r] - rm[r]) / (2.0 * h);
    } else {
      for (int r = 0; r < 6; ++r) j[r][c] = (rp[r] - r0[r]) / h;
    }
  }
  return j;
}

Controls ColdStart(const AircraftModel& ac, const FlightCondition& fc) {
  // Hover blade-element/momentum closed form: CT = (σa/2)(θ0/3 + θtw/4 - λ/2), λ = sqrt(CT/2).
  const auto& mr = ac.main_rotor;
  const double tip = mr.rotor_speed_rad_per_s * mr.radius_m;
  const double area = M_PI * mr.radius_m * mr.radius_m;
  const double ct = fc.gross_mass_kg * isa::kGravity_m_per_s2 /
                    (std::max(fc.density_kg_per_m3, 1e-3) * area * tip * tip);
  const double sigma = mr.blade_count * mr.chord_m / (M_PI * mr.radius_m);
  const double lam = std::sqrt(std::max(ct, 0.0) / 2.0);
  Controls c;
  c.theta0_rad =
      3.0 * (2.0 * ct / (sigma * mr.lift_curve_slope_per_rad) - mr.twist_rad / 4.0 + lam / 2.0);
  c.theta0_tail_rad = 8.0 / kDegPerRad;
  return c;
}

TrimResult Trim(const AircraftModel& ac, const FlightCondition& fc, const Options& opt,
                const std::optional<Controls>& warm_start) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  TrimResult res;
  std::ostringstream reasons;
  std::string why;
  auto invalid = [&](const std::string& m) {
    res.flags |= kFlagInvalidInput;
    res.summary.status = Summary::Status::kFailure;
    res.summary.message = m;
    res.reasons = m;
    return res;
  };
  if (!opt.IsValid(&why)) return invalid("invalid options: " + why);
  if (!(fc.gross_mass_kg > 0.0) || !std::isfinite(fc.gross_mass_kg)) {
    return invalid("gross_mass_kg > 0 required");
  }
  if (!(fc.density_kg_per_m3 > 0.0) || !(fc.speed_of_sound_m_per_s > 0.0)) {
    return invalid("density and speed of sound > 0 required");
  }
  if (!(fc.airspeed_m_per_s >= 0.0) || !std::isfinite(fc.airspeed_m_per_s) ||
      !std::isfinite(fc.flight_path_angle_rad) || !std::isfinite(fc.turn_rate_rad_per_s)) {
    return invalid("airspeed >= 0 and finite flight-path angle and turn rate required");
  }
  if (ac.max_takeoff_mass_kg > 0.0 && fc.gross_mass_kg > ac.max_takeoff_mass_kg) {
    res.flags |= kFlagAboveMaxTakeoffMass;
    reasons << "gross mass " << fc.gross_mass_kg << " kg above MTOW " << ac.max_takeoff_mass_kg
            << " kg\n";
  }
  // VNE as calibrated airspeed (methodology §1), the same rule `hector validate` applies.
  const auto vne = envelope::CheckVne(
      ac.Vne(), fc.airspeed_m_per_s,
      envelope::AmbientFromDensityAndSpeedOfSound(fc.density_kg_per_m3, fc.speed_of_sound_m_per_s),
      fc.gross_mass_kg);
  if (vne.above) {
    res.flags |= kFlagAboveVne;
    reasons << envelope::DescribeVne(ac.Vne(), vne) << "\n";
  }

  std::array<double, 6> x = (warm_start ? *warm_start : ColdStart(ac, fc)).AsArray();
  // Bounds (rad): collective, cyclics, tail collective, pitch, roll.
  constexpr double d = 1.0 / kDegPerRad;
  const std::array<double, 6> lo{-5 * d, -20 * d, -20 * d, -25 * d, -45 * d, -75 * d};
  const std::array<double, 6> hi{35 * d, 20 * d, 20 * d, 40 * d, 45 * d, 75 * d};
  for (int i = 0; i < 6; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  auto norm = [](const std::array<double, 6>& r) {
    double n = 0.0;
    for (double v : r) n = std::max(n, std::abs(v));
    return n;
  };
  // The rotor's inner state travels with the iterate (the request alone fixes the sequence).
  detail::RotorInnerState inner;
  Evaluation ev = EvaluateImpl(ac, fc, Controls::FromArray(x), opt.rotor, &inner);
  double rn = norm(ev.residual);
  int it = 0;
  Summary::Status status = Summary::Status::kNoConvergence;
  std::string message;
  Eigen::Matrix<double, 6, 6> jm;
  bool have_jacobian = false;  // false: (re)compute by differences at the current iterate
  bool broyden_jacobian = false;
  Eigen::Matrix<double, 6, 1> last_dx, last_dr;
  for (;; ++it) {
    if (rn < opt.tolerance && inner.tolerance > 1e-2 * opt.tolerance) {
      // Converged on an inner solve looser than 1 % of the trim tolerance (StepInnerTolerance):
      // the iterate's loads again at the full inner tolerance (a pass or two from its own
      // state), and the test again on them.
      inner.tolerance = detail::kInnerTolerance;
      inner.has_output = false;
      ev = EvaluateImpl(ac, fc, Controls::FromArray(x), opt.rotor, &inner);
      rn = norm(ev.residual);
    }
    if (!std::isfinite(rn)) {
      status = Summary::Status::kFailure;
      message = "residual not finite";
      break;
    }
    if (rn < opt.tolerance) {
      status = Summary::Status::kConverged;
      break;
    }
    if (it >= opt.max_iterations) {
      message = "iteration cap reached";
      break;
    }
    if (std::chrono::duration<double>(Clock::now() - t0).count() > opt.max_wall_time_s) {
      message = "wall-time cap reached";
      break;
    }
    Eigen::Matrix<double, 6, 1> rv;
    for (int r = 0; r < 6; ++r) rv(r) = ev.residual[r];
    if (!have_jacobian) {
      if (opt.central_differences) {
        const auto jac = Jacobian(ac, fc, Controls::FromArray(x), opt.rotor, opt.fd_step_rad, true);
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c) jm(r, c) = jac[r][c];
      } else {
        jm = ForwardJacobian(ac, fc, x, ev.residual, inner, opt.rotor, opt.fd_step_rad);
      }
      have_jacobian = true;
      broyden_jacobian = false;
    } else {
      // Broyden's ("good") rank-1 update with the last step and residual change.
      const double dd = last_dx.squaredNorm();
      if (dd > 0.0) jm += ((last_dr - jm * last_dx) * last_dx.transpose()) / dd;
      broyden_jacobian = true;
    }
    Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(jm);
    if (!lu.isInvertible()) {
      if (broyden_jacobian) {
        have_jacobian = false;
        continue;
      }
      status = Summary::Status::kFailure;
      message = "singular Jacobian";
      break;
    }
    Eigen::Matrix<double, 6, 1> dx = -lu.solve(rv);
    // Step limit: 5 deg on any unknown.
    const double big = dx.cwiseAbs().maxCoeff();
    if (big > 5.0 * d) dx *= 5.0 * d / big;
    // Backtracking on the max residual (damping), projected onto the bounds. A Broyden step that
    // does not reduce the residual at full length is not damped: the Jacobian is refreshed by
    // differences instead.
    double step = 1.0;
    std::array<double, 6> xn{};
    Evaluation en;
    detail::RotorInnerState trial;
    double rnn = 0.0;
    bool accepted = false;
    for (int k = 0; k < 8; ++k) {
      for (int i = 0; i < 6; ++i) xn[i] = std::clamp(x[i] + step * dx(i), lo[i], hi[i]);
      trial = inner;
      trial.tolerance = StepInnerTolerance(rn);
      en = EvaluateImpl(ac, fc, Controls::FromArray(xn), opt.rotor, &trial);
      rnn = norm(en.residual);
      if (std::isfinite(rnn) && rnn < (1.0 - 1e-4 * step) * rn) {
        accepted = true;
        break;
      }
      if (broyden_jacobian) break;
      step *= 0.5;
    }
    if (!accepted && broyden_jacobian) {
      have_jacobian = false;  // retry this iterate with a fresh difference Jacobian
      continue;
    }
    for (int i = 0; i < 6; ++i) {
      last_dx(i) = xn[i] - x[i];
      last_dr(i) = en.residual[i] - ev.residual[i];
    }
    have_jacobian = opt.broyden_updates;
    x = xn;
    ev = en;
    inner = trial;
    rn = rnn;
  }
  res.controls = Controls::FromArray(x);
  res.evaluation = ev;
  res.summary.status = status;
  res.summary.iterations = it;
  res.summary.final_residual = rn;
  res.summary.message = message;
  res.power = ComputePowerBudget(ac, ev.main_rotor_power_W, ev.tail_rotor_power_W);
  if (status != Summary::Status::kConverged) {
    res.flags |= kFlagNoConvergence;
    reasons << "trim did not converge: " << res.summary.BriefReport() << "\n";
  }
  if (res.power.margin_W < 0.0) {
    res.flags |= kFlagPowerAboveAvailable;
    reasons << "total shaft power " << res.power.total_W / 1e3 << " kW above available "
            << res.power.available_W / 1e3 << " kW\n";
  }
  if (ev.advancing_tip_mach >= 1.0) {
    res.flags |= kFlagAdvancingTipSupersonic;
    reasons << "advancing-tip Mach " << ev.advancing_tip_mach << " >= 1\n";
  }
  res.reasons = reasons.str();
  return res;
}

AircraftModel Mirrored(const AircraftModel& ac) {
  AircraftModel m = ac;
  m.main_rotor.clockwise_seen_from_above = !ac.main_rotor.clockwise_seen_from_above;
  m.tail_rotor.thrust_to_port = !ac.tail_rotor.thrust_to_port;
  m.fin.zero_lift_angle_rad = -ac.fin.zero_lift_angle_rad;
  // Mirror in the x–z plane: Ixz is unchanged; the sideslip fits change sign with odd terms.
  for (auto* c : {&m.fuselage.y_force_N, &m.fuselage.yaw_moment_N_m}) {
    (*c)[0] = -(*c)[0];
    (*c)[2] = -(*c)[2];
  }
  return m;
}

}  // namespace hector::trim
