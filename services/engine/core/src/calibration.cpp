#include "hector/engine/calibration.hpp"

#include <algorithm>
#include <cmath>

#include "hector/common/errors.hpp"

namespace hector::engine {

namespace {
bool Residuals(EngineDefinition d, double bypass, double scale, const CalibrationTargets& t,
               double r[2], EngineModel* model) {
  d.calibration.bypass_fraction = bypass;
  d.calibration.efficiency_scale = scale;
  try {
    auto m = DesignEngine(d);
    const auto& s = m.design;
    r[0] = s.shaft_power_W / t.shaft_power_W - 1.0;
    r[1] = (s.fuel_flow_kg_per_s / s.shaft_power_W) / t.sfc_kg_per_J - 1.0;
    if (model != nullptr) *model = std::move(m);
    return std::isfinite(r[0]) && std::isfinite(r[1]);
  } catch (const ModelError&) {
    return false;
  }
}
}  // namespace

CalibrationResult Calibrate(const EngineDefinition& definition, const CalibrationTargets& t) {
  definition.Validate();
  if (!(t.shaft_power_W > 0.0 && t.sfc_kg_per_J > 0.0)) {
    throw ModelError("engine calibration", "targets", "power/SFC", "both > 0");
  }
  CalibrationResult out;
  double x[2] = {definition.calibration.bypass_fraction, definition.calibration.efficiency_scale};
  // Start inside the bounds (the knobs must end there; the Newton path may leave them slightly).
  x[0] = std::clamp(x[0], t.bypass_min, t.bypass_max);
  x[1] = std::clamp(x[1], t.scale_min, t.scale_max);
  double r[2];
  if (!Residuals(definition, x[0], x[1], t, r, nullptr)) {
    out.summary.status = Summary::Status::kFailure;
    out.summary.message = "the starting knobs give no design point";
    return out;
  }
  int it = 0;
  for (; it < t.max_iterations; ++it) {
    const double norm = std::max(std::abs(r[0]), std::abs(r[1]));
    out.summary.final_residual = norm;
    if (norm <= t.tolerance) break;
    double j[2][2];
    for (int k = 0; k < 2; ++k) {
      double xp[2] = {x[0], x[1]};
      const double h = 1e-7;
      xp[k] += h;
      double rp[2];
      if (!Residuals(definition, xp[0], xp[1], t, rp, nullptr)) {
        out.summary.status = Summary::Status::kFailure;
        out.summary.message = "design point not evaluable near the knobs";
        return out;
      }
      j[0][k] = (rp[0] - r[0]) / h;
      j[1][k] = (rp[1] - r[1]) / h;
    }
    const double det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    if (!(std::abs(det) > 0.0)) {
      out.summary.status = Summary::Status::kFailure;
      out.summary.message = "singular calibration Jacobian";
      return out;
    }
    double dx[2] = {-(j[1][1] * r[0] - j[0][1] * r[1]) / det,
                    -(-j[1][0] * r[0] + j[0][0] * r[1]) / det};
    double alpha = 1.0;
    bool ok = false;
    for (int ls = 0; ls < 10; ++ls) {
      double xt[2] = {x[0] + alpha * dx[0], x[1] + alpha * dx[1]};
      double rt[2];
      if (Residuals(definition, xt[0], xt[1], t, rt, nullptr) &&
          std::max(std::abs(rt[0]), std::abs(rt[1])) < norm) {
        x[0] = xt[0];
        x[1] = xt[1];
        r[0] = rt[0];
        r[1] = rt[1];
        ok = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!ok) break;
  }
  out.summary.iterations = it;
  out.summary.final_residual = std::max(std::abs(r[0]), std::abs(r[1]));
  out.knobs = definition.calibration;
  out.knobs.bypass_fraction = x[0];
  out.knobs.efficiency_scale = x[1];
  Residuals(definition, x[0], x[1], t, r, &out.model);
  out.inside_bounds = x[0] >= t.bypass_min && x[0] <= t.bypass_max && x[1] >= t.scale_min &&
                      x[1] <= t.scale_max;
  if (out.summary.final_residual <= t.tolerance * 10.0) {
    out.summary.status = Summary::Status::kConverged;
    out.summary.message = out.inside_bounds ? "calibrated inside the methodology bounds"
                                            : "calibrated, but a knob is outside its bounds";
  } else {
    out.summary.status = Summary::Status::kNoConvergence;
    out.summary.message = "calibration did not reach the targets";
  }
  return out;
}

}  // namespace hector::engine
