#include "hector/emissions/equilibrium.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hector/common/errors.hpp"

namespace hector::emissions {

namespace {

// RP-1311 section 3.3: species with n_j/n below 1e-8 (ln = -18.420681) are "trace" for the
// control factor; they may rise by at most to n_j/n = 1e-4 (ln = -9.2103404) in one step.
constexpr double kTraceLn = 18.420681;
constexpr double kTraceTargetLn = 9.2103404;
// CEA cold start: n = 0.1 kg-mol per kg of mixture spread evenly (RP-1311 section 3.2).
constexpr double kColdStartTotal_mol_per_kg = 100.0;

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

}  // namespace

std::string_view TerminationName(Termination t) {
  switch (t) {
    case Termination::kConverged:
      return "converged";
    case Termination::kNoConvergence:
      return "no_convergence";
    case Termination::kFailure:
      return "failure";
  }
  return "failure";
}

bool EquilibriumOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* msg) {
    if (why != nullptr) *why = msg;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations >= 1");
  if (!(composition_tolerance > 0.0 && composition_tolerance < 1e-2)) {
    return fail("0 < composition_tolerance < 1e-2");
  }
  if (!(temperature_tolerance > 0.0 && temperature_tolerance < 1e-2)) {
    return fail("0 < temperature_tolerance < 1e-2");
  }
  if (!(element_tolerance > 0.0 && element_tolerance < 1e-3)) {
    return fail("0 < element_tolerance < 1e-3");
  }
  if (!(min_temperature_K > 0.0 && max_temperature_K > min_temperature_K)) {
    return fail("0 < min_temperature_K < max_temperature_K");
  }
  if (!(initial_temperature_K >= min_temperature_K && initial_temperature_K <= max_temperature_K)) {
    return fail("min_temperature_K <= initial_temperature_K <= max_temperature_K");
  }
  return true;
}

std::vector<double> EquilibriumState::MoleFractions() const {
  double sum = 0.0;
  for (double n : species_mol_per_kg) sum += n;
  std::vector<double> x(species_mol_per_kg.size(), 0.0);
  if (sum <= 0.0) return x;
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = species_mol_per_kg[j] / sum;
  return x;
}

std::string EquilibriumSummary::BriefReport() const {
  return std::string(TerminationName(termination)) + " after " + std::to_string(iterations) +
         " iterations (final residual " + Num(final_residual) + ")" +
         (message.empty() ? "" : ": " + message);
}

EquilibriumSolver::EquilibriumSolver(const ThermoDatabase& db,
                                     const std::vector<std::string>& species) {
  if (species.empty()) {
    throw ConfigError(SourceLocation{db.file(), 0, 0}, "species", "[]",
                      "at least one product species");
  }
  for (const auto& name : species) {
    const Species* s = db.Find(name);
    if (s == nullptr) {
      throw ConfigError(SourceLocation{db.file(), 0, 0}, "species", name,
                        "a species defined in the thermo data");
    }
    if (s->condensed || s->intervals.empty()) {
      throw ConfigError(SourceLocation{db.file(), s->source_line, 0}, "species", name,
                        "a gaseous species with NASA-9 intervals (condensed products are not "
                        "supported)");
    }
    if (std::find(names_.begin(), names_.end(), name) != names_.end()) {
      throw ConfigError(SourceLocation{db.file(), 0, 0}, "species", name,
                        "each product species listed once");
    }
    for (const auto& [e, n] : s->elements) {
      if (e == "E") {
        throw ConfigError(SourceLocation{db.file(), s->source_line, 0}, "species", name,
                          "neutral species (ions are not supported)");
      }
      if (std::find(elements_.begin(), elements_.end(), e) == elements_.end()) {
        elements_.push_back(e);
      }
    }
    names_.push_back(name);
    data_.push_back(s);
  }
  a_.assign(elements_.size() * names_.size(), 0.0);
  for (std::size_t j = 0; j < names_.size(); ++j) {
    for (const auto& [e, n] : data_[j]->elements) {
      const auto i = static_cast<std::size_t>(ElementIndex(e));
      a_[i * names_.size() + j] += n;
    }
  }
}

int EquilibriumSolver::SpeciesIndex(std::string_view name) const {
  for (std::size_t j = 0; j < names_.size(); ++j) {
    if (names_[j] == name) return static_cast<int>(j);
  }
  return -1;
}

int EquilibriumSolver::ElementIndex(std::string_view symbol) const {
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    if (elements_[i] == symbol) return static_cast<int>(i);
  }
  return -1;
}

double EquilibriumSolver::Enthalpy_J_per_kg(const EquilibriumState& s) const {
  double h = 0.0;
  for (std::size_t j = 0; j < names_.size(); ++j) {
    if (s.species_mol_per_kg[j] > 0.0) {
      h += s.species_mol_per_kg[j] * data_[j]->H_J_per_mol(s.temperature_K);
    }
  }
  return h;
}

double EquilibriumSolver::ChemicalPotentialOverRT(const EquilibriumState& s, std::size_t j) const {
  double sum = 0.0;
  for (double n : s.species_mol_per_kg) sum += n;
  const double t = s.temperature_K;
  return data_[j]->HOverRT(t) - data_[j]->SOverR(t) + s.ln_species[j] - std::log(sum) +
         std::log(s.pressure_Pa / kStandardPressure_Pa);
}

EquilibriumSummary EquilibriumSolver::Solve(const EquilibriumProblem& problem,
                                            const EquilibriumOptions& options,
                                            const EquilibriumState* warm_start,
                                            EquilibriumState* out) const {
  const std::string model = "equilibrium";
  std::string why;
  if (!options.IsValid(&why)) throw ModelError(model, "options", "", why);
  const std::size_t ns = names_.size();
  const std::size_t ne = elements_.size();
  if (problem.element_mol_per_kg.size() != ne) {
    throw ModelError(model, "element_mol_per_kg", std::to_string(problem.element_mol_per_kg.size()),
                     "one amount per element of the species set (" + std::to_string(ne) + ")");
  }
  if (!(problem.pressure_Pa > 0.0) || !std::isfinite(problem.pressure_Pa)) {
    throw ModelError(model, "pressure_Pa", Num(problem.pressure_Pa), "P > 0");
  }
  const bool hp = problem.kind == EquilibriumProblemKind::kHP;
  if (!hp && !(problem.temperature_K >= options.min_temperature_K &&
               problem.temperature_K <= options.max_temperature_K)) {
    throw ModelError(model, "temperature_K", Num(problem.temperature_K),
                     "within [" + Num(options.min_temperature_K) + ", " +
                         Num(options.max_temperature_K) + "] K");
  }
  if (hp && !std::isfinite(problem.enthalpy_J_per_kg)) {
    throw ModelError(model, "enthalpy_J_per_kg", Num(problem.enthalpy_J_per_kg), "finite");
  }
  double b0_max = 0.0;
  for (std::size_t i = 0; i < ne; ++i) {
    const double b = problem.element_mol_per_kg[i];
    if (!(b >= 0.0) || !std::isfinite(b)) {
      throw ModelError(model, "element_mol_per_kg[" + elements_[i] + "]", Num(b), ">= 0");
    }
    b0_max = std::max(b0_max, b);
  }
  if (b0_max <= 0.0) throw ModelError(model, "element_mol_per_kg", "0", "some element > 0");

  // Active elements (b_i0 > 0) and species made of active elements only; the others are absent.
  std::vector<std::size_t> el;
  for (std::size_t i = 0; i < ne; ++i) {
    if (problem.element_mol_per_kg[i] > 0.0) el.push_back(i);
  }
  std::vector<std::size_t> sp;
  for (std::size_t j = 0; j < ns; ++j) {
    bool ok = true;
    for (std::size_t i = 0; i < ne; ++i) {
      if (Atoms(i, j) != 0.0 && problem.element_mol_per_kg[i] <= 0.0) ok = false;
    }
    if (ok) sp.push_back(j);
  }
  for (std::size_t i : el) {
    bool carried = false;
    for (std::size_t j : sp) carried = carried || Atoms(i, j) != 0.0;
    if (!carried) {
      throw ModelError(model, "species", elements_[i],
                       "every element of the reactants is carried by some product species");
    }
  }
  const std::size_t nel = el.size();
  const std::size_t nsp = sp.size();
  const std::size_t m = nel + 1 + (hp ? 1 : 0);
  const double ln_p = std::log(problem.pressure_Pa / kStandardPressure_Pa);

  // Iterate: ln n_j, ln n, T.
  std::vector<double> ln_nj(ns, -std::numeric_limits<double>::infinity());
  double ln_n = 0.0;
  double t = hp ? options.initial_temperature_K : problem.temperature_K;
  const bool warm = warm_start != nullptr && warm_start->ln_species.size() == ns &&
                    warm_start->total_mol_per_kg > 0.0 && warm_start->temperature_K > 0.0;
  if (warm) {
    ln_n = std::log(warm_start->total_mol_per_kg);
    for (std::size_t j : sp) {
      const double l = warm_start->ln_species[j];
      // A species absent from the warm start restarts as a trace (n_j/n = 1e-20).
      ln_nj[j] = std::isfinite(l) ? l : ln_n - 46.0;
    }
    if (hp) {
      t = std::clamp(warm_start->temperature_K, options.min_temperature_K,
                     options.max_temperature_K);
    }
  } else {
    ln_n = std::log(kColdStartTotal_mol_per_kg);
    for (std::size_t j : sp) ln_nj[j] = std::log(kColdStartTotal_mol_per_kg / nsp);
  }

  std::vector<double> nj(ns, 0.0), h_rt(ns, 0.0), s_r(ns, 0.0), cp_r(ns, 0.0), mu(ns, 0.0),
      dln(ns, 0.0);
  Eigen::MatrixXd g(m, m);
  Eigen::VectorXd rhs(m);
  std::vector<double> pi(ne, 0.0);
  EquilibriumSummary summary;
  int clamped = 0;

  auto write_out = [&](void) {
    out->temperature_K = t;
    out->pressure_Pa = problem.pressure_Pa;
    out->species_mol_per_kg.assign(ns, 0.0);
    out->ln_species = ln_nj;
    for (std::size_t j : sp) out->species_mol_per_kg[j] = std::exp(ln_nj[j]);
    out->total_mol_per_kg = std::exp(ln_n);
    out->element_potentials = pi;
  };

  for (int it = 1; it <= options.max_iterations; ++it) {
    summary.iterations = it;
    const double n = std::exp(ln_n);
    double sum_n = 0.0;
    for (std::size_t j : sp) {
      const Species& s = *data_[j];
      const Nasa9Interval& iv = s.IntervalAt(t);
      const auto& a = iv.a;
      const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, inv = 1.0 / t, inv2 = inv * inv;
      const double lnt = std::log(t);
      cp_r[j] = a[0] * inv2 + a[1] * inv + a[2] + a[3] * t + a[4] * t2 + a[5] * t3 + a[6] * t4;
      h_rt[j] = -a[0] * inv2 + a[1] * lnt * inv + a[2] + a[3] * t / 2.0 + a[4] * t2 / 3.0 +
                a[5] * t3 / 4.0 + a[6] * t4 / 5.0 + iv.b1 * inv;
      s_r[j] = -a[0] * inv2 / 2.0 - a[1] * inv + a[2] * lnt + a[3] * t + a[4] * t2 / 2.0 +
               a[5] * t3 / 3.0 + a[6] * t4 / 4.0 + iv.b2;
      nj[j] = std::exp(ln_nj[j]);
      sum_n += nj[j];
      // RP-1311 eq. (2.11), ideal gas.
      mu[j] = h_rt[j] - s_r[j] + ln_nj[j] - ln_n + ln_p;
    }
    // RP-1311 eqs. (2.24)-(2.26), gases only: unknowns pi_i (active elements), Dln n, [Dln T].
    g.setZero();
    rhs.setZero();
    for (std::size_t k = 0; k < nel; ++k) {
      const std::size_t ek = el[k];
      double bk = 0.0;
      for (std::size_t kk = 0; kk < nel; ++kk) {
        const std::size_t ei = el[kk];
        double sum = 0.0;
        for (std::size_t j : sp) sum += Atoms(ek, j) * Atoms(ei, j) * nj[j];
        g(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(kk)) = sum;
      }
      double akn = 0.0, akh = 0.0, akmu = 0.0;
      for (std::size_t j : sp) {
        const double an = Atoms(ek, j) * nj[j];
        bk += an;
        akn += an;
        akh += an * h_rt[j];
        akmu += an * mu[j];
      }
      const auto kr = static_cast<Eigen::Index>(k);
      g(kr, static_cast<Eigen::Index>(nel)) = akn;
      if (hp) g(kr, static_cast<Eigen::Index>(nel + 1)) = akh;
      rhs(kr) = problem.element_mol_per_kg[ek] - bk + akmu;
    }
    {
      const auto r = static_cast<Eigen::Index>(nel);
      double sh = 0.0, smu = 0.0, shmu = 0.0, scp = 0.0, sh2 = 0.0;
      for (std::size_t j : sp) {
        sh += nj[j] * h_rt[j];
        smu += nj[j] * mu[j];
        shmu += nj[j] * h_rt[j] * mu[j];
        scp += nj[j] * cp_r[j];
        sh2 += nj[j] * h_rt[j] * h_rt[j];
      }
      for (std::size_t kk = 0; kk < nel; ++kk) {
        g(r, static_cast<Eigen::Index>(kk)) = g(static_cast<Eigen::Index>(kk), r);
      }
      g(r, r) = sum_n - n;
      if (hp) g(r, r + 1) = sh;
      rhs(r) = n - sum_n + smu;
      if (hp) {
        const auto q = r + 1;
        for (std::size_t kk = 0; kk < nel; ++kk) {
          g(q, static_cast<Eigen::Index>(kk)) = g(static_cast<Eigen::Index>(kk), q);
        }
        g(q, r) = sh;
        g(q, q) = scp + sh2;
        rhs(q) = problem.enthalpy_J_per_kg / (kGasConstant_J_per_mol_K * t) - sh + shmu;
      }
    }
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(g);
    Eigen::VectorXd x = lu.solve(rhs);
    if (!x.allFinite() || !(std::abs(lu.determinant()) > 0.0)) {
      summary.termination = Termination::kFailure;
      summary.message = "singular iteration matrix at iteration " + std::to_string(it) +
                        " (T = " + Num(t) +
                        " K): the gaseous product set may be unable to hold "
                        "the reactant elements (very rich mixtures need hydrocarbon products such "
                        "as CH4; condensed carbon is not modelled)";
      write_out();
      return summary;
    }
    std::fill(pi.begin(), pi.end(), 0.0);
    for (std::size_t k = 0; k < nel; ++k) pi[el[k]] = x(static_cast<Eigen::Index>(k));
    const double dln_n = x(static_cast<Eigen::Index>(nel));
    const double dln_t = hp ? x(static_cast<Eigen::Index>(nel + 1)) : 0.0;
    // RP-1311 eq. (2.18): species corrections.
    for (std::size_t j : sp) {
      double sum = 0.0;
      for (std::size_t k = 0; k < nel; ++k) sum += Atoms(el[k], j) * pi[el[k]];
      dln[j] = -mu[j] + sum + dln_n + h_rt[j] * dln_t;
    }
    // Control factor, RP-1311 eqs. (3.1)-(3.3).
    double big = 5.0 * std::max(std::abs(dln_t), std::abs(dln_n));
    double lambda = 1.0;
    for (std::size_t j : sp) {
      if (!(dln[j] > 0.0)) continue;
      if (ln_nj[j] - ln_n > -kTraceLn) {
        big = std::max(big, dln[j]);
      } else {
        const double d = dln[j] - dln_n;
        if (d > 0.0) lambda = std::min(lambda, std::abs((-(ln_nj[j] - ln_n) - kTraceTargetLn) / d));
      }
    }
    if (big > 2.0) lambda = std::min(lambda, 2.0 / big);
    // Convergence test on the full corrections (RP-1311 section 3.6).
    double resid = std::abs(dln_n) * n / sum_n;
    for (std::size_t j : sp) resid = std::max(resid, nj[j] * std::abs(dln[j]) / sum_n);
    summary.final_residual = std::max(resid, hp ? std::abs(dln_t) : 0.0);
    // Update.
    for (std::size_t j : sp) ln_nj[j] += lambda * dln[j];
    ln_n += lambda * dln_n;
    if (hp) {
      t *= std::exp(lambda * dln_t);
      if (t < options.min_temperature_K || t > options.max_temperature_K) {
        t = std::clamp(t, options.min_temperature_K, options.max_temperature_K);
        if (++clamped >= 3) {
          summary.termination = Termination::kFailure;
          summary.message = "temperature left the range of the thermo data [" +
                            Num(options.min_temperature_K) + ", " + Num(options.max_temperature_K) +
                            "] K";
          write_out();
          return summary;
        }
      } else {
        clamped = 0;
      }
    }
    if (!std::isfinite(t) || !std::isfinite(ln_n)) {
      summary.termination = Termination::kFailure;
      summary.message = "non-finite iterate at iteration " + std::to_string(it);
      write_out();
      return summary;
    }
    const bool small = resid <= options.composition_tolerance &&
                       (!hp || std::abs(dln_t) <= options.temperature_tolerance) && lambda == 1.0;
    if (small) {
      double worst = 0.0;
      for (std::size_t i : el) {
        double b = 0.0;
        for (std::size_t j : sp) b += Atoms(i, j) * std::exp(ln_nj[j]);
        worst = std::max(worst, std::abs(problem.element_mol_per_kg[i] - b));
      }
      if (worst <= options.element_tolerance * b0_max) {
        summary.termination = Termination::kConverged;
        summary.message.clear();
        write_out();
        return summary;
      }
    }
  }
  summary.termination = Termination::kNoConvergence;
  summary.message = "no convergence in " + std::to_string(options.max_iterations) +
                    " iterations (residual " + Num(summary.final_residual) + ", T = " + Num(t) +
                    " K)";
  write_out();
  return summary;
}

EquilibriumState StateFromPotentials(const EquilibriumSolver& solver, const double* w,
                                     double pressure_Pa) {
  EquilibriumState s;
  const std::size_t ns = solver.species().size();
  const std::size_t ne = solver.elements().size();
  s.temperature_K = w[0];
  s.pressure_Pa = pressure_Pa;
  const double ln_n = w[1];
  s.total_mol_per_kg = std::exp(ln_n);
  s.element_potentials.assign(w + 2, w + 2 + ne);
  s.ln_species.assign(ns, 0.0);
  s.species_mol_per_kg.assign(ns, 0.0);
  const double ln_p = std::log(pressure_Pa / kStandardPressure_Pa);
  for (std::size_t j = 0; j < ns; ++j) {
    const Species& sp = solver.species_data(j);
    double sum = 0.0;
    for (std::size_t i = 0; i < ne; ++i) sum += solver.Atoms(i, j) * s.element_potentials[i];
    const double t = s.temperature_K;
    double l = sum - (sp.HOverRT(t) - sp.SOverR(t)) - ln_p + ln_n;
    l = std::min(l, ln_n);
    s.ln_species[j] = l;
    s.species_mol_per_kg[j] = std::exp(l);
  }
  return s;
}

std::vector<double> PackWarmStart(const EquilibriumState& s) {
  std::vector<double> w;
  if (s.empty() || !(s.total_mol_per_kg > 0.0)) return w;
  w.reserve(2 + s.element_potentials.size());
  w.push_back(s.temperature_K);
  w.push_back(std::log(s.total_mol_per_kg));
  for (double pi : s.element_potentials) w.push_back(pi);
  return w;
}

}  // namespace hector::emissions
