#pragma once
// Discrete-time speed controllers, sampled every T_s, output i_q* held by a
// zero-order hold until the next sample.
//
// Sliding mode (Eqs. 21-29): x1 = w0 - w, x2 = dx1/dt = -dw/dt (backward difference
// of the measured speed), s = c x1 + x2 (Eq. 24). The reaching law
//   ds/dt = -g(e) sgn(s) - k s,
//   traditional (Eq. 25): g = epsilon;  improved (Eq. 28): g = epsilon + e^2, e = x1,
// together with ds/dt = c x2 - M di_q/dt (Eq. 23) gives the control law of Eq. (29):
//   i_q = (1/M) integral( g sgn(s) + k s + c x2 ) dt,
// integrated by forward Euler over one sample. The boundary-layer variant replaces
// sgn(s) by sat(s/phi) in the improved law. The PI speed loop is
//   i_q = kp e + ki integral(e) dt.
// All outputs are limited to |i_q| <= i_max. Anti-windup: the SMC integral IS the
// output, so it is clamped at the limit; the PI integrator is frozen while the output
// is saturated in the direction the error drives it (conditional integration).
#include <memory>
#include <string>
#include <vector>

namespace sagmill::control {

enum class ControllerKind { kTraditional, kImproved, kBoundaryLayer, kPi };

/// "traditional", "improved", "boundary_layer", "pi".
const std::vector<std::string>& controller_names();
std::string to_string(ControllerKind kind);
/// InputError listing the known names (with a "did you mean") for an unknown one.
ControllerKind controller_from_string(const std::string& name);

struct SmcGains {
  double c = 10.0;              ///< sliding surface slope (1/s), Eq. (24)
  double k = 5.0;               ///< exponential reaching gain (1/s), Eq. (25)
  double epsilon = 0.1;         ///< constant-rate reaching gain, Eq. (25)
  double boundary_layer = 1.0;  ///< phi of sat(s/phi), in the units of s
};

struct PiGains {
  double kp = 0.0;  ///< A per (rad/s)
  double ki = 0.0;  ///< A per rad
};

/// PI gains for a double real closed-loop pole at -w_n on the model dw/dt = M i_q:
/// kp = 2 w_n / M, ki = w_n^2 / M.
PiGains design_pi(double model_gain, double bandwidth_rad_s);

struct ControllerParams {
  ControllerKind kind = ControllerKind::kImproved;
  SmcGains smc;
  PiGains pi;
  double model_gain = 1.0;        ///< M of Eq. (22)
  double output_limit_a = 1.0;    ///< |i_q*| limit
  double sample_period_s = 1e-4;  ///< T_s
  /// Throws InputError for non-positive gains, limit or period.
  void validate() const;
};

/// Values the controller computed at the last sample (for output and metrics).
struct ControllerTrace {
  double error = 0.0;    ///< x1 = w0 - w
  double surface = 0.0;  ///< s (SMC) or 0 (PI)
  double output = 0.0;   ///< i_q* after limiting
  bool saturated = false;
};

class SpeedController {
 public:
  explicit SpeedController(const ControllerParams& params);
  /// Starts the controller at a steady `speed` with output i_q* = iq0 (bumpless: the run
  /// starts in equilibrium, so both the SMC integral and the PI integral start at iq0).
  void reset(double speed, double iq0);
  /// One sample: measured controlled speed `w` and target `w0`; returns i_q*.
  double update(double w0, double w);
  const ControllerTrace& trace() const { return trace_; }
  const ControllerParams& params() const { return p_; }

  /// The controller's memory between two samples (checkpoints of a co-simulation).
  struct State {
    double prev_speed = 0.0;
    double integral = 0.0;
    bool first = true;
    ControllerTrace trace;
  };
  State state() const { return {prev_speed_, integral_, first_, trace_}; }
  void set_state(const State& s) {
    prev_speed_ = s.prev_speed;
    integral_ = s.integral;
    first_ = s.first;
    trace_ = s.trace;
  }

 private:
  ControllerParams p_;
  ControllerTrace trace_;
  double prev_speed_ = 0.0;
  double integral_ = 0.0;  // SMC: i_q itself; PI: the integral part
  bool first_ = true;
};

}  // namespace sagmill::control
