#pragma once
// A live DEM charge for the co-simulation: a dem::Mill in driven-speed mode (the drum's
// speed set before every engine step from the drive's state, DrumMotion::set_speed), its
// drive torque about the axis averaged over each coupling interval. The mill is the
// sweep's own mill of a case (sweep::case_mill: the same drum, slice, charge, seed and
// engine settings as the torque table was measured on), or any MillSpec.
//
// Before the coupling starts the mill is filled (settled at rest) and turned `warmup_s` at
// the initial speed, so that a run that starts "steady at ω0" starts from a charge that has
// reached its steady motion there; the initial torque is the mean over the warm-up's last
// `warmup_average_s` (a single step's torque is contact noise).
#include <memory>
#include <string>

#include "sagmill/control/charge_model.hpp"
#include "sagmill/dem/drum/mill.hpp"

namespace sagmill::sweep {
struct SweepConfig;
struct Case;
}  // namespace sagmill::sweep

namespace sagmill::control {

struct DemChargeOptions {
  double warmup_s = 0.0;          ///< turned at the initial speed before the coupling (s)
  double warmup_average_s = 0.0;  ///< the initial torque's average (s; 0: the last step)
};

class DemCharge : public ChargeModel {
 public:
  /// Builds the mill (driven), fills it, turns it warmup_s at omega0_rad_s (the mill's
  /// speed). InputError for a spec the mill refuses or bad options.
  DemCharge(const dem::MillSpec& spec, double omega0_rad_s, const DemChargeOptions& options);
  /// For a resume: the mill built from `spec` and not filled; restore_state() brings the
  /// checkpointed charge into it.
  static std::unique_ptr<DemCharge> for_restore(const dem::MillSpec& spec);

  std::string describe() const override;
  double time_s() const override;
  double step_s() const override;
  double full_drum_factor() const override { return mill_->full_drum_factor(); }
  double initial_torque_n_m() const override { return initial_torque_; }
  ChargeInterval advance(double t_end_s, double omega_begin_rad_s, double omega_end_rad_s) override;
  void save_state(io::CheckpointFile& file) const override;
  void restore_state(const io::CheckpointFile& file) override;

  dem::Mill& mill() { return *mill_; }
  const dem::Mill& mill() const { return *mill_; }
  /// Wall time of the fill and the warm-up (s).
  double setup_wall_s() const { return setup_wall_s_; }
  double warmup_s() const { return offset_s_; }

 private:
  explicit DemCharge(const dem::MillSpec& spec);

  std::unique_ptr<dem::Mill> mill_;
  double offset_s_ = 0.0;  // mill time where the coupling's clock is 0 (the warm-up's end)
  double initial_torque_ = 0.0;
  double omega0_ = 0.0;  // the warm-up's speed
  double setup_wall_s_ = 0.0;
};

/// The case (size_mm, number) of a sweep's plan; InputError naming the cases the plan has
/// when it is not one of them.
sweep::Case find_sweep_case(const sweep::SweepConfig& config, double size_mm, double number);

/// The mill of one case of a sweep (size_mm, number), driven at `omega0_rad_s`:
/// sweep::case_mill with driven = true. InputError naming the cases when it is not in the
/// sweep's plan.
dem::MillSpec sweep_case_mill(const sweep::SweepConfig& config, double size_mm, double number,
                              double omega0_rad_s);

}  // namespace sagmill::control
