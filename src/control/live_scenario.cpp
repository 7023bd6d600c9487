// A scenario's live DEM load ([load.live]): the co-simulation's setup and its charge's mill.
#include <cmath>

#include "sagmill/control/scenario.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/sweep_config.hpp"

namespace sagmill::control {

CoSimulationSetup cosim_setup_for(const Scenario& scenario, ControllerKind kind) {
  if (!scenario.live) throw InputError(scenario.source.string() + ": no [load.live]");
  CoSimulationSetup cs;
  cs.drive = setup_for(scenario, kind);
  // The charge's inertia is in the live torque (its reaction to the drum's acceleration):
  // the plant keeps the shell, lifters, end walls and rotor only.
  cs.drive.motor.inertia_kg_m2 -= scenario.live->charge_inertia_motor_kg_m2;
  cs.gear = scenario.gear;
  cs.step_scale = scenario.setup.load.step_scale();
  cs.step_time_s = scenario.setup.load.disturbance_time();
  cs.drum_speed = scenario.live->drum_speed;
  return cs;
}

dem::MillSpec live_charge_spec(const Scenario& scenario) {
  if (!scenario.live) throw InputError(scenario.source.string() + ": no [load.live]");
  const auto config = sweep::read_sweep_config(scenario.live->sweep);
  if (config.config_hash != scenario.live->sweep_hash) {
    throw InputError(scenario.live->sweep.string() + ": its config hash changed from " +
                     scenario.live->sweep_hash + " to " + config.config_hash +
                     " since the scenario was read");
  }
  const auto& s = scenario.setup;
  const double w_mill0 = scenario.gear.mill_speed(s.initial_speed / s.motor.frame_factor());
  return sweep_case_mill(config, scenario.target.size_mm, scenario.target.number, w_mill0);
}

}  // namespace sagmill::control
