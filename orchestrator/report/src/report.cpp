#include "hector/mission/report.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "hector/common/errors.hpp"
#include "hector/common/units.hpp"

namespace hector::mission {
namespace {

using Json = nlohmann::json;

// ------------------------------------------------------------------ segment field table
// The one list of segment fields: JSON segment objects and CSV columns both come from it.
struct NumberField {
  const char* name;
  std::function<double(const SegmentRecord&)> get;
  std::function<void(SegmentRecord&, double)> set;
};
struct MapField {
  const char* name;
  std::map<std::string, double> SegmentRecord::*member;
};

#define HECTOR_NUM(field)                                                      \
  NumberField {                                                                \
#field, [](const SegmentRecord& r) { return static_cast<double>(r.field); }, \
        [](SegmentRecord& r, double v) { r.field = static_cast<decltype(r.field)>(v); } \
  }

const std::vector<NumberField>& NumberFields() {
  static const std::vector<NumberField> k{
      HECTOR_NUM(index),
      HECTOR_NUM(task_index),
      HECTOR_NUM(idle),
      HECTOR_NUM(t_start_s),
      HECTOR_NUM(t_end_s),
      HECTOR_NUM(time_s),
      HECTOR_NUM(duration_s),
      HECTOR_NUM(latitude_deg),
      HECTOR_NUM(longitude_deg),
      HECTOR_NUM(altitude_agl_m),
      HECTOR_NUM(altitude_msl_m),
      HECTOR_NUM(airspeed_m_per_s),
      HECTOR_NUM(ground_speed_m_per_s),
      HECTOR_NUM(climb_rate_m_per_s),
      HECTOR_NUM(turn_rate_deg_per_s),
      HECTOR_NUM(heading_deg),
      HECTOR_NUM(distance_m),
      HECTOR_NUM(mach),
      HECTOR_NUM(ambient_pressure_Pa),
      HECTOR_NUM(ambient_temperature_K),
      HECTOR_NUM(payload_kg),
      HECTOR_NUM(aum_kg),
      HECTOR_NUM(trim_converged),
      HECTOR_NUM(trim_iterations),
      HECTOR_NUM(trim_flags),
      HECTOR_NUM(theta0_rad),
      HECTOR_NUM(theta1s_rad),
      HECTOR_NUM(theta1c_rad),
      HECTOR_NUM(theta0_tail_rad),
      HECTOR_NUM(pitch_rad),
      HECTOR_NUM(roll_rad),
      HECTOR_NUM(total_power_W),
      HECTOR_NUM(main_rotor_power_W),
      HECTOR_NUM(tail_rotor_power_W),
      HECTOR_NUM(engine_power_W),
      HECTOR_NUM(power_available_W),
      HECTOR_NUM(power_margin_W),
      HECTOR_NUM(power_margin_total_W),
      HECTOR_NUM(engine_converged),
      HECTOR_NUM(engine_iterations),
      HECTOR_NUM(engine_flags),
      HECTOR_NUM(fuel_flow_kg_per_s),
      HECTOR_NUM(total_fuel_flow_kg_per_s),
      HECTOR_NUM(sfc_kg_per_J),
      HECTOR_NUM(tet_K),
      HECTOR_NUM(tot_K),
      HECTOR_NUM(opr),
      HECTOR_NUM(p3_Pa),
      HECTOR_NUM(t3_K),
      HECTOR_NUM(w3_kg_per_s),
      HECTOR_NUM(n1_pct),
      HECTOR_NUM(ei_co2_g_per_kg),
      HECTOR_NUM(ei_h2o_g_per_kg),
      HECTOR_NUM(co2_rate_kg_per_s),
      HECTOR_NUM(h2o_rate_kg_per_s),
      HECTOR_NUM(cumulative_fuel_kg),
      HECTOR_NUM(cumulative_co2_kg),
      HECTOR_NUM(cumulative_h2o_kg),
  };
  return k;
}
#undef HECTOR_NUM

const std::vector<MapField>& MapFields() {
  static const std::vector<MapField> k{
      {"ei_nox_g_per_kg", &SegmentRecord::ei_nox_g_per_kg},
      {"nox_rate_kg_per_s", &SegmentRecord::nox_rate_kg_per_s},
      {"exit_T_K", &SegmentRecord::exit_T_K},
      {"cumulative_nox_kg", &SegmentRecord::cumulative_nox_kg},
  };
  return k;
}

/// The calibrations present in the result (the keys of nox_kg, else of the first segment).
std::vector<std::string> Calibrations(const MissionResult& r) {
  std::vector<std::string> out;
  for (const auto& [k, v] : r.nox_kg) out.push_back(k);
  if (out.empty() && !r.segments.empty()) {
    for (const auto& [k, v] : r.segments.front().ei_nox_g_per_kg) out.push_back(k);
  }
  return out;
}

double MapValue(const std::map<std::string, double>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? 0.0 : it->second;
}

Json MapJson(const std::map<std::string, double>& m) {
  Json j = Json::object();
  for (const auto& [k, v] : m) j[k] = v;
  return j;
}

Json CountersJson(const PortCounters& c) {
  return Json{{"requests", c.requests}, {"points", c.points}, {"max_in_flight", c.max_in_flight}};
}

std::string CsvEscape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// Shortest text that reads back to the same double (std::to_chars round trip).
std::string Number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace

// --------------------------------------------------------------------------------- JSON
Json ResultToJson(const MissionResult& r) {
  Json j;
  j["mission"] = r.mission;
  j["status"] = MissionStatusName(r.status);
  j["message"] = r.message;
  j["converged"] = r.converged;
  j["iterations"] = r.iterations;
  j["final_residual"] = r.history.empty() ? 0.0 : r.history.back().residual;
  j["time_s"] = r.time_s;
  j["range_km"] = r.range_km;
  j["fuel_burn_kg"] = r.fuel_burn_kg;
  j["co2_kg"] = r.co2_kg;
  j["h2o_kg"] = r.h2o_kg;
  j["nox_kg"] = MapJson(r.nox_kg);
  j["takeoff_fuel_kg"] = r.takeoff_fuel_kg;
  j["reserve_kg"] = r.reserve_kg;
  j["reserve_policy"] = r.reserve_policy;
  j["takeoff_mass_kg"] = r.takeoff_mass_kg;
  j["engine_count"] = r.engine_count;
  j["idle_time_s"] = r.idle_time_s;
  j["idle_fuel_kg"] = r.idle_fuel_kg;
  j["idle_sfc_kg_per_J"] = r.idle_sfc_kg_per_J;
  j["p_mean_hp"] = r.p_mean_hp;
  j["wf_mean_kg_per_s"] = r.wf_mean_kg_per_s;
  j["mean_altitude_m"] = r.mean_altitude_m;
  j["mean_mach"] = r.mean_mach;
  j["ei_nox_mean_g_per_kg"] = MapJson(r.ei_nox_mean_g_per_kg);
  j["foca"] = Json{{"fuel_burn_kg", r.foca.fuel_burn_kg},
                   {"nox_kg", MapJson(r.foca.nox_kg)},
                   {"re_fuel_burn_pct", r.foca.re_fuel_burn_pct},
                   {"re_nox_pct", MapJson(r.foca.re_nox_pct)},
                   {"foca_fuel_burn_kg", r.foca.foca_fuel_burn_kg},
                   {"foca_fuel_flow_kg_per_s", r.foca.foca_fuel_flow_kg_per_s},
                   {"re_foca_fuel_burn_pct", r.foca.re_foca_fuel_burn_pct}};
  if (r.infeasible) {
    const auto& i = *r.infeasible;
    j["infeasible"] = Json{{"segment", i.segment},        {"iteration", i.iteration},
                           {"task_label", i.task_label},  {"what", i.what},
                           {"reason", i.reason},          {"margin", i.margin},
                           {"margin_unit", i.margin_unit}};
  } else {
    j["infeasible"] = nullptr;
  }
  Json history = Json::array();
  for (const auto& h : r.history) {
    history.push_back(Json{{"iteration", h.iteration},
                           {"takeoff_fuel_kg", h.takeoff_fuel_kg},
                           {"fuel_burn_kg", h.fuel_burn_kg},
                           {"reserve_kg", h.reserve_kg},
                           {"residual", h.residual},
                           {"trim_points", h.trim_points},
                           {"engine_points", h.engine_points}});
  }
  j["history"] = std::move(history);
  Json segments = Json::array();
  for (const auto& s : r.segments) {
    Json o;
    o["task_label"] = s.task_label;
    o["kind"] = s.kind;
    for (const auto& f : NumberFields()) o[f.name] = f.get(s);
    for (const auto& f : MapFields()) o[f.name] = MapJson(s.*f.member);
    segments.push_back(std::move(o));
  }
  j["segments"] = std::move(segments);
  const auto& p = r.provenance;
  Json prov;
  prov["models"] = Json::object();
  for (const auto& [k, v] : p.models) prov["models"][k] = v;
  for (const auto& [k, v] : p.strings) prov[k] = v;
  for (const auto& [k, v] : p.numbers) prov[k] = v;
  prov["schedule"] = p.schedule;
  prov["tolerance"] = p.tolerance;
  prov["wall_time_s"] = p.wall_time_s;
  prov["stage_wall_time_s"] = MapJson(p.stage_wall_time_s);
  prov["ports"] = Json{{"trim", CountersJson(p.trim_counters)},
                       {"engine", CountersJson(p.engine_counters)},
                       {"emissions", CountersJson(p.emissions_counters)}};
  Json services = Json::array();
  for (const auto& s : p.services) {
    services.push_back(Json{{"service", s.service},
                            {"instance_id", s.instance_id},
                            {"requests", s.requests},
                            {"points", s.points}});
  }
  prov["services"] = std::move(services);
  j["provenance"] = std::move(prov);
  return j;
}

namespace {

std::map<std::string, double> MapFromJson(const Json& j) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : j.items()) m[k] = v.get<double>();
  return m;
}

PortCounters CountersFromJson(const Json& j) {
  PortCounters c;
  c.requests = j.at("requests").get<std::uint64_t>();
  c.points = j.at("points").get<std::uint64_t>();
  c.max_in_flight = j.at("max_in_flight").get<std::uint64_t>();
  return c;
}

MissionStatus StatusFromName(const std::string& name) {
  for (auto s : {MissionStatus::kConverged, MissionStatus::kNoConvergence,
                 MissionStatus::kInfeasible, MissionStatus::kCancelled, MissionStatus::kFailure}) {
    if (name == MissionStatusName(s)) return s;
  }
  throw ModelError("report", "status", name, "a MissionStatusName");
}

}  // namespace

MissionResult ResultFromJson(const Json& j) {
  try {
    MissionResult r;
    r.mission = j.at("mission").get<std::string>();
    r.status = StatusFromName(j.at("status").get<std::string>());
    r.message = j.at("message").get<std::string>();
    r.converged = j.at("converged").get<bool>();
    r.iterations = j.at("iterations").get<int>();
    r.time_s = j.at("time_s").get<double>();
    r.range_km = j.at("range_km").get<double>();
    r.fuel_burn_kg = j.at("fuel_burn_kg").get<double>();
    r.co2_kg = j.at("co2_kg").get<double>();
    r.h2o_kg = j.at("h2o_kg").get<double>();
    r.nox_kg = MapFromJson(j.at("nox_kg"));
    r.takeoff_fuel_kg = j.at("takeoff_fuel_kg").get<double>();
    r.reserve_kg = j.at("reserve_kg").get<double>();
    r.reserve_policy = j.at("reserve_policy").get<std::string>();
    r.takeoff_mass_kg = j.at("takeoff_mass_kg").get<double>();
    r.engine_count = j.at("engine_count").get<int>();
    r.idle_time_s = j.at("idle_time_s").get<double>();
    r.idle_fuel_kg = j.at("idle_fuel_kg").get<double>();
    r.idle_sfc_kg_per_J = j.at("idle_sfc_kg_per_J").get<double>();
    r.p_mean_hp = j.at("p_mean_hp").get<double>();
    r.wf_mean_kg_per_s = j.at("wf_mean_kg_per_s").get<double>();
    r.mean_altitude_m = j.at("mean_altitude_m").get<double>();
    r.mean_mach = j.at("mean_mach").get<double>();
    r.ei_nox_mean_g_per_kg = MapFromJson(j.at("ei_nox_mean_g_per_kg"));
    const auto& f = j.at("foca");
    r.foca.fuel_burn_kg = f.at("fuel_burn_kg").get<double>();
    r.foca.nox_kg = MapFromJson(f.at("nox_kg"));
    r.foca.re_fuel_burn_pct = f.at("re_fuel_burn_pct").get<double>();
    r.foca.re_nox_pct = MapFromJson(f.at("re_nox_pct"));
    r.foca.foca_fuel_burn_kg = f.at("foca_fuel_burn_kg").get<double>();
    r.foca.foca_fuel_flow_kg_per_s = f.at("foca_fuel_flow_kg_per_s").get<double>();
    r.foca.re_foca_fuel_burn_pct = f.at("re_foca_fuel_burn_pct").get<double>();
    if (const auto& i = j.at("infeasible"); !i.is_null()) {
      Infeasibility x;
      x.segment = i.at("segment").get<int>();
      x.iteration = i.at("iteration").get<int>();
      x.task_label = i.at("task_label").get<std::string>();
      x.what = i.at("what").get<std::string>();
      x.reason = i.at("reason").get<std::string>();
      x.margin = i.at("margin").get<double>();
      x.margin_unit = i.at("margin_unit").get<std::string>();
      r.infeasible = std::move(x);
    }
    for (const auto& h : j.at("history")) {
      FuelIteration it;
      it.iteration = h.at("iteration").get<int>();
      it.takeoff_fuel_kg = h.at("takeoff_fuel_kg").get<double>();
      it.fuel_burn_kg = h.at("fuel_burn_kg").get<double>();
      it.reserve_kg = h.at("reserve_kg").get<double>();
      it.residual = h.at("residual").get<double>();
      it.trim_points = h.at("trim_points").get<int>();
      it.engine_points = h.at("engine_points").get<int>();
      r.history.push_back(it);
    }
    for (const auto& o : j.at("segments")) {
      SegmentRecord s;
      s.task_label = o.at("task_label").get<std::string>();
      s.kind = o.at("kind").get<std::string>();
      for (const auto& fld : NumberFields()) fld.set(s, o.at(fld.name).get<double>());
      for (const auto& fld : MapFields()) s.*fld.member = MapFromJson(o.at(fld.name));
      r.segments.push_back(std::move(s));
    }
    const auto& p = j.at("provenance");
    auto& q = r.provenance;
    for (const auto& [k, v] : p.at("models").items()) q.models[k] = v.get<std::string>();
    q.schedule = p.at("schedule").get<std::string>();
    q.tolerance = p.at("tolerance").get<double>();
    q.wall_time_s = p.at("wall_time_s").get<double>();
    q.stage_wall_time_s = MapFromJson(p.at("stage_wall_time_s"));
    q.trim_counters = CountersFromJson(p.at("ports").at("trim"));
    q.engine_counters = CountersFromJson(p.at("ports").at("engine"));
    q.emissions_counters = CountersFromJson(p.at("ports").at("emissions"));
    for (const auto& s : p.at("services")) {
      q.services.push_back(
          {s.at("service").get<std::string>(), s.at("instance_id").get<std::string>(),
           s.at("requests").get<std::uint64_t>(), s.at("points").get<std::uint64_t>()});
    }
    static const std::set<std::string> known{
        "models", "schedule", "tolerance", "wall_time_s", "ports", "services", "stage_wall_time_s"};
    for (const auto& [k, v] : p.items()) {
      if (known.count(k)) continue;
      if (v.is_string()) q.strings[k] = v.get<std::string>();
      if (v.is_number()) q.numbers[k] = v.get<double>();
    }
    return r;
  } catch (const Json::exception& e) {
    throw ModelError("report", "result document", e.what(), "a hector mission result (JSON)");
  }
}

std::string WriteJson(const MissionResult& result, int indent) {
  return ResultToJson(result).dump(indent) + "\n";
}

// ---------------------------------------------------------------------------------- CSV
std::vector<std::string> CsvColumns(const MissionResult& result) {
  std::vector<std::string> cols{"task_label", "kind"};
  for (const auto& f : NumberFields()) cols.emplace_back(f.name);
  const auto cals = Calibrations(result);
  for (const auto& f : MapFields()) {
    for (const auto& c : cals) cols.push_back(std::string(f.name) + "." + c);
  }
  return cols;
}

std::string WriteCsv(const MissionResult& result) {
  std::ostringstream out;
  const auto cols = CsvColumns(result);
  for (size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << "\n";
  const auto cals = Calibrations(result);
  for (const auto& s : result.segments) {
    out << CsvEscape(s.task_label) << "," << CsvEscape(s.kind);
    for (const auto& f : NumberFields()) out << "," << Number(f.get(s));
    for (const auto& f : MapFields()) {
      for (const auto& c : cals) out << "," << Number(MapValue(s.*f.member, c));
    }
    out << "\n";
  }
  return out.str();
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw ModelError("report", "path", path.string(), "writable file");
}

// -------------------------------------------------------------------------------- plots
std::string FindGnuplot(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    return ::access(name.c_str(), X_OK) == 0 ? name : std::string{};
  }
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    std::string candidate = dir;
    candidate += '/';
    candidate += name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

namespace {

/// Runs `exe script` with stdout/stderr to `log`; returns the exit status (-1: not run).
int RunProcess(const std::string& exe, const std::string& script, const std::string& log) {
  // Open the log before fork and flush stdio: the child must not write the parent's buffers.
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return -1;
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    return -1;
  }
  if (pid == 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execl(exe.c_str(), exe.c_str(), script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fd);
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Quote(const std::filesystem::path& p) {
  std::string s = p.string();
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

bool IsClimb(const SegmentRecord& s) { return s.kind == "climb" || s.kind == "vertical_climb"; }

/// Writes the script, runs gnuplot on it (log beside it) and checks that every image exists.
void RunGnuplot(const std::string& gnuplot, const std::filesystem::path& script, const std::string& text,
                const std::vector<std::filesystem::path>& images) {
  WriteTextFile(script, text);
  const auto log = script.parent_path() / "gnuplot.log";
  const int rc = RunProcess(gnuplot, script.string(), log.string());
  if (rc != 0) {
    std::ifstream lf(log);
    std::stringstream t;
    t << lf.rdbuf();
    throw ModelError("report", "gnuplot exit status", std::to_string(rc),
                     "gnuplot runs " + script.string() + " cleanly: " + t.str());
  }
  for (const auto& p : images) {
    if (!std::filesystem::exists(p) || std::filesystem::file_size(p) == 0) {
      throw ModelError("report", "plot", p.string(), "gnuplot wrote the image");
    }
  }
}

/// The gnuplot executable and the plot directory, or a ModelError naming what is missing.
std::string PreparePlots(const std::filesystem::path& dir, const PlotOptions& options) {
  const std::string gnuplot = FindGnuplot(options.gnuplot);
  if (gnuplot.empty()) {
    throw ModelError("report", "gnuplot", options.gnuplot,
                     "gnuplot must be installed to write plots (Debian: apt-get install "
                     "gnuplot-nox; deploy/install-deps.sh installs it)");
  }
  if (options.format != "svg" && options.format != "png") {
    throw ModelError("report", "plot format", options.format, "svg | png");
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ModelError("report", "plots directory", dir.string(), "can be created");
  return gnuplot;
}

std::string Terminal(const PlotOptions& options) {
  return (options.format == "svg" ? "svg enhanced background rgb 'white' size " : "png size ") +
         std::to_string(options.width_px) + "," + std::to_string(options.height_px);
}

}  // namespace

std::vector<std::filesystem::path> WritePlots(const MissionResult& result,
                                              const std::filesystem::path& dir,
                                              const PlotOptions& options) {
  const std::string gnuplot = PreparePlots(dir, options);
  const auto cals = Calibrations(result);
  // Data: one row per segment, human units (kW, g/s, kg/(kW h), kPa) — the edge of the program.
  std::ostringstream data;
  data << "# time_s engine_power_kW fuel_flow_kg_per_s co2_rate_kg_per_s tet_K sfc_kg_per_kWh "
          "p3_kPa t3_K climb";
  for (const auto& c : cals) data << " nox_rate_g_per_s." << c;
  data << "\n";
  int climb_rows = 0;
  for (const auto& s : result.segments) {
    data << Number(s.time_s) << " " << Number(s.engine_power_W / 1000.0) << " "
         << Number(s.fuel_flow_kg_per_s) << " " << Number(s.co2_rate_kg_per_s) << " "
         << Number(s.tet_K) << " " << Number(s.sfc_kg_per_J * 3.6e6) << " "
         << Number(s.p3_Pa / 1000.0) << " " << Number(s.t3_K) << " " << (IsClimb(s) ? 1 : 0);
    for (const auto& c : cals) data << " " << Number(1000.0 * MapValue(s.nox_rate_kg_per_s, c));
    data << "\n";
    climb_rows += IsClimb(s) ? 1 : 0;
  }
  const auto data_path = dir / "mission_time_history.dat";
  WriteTextFile(data_path, data.str());

  const std::string ext = options.format;
  const std::string terminal = Terminal(options);
  std::ostringstream gp;
  gp << "# Generated by hector_mission_report: mission time histories (paper figs 12-17 style)\n"
     << "set terminal " << terminal << "\n"
     << "set datafile commentschars '#'\n"
     << "set grid\nset key outside bottom center horizontal\n"
     << "D = " << Quote(data_path) << "\n";
  const std::string title = result.mission;
  std::vector<std::filesystem::path> images;
  auto output = [&](const std::string& name) {
    const auto p = dir / (name + "." + ext);
    images.push_back(p);
    gp << "set output " << Quote(p) << "\n";
  };
  const int nox0 = 10;  // first NOx column
  // 1. power and fuel flow
  output("power_fuel_flow");
  gp << "set title '" << title << ": engine power and fuel flow (per engine)' noenhanced\n"
     << "set xlabel 'time (s)'\nset ylabel 'shaft power per engine (kW)'\n"
     << "set y2label 'fuel flow per engine (kg/s)'\nset y2tics\nset ytics nomirror\n"
     << "plot D using 1:2 with lines lw 2 title 'power', "
        "D using 1:3 axes x1y2 with lines lw 2 title 'fuel flow'\n";
  // 2. power and NOx rate
  output("power_nox_rate");
  gp << "set title '" << title << ": engine power and NOx rate (all engines)' noenhanced\n"
     << "set ylabel 'shaft power per engine (kW)'\nset y2label 'NOx rate (g/s)'\n"
     << "plot D using 1:2 with lines lw 2 title 'power'";
  for (size_t c = 0; c < cals.size(); ++c) {
    gp << ", D using 1:" << nox0 + static_cast<int>(c) << " axes x1y2 with lines title 'NOx "
       << cals[c] << "' noenhanced";
  }
  gp << "\n";
  // 3. CO2 rate
  output("co2_rate");
  gp << "set title '" << title << ": CO2 rate (all engines)' noenhanced\n"
     << "set ylabel 'CO2 rate (kg/s)'\nunset y2label\nunset y2tics\nset ytics mirror\n"
     << "plot D using 1:4 with lines lw 2 title 'CO2'\n";
  // 4. TET and SFC
  output("tet_sfc");
  gp << "set title '" << title << ": turbine entry temperature and SFC' noenhanced\n"
     << "set ylabel 'TET (K)'\nset y2label 'SFC (kg/(kW h))'\nset y2tics\nset ytics nomirror\n"
     << "plot D using 1:5 with lines lw 2 title 'TET', "
        "D using 1:6 axes x1y2 with lines lw 2 title 'SFC'\n";
  // 5-6. P3 and T3 against the NOx rate in the climb.
  gp << "unset y2label\nunset y2tics\nset ytics mirror\n";
  const std::string first_nox = std::to_string(nox0);
  output("p3_nox_climb");
  gp << "set title '" << title << ": P3 versus NOx rate in the climb ("
     << (cals.empty() ? "" : cals[0]) << ")' noenhanced\n"
     << "set xlabel 'NOx rate (g/s)'\nset ylabel 'P3 (kPa)'\n";
  if (climb_rows > 0) {
    gp << "plot D using ($9 > 0 ? $" << first_nox << " : NaN):7 with linespoints title 'climb'\n";
  } else {
    gp << "set label 1 'no climb segment' at graph 0.4, graph 0.5\n"
       << "plot [0:1][0:1] NaN notitle\nunset label 1\n";
  }
  output("t3_nox_climb");
  gp << "set title '" << title << ": T3 versus NOx rate in the climb ("
     << (cals.empty() ? "" : cals[0]) << ")' noenhanced\n"
     << "set ylabel 'T3 (K)'\n";
  if (climb_rows > 0) {
    gp << "plot D using ($9 > 0 ? $" << first_nox << " : NaN):8 with linespoints title 'climb'\n";
  } else {
    gp << "set label 1 'no climb segment' at graph 0.4, graph 0.5\n"
       << "plot [0:1][0:1] NaN notitle\nunset label 1\n";
  }
  gp << "unset output\n";
  RunGnuplot(gnuplot, dir / "mission_plots.gp", gp.str(), images);
  return images;
}


std::vector<std::filesystem::path> WritePerformancePlots(const std::vector<PerformanceCurve>& curves,
                                                         const std::filesystem::path& dir,
                                                         const PlotOptions& options) {
  const std::string gnuplot = PreparePlots(dir, options);
  // One data block per curve (gnuplot `index`): airspeed, fuel flow, specific range, feasible;
  // a second file with the Vbe / Vbr points.
  std::ostringstream data, optima;
  data << "# airspeed_kt fuel_flow_kg_per_h specific_range_km_per_kg feasible (one block per curve)\n";
  optima << "# block vbe_kt min_fuel_flow_kg_per_h vbr_kt fuel_flow_at_vbr_kg_per_h max_specific_range_km_per_kg\n";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    data << "# " << Number(c.request.gross_mass_kg) << " kg, " << Number(c.request.altitude_m) << " m\n";
    for (const auto& p : c.points) {
      data << Number(p.airspeed_kt) << " " << Number(p.fuel_flow_kg_per_h) << " "
           << Number(p.specific_range_km_per_kg) << " " << (p.feasible ? 1 : 0) << "\n";
    }
    data << "\n\n";
    if (c.vbe && c.vbr) {
      const double wf_vbr = c.vbr->value > 0.0
                                ? c.vbr->airspeed_kt * units::kMetresPerSecondPerKnot * 3.6 / c.vbr->value
                                : 0.0;
      optima << i << " " << Number(c.vbe->airspeed_kt) << " " << Number(c.vbe->value) << " "
             << Number(c.vbr->airspeed_kt) << " " << Number(wf_vbr) << " " << Number(c.vbr->value) << "\n";
    }
  }
  const auto data_path = dir / "performance_curves.dat";
  const auto optima_path = dir / "performance_optima.dat";
  WriteTextFile(data_path, data.str());
  WriteTextFile(optima_path, optima.str());
  std::ostringstream gp;
  gp << "# Generated by hector_mission_report: performance curves (paper figs 7-8 style)\n"
     << "set terminal " << Terminal(options) << "\n"
     << "set datafile commentschars '#'\nset grid\nset key outside right\n"
     << "D = " << Quote(data_path) << "\nO = " << Quote(optima_path) << "\n";
  std::vector<std::filesystem::path> images;
  auto plot = [&](const std::string& name, const std::string& title, const std::string& ylabel, int col,
                  const std::string& marks) {
    const auto p = dir / (name + "." + options.format);
    images.push_back(p);
    gp << "set output " << Quote(p) << "\nset title '" << title << "'\nset xlabel 'true airspeed (kt)'\n"
       << "set ylabel '" << ylabel << "'\nplot ";
    for (std::size_t i = 0; i < curves.size(); ++i) {
      gp << (i ? ", " : "") << "D index " << i << " using 1:($4 > 0 ? $" << col
         << " : NaN) with lines lw 2 title '" << Number(curves[i].request.gross_mass_kg) << " kg, "
         << Number(curves[i].request.altitude_m) << " m'";
    }
    gp << marks << "\n";
  };
  plot("fuel_flow", "fuel flow versus airspeed (aircraft, all engines)", "fuel flow (kg/h)", 2,
       ", O using 2:3 with points pt 7 ps 1.2 title 'Vbe', O using 4:5 with points pt 5 ps 1.2 title 'Vbr'");
  plot("specific_range", "specific air range versus airspeed", "specific range (km/kg)", 3,
       ", O using 4:6 with points pt 5 ps 1.2 title 'Vbr'");
  gp << "unset output\n";
  RunGnuplot(gnuplot, dir / "performance_plots.gp", gp.str(), images);
  return images;
}

std::filesystem::path WriteCeilingPlot(const std::vector<HoverCeiling>& ceilings,
                                       const std::filesystem::path& dir, const PlotOptions& options) {
  const std::string gnuplot = PreparePlots(dir, options);
  // One block per ISA deviation (in the order they first appear): mass, OGE, OGE -5 % power,
  // OGE +5 % power, IGE (NaN where a ceiling has no value).
  std::vector<double> devs;
  for (const auto& c : ceilings) {
    if (std::find(devs.begin(), devs.end(), c.request.isa_dev_K) == devs.end()) devs.push_back(c.request.isa_dev_K);
  }
  auto value = [](const CeilingValue& v) { return v.altitude_m ? Number(*v.altitude_m) : std::string("NaN"); };
  std::ostringstream data;
  data << "# gross_kg oge_m oge_power_minus5_m oge_power_plus5_m ige_m (one block per ISA deviation)\n";
  for (double d : devs) {
    data << "# ISA " << (d >= 0 ? "+" : "") << Number(d) << " K\n";
    for (const auto& c : ceilings) {
      if (c.request.isa_dev_K != d) continue;
      data << Number(c.request.gross_mass_kg) << " " << value(c.oge) << " " << value(c.oge_power_minus5)
           << " " << value(c.oge_power_plus5) << " " << value(c.ige) << "\n";
    }
    data << "\n\n";
  }
  const auto data_path = dir / "hover_ceiling.dat";
  WriteTextFile(data_path, data.str());
  const auto image = dir / ("hover_ceiling." + options.format);
  std::ostringstream gp;
  gp << "# Generated by hector_mission_report: hover ceilings versus gross mass\n"
     << "set terminal " << Terminal(options) << "\n"
     << "set datafile commentschars '#'\nset grid\nset key outside right\n"
     << "D = " << Quote(data_path) << "\nset output " << Quote(image) << "\n"
     << "set title 'hover ceiling (take-off power; bars: hover power +-5 %)'\n"
     << "set xlabel 'gross mass (kg)'\nset ylabel 'altitude (m)'\nplot ";
  for (std::size_t i = 0; i < devs.size(); ++i) {
    const std::string isa = "ISA" + std::string(devs[i] >= 0 ? "+" : "") + Number(devs[i]);
    gp << (i ? ", " : "") << "D index " << i << " using 1:2:4:3 with yerrorlines lw 2 title 'OGE " << isa
       << "', D index " << i << " using 1:5 with linespoints lw 2 dt 2 title 'IGE " << isa << "'";
  }
  gp << "\nunset output\n";
  RunGnuplot(gnuplot, dir / "hover_ceiling.gp", gp.str(), {image});
  return image;
}

std::vector<std::filesystem::path> WritePayloadRangePlot(const std::vector<PayloadRange>& studies,
                                                         const std::filesystem::path& dir,
                                                         const PlotOptions& options) {
  const std::string gnuplot = PreparePlots(dir, options);
  // One block per study: range, payload (converged points); a second file with the corners.
  std::ostringstream data, corners;
  data << "# range_km payload_kg fuel_kg limited_by (one block per study, converged points)\n";
  corners << "# block range_km payload_kg corner\n";
  for (std::size_t i = 0; i < studies.size(); ++i) {
    data << "# mass model " << studies[i].mass_model << "\n";
    for (const auto& p : studies[i].points) {
      if (!p.converged) continue;
      data << Number(p.range_km) << " " << Number(p.payload_kg) << " " << Number(p.fuel_kg) << " "
           << p.limited_by << "\n";
      if (!p.corner.empty()) {
        corners << i << " " << Number(p.range_km) << " " << Number(p.payload_kg) << " " << p.corner
                << "\n";
      }
    }
    data << "\n\n";
  }
  const auto data_path = dir / "payload_range.dat";
  const auto corners_path = dir / "payload_range_corners.dat";
  WriteTextFile(data_path, data.str());
  WriteTextFile(corners_path, corners.str());
  const auto image = dir / ("payload_range." + options.format);
  std::ostringstream gp;
  gp << "# Generated by hector_mission_report: payload-range diagram (paper fig. 9 style)\n"
     << "set terminal " << Terminal(options) << "\n"
     << "set datafile commentschars '#'\nset grid\nset key bottom left noenhanced\nset offsets 0, graph 0.15, graph 0.1, 0\n"
     << "D = " << Quote(data_path) << "\nC = " << Quote(corners_path) << "\n"
     << "set output " << Quote(image) << "\n"
     << "set title 'payload versus range'\nset xlabel 'range (km)'\nset ylabel 'payload (kg)'\n"
     << "set xrange [0:*]\nset yrange [0:*]\nplot ";
  for (std::size_t i = 0; i < studies.size(); ++i) {
    gp << (i ? ", " : "") << "D index " << i << " using 1:2 with linespoints lw 2 pt 7 ps 0.6 title '"
       << studies[i].mass_model << " (OW " << Number(studies[i].operating_mass_kg) << " kg)'";
  }
  gp << ", C using 2:3 with points pt 6 ps 2 lc rgb 'black' title 'corners'"
     << ", C using 2:3:4 with labels offset 1,1 left font ',9' noenhanced notitle\n"
     << "unset output\n";
  RunGnuplot(gnuplot, dir / "payload_range.gp", gp.str(), {image});
  return {image};
}

// ------------------------------------------------------------------------------ summary
std::string FormatSummary(const MissionResult& r) {
  std::ostringstream o;
  o << std::fixed;
  auto line = [&](const std::string& label, double v, int prec, const std::string& unit) {
    o << "  " << std::left << std::setw(34) << label << std::right << std::setw(14)
      << std::setprecision(prec) << v << " " << unit << "\n";
  };
  o << "mission " << r.mission << ": " << MissionStatusName(r.status) << " — " << r.message << "\n";
  o << "totals (cf. paper table 2)\n";
  line("time", r.time_s, 0, "s");
  line("range", r.range_km, 2, "km");
  line("fuel burn", r.fuel_burn_kg, 3, "kg");
  line("CO2", r.co2_kg, 3, "kg");
  line("H2O", r.h2o_kg, 3, "kg");
  for (const auto& [c, v] : r.nox_kg) line("NOx (" + c + ")", v * 1000.0, 1, "g");
  line("take-off fuel", r.takeoff_fuel_kg, 3, "kg");
  line("reserve (" + r.reserve_policy + ")", r.reserve_kg, 3, "kg");
  line("take-off mass", r.takeoff_mass_kg, 1, "kg");
  line("idle time", r.idle_time_s, 0, "s");
  line("idle fuel", r.idle_fuel_kg, 3, "kg");
  line("idle SFC", r.idle_sfc_kg_per_J * 3.6e6, 4, "kg/(kW h)");
  o << "mean quantities and FOCA comparison (cf. paper table 3)\n";
  line("P_mean per engine", r.p_mean_hp, 2, "hp");
  line("Wf_mean per engine (model)", r.wf_mean_kg_per_s, 5, "kg/s");
  line("Wf_mean per engine (FOCA)", r.foca.foca_fuel_flow_kg_per_s, 5, "kg/s");
  for (const auto& [c, v] : r.ei_nox_mean_g_per_kg) line("EI_NOx(P_mean) " + c, v, 3, "g/kg");
  line("fuel burn t*Wf_mean*N (model)", r.foca.fuel_burn_kg, 3, "kg");
  line("  relative error", r.foca.re_fuel_burn_pct, 2, "%");
  line("fuel burn t*FF_FOCA*N", r.foca.foca_fuel_burn_kg, 3, "kg");
  line("  relative error", r.foca.re_foca_fuel_burn_pct, 2, "%");
  for (const auto& [c, v] : r.foca.nox_kg) {
    line("NOx simplified (" + c + ")", v * 1000.0, 1, "g");
    auto it = r.foca.re_nox_pct.find(c);
    if (it != r.foca.re_nox_pct.end()) line("  relative error", it->second, 2, "%");
  }
  o << "fuel iterations (" << r.iterations << ", " << r.provenance.schedule << ", tolerance "
    << std::scientific << std::setprecision(1) << r.provenance.tolerance << std::fixed << ")\n";
  for (const auto& h : r.history) {
    o << "  " << std::setw(3) << h.iteration << "  take-off fuel " << std::setprecision(4)
      << std::setw(10) << h.takeoff_fuel_kg << " kg  burn " << std::setw(10) << h.fuel_burn_kg
      << " kg  residual " << std::scientific << std::setprecision(3) << h.residual << std::fixed
      << "\n";
  }
  if (r.infeasible) {
    const auto& i = *r.infeasible;
    o << "infeasible at segment " << i.segment << " (" << i.task_label << "): " << i.what << " — "
      << i.reason;
    if (!i.margin_unit.empty()) {
      o << " [margin " << std::setprecision(1) << i.margin << " " << i.margin_unit << "]";
    }
    o << "\n";
  }
  const auto& p = r.provenance;
  o << "evaluations: trim " << p.trim_counters.points << " points / " << p.trim_counters.requests
    << " requests, engine " << p.engine_counters.points << " / " << p.engine_counters.requests
    << ", emissions " << p.emissions_counters.points << " / " << p.emissions_counters.requests
    << "; wall time " << std::setprecision(3) << p.wall_time_s << " s\n";
  for (const auto& s : p.services) {
    o << "  " << s.service << " " << s.instance_id << ": " << s.requests << " requests, "
      << s.points << " points\n";
  }
  return o.str();
}

std::string FormatComparison(const MissionResult& r, const PublishedComparison& pub) {
  std::ostringstream o;
  o << std::fixed;
  o << pub.label << " (" << pub.source << "): comparison only, never a calibration target\n";
  o << "  " << std::left << std::setw(36) << "quantity" << std::right << std::setw(12) << "hector"
    << std::setw(12) << pub.label << std::setw(12) << "diff" << "\n";
  auto row = [&](const std::string& label, std::optional<double> ours, std::optional<double> theirs,
                 int prec, const std::string& unit, bool relative) {
    if (!theirs) return;
    o << "  " << std::left << std::setw(36) << label + " [" + unit + "]" << std::right
      << std::setprecision(prec) << std::setw(12);
    if (ours) {
      o << *ours;
    } else {
      o << "-";
    }
    o << std::setw(12) << *theirs << std::setw(12);
    if (!ours) {
      o << "-";
    } else if (relative && *theirs != 0.0) {
      std::ostringstream d;
      d << std::fixed << std::setprecision(1) << std::showpos << 100.0 * (*ours / *theirs - 1.0) << " %";
      o << d.str();
    } else {
      std::ostringstream d;
      d << std::fixed << std::setprecision(prec) << std::showpos << (*ours - *theirs);
      o << d.str();
    }
    o << "\n";
  };
  auto at = [](const std::map<std::string, double>& m, const std::string& k) -> std::optional<double> {
    const auto it = m.find(k);
    if (it == m.end()) return std::nullopt;
    return it->second;
  };
  auto rel = [&](const std::string& k) -> std::optional<double> {
    const auto a = at(r.nox_kg, "foca-approx"), b = at(r.nox_kg, k);
    if (!a || !b || *a == 0.0) return std::nullopt;
    return 100.0 * (*b / *a - 1.0);
  };
  row("time", r.time_s, pub.time_s, 0, "s", true);
  row("range", r.range_km, pub.range_km, 2, "km", true);
  row("fuel burn", r.fuel_burn_kg, pub.fuel_burn_kg, 2, "kg", true);
  row("CO2", r.co2_kg, pub.co2_kg, 2, "kg", true);
  row("H2O", r.h2o_kg, pub.h2o_kg, 2, "kg", true);
  const auto nox = at(r.nox_kg, "foca-approx");
  row("NOx (foca-approx)", nox, pub.nox_foca_approx_kg, 3, "kg", true);
  row("NOx foca-lower vs foca-approx", rel("foca-lower"), pub.nox_foca_lower_rel_pct, 2, "%", false);
  row("NOx foca-upper vs foca-approx", rel("foca-upper"), pub.nox_foca_upper_rel_pct, 2, "%", false);
  row("P_mean per engine", r.p_mean_hp, pub.p_mean_per_engine_hp, 1, "hp", true);
  row("Wf_mean per engine", r.wf_mean_kg_per_s, pub.wf_mean_per_engine_kg_per_s, 4, "kg/s", true);
  row("EI_NOx(P_mean) foca-approx", at(r.ei_nox_mean_g_per_kg, "foca-approx"),
      pub.ei_nox_mean_foca_approx_g_per_kg, 2, "g/kg", true);
  row("EI_NOx(P_mean) foca-lower", at(r.ei_nox_mean_g_per_kg, "foca-lower"),
      pub.ei_nox_mean_foca_lower_g_per_kg, 2, "g/kg", true);
  row("EI_NOx(P_mean) foca-upper", at(r.ei_nox_mean_g_per_kg, "foca-upper"),
      pub.ei_nox_mean_foca_upper_g_per_kg, 2, "g/kg", true);
  row("RE fuel burn (simplified)", r.foca.re_fuel_burn_pct, pub.re_fuel_burn_pct, 2, "%", false);
  row("RE NOx foca-approx (simplified)", at(r.foca.re_nox_pct, "foca-approx"), pub.re_nox_foca_approx_pct,
      2, "%", false);
  row("RE NOx foca-lower (simplified)", at(r.foca.re_nox_pct, "foca-lower"), pub.re_nox_foca_lower_pct,
      2, "%", false);
  row("RE NOx foca-upper (simplified)", at(r.foca.re_nox_pct, "foca-upper"), pub.re_nox_foca_upper_pct,
      2, "%", false);
  std::optional<double> idle_hp;
  if (r.idle_time_s > 0.0) {
    double e = 0.0, t = 0.0;
    for (const auto& s : r.segments) {
      if (!s.idle) continue;
      e += s.engine_power_W * s.duration_s;
      t += s.duration_s;
    }
    if (t > 0.0) idle_hp = e / t / units::kWattsPerHorsepower;
  }
  row("idle power per engine", idle_hp, pub.idle_power_per_engine_hp, 1, "hp", true);
  row("idle share of mission time", r.time_s > 0.0 ? std::optional<double>(r.idle_time_s / r.time_s) : std::nullopt,
      pub.idle_time_fraction, 3, "-", false);
  return o.str();
}

}  // namespace hector::mission
