#pragma once
// Combustor and calibration documents (hector.doc.Combustor, hector.doc.CombustorCalibration,
// protobuf text format) -> hector::emissions::CombustorModel. Models travel as data: Resolve*
// produces ONE self-contained text (hector.doc.ResolvedCombustor: combustor + calibration + the
// thermo text inlined) whose SHA-256 is the model's identity; ParseResolvedCombustor reads it back
// (the emissions service). Diagnostics carry file:line:column, field, value and rule; nothing
// throws for a bad document.
#include <optional>
#include <string>

#include "hector/config/diagnostic.hpp"
#include "hector/emissions/reactor_chain.hpp"

namespace hector::emissions {

struct LoadedCombustor {
  std::optional<CombustorModel> model;
  config::Diagnostics diagnostics;
  /// The resolved text (hector.doc.ResolvedCombustor) and its SHA-256 (hex).
  std::string resolved_text;
  std::string sha256;
  /// The calibration's target and data set (empty / 0 without a calibration).
  std::string data_set;
  double target_ei_nox_g_per_kg = 0.0;
  bool ok() const { return model.has_value() && !config::HasErrors(diagnostics); }
};

/// Loads a combustor document and, if `calibration_path` is not empty, its calibration; reads
/// the thermo file the combustor names (relative to it), validates everything, and resolves.
LoadedCombustor LoadCombustor(const std::string& combustor_path,
                              const std::string& calibration_path = "");

/// Parses a resolved text (as produced by LoadCombustor); `name` names it in messages.
LoadedCombustor ParseResolvedCombustor(const std::string& name, const std::string& text);

/// The inlet state a calibration was made at (and where it came from).
struct CalibrationInlet {
  ChainInlet inlet;
  std::string source;
};

/// Text of a calibration document (hector.doc.CombustorCalibration) for `combustor_path`
/// written relative to `out_path`'s directory.
std::string CalibrationDocumentText(const std::string& combustor_path, const std::string& out_path,
                                    const std::string& combustor_name, const std::string& data_set,
                                    double volume_scale, double target_ei_g_per_kg,
                                    const std::string& target_source, const CalibrationInlet& at,
                                    double achieved_ei_g_per_kg);

}  // namespace hector::emissions
