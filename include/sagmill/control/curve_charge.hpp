#pragma once
// The analytic stand-in for a DEM charge: the torque of a torque–speed curve (the DEM's own
// table, or any other) at the drum speed of each sub-step, with no state of its own. Run
// through the co-simulation it gives what a CVODE-only run with the same curve gives, up to
// the coupling's error (its one-interval lag and the held torque), which is what
// test_cosimulation measures.
#include <memory>

#include "sagmill/control/charge_model.hpp"
#include "sagmill/control/torque_speed_curve.hpp"

namespace sagmill::control {

class CurveCharge : public ChargeModel {
 public:
  /// T(ω) + k_sigma σ(ω) of `curve` is the FULL drum's torque; the charge reports it
  /// ÷ full_drum_factor (as a slice would) so that the coupling's scaling is exercised.
  /// `step_s` is the sub-step (> 0); `omega0_rad_s` the drum's speed at the start.
  CurveCharge(std::shared_ptr<const TorqueSpeedCurve> curve, double k_sigma, double step_s,
              double omega0_rad_s, double full_drum_factor = 1.0);

  std::string describe() const override;
  double time_s() const override { return t_; }
  double step_s() const override { return dt_; }
  double full_drum_factor() const override { return factor_; }
  double initial_torque_n_m() const override;
  ChargeInterval advance(double t_end_s, double omega_begin_rad_s, double omega_end_rad_s) override;
  void save_state(io::CheckpointFile& file) const override;
  void restore_state(const io::CheckpointFile& file) override;

 private:
  std::shared_ptr<const TorqueSpeedCurve> curve_;
  double k_sigma_, dt_, omega0_, factor_;
  double t_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace sagmill::control
