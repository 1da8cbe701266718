#include "hector/mission/level_flight.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "hector/common/isa.hpp"
#include "hector/mission/mission_runner.hpp"

namespace hector::mission {

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

bool ParseFinite(const std::string& s, double& v) {
  std::istringstream in(s);
  in >> v;
  return !in.fail() && (in.eof() || (in >> std::ws).eof()) && std::isfinite(v);
}

/// A flight point as a segment (what MakeTrimQuery and MakeEngineQuery read).
Segment AsSegment(const FlightPointQuery& p) {
  Segment s;
  s.airspeed_m_per_s = p.airspeed_m_per_s;
  s.climb_rate_m_per_s = p.climb_rate_m_per_s;
  s.altitude_msl_m = p.altitude_m;
  s.altitude_agl_m = p.height_agl_m;
  s.intake_mach =
      p.airspeed_m_per_s / isa::AtGeometric(p.altitude_m, p.isa_dev_K).speed_of_sound_m_per_s;
  return s;
}

}  // namespace

std::optional<std::vector<FuelFlowReferencePoint>> ReadFuelFlowReference(const std::string& path,
                                                                         std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot be read";
    return std::nullopt;
  }
  std::vector<FuelFlowReferencePoint> points;
  std::string line;
  int n = 0;
  int col_v = -1, col_f = -1;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto cells = SplitCsv(line);
    if (col_v < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "airspeed_kt") col_v = static_cast<int>(i);
        if (cells[i] == "fuel_flow_kg_per_h") col_f = static_cast<int>(i);
      }
      if (col_v < 0 || col_f < 0) {
        error = path + ":" + std::to_string(n) +
                ": header: the columns airspeed_kt and fuel_flow_kg_per_h are required (found '" +
                line + "')";
        return std::nullopt;
      }
      continue;
    }
    const auto where = path + ":" + std::to_string(n) + ": ";
    if (static_cast<int>(cells.size()) <= std::max(col_v, col_f)) {
      error = where + "row has " + std::to_string(cells.size()) + " cells, the header names " +
              std::to_string(std::max(col_v, col_f) + 1);
      return std::nullopt;
    }
    FuelFlowReferencePoint p;
    p.line = n;
    if (!ParseFinite(cells[col_v], p.airspeed_kt) || p.airspeed_kt < 0.0) {
      error = where + "airspeed_kt: '" + cells[col_v] + "' must be a finite number >= 0";
      return std::nullopt;
    }
    if (!ParseFinite(cells[col_f], p.fuel_flow_kg_per_h) || !(p.fuel_flow_kg_per_h > 0.0)) {
      error = where + "fuel_flow_kg_per_h: '" + cells[col_f] + "' must be a finite number > 0";
      return std::nullopt;
    }
    if (!points.empty() && !(p.airspeed_kt > points.back().airspeed_kt)) {
      error = where + "airspeed_kt: " + cells[col_v] + " must be above the previous row's " +
              std::to_string(points.back().airspeed_kt);
      return std::nullopt;
    }
    points.push_back(p);
  }
  if (points.empty()) {
    error = path + ": no data rows";
    return std::nullopt;
  }
  return points;
}

double PerEnginePower_W(const TrimAnswer& trim, int engine_count) {
  if (!trim.engine_power_W.empty()) {
    double sum = 0.0;
    for (double p : trim.engine_power_W) sum += p;
    return sum / static_cast<double>(trim.engine_power_W.size());
  }
  return trim.total_power_W / static_cast<double>(engine_count);
}

std::vector<FlightPointAnswer> TrimFlightPoints(TrimPort& trim, int engine_count,
                                                const std::vector<FlightPointQuery>& points) {
  std::vector<FlightPointAnswer> out(points.size());
  if (points.empty()) return out;
  // Each point as a segment, so the requests come from the loop's own MakeTrimQuery (flight
  // Mach = TAS / a at the point's ambient state, as the segmenter sets it).
  std::vector<TrimQuery> tq;
  tq.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto s = AsSegment(points[i]);
    out[i].mach = s.intake_mach;
    tq.push_back(MakeTrimQuery(s, points[i].gross_mass_kg, points[i].isa_dev_K, {}));
  }
  auto trims = trim.Submit(std::move(tq)).get();
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& a = out[i];
    if (i >= trims.size()) {
      a.message = "trim: no answer";
      continue;
    }
    a.trim = std::move(trims[i]);
    if (!a.trim.ok || !a.trim.converged) {
      a.message = "trim " + std::string(a.trim.ok ? "did not converge" : "failed") +
                  (a.trim.message.empty() ? "" : ": " + a.trim.message);
      continue;
    }
    a.per_engine_power_W = PerEnginePower_W(a.trim, engine_count);
  }
  return out;
}

std::vector<FlightPointAnswer> EvaluateFlightPoints(TrimPort& trim, EnginePort& engine, int engine_count,
                                                    const std::vector<FlightPointQuery>& points) {
  auto out = TrimFlightPoints(trim, engine_count, points);
  std::vector<EngineQuery> eq;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& a = out[i];
    if (!a.trim.ok || !a.trim.converged) continue;
    eq.push_back(MakeEngineQuery(AsSegment(points[i]), a.per_engine_power_W, points[i].isa_dev_K, {}));
    index.push_back(i);
  }
  if (eq.empty()) return out;
  auto engines = engine.Submit(std::move(eq)).get();
  for (std::size_t j = 0; j < index.size(); ++j) {
    auto& a = out[index[j]];
    if (j >= engines.size()) {
      a.message = "engine: no answer";
      continue;
    }
    a.engine = std::move(engines[j]);
    if (!a.engine.ok || !a.engine.converged) {
      a.message = "engine " + std::string(a.engine.ok ? "did not converge" : "failed") +
                  (a.engine.message.empty() ? "" : ": " + a.engine.message);
      continue;
    }
    a.fuel_flow_kg_per_s = engine_count * a.engine.fuel_flow_kg_per_s;
    a.ok = true;
    if (!a.trim.message.empty()) a.message = a.trim.message;
  }
  return out;
}

}  // namespace hector::mission
