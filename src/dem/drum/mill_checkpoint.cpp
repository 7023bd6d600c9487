// The mill's checkpoint: the engine's sections ("sim.*", the walls' among them) and the
// mill's own ("mill.*": the drum motion, the rotation's start, the fill report, counters).
#include "sagmill/dem/drum/mill.hpp"

#include <string>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

void Mill::save_state(io::CheckpointFile& f) const {
  if (!filled_) throw InputError("checkpoint: the mill has not been filled");
  sim_->save_state(f);
  f.put_u64("mill.format", detail::kStateFormat);
  f.put_u64("mill.driven", motion_->driven() ? 1 : 0);
  f.put_f64("mill.frame.time", motion_->time());
  f.put_f64("mill.frame.angle", motion_->angle());
  f.put_f64("mill.frame.omega", motion_->omega());
  f.put_f64("mill.t0", t0_);
  f.put_string("mill.fill.method", report_.method);
  f.put_u64("mill.fill.inserted", report_.inserted);
  f.put_f64("mill.fill.settle_time_s", report_.settle_time_s);
  f.put_f64("mill.fill.kinetic_energy_j", report_.kinetic_energy_j);
  f.put_u64("mill.fill.settled", report_.settled ? 1 : 0);
  f.put_u64("mill.fill.steps", report_.steps);
  f.put_u64("mill.stale_total", stale_total_);
  f.put_u64("mill.queries_total", queries_total_);
  f.put_u64("mill.stale_rebuilds", stale_rebuilds_);
  f.put_u64("mill.stale_seen", stale_seen_);
}

void Mill::restore_state(const io::CheckpointFile& f) {
  if (filled_) throw InputError("checkpoint: restore into a mill that was already filled");
  if (!detail::supported_format(f.get_u64("mill.format"))) {
    throw InputError("checkpoint: mill state format " + std::to_string(f.get_u64("mill.format")) +
                     " is not one of the supported 1 and " + std::to_string(detail::kStateFormat));
  }
  sim_->restore_state(f);
  const bool driven = f.get_u64("mill.driven") != 0;
  *motion_ = driven ? DrumMotion() : DrumMotion(spec_.speed);  // the walls read it
  motion_->set_state(f.get_f64("mill.frame.time"), f.get_f64("mill.frame.angle"),
                     f.get_f64("mill.frame.omega"));
  spec_.driven = driven;
  t0_ = f.get_f64("mill.t0");
  report_.method = f.get("mill.fill.method");
  report_.inserted = f.get_u64("mill.fill.inserted");
  report_.settle_time_s = f.get_f64("mill.fill.settle_time_s");
  report_.kinetic_energy_j = f.get_f64("mill.fill.kinetic_energy_j");
  report_.settled = f.get_u64("mill.fill.settled") != 0;
  report_.steps = f.get_u64("mill.fill.steps");
  stale_total_ = f.get_u64("mill.stale_total");
  queries_total_ = f.get_u64("mill.queries_total");
  stale_rebuilds_ = f.get_u64("mill.stale_rebuilds");
  stale_seen_ = f.get_u64("mill.stale_seen");
  if (report_.inserted != sim_->particles().size()) {
    throw InputError("checkpoint: the charge does not match the configured mill");
  }
  filled_ = true;
  rotating_ = true;
}

}  // namespace sagmill::dem
