#pragma once
// hector_mission_report: the ONE writer of mission results (issue 8) — the JSON result document,
// the CSV time history (one row per segment, the same fields as the JSON segments), the
// time-history plots (the paper's figures 12–17 style, through gnuplot) and the text summary
// (the paper's tables 2 and 3). Used by `hector run --in-process` and by service runs alike.
// No DDS, no protobuf.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hector/mission/mission_result.hpp"
#include "hector/mission/payload_range.hpp"
#include "hector/mission/performance.hpp"

namespace hector::mission {

/// The result document. Top-level keys of the issue: mission, converged, iterations, time_s,
/// range_km, fuel_burn_kg, co2_kg, h2o_kg, nox_kg{calibration}, takeoff_fuel_kg, reserve_kg,
/// p_mean_hp, wf_mean_kg_per_s, ei_nox_mean_g_per_kg{calibration, foca}, foca{fuel_burn_kg,
/// nox_kg{…}, re_fuel_burn_pct, re_nox_pct{…}, …}, infeasible (null | object), segments[],
/// provenance{…}; plus status, message, history[], reserve_policy, takeoff_mass_kg, idle_*,
/// engine_count, mean_altitude_m, mean_mach. Every number is one JSON number (booleans of the
/// segments are 0/1, as in the CSV).
nlohmann::json ResultToJson(const MissionResult& result);
/// ResultToJson(result).dump(indent).
std::string WriteJson(const MissionResult& result, int indent = 2);
/// The inverse of ResultToJson (exact: doubles round-trip), so a result that travelled as its
/// JSON document is written by the same writer. Throws hector::ModelError naming the bad key.
MissionResult ResultFromJson(const nlohmann::json& document);

/// The CSV column names (segment fields; per-calibration fields as `name.calibration`).
std::vector<std::string> CsvColumns(const MissionResult& result);
/// Header line plus one row per segment.
std::string WriteCsv(const MissionResult& result);

/// Writes `text` to `path` (creating parent directories); throws hector::ModelError on failure.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

struct PlotOptions {
  std::string format = "svg";       // "svg" | "png"
  std::string gnuplot = "gnuplot";  // executable name (searched in PATH) or path
  int width_px = 900;
  int height_px = 540;
};
/// The gnuplot executable found in PATH (or as given), empty if none.
std::string FindGnuplot(const std::string& name = "gnuplot");
/// Writes the time-history plots into `dir`: power_fuel_flow, power_nox_rate, co2_rate, tet_sfc
/// (versus time), p3_nox_climb and t3_nox_climb (P3 and T3 versus NOx rate in the climb), plus
/// the data and gnuplot script they come from. Returns the image paths. Throws hector::ModelError
/// with an install hint when gnuplot is missing, or when it fails.
std::vector<std::filesystem::path> WritePlots(const MissionResult& result,
                                              const std::filesystem::path& dir,
                                              const PlotOptions& options = {});

/// The performance-curve plots into `dir` (paper figs 7-8 style): fuel_flow (with Vbe and Vbr
/// marked) and specific_range (with Vbr) versus true airspeed, one line per curve, feasible points
/// only; plus their data and gnuplot script. Returns the image paths; throws hector::ModelError as
/// WritePlots does.
std::vector<std::filesystem::path> WritePerformancePlots(const std::vector<PerformanceCurve>& curves,
                                                         const std::filesystem::path& dir,
                                                         const PlotOptions& options = {});

/// Writes hover_ceiling.<format> into `dir`: the OGE and IGE hover ceilings versus gross mass, one
/// pair of lines per ISA deviation, the OGE ceiling with bars from its +-5 % hover-power
/// sensitivity; ceilings without a value are left out. Returns the image path.
std::filesystem::path WriteCeilingPlot(const std::vector<HoverCeiling>& ceilings,
                                       const std::filesystem::path& dir,
                                       const PlotOptions& options = {});

/// The payload-range diagram into `dir` (paper fig. 9 style): payload versus range, one line per
/// study (converged points), its corners marked and named (zero payload, fuel capacity, maximum
/// payload); plus its data and gnuplot script. Returns the image path (payload_range.svg);
/// throws hector::ModelError as WritePlots does.
std::vector<std::filesystem::path> WritePayloadRangePlot(const std::vector<PayloadRange>& studies,
                                                         const std::filesystem::path& dir,
                                                         const PlotOptions& options = {});

/// The text summary: mission totals (the paper's table 2: time, range, fuel, CO2, H2O, NOx per
/// calibration), mean quantities and FOCA comparison (table 3: P_mean, Wf_mean, EI_NOx at P_mean,
/// simplified estimates and relative errors), fuel iterations, infeasibility, services.
std::string FormatSummary(const MissionResult& result);

/// Published results of another tool (the mission document's published_comparisons; methodology
/// §6): a quantity absent from the publication is nullopt.
struct PublishedComparison {
  std::string label, source;
  std::optional<double> time_s, range_km, fuel_burn_kg, co2_kg, h2o_kg, nox_foca_approx_kg,
      nox_foca_lower_rel_pct, nox_foca_upper_rel_pct, p_mean_per_engine_hp,
      wf_mean_per_engine_kg_per_s, ei_nox_mean_foca_approx_g_per_kg,
      ei_nox_mean_foca_lower_g_per_kg, ei_nox_mean_foca_upper_g_per_kg, re_fuel_burn_pct,
      re_nox_foca_approx_pct, re_nox_foca_lower_pct, re_nox_foca_upper_pct,
      idle_power_per_engine_hp, idle_time_fraction;
};

/// The comparison table printed under the summary, headed by the label ("HECTOR (Goulos et al.
/// 2015) — comparison only, not a calibration target"): quantity, hector, published, difference.
std::string FormatComparison(const MissionResult& result, const PublishedComparison& published);

}  // namespace hector::mission
