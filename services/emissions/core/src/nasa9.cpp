#include "hector/emissions/nasa9.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "hector/common/errors.hpp"

namespace hector::emissions {

namespace {

std::string Trim(std::string_view s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

bool StartsWithWord(std::string_view line, std::string_view word) {
  std::string t = Trim(line);
  if (t.size() < word.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(t[i])) !=
        std::tolower(static_cast<unsigned char>(word[i]))) {
      return false;
    }
  }
  return t.size() == word.size() || std::isspace(static_cast<unsigned char>(t[word.size()]));
}

/// Line reader with 1-based line numbers and fixed-column field access.
class Lines {
 public:
  Lines(std::string_view text, std::string file) : file_(std::move(file)) {
    std::size_t pos = 0;
    while (pos <= text.size()) {
      std::size_t nl = text.find('\n', pos);
      if (nl == std::string_view::npos) nl = text.size();
      std::string line(text.substr(pos, nl - pos));
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(std::move(line));
      if (nl == text.size()) break;
      pos = nl + 1;
    }
  }
  std::size_t size() const { return lines_.size(); }
  const std::string& at(std::size_t i) const { return lines_[i]; }
  const std::string& file() const { return file_; }

  [[noreturn]] void Fail(std::size_t i, int column, const std::string& field,
                         const std::string& value, const std::string& rule) const {
    throw ConfigError(SourceLocation{file_, static_cast<int>(i + 1), column}, field, value, rule);
  }

  /// Columns [first, first+width) (1-based first), padded with blanks past the end of the line.
  std::string Field(std::size_t i, int first, int width) const {
    const std::string& l = lines_[i];
    std::string out(static_cast<std::size_t>(width), ' ');
    for (int k = 0; k < width; ++k) {
      std::size_t c = static_cast<std::size_t>(first - 1 + k);
      if (c < l.size()) out[static_cast<std::size_t>(k)] = l[c];
    }
    return out;
  }

  /// A Fortran real (D or E exponent) in fixed columns; blank is an error unless allowed.
  double Number(std::size_t i, int first, int width, const std::string& field,
                bool blank_is_zero = false) const {
    std::string raw = Field(i, first, width);
    std::string t = Trim(raw);
    if (t.empty()) {
      if (blank_is_zero) return 0.0;
      Fail(i, first, field, "\"\"", "a number in columns " + Columns(first, width));
    }
    std::string s = t;
    for (char& ch : s) {
      if (ch == 'D' || ch == 'd') ch = 'E';
    }
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
      Fail(i, first, field, "\"" + t + "\"", "a finite number in columns " + Columns(first, width));
    }
    return v;
  }

  int Integer(std::size_t i, int first, int width, const std::string& field) const {
    std::string t = Trim(Field(i, first, width));
    if (t.empty()) t = "0";
    char* end = nullptr;
    long v = std::strtol(t.c_str(), &end, 10);
    if (*end != '\0') {
      Fail(i, first, field, "\"" + t + "\"", "an integer in columns " + Columns(first, width));
    }
    return static_cast<int>(v);
  }

  static std::string Columns(int first, int width) {
    return std::to_string(first) + "-" + std::to_string(first + width - 1);
  }

 private:
  std::string file_;
  std::vector<std::string> lines_;
};

bool IsComment(const std::string& line) {
  std::string t = Trim(line);
  return t.empty() || t[0] == '!' || t[0] == '#';
}

void EvaluateInterval(const Nasa9Interval& iv, double t, double* cp, double* h, double* s) {
  const auto& a = iv.a;
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double t4 = t3 * t;
  const double inv = 1.0 / t;
  const double inv2 = inv * inv;
  const double lnt = std::log(t);
  if (cp != nullptr) {
    *cp = a[0] * inv2 + a[1] * inv + a[2] + a[3] * t + a[4] * t2 + a[5] * t3 + a[6] * t4;
  }
  if (h != nullptr) {
    *h = -a[0] * inv2 + a[1] * lnt * inv + a[2] + a[3] * t / 2.0 + a[4] * t2 / 3.0 +
         a[5] * t3 / 4.0 + a[6] * t4 / 5.0 + iv.b1 * inv;
  }
  if (s != nullptr) {
    *s = -a[0] * inv2 / 2.0 - a[1] * inv + a[2] * lnt + a[3] * t + a[4] * t2 / 2.0 +
         a[5] * t3 / 3.0 + a[6] * t4 / 4.0 + iv.b2;
  }
}

}  // namespace

std::string NormalizeElementSymbol(std::string_view symbol) {
  std::string s = Trim(symbol);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i] = static_cast<char>(i == 0 ? std::toupper(static_cast<unsigned char>(s[i]))
                                    : std::tolower(static_cast<unsigned char>(s[i])));
  }
  return s;
}

double Species::t_min_K() const { return intervals.empty() ? 0.0 : intervals.front().t_min_K; }
double Species::t_max_K() const { return intervals.empty() ? 0.0 : intervals.back().t_max_K; }

const Nasa9Interval& Species::IntervalAt(double t_K) const {
  if (intervals.empty()) {
    throw ModelError("thermo " + name, "T_K", std::to_string(t_K),
                     "species has no NASA-9 intervals (assigned enthalpy only)");
  }
  for (const auto& iv : intervals) {
    if (t_K <= iv.t_max_K) return iv;
  }
  return intervals.back();
}

double Species::CpOverR(double t_K) const {
  double cp = 0.0;
  EvaluateInterval(IntervalAt(t_K), t_K, &cp, nullptr, nullptr);
  return cp;
}
double Species::HOverRT(double t_K) const {
  if (intervals.empty() && std::abs(t_K - assigned_T_K) < 1e-9) {
    return hf298_J_per_mol / (kGasConstant_J_per_mol_K * t_K);
  }
  double h = 0.0;
  EvaluateInterval(IntervalAt(t_K), t_K, nullptr, &h, nullptr);
  return h;
}
double Species::SOverR(double t_K) const {
  double s = 0.0;
  EvaluateInterval(IntervalAt(t_K), t_K, nullptr, nullptr, &s);
  return s;
}

double Species::Atoms(std::string_view element) const {
  for (const auto& [e, n] : elements) {
    if (e == element) return n;
  }
  return 0.0;
}

ThermoDatabase ThermoDatabase::Load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(SourceLocation{path.string(), 0, 0}, "thermo file", path.string(),
                      "an existing, readable NASA-9 thermo.inp file");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), path.string());
}

ThermoDatabase ThermoDatabase::Parse(std::string_view text, const std::string& file) {
  Lines lines(text, file);
  ThermoDatabase db;
  db.file_ = file;
  std::size_t i = 0;
  // Header: comments, then the "thermo" keyword line, then the line of global temperature ranges.
  while (i < lines.size() && IsComment(lines.at(i))) ++i;
  if (i >= lines.size() || !StartsWithWord(lines.at(i), "thermo")) {
    lines.Fail(std::min(i, lines.size() - 1), 1, "header",
               i < lines.size() ? "\"" + Trim(lines.at(i)) + "\"" : "end of file",
               "the first non-comment line is the keyword 'thermo'");
  }
  ++i;
  while (i < lines.size() && IsComment(lines.at(i))) ++i;
  if (i >= lines.size())
    lines.Fail(lines.size() - 1, 1, "header", "end of file",
               "a line of global temperature ranges follows 'thermo'");
  for (int k = 0; k < 4; ++k) lines.Number(i, 1 + 10 * k, 10, "global temperature range");
  ++i;

  bool reactants = false;
  bool ended = false;
  while (i < lines.size()) {
    const std::string& line = lines.at(i);
    if (IsComment(line)) {
      ++i;
      continue;
    }
    std::string t = Trim(line);
    if (StartsWithWord(line, "END")) {
      std::string up = t;
      for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (up.rfind("END PRODUCTS", 0) == 0) {
        reactants = true;
        ++i;
        continue;
      }
      ended = true;
      break;
    }
    // Name line: name in columns 1-18 (first token), comments after.
    Species sp;
    sp.source_line = static_cast<int>(i + 1);
    std::string name_field = Trim(lines.Field(i, 1, 18));
    std::size_t sp_end = name_field.find_first_of(" \t");
    sp.name = name_field.substr(0, sp_end);
    if (sp.name.empty()) lines.Fail(i, 1, "species name", "\"\"", "a name in columns 1-18");
    sp.comment = line.size() > 18 ? Trim(std::string_view(line).substr(18)) : std::string();
    sp.reactant_only = reactants;
    const std::string where = "species " + sp.name;
    if (db.index_.count(sp.name) != 0) {
      lines.Fail(i, 1, where, "\"" + sp.name + "\"", "each species name appears once");
    }
    auto need_line = [&](std::size_t k, const std::string& what) {
      if (k >= lines.size() || StartsWithWord(lines.at(k), "END")) {
        lines.Fail(std::min(k, lines.size() - 1), 1, where, "end of block",
                   "the block continues with " + what);
      }
    };
    // Line 2: intervals, reference code, formula, phase, molar mass, heat of formation.
    ++i;
    need_line(i, "the formula line");
    const int n_intervals = lines.Integer(i, 1, 2, where + ".intervals");
    if (n_intervals < 0 || n_intervals > 9) {
      lines.Fail(i, 1, where + ".intervals", std::to_string(n_intervals), "0 to 9 intervals");
    }
    sp.reference = Trim(lines.Field(i, 4, 6));
    for (int k = 0; k < 5; ++k) {
      const int col = 11 + 8 * k;
      std::string sym = Trim(lines.Field(i, col, 2));
      double count = lines.Number(i, col + 2, 6, where + ".formula", true);
      if (sym.empty()) {
        if (count != 0.0) {
          lines.Fail(i, col, where + ".formula", std::to_string(count),
                     "an atom count needs an element symbol in columns " + Lines::Columns(col, 2));
        }
        continue;
      }
      for (char c : sym) {
        if (!std::isalpha(static_cast<unsigned char>(c))) {
          lines.Fail(i, col, where + ".formula", "\"" + sym + "\"",
                     "an element symbol of letters in columns " + Lines::Columns(col, 2));
        }
      }
      if (count == 0.0) continue;
      if (count < 0.0 && NormalizeElementSymbol(sym) != "E") {
        lines.Fail(i, col + 2, where + ".formula", std::to_string(count), "atom counts >= 0");
      }
      sp.elements.emplace_back(NormalizeElementSymbol(sym), count);
    }
    sp.condensed = lines.Integer(i, 51, 2, where + ".phase") != 0;
    const double m_g_per_mol = lines.Number(i, 53, 13, where + ".molar_mass");
    if (m_g_per_mol <= 0.0) {
      lines.Fail(i, 53, where + ".molar_mass", std::to_string(m_g_per_mol), "molar mass > 0");
    }
    sp.molar_mass_kg_per_mol = m_g_per_mol * 1e-3;
    sp.hf298_J_per_mol = lines.Number(i, 66, 15, where + ".heat_of_formation");
    if (sp.elements.empty()) {
      lines.Fail(i, 11, where + ".formula", "empty", "at least one element with a count");
    }
    if (sp.name == "Air") {
      // NASA CEA's database compiler replaces the rounded printed formula of 'Air' by the exact
      // composition of dry air N2/O2/Ar/CO2 = 78.084/20.9476/0.9365/0.0319 mol %
      // (nasa/cea source/database_compile.f90; noted in the header of nasa9_cea_subset.inp).
      sp.elements = {{"N", 1.56168}, {"O", 0.41959}, {"Ar", 0.009365}, {"C", 0.000319}};
    }
    if (n_intervals == 0) {
      ++i;
      need_line(i, "the assigned-temperature line");
      sp.assigned_T_K = lines.Number(i, 1, 11, where + ".assigned_T");
      ++i;
    } else {
      ++i;
      for (int k = 0; k < n_intervals; ++k) {
        const std::string f = where + ".intervals[" + std::to_string(k) + "]";
        need_line(i, "interval " + std::to_string(k + 1) + " of " + std::to_string(n_intervals));
        Nasa9Interval iv;
        iv.t_min_K = lines.Number(i, 1, 11, f + ".t_min");
        iv.t_max_K = lines.Number(i, 12, 11, f + ".t_max");
        if (!(iv.t_min_K > 0.0 && iv.t_max_K > iv.t_min_K)) {
          lines.Fail(i, 1, f + ".T_range",
                     std::to_string(iv.t_min_K) + ".." + std::to_string(iv.t_max_K),
                     "0 < t_min < t_max");
        }
        if (!sp.intervals.empty() && std::abs(sp.intervals.back().t_max_K - iv.t_min_K) > 1e-6) {
          lines.Fail(i, 1, f + ".t_min", std::to_string(iv.t_min_K),
                     "intervals are contiguous (previous t_max " +
                         std::to_string(sp.intervals.back().t_max_K) + ")");
        }
        const int n_coef = lines.Integer(i, 23, 1, f + ".coefficients");
        if (n_coef != 7) {
          lines.Fail(i, 23, f + ".coefficients", std::to_string(n_coef),
                     "7 coefficients (NASA 9-coefficient form)");
        }
        static constexpr std::array<double, 8> kExponents{-2, -1, 0, 1, 2, 3, 4, 0};
        for (int e = 0; e < 8; ++e) {
          double x = lines.Number(i, 24 + 5 * e, 5, f + ".exponents");
          if (x != kExponents[static_cast<std::size_t>(e)]) {
            lines.Fail(i, 24 + 5 * e, f + ".exponents", std::to_string(x),
                       "the standard exponents -2 -1 0 1 2 3 4 0");
          }
        }
        ++i;
        need_line(i, "coefficients a1-a5");
        for (int c = 0; c < 5; ++c) {
          iv.a[static_cast<std::size_t>(c)] =
              lines.Number(i, 1 + 16 * c, 16, f + ".a" + std::to_string(c + 1));
        }
        ++i;
        need_line(i, "coefficients a6, a7, b1, b2");
        iv.a[5] = lines.Number(i, 1, 16, f + ".a6");
        iv.a[6] = lines.Number(i, 17, 16, f + ".a7");
        iv.b1 = lines.Number(i, 49, 16, f + ".b1");
        iv.b2 = lines.Number(i, 65, 16, f + ".b2");
        sp.intervals.push_back(iv);
        ++i;
      }
    }
    db.index_.emplace(sp.name, db.species_.size());
    db.species_.push_back(std::move(sp));
  }
  if (!ended) {
    lines.Fail(lines.size() - 1, 1, "file", "end of file", "the data end with 'END REACTANTS'");
  }
  if (db.species_.empty()) lines.Fail(i, 1, "file", "no species", "at least one species block");
  return db;
}

const Species* ThermoDatabase::Find(std::string_view name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : &species_[it->second];
}

const Species& ThermoDatabase::Get(std::string_view name) const {
  const Species* s = Find(name);
  if (s == nullptr) {
    throw ConfigError(SourceLocation{file_, 0, 0}, "species", std::string(name),
                      "a species defined in the thermo data");
  }
  return *s;
}

std::vector<std::string> ThermoDatabase::GasProductNames() const {
  std::vector<std::string> out;
  for (const auto& s : species_) {
    if (!s.reactant_only && !s.condensed) out.push_back(s.name);
  }
  return out;
}

}  // namespace hector::emissions
