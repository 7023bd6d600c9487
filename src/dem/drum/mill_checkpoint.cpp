// The mill's checkpoint: the engine's sections ("sim.*", the walls' among them) and the
// mill's own ("mill.*": the drum motion, the rotation's start, the fill report, counters).
#include "sagmill/dem/drum/mill.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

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

StateBounds Mill::state_bounds() const {
  // The drum's bounding box (its mesh's, or the cylinder's over [0, L]) enlarged by its
  // largest side: no sphere of a closed drum gets there, and a periodic slice's spheres
  // stay within skin/2 of [0, ℓ).
  double z_lo = 0.0, z_hi = length_, r = radius_;
  if (const TriangleMesh* m = mesh()) {
    z_lo = m->bounds().min.z;
    z_hi = m->bounds().max.z;
    for (const Vec3& v : m->vertices())
      r = std::max(r, std::hypot(v.x, v.y));
  }
  const double margin = std::max(2.0 * r, z_hi - z_lo);
  StateBounds b;
  b.lo = {-r - margin, -r - margin, z_lo - margin};
  b.hi = {r + margin, r + margin, z_hi + margin};
  b.what = "the drum's bounding box enlarged by " + detail::num(margin) + " m";
  return b;
}

void Mill::restore_state(const io::CheckpointFile& f) {
  if (filled_) throw InputError("checkpoint: restore into a mill that was already filled");
  // The mill's own sections are read and checked before the engine restores its state, which
  // checks the rest: a refused file leaves the mill as it was.
  const detail::StateReader r(f);
  const std::uint64_t format = r.u64("mill.format");
  if (!detail::supported_format(format)) {
    r.fail("mill.format", "mill state format " + std::to_string(format) +
                              " is not one of the supported 1 and " +
                              std::to_string(detail::kStateFormat));
  }
  const std::uint64_t particles = r.u64("sim.particles");
  const std::size_t charge = charge_.ore_count + charge_.ball_count;
  const std::uint64_t inserted = r.u64("mill.fill.inserted");
  if (particles != charge || inserted != charge) {
    r.fail("mill.fill.inserted", "the checkpoint's charge (" + std::to_string(inserted) +
                                     " inserted, " + std::to_string(particles) +
                                     " particles) does not match the configured mill's " +
                                     std::to_string(charge) + " particles");
  }
  const std::string& method = r.bytes("mill.fill.method");
  if (method != charge_.fill_method) {
    std::string shown;
    for (const char c : method.substr(0, 40))
      shown += c >= ' ' && c <= '~' ? c : '?';
    r.fail("mill.fill.method",
           "'" + shown + "' is not this mill's fill method '" + charge_.fill_method + "'");
  }
  const bool driven = r.flag("mill.driven");
  const double engine_time = r.f64_at_least("sim.time", 0.0, " s");
  const double t0 = r.f64_in("mill.t0", 0.0, engine_time, " s");
  // The drum's clock is the engine's since the start of rotation: ahead of it, the next
  // step would move the drum back in time.
  const double since = engine_time - t0;
  const double frame_time = r.f64_in("mill.frame.time", 0.0, since * (1.0 + 1e-12), " s");
  const double frame_angle = r.f64_finite("mill.frame.angle", " rad");
  const double frame_omega = r.f64_finite("mill.frame.omega", " rad/s");
  FillReport report = report_;
  report.method = method;
  report.inserted = static_cast<std::size_t>(inserted);
  report.settle_time_s = r.f64_at_least("mill.fill.settle_time_s", 0.0, " s");
  report.kinetic_energy_j = r.f64_at_least("mill.fill.kinetic_energy_j", 0.0, " J");
  report.settled = r.flag("mill.fill.settled");
  report.steps = r.u64("mill.fill.steps");
  const std::uint64_t stale_total = r.u64("mill.stale_total");
  const std::uint64_t queries_total = r.u64("mill.queries_total");
  const std::uint64_t stale_rebuilds = r.u64("mill.stale_rebuilds");
  const std::uint64_t stale_seen = r.u64("mill.stale_seen");

  sim_->restore_state(f, state_bounds());
  // The walls read the motion: set after the engine's restore, as before these checks.
  *motion_ = driven ? DrumMotion() : DrumMotion(spec_.speed);
  motion_->set_state(frame_time, frame_angle, frame_omega);
  spec_.driven = driven;
  t0_ = t0;
  report_ = std::move(report);
  stale_total_ = static_cast<std::size_t>(stale_total);
  queries_total_ = static_cast<std::size_t>(queries_total);
  stale_rebuilds_ = static_cast<std::size_t>(stale_rebuilds);
  stale_seen_ = static_cast<std::size_t>(stale_seen);
  filled_ = true;
  rotating_ = true;
}

}  // namespace sagmill::dem
