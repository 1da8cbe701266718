#include "hector/emissions/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "hector/common/errors.hpp"

namespace hector::emissions {

namespace {
std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}
}  // namespace

bool CvodeOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-2)) {
    return fail("0 < relative_tolerance < 1e-2");
  }
  if (!(absolute_tolerance > 0.0) || !std::isfinite(absolute_tolerance)) {
    return fail("absolute_tolerance > 0");
  }
  if (max_steps < 1) return fail("max_steps >= 1");
  return true;
}

std::string CvodeSummary::BriefReport() const {
  return std::string(TerminationName(termination)) + " after " + std::to_string(iterations) +
         " CVODE steps (t = " + Num(final_residual) + " s)" +
         (message.empty() ? "" : ": " + message);
}

struct CvodeIntegrator::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  bool initialised = false;
  Rhs rhs;
  std::size_t n = 0;
  std::string callback_error;  // set inside a callback, read after CVode returns
  std::string cvode_error;     // last message of CVODE's error handler

  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (a != nullptr) SUNMatDestroy(a);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }

  // The C callbacks: nothing may escape them.
  static int F(realtype t, N_Vector y, N_Vector ydot, void* user) noexcept {
    auto* self = static_cast<Impl*>(user);
    try {
      const double* yy = N_VGetArrayPointer(y);
      double* dd = N_VGetArrayPointer(ydot);
      self->rhs(t, yy, dd);
      for (std::size_t k = 0; k < self->n; ++k) {
        if (!std::isfinite(dd[k])) {
          self->callback_error = "non-finite derivative of component " + std::to_string(k) +
                                 " at t = " + Num(t) + " s";
          return -1;
        }
      }
      return 0;
    } catch (const std::exception& e) {
      self->callback_error =
          std::string("right-hand side threw at t = ") + Num(t) + " s: " + e.what();
      return -1;
    } catch (...) {
      self->callback_error =
          "right-hand side threw a non-standard exception at t = " + Num(t) + " s";
      return -1;
    }
  }

  static void ErrorHandler(int code, const char* module, const char* function, char* msg,
                           void* user) noexcept {
    auto* self = static_cast<Impl*>(user);
    try {
      self->cvode_error = std::string(module != nullptr ? module : "CVODE") +
                          "::" + (function != nullptr ? function : "?") + " (" +
                          std::to_string(code) + "): " + (msg != nullptr ? msg : "");
    } catch (...) {
      // Out of memory while formatting: keep the previous message.
    }
  }
};

CvodeIntegrator::CvodeIntegrator(std::size_t n, Rhs rhs, const CvodeOptions& options)
    : n_(n), impl_(std::make_unique<Impl>()) {
  std::string why;
  if (n == 0) throw ModelError("cvode", "size", "0", "at least one state component");
  if (!options.IsValid(&why)) throw ModelError("cvode", "options", "", why);
  if (!rhs) throw ModelError("cvode", "rhs", "empty", "a right-hand side function");
  impl_->rhs = std::move(rhs);
  impl_->n = n;
  const auto len = static_cast<sunindextype>(n);
  if (SUNContext_Create(nullptr, &impl_->ctx) != 0) {
    throw ModelError("cvode", "SUNContext", "", "SUNContext_Create succeeds");
  }
  impl_->y = N_VNew_Serial(len, impl_->ctx);
  impl_->a = SUNDenseMatrix(len, len, impl_->ctx);
  impl_->mem = CVodeCreate(CV_BDF, impl_->ctx);
  if (impl_->y == nullptr || impl_->a == nullptr || impl_->mem == nullptr) {
    throw ModelError("cvode", "allocation", "", "SUNDIALS allocates the vector, matrix and memory");
  }
  N_VConst(0.0, impl_->y);
  impl_->ls = SUNLinSol_Dense(impl_->y, impl_->a, impl_->ctx);
  if (impl_->ls == nullptr)
    throw ModelError("cvode", "linear solver", "", "SUNLinSol_Dense succeeds");
  CVodeSetErrHandlerFn(impl_->mem, &Impl::ErrorHandler, impl_.get());
  if (CVodeInit(impl_->mem, &Impl::F, 0.0, impl_->y) != CV_SUCCESS ||
      CVodeSetUserData(impl_->mem, impl_.get()) != CV_SUCCESS ||
      CVodeSStolerances(impl_->mem, options.relative_tolerance, options.absolute_tolerance) !=
          CV_SUCCESS ||
      CVodeSetLinearSolver(impl_->mem, impl_->ls, impl_->a) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(impl_->mem, options.max_steps) != CV_SUCCESS) {
    throw ModelError("cvode", "setup", impl_->cvode_error, "CVODE accepts the setup");
  }
  impl_->initialised = false;
}

CvodeIntegrator::~CvodeIntegrator() = default;

CvodeSummary CvodeIntegrator::Integrate(double t0, double t_end, std::vector<double>& y) {
  CvodeSummary s;
  s.final_residual = t0;
  if (y.size() != n_) {
    s.message =
        "state has " + std::to_string(y.size()) + " components, expected " + std::to_string(n_);
    return s;
  }
  if (!(t_end >= t0) || !std::isfinite(t_end) || !std::isfinite(t0)) {
    s.message = "t_end " + Num(t_end) + " s must be finite and >= t0 " + Num(t0) + " s";
    return s;
  }
  for (std::size_t k = 0; k < n_; ++k) {
    if (!std::isfinite(y[k])) {
      s.message = "non-finite initial state component " + std::to_string(k);
      return s;
    }
  }
  if (t_end == t0) {
    s.termination = Termination::kConverged;
    return s;
  }
  double* yy = N_VGetArrayPointer(impl_->y);
  for (std::size_t k = 0; k < n_; ++k) yy[k] = y[k];
  impl_->callback_error.clear();
  impl_->cvode_error.clear();
  if (CVodeReInit(impl_->mem, t0, impl_->y) != CV_SUCCESS) {
    s.message = "CVodeReInit failed: " + impl_->cvode_error;
    return s;
  }
  CVodeSetStopTime(impl_->mem, t_end);
  realtype t = t0;
  const int flag = CVode(impl_->mem, t_end, impl_->y, &t, CV_NORMAL);
  long steps = 0;
  CVodeGetNumSteps(impl_->mem, &steps);
  s.iterations = static_cast<int>(steps);
  s.final_residual = t;
  for (std::size_t k = 0; k < n_; ++k) y[k] = yy[k];
  if (flag >= 0) {
    s.termination = Termination::kConverged;
    return s;
  }
  s.termination = flag == CV_TOO_MUCH_WORK ? Termination::kNoConvergence : Termination::kFailure;
  // CVodeGetReturnFlagName returns memory the caller frees.
  std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  s.message = std::string("CVODE flag ") + (name ? name.get() : std::to_string(flag).c_str());
  if (!impl_->callback_error.empty()) s.message += "; " + impl_->callback_error;
  if (!impl_->cvode_error.empty()) s.message += "; " + impl_->cvode_error;
  return s;
}

}  // namespace hector::emissions
