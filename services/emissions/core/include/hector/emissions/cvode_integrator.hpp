#pragma once
// RAII wrapper of SUNDIALS CVODE 6 (BDF, Newton iteration with the dense direct linear solver) for
// small stiff systems y' = f(t, y). Owns the SUNContext, the N_Vector, the dense SUNMatrix, the
// linear solver and the CVODE memory; frees them in the destructor.
//
// No exception ever crosses the CVODE callbacks: the right-hand side is a std::function called
// inside a try/catch in the C callback; an exception, or a non-finite derivative, makes the
// callback return -1 (unrecoverable), and the message travels to the Summary returned by
// Integrate(). CVODE's own error messages (error handler) are captured the same way. A CVODE
// failure never throws: Integrate() returns kFailure / kNoConvergence with the message.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hector/emissions/equilibrium.hpp"  // Termination

namespace hector::emissions {

struct CvodeOptions {
  double relative_tolerance = 1e-9;
  /// Absolute tolerance on each state component (same units as y).
  double absolute_tolerance = 1e-16;
  long max_steps = 20000;
  bool IsValid(std::string* why = nullptr) const;
};

/// Result of one integration (architecture §3 Summary).
struct CvodeSummary {
  Termination termination = Termination::kFailure;
  std::string message;
  int iterations = 0;           // CVODE internal steps
  double final_residual = 0.0;  // the time reached, s (== t_end when converged)
  bool converged() const { return termination == Termination::kConverged; }
  std::string BriefReport() const;
};

class CvodeIntegrator {
 public:
  /// f(t, y, ydot) fills ydot (size n). It may throw: the exception is caught in the callback.
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;

  /// Throws hector::ModelError for n == 0 or invalid options, and if SUNDIALS cannot allocate.
  CvodeIntegrator(std::size_t n, Rhs rhs, const CvodeOptions& options = {});
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Integrates from (t0, y) to t_end; on return `y` holds the state at the time reached.
  /// Never throws for an integration failure.
  CvodeSummary Integrate(double t0, double t_end, std::vector<double>& y);

  std::size_t size() const { return n_; }

 private:
  struct Impl;
  std::size_t n_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hector::emissions
