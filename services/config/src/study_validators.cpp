#include "study_validators.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

#include "hector/config/document.hpp"
#include "hector/config/mass_model.hpp"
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

}  // namespace hector::config
