#pragma once
// The charge on the other side of a co-simulation (cosimulation.hpp): whatever turns with
// the drum and pushes back on it. The drive's side hands it the drum's speed over one
// coupling interval; the charge advances its own sub-steps over that interval and answers
// with the mean torque the drive put into it. Two implementations: a live DEM charge
// (dem_charge.hpp) and an analytic stand-in, a torque–speed curve evaluated at each
// sub-step (curve_charge.hpp), which is how the coupling itself is tested against a run
// that CVODE integrates alone.
//
// Mill side throughout: speeds of the drum (rad/s), torques about its axis (N m) of the
// SIMULATED charge (a slice's, for a slice: × full_drum_factor() for the full drum's).
#include <cstdint>
#include <string>

namespace sagmill::io {
class CheckpointFile;
}

namespace sagmill::control {

/// What the charge did over one coupling interval.
struct ChargeInterval {
  /// Mean over the sub-steps of the drive torque on the charge (N m): the angular impulse
  /// the drum gave it over the interval, divided by the interval.
  double mean_torque_n_m = 0.0;
  /// Σ T ω Δt over the sub-steps: the work the drum did on the charge (J).
  double work_j = 0.0;
  std::uint64_t steps = 0;
};

class ChargeModel {
 public:
  virtual ~ChargeModel() = default;
  /// One line for reports (what the charge is, how many particles, its time step).
  virtual std::string describe() const = 0;
  /// The charge's clock (s): 0 where the coupling starts.
  virtual double time_s() const = 0;
  /// Its sub-step (s); an interval takes the steps that bring time_s() nearest its end.
  virtual double step_s() const = 0;
  /// Figures of the simulated charge × this = the full drum's (1 unless a slice).
  virtual double full_drum_factor() const = 0;
  /// The torque to start from (N m, simulated charge): the run starts in equilibrium
  /// against it.
  virtual double initial_torque_n_m() const = 0;
  /// Advances the charge from time_s() to t_end_s with the drum's speed linear from
  /// omega_begin (at time_s()) to omega_end (at t_end_s); each sub-step turns the drum at
  /// the speed of its midpoint, so the drum's angle is the trapezoid of the two.
  virtual ChargeInterval advance(double t_end_s, double omega_begin_rad_s,
                                 double omega_end_rad_s) = 0;
  /// Checkpoints: the charge's complete state, bit for bit, as sections of `file`.
  virtual void save_state(io::CheckpointFile& file) const = 0;
  /// Into a charge built from the same inputs and not yet run.
  virtual void restore_state(const io::CheckpointFile& file) = 0;
};

/// The sub-steps an interval from `t_s` to `t_end_s` takes at step `dt_s`: those that
/// bring the clock nearest t_end_s (at least one), so that the charge's clock never drifts
/// from the drive's by more than half a step.
std::uint64_t steps_to(double t_s, double t_end_s, double dt_s);

}  // namespace sagmill::control
