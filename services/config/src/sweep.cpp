#include "hector/config/sweep.hpp"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>

#include "hector/common/units.hpp"

namespace hector::config {

const std::vector<SweepAxisRule>& SweepAxisRules() {
  static const std::vector<SweepAxisRule> kRules = {
      {"payload_kg", 0.0, 100000.0, true, "0 <= payload_kg <= 100000"},
      {kSweepTakeoffFuelAxis, 0.0, 100000.0, false, "0 < takeoff_fuel_kg <= 100000"},
      {"reserve_kg", 0.0, 10000.0, true, "0 <= reserve_kg <= 10000"},
      {"isa_dev_K", -60.0, 60.0, true, "-60 <= isa_dev_K <= 60"},
      {"altitude_offset_m", -10000.0, 10000.0, true, "-10000 <= altitude_offset_m <= 10000"},
      {"cruise_airspeed_kt", 0.0, 250.0, false, "0 < cruise_airspeed_kt <= 250"},
  };
  return kRules;
}

const SweepAxisRule* FindSweepAxis(const std::string& name) {
  for (const auto& r : SweepAxisRules()) {
    if (name == r.name) return &r;
  }
  return nullptr;
}

std::string SweepAxisNames() {
  std::string out;
  for (const auto& r : SweepAxisRules()) out += (out.empty() ? "" : ", ") + std::string(r.name);
  return out;
}

std::vector<double> ExpandSweepGrid(double min, double step, double max, std::size_t limit) {
  std::vector<double> out;
  if (!(step > 0.0 && max >= min)) return out;
  const double slack = 1e-9 * std::max({std::abs(min), std::abs(max), step});
  for (std::size_t i = 0; i <= limit; ++i) {
    const double v = min + static_cast<double>(i) * step;
    if (v > max + slack) break;
    out.push_back(v);
  }
  return out;
}

namespace {

using E = doc::TaskElement::ElementCase;

bool ForwardFlight(E e) {
  return e == E::kClimbingFlight || e == E::kCruise || e == E::kLoiter || e == E::kDescent;
}

}  // namespace

std::optional<std::string> ApplySweepAxis(doc::Mission& m, const std::string& name, double value) {
  if (name == "payload_kg") {
    m.set_initial_payload_kg(value);
  } else if (name == kSweepTakeoffFuelAxis) {
    // Applied to the run (the mission loop's take-off fuel), not to the document.
  } else if (name == "reserve_kg") {
    m.mutable_reserve()->set_fixed_kg(value);  // the oneof: replaces time_s or fraction
  } else if (name == "isa_dev_K") {
    m.mutable_ambient()->set_isa_deviation_k(value);
  } else if (name == "altitude_offset_m") {
    int shifted = 0;
    for (int i = 0; i < m.tasks_size(); ++i) {
      auto* t = m.mutable_tasks(i);
      switch (t->element_case()) {
        case E::kClimbingFlight:
          t->mutable_climbing_flight()->set_target_altitude_agl_m(
              t->climbing_flight().target_altitude_agl_m() + value);
          ++shifted;
          break;
        case E::kCruise:
          t->mutable_cruise()->set_altitude_agl_m(t->cruise().altitude_agl_m() + value);
          ++shifted;
          break;
        case E::kLoiter:
          t->mutable_loiter()->set_altitude_agl_m(t->loiter().altitude_agl_m() + value);
          ++shifted;
          break;
        case E::kDescent:
          // A step down between en-route levels moves with them; a descent to the hover or
          // landing height (followed by anything but forward flight) keeps its target.
          if (i + 1 < m.tasks_size() && ForwardFlight(m.tasks(i + 1).element_case())) {
            t->mutable_descent()->set_target_altitude_agl_m(t->descent().target_altitude_agl_m() +
                                                            value);
            ++shifted;
          }
          break;
        default:
          break;
      }
    }
    if (shifted == 0) {
      return "the mission has no en-route forward-flight element (climbing_flight, cruise, loiter) "
             "whose altitude the offset could move";
    }
  } else if (name == "cruise_airspeed_kt") {
    int cruises = 0;
    for (int i = 0; i < m.tasks_size(); ++i) {
      auto* t = m.mutable_tasks(i);
      if (t->element_case() != E::kCruise) continue;
      t->mutable_cruise()->set_airspeed_m_per_s(value * units::kMetresPerSecondPerKnot);
      ++cruises;
    }
    if (cruises == 0)
      return "the mission has no cruise element whose airspeed the axis could replace";
  } else {
    return "an axis name (" + SweepAxisNames() + ")";
  }
  return std::nullopt;
}

std::string MissionDocumentText(const doc::Mission& mission) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(mission, &text);
  return "# proto-message: hector.doc.Mission\n" + text;
}

}  // namespace hector::config
