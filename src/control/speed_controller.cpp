#include "sagmill/control/speed_controller.hpp"

#include <algorithm>
#include <cmath>

#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::control {

const std::vector<std::string>& controller_names() {
  static const std::vector<std::string> names = {"traditional", "improved", "boundary_layer", "pi"};
  return names;
}

std::string to_string(ControllerKind kind) {
  return controller_names()[static_cast<std::size_t>(kind)];
}

ControllerKind controller_from_string(const std::string& name) {
  const auto& names = controller_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<ControllerKind>(i);
  }
  std::string msg = "unknown controller \"" + name + "\"; expected one of:";
  for (const auto& n : names)
    msg += " " + n;
  if (auto near = io::nearest_word(name, names)) msg += " (did you mean \"" + *near + "\"?)";
  throw InputError(msg);
}

namespace {
void require_positive(const std::string& name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw InputError(name + " = " + std::to_string(v) +
                     " is not allowed; it must be a finite number > 0");
  }
}
double sign(double s) {
  return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
}
}  // namespace

PiGains design_pi(double model_gain, double bandwidth_rad_s) {
  require_positive("controller model gain M", model_gain);
  require_positive("controller.pi.bandwidth_rad_s", bandwidth_rad_s);
  return {2.0 * bandwidth_rad_s / model_gain, bandwidth_rad_s * bandwidth_rad_s / model_gain};
}

void ControllerParams::validate() const {
  require_positive("controller.sample_period_s", sample_period_s);
  require_positive("controller model gain M", model_gain);
  require_positive("controller output limit (motor.current_limit_a)", output_limit_a);
  if (kind == ControllerKind::kPi) {
    require_positive("controller.pi.kp", pi.kp);
    if (!(pi.ki >= 0.0) || !std::isfinite(pi.ki))
      throw InputError("controller.pi.ki must be a finite number >= 0");
  } else {
    require_positive("controller.smc.c", smc.c);
    require_positive("controller.smc.k", smc.k);
    require_positive("controller.smc.epsilon", smc.epsilon);
    if (kind == ControllerKind::kBoundaryLayer)
      require_positive("controller.smc.boundary_layer", smc.boundary_layer);
  }
}

SpeedController::SpeedController(const ControllerParams& params) : p_(params) {
  p_.validate();
}

void SpeedController::reset(double speed, double iq0) {
  prev_speed_ = speed;
  first_ = true;
  const double lim = p_.output_limit_a;
  // Bumpless start: the SMC integral is i_q itself, the PI integral carries i_q at e = 0.
  integral_ = std::clamp(iq0, -lim, lim);
  trace_ = ControllerTrace{};
  trace_.output = integral_;
}

double SpeedController::update(double w0, double w) {
  const double ts = p_.sample_period_s;
  const double lim = p_.output_limit_a;
  const double x1 = w0 - w;
  // x2 = dx1/dt = -dw/dt for a constant target; backward difference (0 at the first sample,
  // i.e. the run starts from a steady speed).
  const double x2 = first_ ? 0.0 : -(w - prev_speed_) / ts;
  first_ = false;
  prev_speed_ = w;
  trace_.error = x1;
  double out = 0.0;
  if (p_.kind == ControllerKind::kPi) {
    const double unsat = p_.pi.kp * x1 + integral_;
    const bool high = unsat > lim && x1 > 0.0;
    const bool low = unsat < -lim && x1 < 0.0;
    if (!high && !low) integral_ += p_.pi.ki * ts * x1;  // conditional integration
    out = std::clamp(p_.pi.kp * x1 + integral_, -lim, lim);
    trace_.surface = 0.0;
    trace_.saturated = std::abs(p_.pi.kp * x1 + integral_) > lim;
  } else {
    const auto& g = p_.smc;
    const double s = g.c * x1 + x2;                                // Eq. (24)
    double rate = g.epsilon;                                       // Eq. (25)
    if (p_.kind != ControllerKind::kTraditional) rate += x1 * x1;  // Eq. (28)
    const double sw = p_.kind == ControllerKind::kBoundaryLayer
                          ? std::clamp(s / g.boundary_layer, -1.0, 1.0)
                          : sign(s);
    // Eq. (29): di_q/dt = (g sgn(s) + k s + c x2) / M, forward Euler over one sample.
    const double next = integral_ + ts / p_.model_gain * (rate * sw + g.k * s + g.c * x2);
    integral_ = std::clamp(next, -lim, lim);  // anti-windup: the integral is the output
    trace_.saturated = next != integral_;
    trace_.surface = s;
    out = integral_;
  }
  trace_.output = out;
  return out;
}

}  // namespace sagmill::control
