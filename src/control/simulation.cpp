#include "sagmill/control/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "sagmill/control/metrics.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::control {

void check_reachable(const MotorParams& m, double target_speed, double load_torque_n_m,
                     double load_at_rad_s) {
  const double wm = std::abs(target_speed) / m.frame_factor();
  std::ostringstream msg;
  msg.precision(6);
  if (!std::isfinite(target_speed)) throw InputError("the target speed is not finite");
  if (m.max_speed_rad_s > 0.0 && wm > m.max_speed_rad_s) {
    msg << "target speed " << target_speed << " rad/s (" << wm
        << " rad/s mechanical) is outside the motor's reach: motor.max_speed_rad_s = "
        << m.max_speed_rad_s;
    throw InputError(msg.str());
  }
  // The torque the motor must give at least: the largest load on the way to the target
  // and at it, plus the friction at the target (the fastest the run goes).
  const double friction = m.viscous_friction_n_m_s * wm;
  const double needed = std::abs(load_torque_n_m) + friction;
  const double kt = m.torque_constant();
  const double iq = needed / kt;
  if (iq > m.current_limit_a) {
    msg << "target speed " << target_speed << " rad/s is outside the motor's reach: the load "
        << "needs T = " << needed << " N m at the motor shaft";
    if (std::isfinite(load_at_rad_s)) {
      msg << " (its largest, at " << load_at_rad_s << " rad/s mechanical on the way from the "
          << "start to the target";
      if (friction > 0.0) msg << ", with friction " << friction << " N m";
      msg << ")";
    } else if (friction > 0.0) {
      msg << " (load " << std::abs(load_torque_n_m) << " N m + friction " << friction << " N m)";
    }
    msg << ", but the motor gives at most T_max = 1.5 p psi i_max = " << kt * m.current_limit_a
        << " N m (K_t = " << kt << " N m/A, motor.current_limit_a = " << m.current_limit_a
        << " A): holding it needs i_q = " << iq
        << " A. Raise motor.current_limit_a (or flux_wb, pole_pairs), or size the motor for "
           "the load ([motor.sizing], docs/control.md)";
    throw InputError(msg.str());
  }
  const double we = m.pole_pairs * wm;
  const double vq = m.resistance_ohm * iq + we * m.flux_wb;
  const double vd = -we * m.inductance_h * iq;
  const double v = std::hypot(vd, vq);
  if (v > m.voltage_limit_v) {
    msg << "target speed " << target_speed << " rad/s is outside the motor's reach: the "
        << "steady-state voltage |v_dq| = " << v << " V (back-EMF " << we * m.flux_wb
        << " V) exceeds motor.voltage_limit_v = " << m.voltage_limit_v << " V";
    throw InputError(msg.str());
  }
}

ControllerParams SimulationSetup::controller_params() const {
  ControllerParams p = controller;
  p.model_gain = motor.model_gain();
  p.output_limit_a = motor.current_limit_a;
  return p;
}

void SimulationSetup::validate() const {
  motor.validate();
  controller_params().validate();
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw InputError("scenario.duration_s must be a finite number > 0");
  if (duration_s / controller.sample_period_s > 5e7)
    throw InputError("duration_s / sample_period_s is above 5e7 samples");
  if (!std::isfinite(initial_speed)) throw InputError("the initial speed is not finite");
  if (current_loop.mode == CurrentMode::kPiLoop &&
      (!(current_loop.bandwidth_rad_s > 0.0) || !std::isfinite(current_loop.bandwidth_rad_s)))
    throw InputError("current_loop.bandwidth_rad_s must be a finite number > 0");
  // The load over the speeds the run passes on its way (mechanical, start to target).
  const double k = motor.frame_factor();
  double at = 0.0;
  const double peak = load.peak_torque(initial_speed / k, target_speed / k, &at);
  check_reachable(motor, target_speed, peak, at);
}

namespace {

// Discrete dq current PI with decoupling and a circular voltage limit.
class CurrentController {
 public:
  CurrentController(const MotorParams& m, double bandwidth, double ts)
      : m_(m), kp_(m.inductance_h * bandwidth), ki_(m.resistance_ohm * bandwidth), ts_(ts) {}
  void update(double iq_ref, double id, double iq, double omega_m, double* vd, double* vq) {
    const double we = m_.pole_pairs * omega_m;
    const double ed = -id, eq = iq_ref - iq;
    const double ud = kp_ * ed + int_d_ - we * m_.inductance_h * iq;
    const double uq = kp_ * eq + int_q_ + we * (m_.inductance_h * id + m_.flux_wb);
    const double mag = std::hypot(ud, uq);
    if (mag > m_.voltage_limit_v) {
      const double f = m_.voltage_limit_v / mag;  // limited: integrators frozen (anti-windup)
      *vd = ud * f;
      *vq = uq * f;
    } else {
      int_d_ += ki_ * ts_ * ed;
      int_q_ += ki_ * ts_ * eq;
      *vd = ud;
      *vq = uq;
    }
  }
  void preset(double vq_integral) { int_q_ = vq_integral; }

 private:
  MotorParams m_;
  double kp_, ki_, ts_;
  double int_d_ = 0.0, int_q_ = 0.0;
};

void reserve(TimeSeries& s, std::size_t n) {
  for (auto* v : {&s.t, &s.speed, &s.target, &s.omega_m, &s.iq_ref, &s.id, &s.iq, &s.torque_e,
                  &s.torque_load, &s.surface, &s.vd, &s.vq})
    v->reserve(n);
}

}  // namespace

SimulationResult simulate(const SimulationSetup& setup, const SimulationOptions& options) {
  setup.validate();
  if (options.max_trace_rows == 1) {
    throw InputError("a trace of " + std::to_string(options.max_trace_rows) +
                     " row cannot hold the first and the last sample (use 0 or >= 2)");
  }
  const auto t_start = std::chrono::steady_clock::now();

  const MotorParams& m = setup.motor;
  const CurrentMode mode = setup.current_loop.mode;
  const double kappa = m.frame_factor();
  const double ts = setup.controller.sample_period_s;
  const auto n_samples = static_cast<std::size_t>(std::llround(setup.duration_s / ts));
  if (n_samples < 1) throw InputError("scenario.duration_s is shorter than one sample period");

  // The run starts in equilibrium at the initial speed: i_q balances load and friction.
  const double wm0 = setup.initial_speed / kappa;
  const double iq0 =
      (setup.load.torque(0.0, wm0) + m.viscous_friction_n_m_s * wm0) / m.torque_constant();
  std::vector<double> y0 =
      mode == CurrentMode::kIdeal ? std::vector<double>{wm0} : std::vector<double>{0.0, iq0, wm0};
  PlantIntegrator plant(m, mode, &setup.load, setup.solver, 0.0, y0);
  SpeedController speed_ctl(setup.controller_params());
  speed_ctl.reset(setup.initial_speed, iq0);
  CurrentController current_ctl(m, setup.current_loop.bandwidth_rad_s, ts);
  current_ctl.preset(m.resistance_ohm * iq0);

  SimulationResult result;
  TimeSeries& s = result.series;
  // Rows 0, k, 2k, … and the last: at most max_trace_rows (n / (rows − 1) rounded up).
  const std::size_t rows_max = options.max_trace_rows;
  const std::size_t stride =
      rows_max >= 2 && n_samples + 1 > rows_max ? (n_samples + rows_max - 2) / (rows_max - 1) : 1;
  result.trace_stride = stride;
  reserve(s, n_samples / stride + 2);
  std::optional<MetricsAccumulator> metrics;
  if (options.metrics) {
    metrics.emplace(*options.metrics, static_cast<double>(n_samples) * ts);
  }
  const std::size_t iw = speed_index(mode);
  PlantInput input;
  input.mode = mode;
  input.iq = iq0;
  for (std::size_t k = 0; k <= n_samples; ++k) {
    const double t = static_cast<double>(k) * ts;
    const auto& y = plant.state();
    const double wm = y[iw];
    const double w = kappa * wm;
    const double id = mode == CurrentMode::kIdeal ? 0.0 : y[0];
    double iq = mode == CurrentMode::kIdeal ? input.iq : y[1];
    if (k < n_samples) {
      const double iq_ref = speed_ctl.update(setup.target_speed, w);
      if (mode == CurrentMode::kIdeal) {
        input.iq = iq_ref;
        iq = iq_ref;  // the ideal current follows the reference at once
      } else {
        current_ctl.update(iq_ref, id, iq, wm, &input.vd, &input.vq);
      }
    }
    if (metrics) metrics->add(t, w, setup.target_speed, iq);
    if (k % stride == 0 || k == n_samples) {
      s.t.push_back(t);
      s.speed.push_back(w);
      s.target.push_back(setup.target_speed);
      s.omega_m.push_back(wm);
      s.iq_ref.push_back(speed_ctl.trace().output);
      s.id.push_back(id);
      s.iq.push_back(iq);
      s.torque_e.push_back(electromagnetic_torque(m, iq));
      s.torque_load.push_back(setup.load.torque(t, wm));
      s.surface.push_back(speed_ctl.trace().surface);
      s.vd.push_back(input.vd);
      s.vq.push_back(input.vq);
    }
    if (options.progress) options.progress(t, setup.duration_s);
    if (k == n_samples) break;
    plant.set_input(input);
    plant.advance(static_cast<double>(k + 1) * ts);
  }
  result.stats = plant.stats();
  result.samples = n_samples;
  if (metrics) result.metrics = std::make_shared<const Metrics>(metrics->result());
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

}  // namespace sagmill::control
