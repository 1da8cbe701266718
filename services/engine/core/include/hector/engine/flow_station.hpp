#pragma once
// A gas-path flow station: mass flow, total pressure, total temperature and fuel-air ratio, with
// its total enthalpy and isentropic temperature from the Walsh & Fletcher gas properties
// (gas_properties.hpp; W&F 2004, chapter 3).

#include "hector/engine/gas_properties.hpp"

namespace hector::engine {

/// Total (stagnation) state of the flow at one station. FAR is kg fuel per kg dry air.
struct FlowStation {
  double W_kg_per_s = 0.0;
  double Pt_Pa = 0.0;
  double Tt_K = 0.0;
  double FAR = 0.0;

  /// Specific total enthalpy on the W&F datum, J/kg.
  double TotalEnthalpy_J_per_kg() const { return Enthalpy_J_per_kg(Tt_K, FAR); }
  /// Total enthalpy flow W·ht, W.
  double TotalEnthalpyFlow_W() const { return W_kg_per_s * TotalEnthalpy_J_per_kg(); }
  /// Specific heat at the total temperature, J/(kg K).
  double Cp_J_per_kg_K() const { return engine::Cp_J_per_kg_K(Tt_K, FAR); }
  /// W&F entropy function at the total temperature, J/(kg K).
  double EntropyFunction_J_per_kg_K() const {
    return engine::EntropyFunction_J_per_kg_K(Tt_K, FAR);
  }
};

/// Total temperature after an isentropic change of total pressure by `pressure_ratio`
/// (P_out/P_in) from `in`, at the station's FAR (Newton on the entropy function).
IsentropicResult IsentropicTemperature(const FlowStation& in, double pressure_ratio,
                                       const IsentropicOptions& options = {});

}  // namespace hector::engine
