#pragma once
// The equilibrium solver caps a request may set (v1::SolverOptions), shared by the emissions and
// equilibrium adapters. Bounded on purpose: hector-emissions has one compute thread, and before
// these bounds a request with max_iterations 9175040 and tolerance 2e-289 (found by
// tests/fuzz/requests_fuzz.cpp) held it for 10 s per point — with 2^32 - 1 iterations for hours —
// since a tolerance below double precision is never met and only the iteration cap ends the solve.
#include <cstdint>
#include <string>

#include "hector/common/input_check.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "hector_common.h"

namespace hector::emissions {

/// The largest iteration cap a request may ask for (the default is 200; CEA converges in < 50).
inline constexpr std::uint32_t kMaxRequestIterations = 1000;
/// The smallest composition tolerance a request may ask for: near double precision for the
/// mole-number corrections, so a tighter one could only exhaust the iteration cap.
inline constexpr double kMinRequestTolerance = 1e-12;

/// Applies `in` to `out` (0 keeps the default); false with the input-rule message
/// ("options.max_iterations: value … violates: …") when a cap is outside its bounds.
inline bool ApplySolverOptions(const v1::SolverOptions& in, EquilibriumOptions* out, std::string* why) {
  InputCheck check("options");
  check.Check(in.max_iterations() <= kMaxRequestIterations, "max_iterations",
              static_cast<double>(in.max_iterations()),
              "0 (the default) or 1 <= max_iterations <= " + std::to_string(kMaxRequestIterations));
  check.Check(in.tolerance() == 0.0 || (in.tolerance() >= kMinRequestTolerance && in.tolerance() < 1e-2),
              "tolerance", in.tolerance(), "0 (the default) or 1e-12 <= tolerance < 1e-2");
  if (!check.ok()) {
    *why = check.Joined();
    return false;
  }
  if (in.max_iterations() > 0) out->max_iterations = static_cast<int>(in.max_iterations());
  if (in.tolerance() > 0.0) out->composition_tolerance = in.tolerance();
  return true;
}

}  // namespace hector::emissions
