// nlohmann-json is header-only and is neither DDS nor protobuf, so a core may use it
// (architecture §2 dependency rule forbids only Fast DDS, generated IDL types and protobuf).
#include "hector/engine/component_map.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hector/common/errors.hpp"

namespace hector::engine {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& file, const std::string& field, const std::string& value,
                       const std::string& rule) {
  throw ConfigError(SourceLocation{file, 0, 0}, field, value, rule);
}

std::string Brief(const json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

const json& Require(const json& doc, const std::string& file, const std::string& field) {
  const auto it = doc.find(field);
  if (it == doc.end()) Fail(file, field, "(absent)", "required field of a pyCycle map");
  return *it;
}

double Number(const json& j, const std::string& file, const std::string& field) {
  if (!j.is_number()) Fail(file, field, Brief(j), "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(file, field, Brief(j), "must be finite");
  return v;
}

std::vector<double> Axis(const json& doc, const std::string& file, const std::string& field,
                         std::size_t min_size) {
  const json& a = Require(doc, file, field);
  if (!a.is_array()) Fail(file, field, Brief(a), "must be an array of numbers");
  if (a.size() < min_size) {
    Fail(file, field, Brief(a), "needs at least " + std::to_string(min_size) + " entries");
  }
  std::vector<double> v;
  v.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    v.push_back(Number(a[i], file, field + "[" + std::to_string(i) + "]"));
    if (i > 0 && !(v[i] > v[i - 1])) {
      Fail(file, field + "[" + std::to_string(i) + "]", Brief(a[i]),
           "axis must be strictly increasing");
    }
  }
  return v;
}

// Reads table[0][i][j] (alpha slice 0) after checking the full [alpha][speed][x] shape.
std::vector<double> ReadTable(const json& doc, const std::string& file, const std::string& field,
                              std::size_t n_alpha, std::size_t n_speed, std::size_t n_x) {
  const json& t = Require(doc, file, field);
  auto check_array = [&](const json& j, std::size_t n, const std::string& where,
                         const std::string& axis) {
    if (!j.is_array() || j.size() != n) {
      Fail(file, where, j.is_array() ? "array of " + std::to_string(j.size()) : Brief(j),
           "must be an array of " + std::to_string(n) + " entries (one per " + axis + ")");
    }
  };
  check_array(t, n_alpha, field, "alphaMap entry");
  std::vector<double> values;
  values.reserve(n_speed * n_x);
  for (std::size_t a = 0; a < n_alpha; ++a) {
    const std::string fa = field + "[" + std::to_string(a) + "]";
    check_array(t[a], n_speed, fa, "speed");
    for (std::size_t i = 0; i < n_speed; ++i) {
      const std::string fi = fa + "[" + std::to_string(i) + "]";
      check_array(t[a][i], n_x, fi, "R-line or PR");
      for (std::size_t j = 0; j < n_x; ++j) {
        const double v = Number(t[a][i][j], file, fi + "[" + std::to_string(j) + "]");
        if (a == 0) values.push_back(v);
      }
    }
  }
  return values;
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Cell index k (0 <= k <= n-2) with axis[k] <= v < axis[k+1], clamped to the edge cells, and the
// local coordinate (v - axis[k]) / (axis[k+1] - axis[k]); out is set when v lies off the axis.
double Locate(const std::vector<double>& axis, double v, std::size_t* k, bool* out) {
  *out = v < axis.front() || v > axis.back();
  const auto it = std::upper_bound(axis.begin(), axis.end(), v);
  std::size_t i = it == axis.begin() ? 0 : static_cast<std::size_t>(it - axis.begin()) - 1;
  i = std::min(i, axis.size() - 2);
  *k = i;
  return (v - axis[i]) / (axis[i + 1] - axis[i]);
}

}  // namespace

ComponentMap ComponentMap::Parse(std::string_view json_text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    Fail(file, "(document)", "", std::string("valid JSON: ") + e.what());
  }
  if (!doc.is_object()) Fail(file, "(document)", Brief(doc), "must be a JSON object");

  ComponentMap map;
  map.file_ = file;
  const json& name = Require(doc, file, "name");
  if (!name.is_string()) Fail(file, "name", Brief(name), "must be a string");
  map.name_ = name.get<std::string>();
  const json& kind = Require(doc, file, "kind");
  if (!kind.is_string()) Fail(file, "kind", Brief(kind), "must be a string");
  std::vector<std::string> table_fields;
  if (kind.get<std::string>() == "compressor") {
    map.kind_ = MapKind::kCompressor;
    map.speed_field_ = "NcMap";
    map.x_field_ = "RlineMap";
    table_fields = {"WcMap", "effMap", "PRmap"};
    if (const auto it = doc.find("RlineStall"); it != doc.end()) {
      map.rline_stall_ = Number(*it, file, "RlineStall");
    }
  } else if (kind.get<std::string>() == "turbine") {
    map.kind_ = MapKind::kTurbine;
    map.speed_field_ = "NpMap";
    map.x_field_ = "PRmap";
    table_fields = {"WpMap", "effMap"};
  } else {
    Fail(file, "kind", Brief(kind), "must be \"compressor\" or \"turbine\"");
  }

  const std::vector<double> alphas = Axis(doc, file, "alphaMap", 1);
  map.alpha_ = alphas.front();
  map.speeds_ = Axis(doc, file, map.speed_field_, 2);
  map.x_values_ = Axis(doc, file, map.x_field_, 2);
  for (const std::string& f : table_fields) {
    map.tables_.push_back(
        Table{f, ReadTable(doc, file, f, alphas.size(), map.speeds_.size(), map.x_values_.size())});
  }
  return map;
}

ComponentMap ComponentMap::Load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path.string(), "(file)", "", "map file must exist and be readable");
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path.string());
}

std::vector<std::string> ComponentMap::table_names() const {
  std::vector<std::string> names;
  for (const Table& t : tables_) names.push_back(t.name);
  return names;
}

bool ComponentMap::HasTable(std::string_view table) const {
  return std::any_of(tables_.begin(), tables_.end(),
                     [&](const Table& t) { return t.name == table; });
}

const ComponentMap::Table& ComponentMap::FindTable(std::string_view table) const {
  for (const Table& t : tables_) {
    if (t.name == table) return t;
  }
  throw ModelError("component map " + name_ + " (" + file_ + ")", "table", std::string(table),
                   "one of the map's tables");
}

double ComponentMap::Node(std::string_view table, std::size_t i_speed, std::size_t j_x) const {
  const Table& t = FindTable(table);
  if (i_speed >= speeds_.size() || j_x >= x_values_.size()) {
    throw ModelError("component map " + name_, "index",
                     std::to_string(i_speed) + "," + std::to_string(j_x), "inside the grid");
  }
  return t.values[i_speed * x_values_.size() + j_x];
}

MapLookup ComponentMap::Interpolate(std::string_view table, double speed, double x) const {
  const Table& t = FindTable(table);
  if (!std::isfinite(speed) || !std::isfinite(x)) {
    throw ModelError("component map " + name_, speed_field_ + "/" + x_field_,
                     Num(speed) + "/" + Num(x), "finite");
  }
  MapLookup r;
  std::size_t i = 0;
  std::size_t j = 0;
  const double u = Locate(speeds_, speed, &i, &r.speed_out_of_map);
  const double v = Locate(x_values_, x, &j, &r.x_out_of_map);
  const std::size_t n = x_values_.size();
  const double f00 = t.values[i * n + j];
  const double f01 = t.values[i * n + j + 1];
  const double f10 = t.values[(i + 1) * n + j];
  const double f11 = t.values[(i + 1) * n + j + 1];
  const double lo = (1.0 - v) * f00 + v * f01;
  const double hi = (1.0 - v) * f10 + v * f11;
  r.value = (1.0 - u) * lo + u * hi;
  return r;
}

}  // namespace hector::engine
