#include "sagmill/control/curve_charge.hpp"

#include <cmath>
#include <sstream>

#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::control {

std::uint64_t steps_to(double t_s, double t_end_s, double dt_s) {
  const double n = std::round((t_end_s - t_s) / dt_s);
  return n < 1.0 ? 1 : static_cast<std::uint64_t>(n);
}

CurveCharge::CurveCharge(std::shared_ptr<const TorqueSpeedCurve> curve, double k_sigma,
                         double step_s, double omega0_rad_s, double full_drum_factor)
    : curve_(std::move(curve)),
      k_sigma_(k_sigma),
      dt_(step_s),
      omega0_(omega0_rad_s),
      factor_(full_drum_factor) {
  if (!curve_) throw InputError("curve charge: no torque-speed curve");
  if (!(dt_ > 0.0) || !std::isfinite(dt_))
    throw InputError("curve charge: the step must be a finite number > 0");
  if (!(factor_ > 0.0) || !std::isfinite(factor_))
    throw InputError("curve charge: the full-drum factor must be a finite number > 0");
  if (!std::isfinite(omega0_) || !std::isfinite(k_sigma_))
    throw InputError("curve charge: the initial speed and k_sigma must be finite");
}

std::string CurveCharge::describe() const {
  std::ostringstream s;
  s.precision(4);
  s << "analytic charge: the torque-speed curve " << curve_->source() << " (T + " << k_sigma_
    << " sigma) at each sub-step of " << dt_ << " s";
  if (factor_ != 1.0) s << ", reported / " << factor_ << " as a slice";
  return s.str();
}

double CurveCharge::initial_torque_n_m() const {
  return curve_->torque(omega0_, k_sigma_) / factor_;
}

ChargeInterval CurveCharge::advance(double t_end_s, double omega_begin, double omega_end) {
  const std::uint64_t n = steps_to(t_, t_end_s, dt_);
  const double t_begin = t_;
  const double span = t_end_s - t_begin;
  ChargeInterval out;
  double sum = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    // The drum's speed at the step's midpoint, on the line between the interval's ends.
    const double tm = static_cast<double>(steps_ + i) * dt_ + 0.5 * dt_;
    const double f = span > 0.0 ? (tm - t_begin) / span : 0.0;
    const double w = omega_begin + (omega_end - omega_begin) * f;
    const double torque = curve_->torque(w, k_sigma_) / factor_;
    sum += torque;
    out.work_j += torque * w * dt_;
  }
  steps_ += n;
  t_ = static_cast<double>(steps_) * dt_;
  out.steps = n;
  out.mean_torque_n_m = sum / static_cast<double>(n);
  return out;
}

void CurveCharge::save_state(io::CheckpointFile& file) const {
  file.put_u64("charge.curve.steps", steps_);
  file.put_f64("charge.curve.step_s", dt_);
}

void CurveCharge::restore_state(const io::CheckpointFile& file) {
  if (file.get_f64("charge.curve.step_s") != dt_)
    throw InputError("checkpoint: the curve charge's step differs from this run's");
  steps_ = file.get_u64("charge.curve.steps");
  t_ = static_cast<double>(steps_) * dt_;
}

}  // namespace sagmill::control
