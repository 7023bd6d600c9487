// The co-simulation loop (cosimulation.hpp; the scheme and its limits: docs/control.md
// section 7).
#include "sagmill/control/cosimulation.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "current_controller.hpp"
#include "sagmill/control/load_torque.hpp"
#include "sagmill/control/metrics.hpp"
#include "sagmill/control/plant_integrator.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::control {

namespace {

constexpr std::uint64_t kLoopFormat = 1;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The trace's columns, in a fixed order (checkpoint section names).
struct Columns {
  TimeSeries* s;
  std::vector<double>* charge;
  std::vector<double>* omega_mill;
  std::vector<std::pair<const char*, std::vector<double>*>> all() const {
    return {{"t", &s->t},
            {"speed", &s->speed},
            {"target", &s->target},
            {"omega_m", &s->omega_m},
            {"iq_ref", &s->iq_ref},
            {"id", &s->id},
            {"iq", &s->iq},
            {"torque_e", &s->torque_e},
            {"torque_load", &s->torque_load},
            {"surface", &s->surface},
            {"vd", &s->vd},
            {"vq", &s->vq},
            {"charge_torque_mill", charge},
            {"omega_mill", omega_mill}};
  }
};

std::vector<long> stats_array(const SolverStats& s) {
  return {s.steps,
          s.rhs_evals,
          s.jac_evals,
          s.linear_setups,
          s.error_test_fails,
          s.nonlinear_iters,
          s.nonlinear_conv_fails,
          s.reinits};
}

SolverStats stats_from(const std::vector<long>& v) {
  if (v.size() != 8) throw InputError("checkpoint: cosim.stats does not hold 8 counters");
  SolverStats s;
  s.steps = v[0];
  s.rhs_evals = v[1];
  s.jac_evals = v[2];
  s.linear_setups = v[3];
  s.error_test_fails = v[4];
  s.nonlinear_iters = v[5];
  s.nonlinear_conv_fails = v[6];
  s.reinits = v[7];
  return s;
}

}  // namespace

void CoSimulationSetup::validate() const {
  drive.validate();
  gear.validate("target.gear_ratio");
  if (!(step_scale >= 0.0) || !std::isfinite(step_scale))
    throw InputError("load.step_scale must be a finite number >= 0");
  if (!std::isfinite(step_time_s)) throw InputError("load.step_time_s must be finite");
}

CoSimulationResult cosimulate(const CoSimulationSetup& setup, ChargeModel& charge,
                              const CoSimulationOptions& options,
                              const io::CheckpointFile* resume) {
  setup.validate();
  const auto& options_base = options.base;
  if (options_base.max_trace_rows == 1)
    throw InputError("a trace of 1 row cannot hold the first and the last sample (use 0 or >= 2)");
  if (!(options.checkpoint_interval_s >= 0.0) || !std::isfinite(options.checkpoint_interval_s))
    throw InputError("the checkpoint interval must be a finite number >= 0");
  const auto t_start = Clock::now();

  const SimulationSetup& d = setup.drive;
  const MotorParams& m = d.motor;
  const CurrentMode mode = d.current_loop.mode;
  const double kappa = m.frame_factor();
  const double ts = d.controller.sample_period_s;
  const auto n_samples = static_cast<std::size_t>(std::llround(d.duration_s / ts));
  if (n_samples < 1) throw InputError("scenario.duration_s is shorter than one sample period");
  if (!(charge.step_s() > 0.0) || charge.step_s() > ts) {
    throw InputError("the charge's step " + std::to_string(charge.step_s()) +
                     " s must be > 0 and no longer than the coupling interval (the sample "
                     "period) " +
                     std::to_string(ts) + " s");
  }
  const double factor = charge.full_drum_factor();
  const Gear& gear = setup.gear;
  // The load step applies to the intervals that start at or after its time.
  auto scale_at = [&](double t) {
    return setup.step_time_s >= 0.0 && t >= setup.step_time_s - 1e-9 * ts ? setup.step_scale : 1.0;
  };
  // The torque the plant integrates over an interval from t at motor speed wm: the charge's
  // mean torque of the interval before, for the full drum, through the gear.
  auto held_motor_torque = [&](double t, double wm, double charge_mean) {
    return gear.motor_torque(scale_at(t) * factor * charge_mean, gear.mill_speed(wm));
  };

  CoSimulationResult out;
  SimulationResult& r = out.drive;
  TimeSeries& s = r.series;
  const Columns cols{&s, &out.charge_torque_mill_n_m, &out.omega_mill_rad_s};
  const std::size_t rows_max = options_base.max_trace_rows;
  const std::size_t stride =
      rows_max >= 2 && n_samples + 1 > rows_max ? (n_samples + rows_max - 2) / (rows_max - 1) : 1;
  r.trace_stride = stride;
  std::optional<MetricsAccumulator> metrics;
  if (options_base.metrics) {
    metrics.emplace(*options_base.metrics, static_cast<double>(n_samples) * ts);
  }
  const std::size_t iw = speed_index(mode);

  // The loop's state at the top of sample k (after interval k - 1).
  std::size_t k0 = 0;
  double t0 = 0.0;
  std::vector<double> y0;
  double charge_mean = charge.initial_torque_n_m();  // T̄_{k-1}
  SpeedController speed_ctl(d.controller_params());
  detail::CurrentController current_ctl(m, d.current_loop.bandwidth_rad_s, ts);
  PlantInput input;
  input.mode = mode;
  SolverStats stats_before;
  double next_checkpoint = options.checkpoint_interval_s;
  if (!resume) {
    // In equilibrium at the initial speed against the charge's initial torque.
    const double wm0 = d.initial_speed / kappa;
    const double iq0 = (held_motor_torque(0.0, wm0, charge_mean) + m.viscous_friction_n_m_s * wm0) /
                       m.torque_constant();
    y0 =
        mode == CurrentMode::kIdeal ? std::vector<double>{wm0} : std::vector<double>{0.0, iq0, wm0};
    speed_ctl.reset(d.initial_speed, iq0);
    current_ctl.preset(m.resistance_ohm * iq0);
    input.iq = iq0;
  } else {
    const auto& f = *resume;
    if (f.get_u64("cosim.format") != kLoopFormat) {
      throw InputError("checkpoint: co-simulation loop format " +
                       std::to_string(f.get_u64("cosim.format")) + " is not this build's " +
                       std::to_string(kLoopFormat));
    }
    if (f.get_u64("cosim.samples") != n_samples || f.get_f64("cosim.sample_period_s") != ts ||
        f.get_u64("cosim.stride") != stride || f.get_u64("cosim.mode") != state_size(mode)) {
      throw InputError(
          "checkpoint: it was written by a run of another duration, sample period, trace "
          "bound or current loop than this one");
    }
    k0 = f.get_u64("cosim.k");
    t0 = f.get_f64("cosim.t");
    y0 = f.get_array<double>("cosim.y");
    if (y0.size() != state_size(mode) || k0 == 0 || k0 > n_samples)
      throw InputError("checkpoint: cosim.k or cosim.y does not fit this run");
    charge_mean = f.get_f64("cosim.charge_mean");
    SpeedController::State cs;
    cs.prev_speed = f.get_f64("cosim.ctl.prev_speed");
    cs.integral = f.get_f64("cosim.ctl.integral");
    cs.first = f.get_u64("cosim.ctl.first") != 0;
    cs.trace.error = f.get_f64("cosim.ctl.error");
    cs.trace.surface = f.get_f64("cosim.ctl.surface");
    cs.trace.output = f.get_f64("cosim.ctl.output");
    cs.trace.saturated = f.get_u64("cosim.ctl.saturated") != 0;
    speed_ctl.set_state(cs);
    current_ctl.set_integrals(f.get_f64("cosim.cur.int_d"), f.get_f64("cosim.cur.int_q"));
    input.iq = f.get_f64("cosim.input.iq");
    input.vd = f.get_f64("cosim.input.vd");
    input.vq = f.get_f64("cosim.input.vq");
    stats_before = stats_from(f.get_array<long>("cosim.stats"));
    r.motor_energy_j = f.get_f64("cosim.energy.motor");
    r.load_energy_j = f.get_f64("cosim.energy.load");
    out.charge_energy_j = f.get_f64("cosim.energy.charge");
    out.charge_steps = f.get_u64("cosim.charge_steps");
    out.intervals = f.get_u64("cosim.intervals");
    next_checkpoint = f.get_f64("cosim.next_checkpoint_s");
    if (metrics) metrics->set_state_bytes(f.get("cosim.metrics"));
    for (const auto& [name, v] : cols.all())
      *v = f.get_array<double>(std::string("cosim.trace.") + name);
    out.resumed = true;
  }
  for (const auto& [name, v] : cols.all())
    v->reserve(n_samples / stride + 2);

  // The held torque is the plant's load; it changes at every interval (a discontinuity:
  // CVODE restarts there whatever solver.reinit_each_sample says).
  LoadTorque held = LoadTorque::constant(0.0);
  SolverOptions solver = d.solver;
  solver.reinit_each_sample = true;
  PlantIntegrator plant(m, mode, &held, solver, t0, y0);

  auto save = [&](std::size_t k, double t) {
    io::CheckpointFile f;
    f.put_u64("cosim.format", kLoopFormat);
    f.put_u64("cosim.samples", n_samples);
    f.put_f64("cosim.sample_period_s", ts);
    f.put_u64("cosim.stride", stride);
    f.put_u64("cosim.mode", state_size(mode));
    f.put_u64("cosim.k", k);
    f.put_f64("cosim.t", t);
    f.put_array("cosim.y", plant.state());
    f.put_f64("cosim.charge_mean", charge_mean);
    const auto cs = speed_ctl.state();
    f.put_f64("cosim.ctl.prev_speed", cs.prev_speed);
    f.put_f64("cosim.ctl.integral", cs.integral);
    f.put_u64("cosim.ctl.first", cs.first ? 1 : 0);
    f.put_f64("cosim.ctl.error", cs.trace.error);
    f.put_f64("cosim.ctl.surface", cs.trace.surface);
    f.put_f64("cosim.ctl.output", cs.trace.output);
    f.put_u64("cosim.ctl.saturated", cs.trace.saturated ? 1 : 0);
    f.put_f64("cosim.cur.int_d", current_ctl.integral_d());
    f.put_f64("cosim.cur.int_q", current_ctl.integral_q());
    f.put_f64("cosim.input.iq", input.iq);
    f.put_f64("cosim.input.vd", input.vd);
    f.put_f64("cosim.input.vq", input.vq);
    SolverStats st = stats_before;
    st += plant.stats();
    f.put_array("cosim.stats", stats_array(st));
    f.put_f64("cosim.energy.motor", r.motor_energy_j);
    f.put_f64("cosim.energy.load", r.load_energy_j);
    f.put_f64("cosim.energy.charge", out.charge_energy_j);
    f.put_u64("cosim.charge_steps", out.charge_steps);
    f.put_u64("cosim.intervals", out.intervals);
    f.put_f64("cosim.next_checkpoint_s", next_checkpoint);
    if (metrics) f.put("cosim.metrics", metrics->state_bytes());
    for (const auto& [name, v] : cols.all())
      f.put_array(std::string("cosim.trace.") + name, *v);
    charge.save_state(f);
    options.write_checkpoint(f);
  };

  for (std::size_t k = k0; k <= n_samples; ++k) {
    const double t = static_cast<double>(k) * ts;
    if (k > k0 && k < n_samples) {
      // Checkpoints and stops fall on coupling instants, before the sample: the state is
      // then the plant's, the controller's and the charge's at t_k, nothing half-done.
      const bool stop = options.stop && options.stop();
      const bool due = options.checkpoint_interval_s > 0.0 && t >= next_checkpoint - 0.5 * ts;
      if (due) {
        while (next_checkpoint <= t + 0.5 * ts)
          next_checkpoint += options.checkpoint_interval_s;
      }
      if ((due || stop) && options.write_checkpoint) save(k, t);
      if (stop) {
        out.stopped = true;
        break;
      }
    }
    const auto& y = plant.state();
    const double wm = y[iw];
    const double w = kappa * wm;
    const double id = mode == CurrentMode::kIdeal ? 0.0 : y[0];
    double iq = mode == CurrentMode::kIdeal ? input.iq : y[1];
    if (k < n_samples) {
      const double iq_ref = speed_ctl.update(d.target_speed, w);
      if (mode == CurrentMode::kIdeal) {
        input.iq = iq_ref;
        iq = iq_ref;
      } else {
        current_ctl.update(iq_ref, id, iq, wm, &input.vd, &input.vq);
      }
    }
    const double load_now = held_motor_torque(t, wm, charge_mean);
    if (metrics) metrics->add(t, w, d.target_speed, iq);
    if (k % stride == 0 || k == n_samples) {
      s.t.push_back(t);
      s.speed.push_back(w);
      s.target.push_back(d.target_speed);
      s.omega_m.push_back(wm);
      s.iq_ref.push_back(speed_ctl.trace().output);
      s.id.push_back(id);
      s.iq.push_back(iq);
      s.torque_e.push_back(electromagnetic_torque(m, iq));
      s.torque_load.push_back(load_now);
      s.surface.push_back(speed_ctl.trace().surface);
      s.vd.push_back(input.vd);
      s.vq.push_back(input.vq);
      out.charge_torque_mill_n_m.push_back(factor * charge_mean);
      out.omega_mill_rad_s.push_back(gear.mill_speed(wm));
    }
    if (options_base.progress) options_base.progress(t, d.duration_s);
    if (k == n_samples) break;

    // 2. The plant over the interval against the held torque.
    const double t1 = static_cast<double>(k + 1) * ts;
    const auto tc = Clock::now();
    held = LoadTorque::constant(load_now);
    plant.set_input(input);
    plant.advance(t1);
    out.cvode_wall_s += seconds_since(tc);
    const double wm1 = plant.state()[iw];
    r.motor_energy_j += electromagnetic_torque(m, iq) * 0.5 * (wm + wm1) * ts;
    r.load_energy_j += load_now * 0.5 * (wm + wm1) * ts;

    // 3. The charge over the same interval, at the drum speed the plant went through.
    const double w_begin = gear.mill_speed(wm);
    const double w_end =
        setup.drum_speed == DrumSpeedCoupling::kLinear ? gear.mill_speed(wm1) : w_begin;
    const auto td = Clock::now();
    const ChargeInterval ci = charge.advance(t1, w_begin, w_end);
    out.charge_wall_s += seconds_since(td);
    charge_mean = ci.mean_torque_n_m;
    out.charge_steps += ci.steps;
    out.charge_energy_j += scale_at(t) * factor * ci.work_j;
    ++out.intervals;
  }
  r.stats = stats_before;
  r.stats += plant.stats();
  r.samples = n_samples;
  if (metrics) r.metrics = std::make_shared<const Metrics>(metrics->result());
  r.wall_time_s = seconds_since(t_start);
  return out;
}

}  // namespace sagmill::control
