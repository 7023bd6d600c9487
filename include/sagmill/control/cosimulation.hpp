#pragma once
// Co-simulation of the drive and a live charge (docs/control.md section 7): the drive's
// plant (motor, shell, lifters, end walls, rotor) is integrated by CVODE between the
// controller's samples exactly as in simulate(); the charge (charge_model.hpp: a live DEM
// charge, or an analytic stand-in) advances its own sub-steps over the same intervals.
// The coupling interval is the controller's sample period T_s. Over interval k,
// [t_k, t_k+1]:
//
//   1. the controller samples ω(t_k) and sets its output, held over the interval;
//   2. CVODE integrates the plant to t_k+1 against the charge's torque T̄_{k-1}, the mean
//      over the PREVIOUS interval (×full_drum_factor, × the load step's scale once
//      t_k >= step_time_s, referred through the gear), held constant;
//   3. the charge advances over [t_k, t_k+1] with the drum's speed linear from
//      ω(t_k)/n to ω(t_k+1)/n (or held at ω(t_k)/n) and gives T̄_k for the next interval.
//
// An explicit staggered scheme with a one-interval lag of the torque, no iteration and no
// filter beyond the interval mean (the mean keeps the angular impulse the charge took).
// The charge's inertia is in its torque, so the plant's J must NOT count it again.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sagmill/control/charge_model.hpp"
#include "sagmill/control/gear.hpp"
#include "sagmill/control/simulation.hpp"

namespace sagmill::io {
class CheckpointFile;
}

namespace sagmill::control {

enum class DrumSpeedCoupling { kLinear, kHeld };

struct CoSimulationSetup {
  /// Motor (J without the live charge), controller, current loop, solver, target, start,
  /// duration. drive.load is not integrated: it is the tabulated load the reach check
  /// runs on (validate()); the charge's torque replaces it.
  SimulationSetup drive;
  Gear gear;
  /// From step_time_s on (when >= 0) the charge's torque is × step_scale (a load step).
  double step_scale = 1.0;
  double step_time_s = -1.0;
  DrumSpeedCoupling drum_speed = DrumSpeedCoupling::kLinear;
  /// InputError for bad parameters (drive.validate() and the step).
  void validate() const;
};

struct CoSimulationOptions {
  SimulationOptions base;  ///< metrics, trace bound, progress
  /// Called every checkpoint_interval_s of simulated time (at a coupling instant) and at a
  /// stop request with the loop's and the charge's state: the caller adds its own
  /// sections and writes the file atomically. 0: no periodic checkpoints.
  double checkpoint_interval_s = 0.0;
  std::function<void(io::CheckpointFile&)> write_checkpoint;
  /// Asked at every coupling instant; true ends the run there (a checkpoint is written
  /// first when write_checkpoint is set). The result then has stopped = true.
  std::function<bool()> stop;
};

/// Beside the drive's trace (SimulationResult::series; its torque_load is the held torque
/// at the motor shaft), one value per trace row.
struct CoSimulationResult {
  SimulationResult drive;
  std::vector<double> charge_torque_mill_n_m;  ///< T̄ of the interval before each row, full drum
  std::vector<double> omega_mill_rad_s;
  std::uint64_t charge_steps = 0;
  std::size_t intervals = 0;
  /// Wall time in the charge's advance(), in CVODE (set_input + advance) and in all.
  double charge_wall_s = 0.0;
  double cvode_wall_s = 0.0;
  /// The work the drum did on the charge in the charge's own steps (J, ×full_drum_factor ×
  /// the step's scale); drive.load_energy_j is what the plant's load took at the motor: the
  /// two differ by the gear's loss and the coupling's lag.
  double charge_energy_j = 0.0;
  bool stopped = false;  ///< ended by options.stop before the duration
  bool resumed = false;
};

/// Runs the co-simulation from its start, or from `resume` (a checkpoint it wrote; the
/// charge must already hold that checkpoint's state: restore_state() is the caller's, so
/// that it can build the charge first). Bit-identical to the run that was not stopped.
CoSimulationResult cosimulate(const CoSimulationSetup& setup, ChargeModel& charge,
                              const CoSimulationOptions& options = {},
                              const io::CheckpointFile* resume = nullptr);

}  // namespace sagmill::control
