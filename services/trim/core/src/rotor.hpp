#pragma once
// Internal: main- and tail-rotor models of hector_trim_core (see rotor.cpp for the sources).
#include <array>
#include <vector>

#include "hector/trim/aircraft_model.hpp"
#include "hector/trim/trim.hpp"

namespace hector::trim::detail {

/// Main-rotor inputs in *canonical* shaft axes: x forward along the shaft-normal plane, y
/// starboard, z down the shaft, for a rotor turning anticlockwise seen from above. A clockwise
/// rotor is computed as the mirror image (y, p, r and θ1c change sign on the way in; Y, L, N on
/// the way out).
struct MainRotorInput {
  std::array<double, 3> hub_velocity_m_per_s{};  // hub velocity relative to the air
  std::array<double, 3> hub_rates_rad_per_s{};   // p, q, r of the shaft axes
  double theta0_rad = 0.0, theta1s_rad = 0.0, theta1c_rad = 0.0;
  double density_kg_per_m3 = 1.225;
  double speed_of_sound_m_per_s = 340.294;
  double hub_height_above_ground_m = 1.0e4;
};

struct MainRotorOutput {
  std::array<double, 3> force_N{};     // on the airframe at the hub, canonical shaft axes
  std::array<double, 3> moment_N_m{};  // about the hub, canonical shaft axes
  double power_W = 0.0;
  double thrust_N = 0.0;  // along -z of the shaft
  double thrust_coefficient = 0.0;
  double mean_inflow_ratio = 0.0;  // λ = λi - μz (positive down through the disc)
  double advance_ratio = 0.0;
  double advancing_tip_mach = 0.0;
  double wake_skew_rad = 0.0;
  std::array<double, 3> flap_rad{};  // β0, β1c, β1s
  double induced_power_W = 0.0;
  double ideal_induced_power_W = 0.0;
  int inner_iterations = 0;
};

/// The inner (flap + inflow) solution of one main-rotor evaluation. Passed back in, it is the
/// starting point of the next evaluation's inner iteration — only within one trim solve (the
/// Newton's finite-difference columns and trial steps start from their base point), so a request
/// still determines its result bit for bit. The converged loads do not depend on it beyond the
/// inner tolerance (1e-13).
/// Convergence of the inner iteration (largest change of β, λi, CT or the tip-loss radius).
constexpr double kInnerTolerance = 1e-12;

struct RotorInnerState {
  bool valid = false;
  std::array<double, 3> beta{};
  double ct = 0.0;
  double tip_loss_radius = 1.0;
  std::vector<double> lambda_i;  // per radial element
  double tolerance = kInnerTolerance;
  // The last evaluation: an identical input (a column of the trim Jacobian that does not touch
  // the main rotor, e.g. the tail-rotor collective) returns it without a pass.
  bool has_output = false;
  MainRotorInput input;
  MainRotorOutput output;
};

MainRotorOutput EvaluateMainRotor(const MainRotorModel& rotor, const MainRotorInput& in,
                                  const RotorOptions& options, RotorInnerState* state = nullptr);

struct TailRotorOutput {
  double thrust_N = 0.0;  // along the thrust side
  double power_W = 0.0;
  double thrust_coefficient = 0.0;
  double inflow_ratio = 0.0;
};

/// Uniform-inflow tail rotor (closed-form blade element + Glauert momentum, Padfield 2007 §3.2.3
/// / Bramwell): `normal_velocity_m_per_s` is the hub velocity along the thrust direction,
/// `inplane_speed_m_per_s` the speed in the disc plane.
TailRotorOutput EvaluateTailRotor(const TailRotorModel& rotor, double theta0_rad,
                                  double normal_velocity_m_per_s, double inplane_speed_m_per_s,
                                  double density_kg_per_m3, bool tip_loss);

}  // namespace hector::trim::detail
