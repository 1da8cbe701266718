#pragma once
// The writers of a sweep result (study kind sweep-study): the JSON result document (`hector sweep
// --json`, and `hector results JOB --json` for a sweep job), one CSV row per point, and a
// one-screen text summary. Field names of the mission totals are those of `hector run --json`.
#include <nlohmann/json.hpp>
#include <string>

#include "study_job.hpp"

namespace hector::job {

/// {"study", "study_kind", "mission", "axes": [names], "points": [{"index", "label", "values":
/// {<axis name>: value...}, <axis name>: value..., "status", "reason", "iterations",
/// "fuel_burn_kg", "takeoff_fuel_kg", "reserve_kg",
/// "takeoff_mass_kg", "time_s", "range_km", "co2_kg", "h2o_kg", "nox_kg": {data set: kg},
/// "p_mean_hp", "wf_mean_kg_per_s"}...], "converged_points", "provenance": {...}} as text. The
/// axes takeoff_fuel_kg and reserve_kg share their names with mission totals: at the top level of
/// a point those keys are the totals (equal to the axis value for a flown point), the axis value
/// is in "values".
/// (2-space indent, doubles in shortest round-trip form). Throws std::invalid_argument when the
/// result is not a sweep.
std::string WriteSweepJson(const StudyResult& result);

/// A header row, then one row per point: index, the axis values (one column per axis, named
/// axis_<name> for takeoff_fuel_kg and reserve_kg, whose plain names are the totals), status,
/// iterations, the totals (NOx one column per data set, nox_<set>_kg) and the reason (quoted).
std::string WriteSweepCsv(const StudyResult& result);

/// A text table of the points (at most 30 rows: the first 20 and the last 10 of a longer
/// sweep) with the converged count and the fuel-burn range: what `hector sweep` prints.
std::string WriteSweepSummary(const StudyResult& result);

/// The service counters of a study's provenance as its JSON writers print them (wall_time_s, the
/// trim / engine / emissions requests and points, max_trim_requests_in_flight, service_records):
/// one block for the sweep, performance and payload-range documents.
nlohmann::ordered_json StudyCountersJson(const mission::Provenance& provenance);

}  // namespace hector::job
