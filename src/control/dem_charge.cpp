#include "sagmill/control/dem_charge.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/sweep_config.hpp"

namespace sagmill::control {

namespace {
dem::MillSpec driven(dem::MillSpec spec, double omega0) {
  spec.driven = true;
  spec.speed = dem::OmegaSchedule::constant(omega0);
  return spec;
}
}  // namespace

sweep::Case find_sweep_case(const sweep::SweepConfig& config, double size_mm, double number) {
  const auto cases = sweep::plan_cases(config);
  for (const auto& c : cases) {
    if (std::abs(c.size_mm - size_mm) <= 1e-9 * std::max(1.0, size_mm) &&
        static_cast<double>(c.number) == number)
      return c;
  }
  std::ostringstream msg;
  msg << config.source << ": the case (size_mm, number) = (" << size_mm << ", " << number
      << ") is not in the sweep's plan; it has";
  for (std::size_t i = 0; i < cases.size() && i < 20; ++i)
    msg << (i ? "," : "") << " (" << cases[i].size_mm << ", " << cases[i].number << ")";
  if (cases.size() > 20) msg << " … (" << cases.size() << " cases)";
  throw InputError(msg.str());
}

dem::MillSpec sweep_case_mill(const sweep::SweepConfig& config, double size_mm, double number,
                              double omega0_rad_s) {
  const sweep::Case c = find_sweep_case(config, size_mm, number);
  return driven(sweep::case_mill(config, c, omega0_rad_s), omega0_rad_s);
}

DemCharge::DemCharge(const dem::MillSpec& spec) : mill_(std::make_unique<dem::Mill>(spec)) {}

std::unique_ptr<DemCharge> DemCharge::for_restore(const dem::MillSpec& spec) {
  return std::unique_ptr<DemCharge>(new DemCharge(driven(spec, spec.speed.omega(0.0))));
}

DemCharge::DemCharge(const dem::MillSpec& spec, double omega0, const DemChargeOptions& o)
    : DemCharge(driven(spec, omega0)) {
  omega0_ = omega0;
  if (!(o.warmup_s >= 0.0) || !std::isfinite(o.warmup_s))
    throw InputError("load.live.warmup_s must be a finite number >= 0");
  if (!(o.warmup_average_s >= 0.0) || !(o.warmup_average_s <= o.warmup_s))
    throw InputError("load.live.warmup_average_s must lie in [0, warmup_s]");
  const auto t0 = std::chrono::steady_clock::now();
  mill_->fill();  // settled at rest; the rotation then starts at omega0 (driven)
  auto& sim = mill_->simulation();
  const double dt = sim.time_step();
  const auto n_warm = static_cast<std::uint64_t>(std::llround(o.warmup_s / dt));
  const auto n_avg = std::min<std::uint64_t>(
      n_warm, static_cast<std::uint64_t>(std::llround(o.warmup_average_s / dt)));
  mill_->advance(n_warm - n_avg);
  if (n_avg == 0) {
    initial_torque_ = mill_->drum_torque_z_n_m();  // the last force pass (of the fill at rest)
  } else {
    double sum = 0.0;
    for (std::uint64_t i = 0; i < n_avg; ++i) {
      mill_->advance(1);
      sum += mill_->drum_torque_z_n_m();
    }
    initial_torque_ = sum / static_cast<double>(n_avg);
  }
  offset_s_ = mill_->time_s();
  setup_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string DemCharge::describe() const {
  std::ostringstream s;
  s.precision(4);
  const auto& m = *mill_;
  const auto rep = m.fill_report();
  s << "DEM charge: " << m.simulation().particle_count() << " particles";
  if (rep.slice) {
    s << " in a " << (rep.periodic ? "periodic " : "") << rep.length_m << " m slice of the "
      << rep.full_drum_length_m << " m drum (torque x " << m.full_drum_factor() << ")";
  }
  s << ", step " << m.simulation().time_step() << " s, filled in " << rep.settle_time_s
    << " s, warmed up " << offset_s_ << " s at " << omega0_ << " rad/s";
  return s.str();
}

double DemCharge::time_s() const {
  return mill_->time_s() - offset_s_;
}

double DemCharge::step_s() const {
  return mill_->simulation().time_step();
}

ChargeInterval DemCharge::advance(double t_end_s, double omega_begin, double omega_end) {
  const double dt = step_s();
  const double t_begin = time_s();
  const std::uint64_t n = steps_to(t_begin, t_end_s, dt);
  const double span = t_end_s - t_begin;
  ChargeInterval out;
  double sum = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    // The speed of the step's midpoint: the drum's angle over the step is then exact for a
    // speed linear in time (DrumMotion turns θ by ω Δt with the ω set before the step).
    const double tm = time_s() + 0.5 * dt;
    const double f = span > 0.0 ? (tm - t_begin) / span : 0.0;
    const double w = omega_begin + (omega_end - omega_begin) * f;
    mill_->set_omega(w);
    mill_->advance(1);
    const double torque = mill_->drum_torque_z_n_m();
    sum += torque;
    out.work_j += torque * w * dt;
  }
  out.steps = n;
  out.mean_torque_n_m = sum / static_cast<double>(n);
  return out;
}

void DemCharge::save_state(io::CheckpointFile& file) const {
  mill_->save_state(file);
  file.put_f64("charge.dem.offset_s", offset_s_);
  file.put_f64("charge.dem.initial_torque_n_m", initial_torque_);
  file.put_f64("charge.dem.omega0_rad_s", omega0_);
}

void DemCharge::restore_state(const io::CheckpointFile& file) {
  mill_->restore_state(file);
  offset_s_ = file.get_f64("charge.dem.offset_s");
  initial_torque_ = file.get_f64("charge.dem.initial_torque_n_m");
  omega0_ = file.get_f64("charge.dem.omega0_rad_s");
}

}  // namespace sagmill::control
