#pragma once
// Design-point calibration (methodology §3.2): solves the combustor bypass/cooling fraction and
// the common efficiency scale so that the design point reproduces the published shaft power and
// SFC exactly at the given TET, flow and pressure ratios. The re-entry point and the intake
// recovery are kept as given. Nothing acts on fuel flow, SFC, LHV, power or eta_b.
#include "hector/engine/engine_model.hpp"
#include "hector/engine/off_design.hpp"

namespace hector::engine {

struct CalibrationTargets {
  double shaft_power_W = 0.0;
  double sfc_kg_per_J = 0.0;
  // Methodology §3.2 bounds.
  double bypass_min = 0.0, bypass_max = 0.20;
  double scale_min = 0.92, scale_max = 1.00;
  int max_iterations = 50;
  double tolerance = 1e-12;   // relative, on power and SFC
};

struct CalibrationResult {
  Summary summary;
  Calibration knobs;
  bool inside_bounds = false;
  EngineModel model;          // designed with the knobs
};

/// 2-D Newton (forward differences, step halving) on (bypass_fraction, efficiency_scale) from the
/// definition's current knobs. Throws hector::ModelError only for an invalid definition.
CalibrationResult Calibrate(const EngineDefinition& definition, const CalibrationTargets& targets);

}  // namespace hector::engine
