#pragma once
// The motor plant integrated by SUNDIALS CVODE (BDF, dense matrix, dense direct
// linear solver, analytic Jacobian). The input is piecewise constant (zero-order
// hold), so every input change is a discontinuity of the right-hand side: advance()
// restarts the integrator there (CVodeReInit) and stops exactly at the next sample
// (CVodeSetStopTime). Every SUNDIALS return code is checked; a failure is a
// SimulationError naming the call, its return flag and the time.
#include <memory>
#include <vector>

#include "sagmill/control/motor.hpp"

namespace sagmill::control {

struct SolverOptions {
  double rel_tol = 1e-8;
  double abs_tol = 1e-8;
  long max_steps = 100000;         ///< per advance() call
  bool reinit_each_sample = true;  ///< false: keep the BDF history across samples
};

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;
  long jac_evals = 0;
  long linear_setups = 0;
  long error_test_fails = 0;
  long nonlinear_iters = 0;
  long nonlinear_conv_fails = 0;
  long reinits = 0;
  SolverStats& operator+=(const SolverStats& o);
};

class PlantIntegrator {
 public:
  PlantIntegrator(const MotorParams& motor, CurrentMode mode, const LoadTorque* load,
                  const SolverOptions& options, double t0, const std::vector<double>& y0);
  ~PlantIntegrator();
  PlantIntegrator(const PlantIntegrator&) = delete;
  PlantIntegrator& operator=(const PlantIntegrator&) = delete;

  /// Sets the held input; the next advance() restarts the integrator (discontinuity).
  void set_input(const PlantInput& input);
  /// Integrates to t_out (> current time), restarting at the load's breakpoints.
  void advance(double t_out);
  double time() const { return t_; }
  const std::vector<double>& state() const { return y_; }
  /// Cumulative statistics over every restart.
  SolverStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
  std::vector<double> y_;
};

}  // namespace sagmill::control
