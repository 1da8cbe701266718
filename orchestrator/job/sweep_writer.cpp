#include "sweep_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hector/config/checker.hpp"

namespace hector::job {

namespace {

using Json = nlohmann::ordered_json;

const SweepResult& SweepOf(const StudyResult& result) {
  if (!result.sweep) {
    throw std::invalid_argument("the study result " + result.name + " is a " + result.kind +
                                ", not a sweep");
  }
  return *result.sweep;
}

/// Every NOx data set of any point, sorted.
std::set<std::string> DataSets(const SweepResult& s) {
  std::set<std::string> sets;
  for (const auto& p : s.points) {
    for (const auto& [k, v] : p.nox_kg) sets.insert(k);
  }
  return sets;
}

/// Axis names that are also names of mission totals (the totals keep the plain name).
bool IsTotalName(const std::string& axis) {
  return axis == "takeoff_fuel_kg" || axis == "reserve_kg";
}

std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += (c == '\n' ? ' ' : c);
  }
  return out + "\"";
}

}  // namespace

std::string WriteSweepJson(const StudyResult& result) {
  const auto& s = SweepOf(result);
  Json out;
  out["study"] = result.name;
  out["study_kind"] = result.kind;
  out["mission"] = s.mission;
  out["axes"] = s.axes;
  out["points"] = Json::array();
  int converged = 0;
  for (const auto& p : s.points) {
    Json q;
    q["index"] = p.index;
    q["label"] = SweepPointLabel(s.axes, p.values);
    q["values"] = Json::object();
    for (std::size_t k = 0; k < s.axes.size() && k < p.values.size(); ++k) {
      q["values"][s.axes[k]] = p.values[k];
      if (!IsTotalName(s.axes[k])) q[s.axes[k]] = p.values[k];  // else the total of that name
    }
    q["status"] = p.status;
    q["reason"] = p.reason;
    q["iterations"] = p.iterations;
    q["fuel_burn_kg"] = p.fuel_burn_kg;
    q["takeoff_fuel_kg"] = p.takeoff_fuel_kg;
    q["reserve_kg"] = p.reserve_kg;
    q["takeoff_mass_kg"] = p.takeoff_mass_kg;
    q["time_s"] = p.time_s;
    q["range_km"] = p.range_km;
    q["co2_kg"] = p.co2_kg;
    q["h2o_kg"] = p.h2o_kg;
    q["nox_kg"] = Json::object();
    for (const auto& [k, v] : p.nox_kg) q["nox_kg"][k] = v;
    q["p_mean_hp"] = p.p_mean_hp;
    q["wf_mean_kg_per_s"] = p.wf_mean_kg_per_s;
    out["points"].push_back(q);
    if (p.status == "converged") ++converged;
  }
  out["converged_points"] = converged;
  const auto& prov = result.provenance;
  Json pj;
  pj["models"] = prov.models;
  for (const auto& [k, v] : prov.strings) pj[k] = v;
  for (const auto& [k, v] : prov.numbers) pj[k] = v;
  pj["tolerance"] = prov.tolerance;
  const auto counters = StudyCountersJson(prov);  // kept alive: items() refers into it
  for (const auto& [k, v] : counters.items()) pj[k] = v;
  out["provenance"] = pj;
  return out.dump(2) + "\n";
}

std::string WriteSweepCsv(const StudyResult& result) {
  const auto& s = SweepOf(result);
  const auto sets = DataSets(s);
  std::ostringstream csv;
  csv << "index";
  for (const auto& a : s.axes) csv << "," << (IsTotalName(a) ? "axis_" + a : a);
  csv << ",status,iterations,fuel_burn_kg,takeoff_fuel_kg,reserve_kg,takeoff_mass_kg,time_s,range_"
         "km,"
         "co2_kg,h2o_kg";
  for (const auto& d : sets) csv << ",nox_" << d << "_kg";
  csv << ",p_mean_hp,wf_mean_kg_per_s,reason\n";
  auto f = [](double v) { return config::FormatValue(v); };
  for (const auto& p : s.points) {
    csv << p.index;
    for (double v : p.values) csv << "," << f(v);
    csv << "," << p.status << "," << p.iterations << "," << f(p.fuel_burn_kg) << ","
        << f(p.takeoff_fuel_kg) << "," << f(p.reserve_kg) << "," << f(p.takeoff_mass_kg) << ","
        << f(p.time_s) << "," << f(p.range_km) << "," << f(p.co2_kg) << "," << f(p.h2o_kg);
    for (const auto& d : sets) {
      const auto it = p.nox_kg.find(d);
      csv << "," << (it == p.nox_kg.end() ? "" : f(it->second));
    }
    csv << "," << f(p.p_mean_hp) << "," << f(p.wf_mean_kg_per_s) << "," << Quote(p.reason) << "\n";
  }
  return csv.str();
}

std::string WriteSweepSummary(const StudyResult& result) {
  const auto& s = SweepOf(result);
  const auto sets = DataSets(s);
  const std::string nox = sets.empty() ? "" : *sets.begin();
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "sweep %s of mission %s: %zu points over %zu axes%s%s%s\n",
                result.name.c_str(), s.mission.c_str(), s.points.size(), s.axes.size(),
                nox.empty() ? "" : " (NOx: ", nox.c_str(), nox.empty() ? "" : ")");
  out += line;
  std::string head;
  std::vector<int> widths;
  for (const auto& a : s.axes) {
    widths.push_back(std::max<int>(8, static_cast<int>(a.size())));
    std::snprintf(line, sizeof line, " %*s", widths.back(), a.c_str());
    head += line;
  }
  std::snprintf(line, sizeof line, "%6s%s %-14s %9s %9s %7s %9s %10s %4s\n", "index", head.c_str(),
                "status", "burn_kg", "TOF_kg", "time_s", "range_km", "NOx_g", "its");
  out += line;
  int converged = 0;
  double lo = 0.0, hi = 0.0;
  bool any = false;
  const std::size_t n = s.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = s.points[i];
    if (p.status == "converged") {
      ++converged;
      lo = any ? std::min(lo, p.fuel_burn_kg) : p.fuel_burn_kg;
      hi = any ? std::max(hi, p.fuel_burn_kg) : p.fuel_burn_kg;
      any = true;
    }
    if (n > 30 && i == 20) {
      std::snprintf(line, sizeof line,
                    "%6s ... %zu more points (the JSON and CSV list every one)\n", "", n - 30);
      out += line;
    }
    if (n > 30 && i >= 20 && i < n - 10) continue;
    std::string vals;
    for (std::size_t k = 0; k < p.values.size(); ++k) {
      std::snprintf(line, sizeof line, " %*s", k < widths.size() ? widths[k] : 8,
                    config::FormatValue(p.values[k]).c_str());
      vals += line;
    }
    const auto it = p.nox_kg.find(nox);
    std::snprintf(line, sizeof line, "%6llu%s %-14s %9.3f %9.3f %7.0f %9.2f %10.1f %4d%s%s\n",
                  static_cast<unsigned long long>(p.index), vals.c_str(), p.status.c_str(),
                  p.fuel_burn_kg, p.takeoff_fuel_kg, p.time_s, p.range_km,
                  it == p.nox_kg.end() ? 0.0 : it->second * 1000.0, p.iterations,
                  p.reason.empty() ? "" : "  ", p.reason.substr(0, 80).c_str());
    out += line;
  }
  if (any) {
    std::snprintf(line, sizeof line, "%d of %zu converged; fuel burn %.3f to %.3f kg; %.2f s\n",
                  converged, n, lo, hi, result.provenance.wall_time_s);
  } else {
    std::snprintf(line, sizeof line, "0 of %zu converged; %.2f s\n", n,
                  result.provenance.wall_time_s);
  }
  out += line;
  return out;
}

Json StudyCountersJson(const mission::Provenance& prov) {
  Json pj;
  pj["wall_time_s"] = prov.wall_time_s;
  pj["trim_requests"] = prov.trim_counters.requests;
  pj["trim_points"] = prov.trim_counters.points;
  pj["engine_requests"] = prov.engine_counters.requests;
  pj["engine_points"] = prov.engine_counters.points;
  pj["emissions_requests"] = prov.emissions_counters.requests;
  pj["emissions_points"] = prov.emissions_counters.points;
  pj["max_trim_requests_in_flight"] = prov.trim_counters.max_in_flight;
  pj["service_records"] = Json::array();
  for (const auto& sr : prov.services) {
    pj["service_records"].push_back({{"service", sr.service},
                                     {"instance_id", sr.instance_id},
                                     {"requests", sr.requests},
                                     {"points", sr.points}});
  }
  return pj;
}

}  // namespace hector::job
