#include "sagmill/control/plant_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "sagmill/control/load_torque.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::control {

SolverStats& SolverStats::operator+=(const SolverStats& o) {
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  jac_evals += o.jac_evals;
  linear_setups += o.linear_setups;
  error_test_fails += o.error_test_fails;
  nonlinear_iters += o.nonlinear_iters;
  nonlinear_conv_fails += o.nonlinear_conv_fails;
  reinits += o.reinits;
  return *this;
}

struct PlantIntegrator::Impl {
  MotorParams motor;
  CurrentMode mode = CurrentMode::kIdeal;
  const LoadTorque* load = nullptr;
  SolverOptions options;
  PlantInput input;
  std::vector<double> breakpoints;
  std::size_t n = 1;
  bool dirty = true;  // the next advance() must (re)start the integrator
  bool initialised = false;
  double restarted_at = -1.0;
  SolverStats done;  // statistics harvested before each restart
  std::string last_error;

  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  void check(int flag, const char* call, double t) const {
    if (flag >= 0) return;
    std::ostringstream msg;
    msg << "CVODE: " << call << " failed at t = " << t << " s with "
        << CVodeGetReturnFlagName(flag);
    if (!last_error.empty()) msg << ": " << last_error;
    throw SimulationError(msg.str());
  }
  template <class T>
  void check_ptr(T* p, const char* call) const {
    if (!p) throw SimulationError(std::string("SUNDIALS: ") + call + " returned NULL");
  }

  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    const auto* self = static_cast<const Impl*>(user);
    plant_derivative(self->motor, self->input, self->load, t, N_VGetArrayPointer(y),
                     N_VGetArrayPointer(ydot));
    for (std::size_t i = 0; i < self->n; ++i) {
      if (!std::isfinite(N_VGetArrayPointer(ydot)[i])) return 1;  // recoverable: retry smaller
    }
    return 0;
  }

  static int jac(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user, N_Vector /*t1*/,
                 N_Vector /*t2*/, N_Vector /*t3*/) {
    const auto* self = static_cast<const Impl*>(user);
    double m[9] = {0};
    plant_jacobian(self->motor, self->input, self->load, t, N_VGetArrayPointer(y), m);
    for (std::size_t i = 0; i < self->n; ++i) {
      for (std::size_t j = 0; j < self->n; ++j) {
        SM_ELEMENT_D(J, static_cast<sunindextype>(i), static_cast<sunindextype>(j)) =
            m[i * self->n + j];
      }
    }
    return 0;
  }

  static void error_handler(int /*code*/, const char* module, const char* function, char* msg,
                            void* user) {
    auto* self = static_cast<Impl*>(user);
    self->last_error = std::string(module) + "::" + function + ": " + msg;
  }

  SolverStats current() const {
    SolverStats s;
    if (!initialised) return s;
    check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps", 0.0);
    check(CVodeGetNumRhsEvals(mem, &s.rhs_evals), "CVodeGetNumRhsEvals", 0.0);
    check(CVodeGetNumJacEvals(mem, &s.jac_evals), "CVodeGetNumJacEvals", 0.0);
    check(CVodeGetNumLinSolvSetups(mem, &s.linear_setups), "CVodeGetNumLinSolvSetups", 0.0);
    check(CVodeGetNumErrTestFails(mem, &s.error_test_fails), "CVodeGetNumErrTestFails", 0.0);
    check(CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iters), "CVodeGetNumNonlinSolvIters", 0.0);
    check(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_conv_fails),
          "CVodeGetNumNonlinSolvConvFails", 0.0);
    return s;
  }

  // (Re)starts the integrator at (t, yv): counters are harvested first because
  // CVodeReInit resets them.
  void restart(double t, const std::vector<double>& yv) {
    std::copy(yv.begin(), yv.end(), N_VGetArrayPointer(y));
    if (!initialised) {
      check(CVodeInit(mem, rhs, t, y), "CVodeInit", t);
      check(CVodeSStolerances(mem, options.rel_tol, options.abs_tol), "CVodeSStolerances", t);
      check(CVodeSetUserData(mem, this), "CVodeSetUserData", t);
      check(CVodeSetLinearSolver(mem, ls, A), "CVodeSetLinearSolver", t);
      check(CVodeSetJacFn(mem, jac), "CVodeSetJacFn", t);
      check(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps", t);
      initialised = true;
    } else {
      done += current();
      check(CVodeReInit(mem, t, y), "CVodeReInit", t);
    }
    done.reinits += 1;
    dirty = false;
  }
};

PlantIntegrator::PlantIntegrator(const MotorParams& motor, CurrentMode mode, const LoadTorque* load,
                                 const SolverOptions& options, double t0,
                                 const std::vector<double>& y0)
    : impl_(std::make_unique<Impl>()), t_(t0), y_(y0) {
  motor.validate();
  if (!(options.rel_tol > 0.0) || !(options.abs_tol > 0.0))
    throw InputError("solver.rel_tol and solver.abs_tol must be > 0");
  if (options.max_steps < 1) throw InputError("solver.max_steps must be >= 1");
  auto& im = *impl_;
  im.motor = motor;
  im.mode = mode;
  im.load = load;
  im.options = options;
  im.input.mode = mode;
  im.n = state_size(mode);
  if (y0.size() != im.n) throw InputError("plant: initial state has the wrong size");
  if (load) im.breakpoints = load->breakpoints();
  if (SUNContext_Create(nullptr, &im.ctx) != 0) throw SimulationError("SUNContext_Create failed");
  im.y = N_VNew_Serial(static_cast<sunindextype>(im.n), im.ctx);
  im.check_ptr(im.y, "N_VNew_Serial");
  const auto n = static_cast<sunindextype>(im.n);
  im.A = SUNDenseMatrix(n, n, im.ctx);
  im.check_ptr(im.A, "SUNDenseMatrix");
  im.ls = SUNLinSol_Dense(im.y, im.A, im.ctx);
  im.check_ptr(im.ls, "SUNLinSol_Dense");
  im.mem = CVodeCreate(CV_BDF, im.ctx);
  im.check_ptr(im.mem, "CVodeCreate");
  im.check(CVodeSetErrHandlerFn(im.mem, Impl::error_handler, impl_.get()), "CVodeSetErrHandlerFn",
           t0);
}

PlantIntegrator::~PlantIntegrator() = default;

void PlantIntegrator::set_input(const PlantInput& input) {
  auto& im = *impl_;
  im.input = input;
  im.input.mode = im.mode;
  if (im.options.reinit_each_sample) im.dirty = true;
}

void PlantIntegrator::advance(double t_out) {
  auto& im = *impl_;
  if (!(t_out > t_)) throw SimulationError("plant: advance() needs a later time");
  const double eps = 1e-12 * std::max(1.0, std::abs(t_out));
  while (t_out - t_ > eps) {
    // The next load breakpoint strictly inside (t_, t_out) ends this segment.
    double seg_end = t_out;
    for (double b : im.breakpoints) {
      if (b > t_ + eps && b < seg_end - eps) seg_end = b;
      if (std::abs(b - t_) <= eps && im.restarted_at != b) im.dirty = true;  // starts here
    }
    if (im.dirty || !im.initialised) {
      im.restart(t_, y_);
      im.restarted_at = t_;
    }
    im.check(CVodeSetStopTime(im.mem, seg_end), "CVodeSetStopTime", t_);
    realtype tret = t_;
    im.check(CVode(im.mem, seg_end, im.y, &tret, CV_NORMAL), "CVode", t_);
    const double* yp = N_VGetArrayPointer(im.y);
    std::copy(yp, yp + im.n, y_.begin());
    for (double v : y_) {
      if (!std::isfinite(v)) {
        std::ostringstream msg;
        msg << "plant state is not finite at t = " << tret << " s";
        throw SimulationError(msg.str());
      }
    }
    t_ = seg_end;
    // A breakpoint of the load is a discontinuity: restart there.
    if (seg_end < t_out) im.dirty = true;
  }
  t_ = t_out;
}

SolverStats PlantIntegrator::stats() const {
  SolverStats s = impl_->done;
  s += impl_->current();
  return s;
}

}  // namespace sagmill::control
