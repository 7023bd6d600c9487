#pragma once
// A closed-loop run: discrete-time speed controller (and, in current-loop mode, a
// discrete dq current PI with decoupling and a voltage limit) at a fixed sample period,
// zero-order hold, and the plant integrated by CVODE between samples.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sagmill/control/load_torque.hpp"
#include "sagmill/control/motor.hpp"
#include "sagmill/control/plant_integrator.hpp"
#include "sagmill/control/speed_controller.hpp"

namespace sagmill::control {

/// Inner current loop: v = PI(i* - i) + decoupling (v_d: -w_e L i_q; v_q: w_e (L i_d + psi)),
/// gains by pole-zero cancellation kp = L w_c, ki = R w_c; the voltage vector is
/// scaled back to the voltage limit, and the PI integrators are frozen while limited.
struct CurrentLoopParams {
  CurrentMode mode = CurrentMode::kIdeal;
  double bandwidth_rad_s = 2000.0;  ///< w_c
};

struct SimulationSetup {
  MotorParams motor;
  CurrentLoopParams current_loop;
  ControllerParams controller;  ///< model_gain and output limit come from motor
  LoadTorque load = LoadTorque::constant(0.0);
  SolverOptions solver;
  double target_speed = 0.0;   ///< w0, in the controlled frame (rad/s)
  double initial_speed = 0.0;  ///< controlled frame (rad/s)
  double duration_s = 1.0;
  /// `controller` with M = motor.model_gain() and the limit motor.current_limit_a.
  ControllerParams controller_params() const;
  /// Throws InputError for bad parameters and for a target the motor cannot reach
  /// (speed rating, voltage at the steady state, torque at the steady state).
  void validate() const;
};

/// One row per sample instant t_k = k T_s (k = 0..N); quantities at t_k, the input
/// columns (iq_ref, vd, vq) are the values held over [t_k, t_k+1).
struct TimeSeries {
  std::vector<double> t, speed, target, omega_m, iq_ref, id, iq, torque_e, torque_load, surface, vd,
      vq;
  std::size_t size() const { return t.size(); }
};

struct MetricsOptions;
struct Metrics;

/// What a run keeps beside its end state: the metrics of every sample (computed as the run
/// goes, so a long run needs no stored series) and a trace bounded in length.
struct SimulationOptions {
  /// When set, result.metrics holds compute_metrics' numbers over every sample.
  const MetricsOptions* metrics = nullptr;
  /// 0: keep every sample in result.series; n >= 2: at most n rows, every k-th sample
  /// (k = result.trace_stride, the smallest that fits) and always the last.
  std::size_t max_trace_rows = 0;
  /// Called after every sample with its time and the run's duration (for progress lines;
  /// the callee rate-limits itself).
  std::function<void(double t_s, double duration_s)> progress;
};

struct SimulationResult {
  TimeSeries series;  ///< every trace_stride-th sample and the last
  std::size_t trace_stride = 1;
  std::shared_ptr<const Metrics> metrics;  ///< with SimulationOptions::metrics
  SolverStats stats;
  double wall_time_s = 0.0;
  std::size_t samples = 0;
};

SimulationResult simulate(const SimulationSetup& setup, const SimulationOptions& options = {});

/// Steady-state check of the reach: throws InputError explaining which limit the target
/// violates (for the torque: the torque needed against the torque the motor gives).
/// `load_torque_n_m` is the largest load the run will see (motor shaft), `load_at_rad_s`
/// the mechanical speed where a speed-dependent load has it (NaN: not speed-dependent).
void check_reachable(const MotorParams& motor, double target_speed, double load_torque_n_m,
                     double load_at_rad_s = std::nan(""));

}  // namespace sagmill::control
