#include "study_validators.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include "hector/config/document.hpp"
#include "hector/config/mass_model.hpp"
#include "hector/config/sweep.hpp"
#include "hector/proto/mission.pb.h"
#include "hector/proto/aircraft.pb.h"
#include "hector/proto/study.pb.h"

namespace hector::config {

std::optional<doc::Aircraft> LoadReferencedAircraft(const std::string& aircraft,
                                                    const std::string& referrer, Checker& c) {
  const auto path = (std::filesystem::path(c.file()).parent_path() / aircraft).lexically_normal();
  auto doc = LoadDocument(path.string());
  std::string problem;
  if (!doc.ok()) {
    for (const auto& d : doc.diagnostics) {
      if (d.severity == Diagnostic::Severity::kError) {
        problem = d.ToString();
        break;
      }
    }
  } else if (doc.type_name != doc::Aircraft::descriptor()->full_name()) {
    problem = path.string() + " is a " + doc.type_name;
  }
  c.Check(problem.empty(), "aircraft", "\"" + aircraft + "\"",
          "an aircraft document (hector.doc.Aircraft, path relative to the " + referrer +
              " file) that loads without errors: " + problem);
  if (!problem.empty()) return std::nullopt;
  return dynamic_cast<const doc::Aircraft&>(*doc.message);
}

namespace {

/// The study's aircraft: LoadReferencedAircraft, plus an error at `aircraft` when it is missing
/// or has no engine document.
std::optional<doc::Aircraft> LoadStudyAircraft(const std::string& aircraft, Checker& c) {
  if (!c.Check(!aircraft.empty(), "aircraft", "\"\"",
               "a study names its aircraft document (path relative to this file)")) {
    return std::nullopt;
  }
  auto a = LoadReferencedAircraft(aircraft, "study", c);
  if (!a) return std::nullopt;
  c.Check(!a->powerplant().engine().empty(), "aircraft", "\"" + aircraft + "\"",
          "the aircraft names its engine document (powerplant.engine): a study evaluates the "
          "engine");
  return a;
}

}  // namespace

void ValidatePerformanceStudy(const google::protobuf::Message& message, Checker& c) {
  const auto& s = dynamic_cast<const doc::PerformanceStudy&>(message);
  const auto aircraft = LoadStudyAircraft(s.aircraft(), c);
  for (int i = 0; i < s.gross_masses_kg_size(); ++i) {
    const double m = s.gross_masses_kg(i);
    c.CheckElement(m > 0.0 && m <= 100000.0, "gross_masses_kg", i, s.gross_masses_kg_size(), m,
                   "0 < gross_masses_kg <= 100000");
    if (aircraft && m > aircraft->max_takeoff_mass_kg()) {
      c.Warn(false, "gross_masses_kg",
             "value " + FormatValue(m) + " kg is above the MTOW " +
                 FormatValue(aircraft->max_takeoff_mass_kg()) +
                 " kg: evaluated, the points keep their flags");
    }
  }
  for (int i = 0; i < s.altitudes_m_size(); ++i) {
    const double h = s.altitudes_m(i);
    c.CheckElement(h >= -500.0 && h <= 9000.0, "altitudes_m", i, s.altitudes_m_size(), h, "-500 <= altitudes_m <= 9000");
  }
  c.InRange("isa_dev_K", s.isa_dev_k(), -60.0, 60.0);
  if (c.Check(s.has_speeds(), "speeds", "",
              "a performance study needs its airspeed grid `speeds { min_kt step_kt max_kt }`")) {
    auto g = c.Child("speeds");
    const auto& sp = s.speeds();
    const bool lo = g.Positive("min_kt", sp.min_kt());
    const bool step = g.Positive("step_kt", sp.step_kt());
    const bool hi = g.Check(sp.max_kt() >= sp.min_kt(), "max_kt", sp.max_kt(), "max_kt >= min_kt");
    g.Check(sp.max_kt() <= 250.0, "max_kt", sp.max_kt(), "max_kt <= 250");
    if (lo && step && hi) {
      const double n = std::floor((sp.max_kt() - sp.min_kt()) / sp.step_kt() + 1e-9) + 1.0;
      g.Check(n <= 1000.0, "step_kt", sp.step_kt(),
              "at most 1000 speeds from min_kt to max_kt (this step gives " + FormatValue(n) + ")");
    }
  }
  for (int i = 0; i < s.ceiling_isa_devs_k_size(); ++i) {
    const double d = s.ceiling_isa_devs_k(i);
    c.CheckElement(d >= -60.0 && d <= 60.0, "ceiling_isa_devs_K", i, s.ceiling_isa_devs_k_size(), d,
                   "-60 <= ceiling_isa_devs_K <= 60");
  }
  c.InRange("concurrency", s.concurrency(), 0.0, 256.0);
}

void ValidatePayloadRangeStudy(const google::protobuf::Message& message, Checker& c) {
  const auto& s = dynamic_cast<const doc::PayloadRangeStudy&>(message);
  const auto aircraft = LoadStudyAircraft(s.aircraft(), c);
  const std::string model = s.mass_model().empty() ? "paper" : s.mass_model();
  if (aircraft) {
    const bool has_mass = c.Check(aircraft->has_mass(), "aircraft", "\"" + s.aircraft() + "\"",
                                  "a payload-range study needs the aircraft's mass block "
                                  "(aircraft.proto MassData)");
    if (has_mass) {
      c.Check(config::MassModelOperatingMass_kg(*aircraft, model).has_value(), "mass_model",
              "\"" + s.mass_model() + "\"",
              "a mass model of the aircraft (" + config::MassModelNames(*aircraft) +
                  "; \"\" = paper)");
    }
  }
  for (int i = 0; i < s.payloads_kg_size(); ++i) {
    const double m = s.payloads_kg(i);
    c.CheckElement(m >= 0.0 && m <= 100000.0, "payloads_kg", i, s.payloads_kg_size(), m,
                   "0 <= payloads_kg <= 100000");
  }
  c.InRange("payload_step_kg", s.payload_step_kg(), 0.0, 100000.0);
  if (s.payloads_kg_size() > 0) {
    c.Check(s.payload_step_kg() == 0.0, "payload_step_kg", s.payload_step_kg(),
            "payload_step_kg is 0 when payloads_kg lists the payloads (one or the other)");
  }
  if (s.cruise_altitude_m() != 0.0) {
    c.Check(s.cruise_altitude_m() > 3.0 && s.cruise_altitude_m() <= 6000.0, "cruise_altitude_m",
            s.cruise_altitude_m(), "3 < cruise_altitude_m <= 6000 (above the 3 m hover height; 0 = 200)");
  }
  c.InRange("reserve_kg", s.reserve_kg(), 0.0, 10000.0);
  c.InRange("cruise_time_step_s", s.cruise_time_step_s(), 0.0, 600.0);
  c.InRange("concurrency", s.concurrency(), 0.0, 256.0);
}

namespace {

/// The first error of a document's diagnostics, "field: message" (the generated point mission
/// has no lines worth citing), or "".
std::string FirstError(const Diagnostics& diagnostics) {
  for (const auto& d : diagnostics) {
    if (d.severity == Diagnostic::Severity::kError) return d.field + ": " + d.message;
  }
  return "";
}

}  // namespace

void ValidateSweepStudy(const google::protobuf::Message& message, Checker& c) {
  const auto& s = dynamic_cast<const doc::SweepStudy&>(message);
  // The base mission.
  std::optional<doc::Mission> mission;
  std::string mission_path;
  if (c.Check(!s.mission().empty(), "mission", "\"\"",
              "a sweep names its base mission document (path relative to this file)")) {
    mission_path = (std::filesystem::path(c.file()).parent_path() / s.mission()).lexically_normal().string();
    auto doc = LoadDocument(mission_path);
    std::string problem;
    if (!doc.ok()) {
      for (const auto& d : doc.diagnostics) {
        if (d.severity == Diagnostic::Severity::kError) {
          problem = d.ToString();
          break;
        }
      }
    } else if (doc.type_name != doc::Mission::descriptor()->full_name()) {
      problem = mission_path + " is a " + doc.type_name;
    }
    if (c.Check(problem.empty(), "mission", "\"" + s.mission() + "\"",
                "a mission document (hector.doc.Mission, path relative to the study file) that "
                "loads without errors: " + problem)) {
      mission = dynamic_cast<const doc::Mission&>(*doc.message);
    }
  }
  c.Check(s.axes_size() > 0, "axes", "0 axes", "a sweep has at least one axis");
  std::set<std::string> seen;
  double points = 1.0;
  bool counted = true;
  for (int i = 0; i < s.axes_size(); ++i) {
    const auto& a = s.axes(i);
    auto ac = c.Child("axes", i);
    const auto* rule = FindSweepAxis(a.name());
    ac.Check(rule != nullptr, "name", "\"" + a.name() + "\"", "an axis name (" + SweepAxisNames() + ")");
    if (rule != nullptr) {
      ac.Check(seen.insert(a.name()).second, "name", "\"" + a.name() + "\"",
               "each axis at most once in a sweep");
    }
    std::vector<double> values(a.values().begin(), a.values().end());
    const bool both = a.values_size() > 0 && a.has_grid();
    ac.Check(!both, "grid", "values and grid",
             "an axis gives its values either as `values` or as `grid { min step max }`, not both");
    ac.Check(a.values_size() > 0 || a.has_grid(), "values", "none",
             "an axis gives its values as `values` or as `grid { min step max }`");
    if (a.has_grid() && !both) {
      auto g = ac.Child("grid");
      const auto& gr = a.grid();
      const bool step = g.Positive("step", gr.step());
      const bool order = g.Check(gr.max() >= gr.min(), "max", gr.max(), "max >= min");
      if (step && order) {
        values = ExpandSweepGrid(gr.min(), gr.step(), gr.max());
        g.Check(values.size() <= 1000, "step", gr.step(),
                "at most 1000 values from min to max (this step gives more)");
      } else {
        values.clear();
      }
    }
    if (a.values_size() > 1000) {
      ac.Check(false, "values", std::to_string(a.values_size()) + " values", "at most 1000 values on an axis");
    }
    if (values.empty() || values.size() > 1000) counted = false;
    points *= static_cast<double>(std::max<std::size_t>(values.size(), 1));
    if (rule == nullptr || both) continue;
    // Each value: its range, then the mission it makes validates (first failure per axis only).
    for (std::size_t k = 0; k < values.size() && k <= 1000; ++k) {
      const double v = values[k];
      const bool in_range = (rule->lo_inclusive ? v >= rule->lo : v > rule->lo) && v <= rule->hi;
      const int n = static_cast<int>(values.size());
      if (a.has_grid()) {
        if (!ac.Check(in_range, "grid", v, std::string(rule->rule))) break;
      } else if (!ac.CheckElement(in_range, "values", static_cast<int>(k), n, v, rule->rule)) {
        continue;
      }
      if (!mission) continue;
      doc::Mission m = *mission;
      if (const auto why = ApplySweepAxis(m, a.name(), v)) {
        ac.Check(false, "name", "\"" + a.name() + "\"", *why);
        break;
      }
      if (a.name() == kSweepTakeoffFuelAxis) continue;  // no document field
      auto checked = ParseDocument(mission_path, MissionDocumentText(m));
      const std::string problem = FirstError(checked.diagnostics);
      if (!problem.empty()) {
        const std::string r = "the mission " + s.mission() + " with " + a.name() + " = " +
                              FormatValue(v) + " validates (" + problem + ")";
        if (a.has_grid()) {
          ac.Check(false, "grid", v, r);
        } else {
          ac.CheckElement(false, "values", static_cast<int>(k), n, v, r);
        }
        break;  // one failure per axis: the neighbours usually fail alike
      }
    }
  }
  if (seen.count(kSweepTakeoffFuelAxis) != 0 && seen.count("reserve_kg") != 0) {
    c.Check(false, "axes", "takeoff_fuel_kg and reserve_kg",
            "not both: with a take-off fuel axis the reserve is what the point does not burn");
  }
  if (counted) {
    c.Check(points <= 10000.0, "axes", FormatValue(points) + " points",
            "at most 10000 points (the product of the axes' value counts)");
  }
  c.InRange("concurrency", s.concurrency(), 0.0, 256.0);
}

}  // namespace hector::config
