#include "sagmill/dem/measure/mill_run.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

// --- protocol -----------------------------------------------------------------------------

RunProtocol RunProtocol::from_config(const io::ConfigSection& root) {
  RunProtocol r;
  const auto run = root.section("run");
  r.max_time_s = run.get_double("max_time_s", r.max_time_s, {0.0, 1e6, true, false});
  r.average_s = run.get_double("average_s", r.average_s, {0.0, 1e6, true, false});
  r.sample_interval_s =
      run.get_double("sample_interval_s", r.sample_interval_s, {0.0, 10.0, true, false});
  const auto st = root.section("steady_state");
  r.steady.window_s = st.get_double("window_s", 1.0, {0.0, 1e5, true, false});
  r.steady.windows = static_cast<std::size_t>(st.get_int("windows", 3, 2, 1000));
  r.steady.relative_tolerance = st.get_double("relative_tolerance", 0.05, {0.0, 10.0, true, false});
  r.steady_floor_per_kg =
      st.get_double("absolute_floor_per_kg", r.steady_floor_per_kg, io::Range::non_negative());
  return r;
}

void RunProtocol::validate(const std::string& where) const {
  if (!(sample_interval_s > 0.0) || !std::isfinite(sample_interval_s)) {
    throw InputError(where + ": the sample interval must be positive");
  }
  if (!(average_s > 0.0) || !(max_time_s > 0.0) || !std::isfinite(max_time_s)) {
    throw InputError(where + ": the averaging window and the maximum time must be positive");
  }
  if (!(min_settle_s >= 0.0) || min_settle_s + average_s > max_time_s * (1.0 + 1e-12)) {
    throw InputError(where +
                     ": the minimum settling time plus the averaging window must not "
                     "exceed the maximum time");
  }
  if (average_s > max_time_s) {
    throw InputError(where + ": the averaging window " + io::format_double(average_s) +
                     " s must not exceed the maximum time " + io::format_double(max_time_s) + " s");
  }
}

// --- the run ------------------------------------------------------------------------------

MillRun::MillRun(MillSpec spec, ProbeSettings probes, RunProtocol protocol)
    : spec_(std::move(spec)), probes_(std::move(probes)), protocol_(protocol) {
  protocol_.validate();
  mill_ = std::make_unique<Mill>(spec_);
  init_probes();
}

MillRun::~MillRun() = default;

void MillRun::init_probes() {
  probes_.drum_radius_m = mill_->radius_m();
  probes_.drum_length_m = mill_->length_m();
  probes_.drum_volume_m3 = mill_->volume_m3();
  if (probes_.profile_smooth_deg < 0.0) {  // default: one lifter spacing
    const int lifters =
        spec_.wall_type == "mesh" && !spec_.mesh_imported ? spec_.drum.lifters.count : 0;
    probes_.profile_smooth_deg = lifters > 0 ? 360.0 / lifters : 0.0;
  }
  probes_.validate();
  series_ = ProbeAccumulator(static_cast<std::size_t>(probes_.zone.bins));
  window_ = ProbeAccumulator(static_cast<std::size_t>(probes_.zone.bins));
  spectra_ = ImpactSpectra(probes_);
  reset_detector();
  schedule_end_s_ = spec_.speed.times().back();
}

void MillRun::fill() {
  mill_->fill();
  reset_detector();
}

void MillRun::reset_detector() {
  // The floor scales with the charge mass (known after the fill or the restore).
  auto st = protocol_.steady;
  st.absolute_floor = std::max(st.absolute_floor,
                               protocol_.steady_floor_per_kg * mill_->fill_report().charge_mass_kg);
  detector_ = std::make_unique<SteadyStateDetector>(
      st, std::vector<std::string>{"kinetic_energy_j", "power_w"});
}

void MillRun::feed_detector(double t, double ke, double power) {
  if (t >= schedule_end_s_) detector_->add(t, {ke, power});
}

DrumState MillRun::drum_state() const {
  return {mill_->omega(), mill_->drum_angle_rad(), mill_->drum_torque_z_n_m(),
          mill_->drum_power_w()};
}

double MillRun::planned_end_s() const {
  return averaging_ ? average_start_s_ + protocol_.average_s
                    : protocol_start_s_ + protocol_.max_time_s;
}

bool MillRun::advance_sample() {
  if (done_) return true;
  Simulation& sim = mill_->simulation();
  sim.set_record_impacts(true);
  const double dt = sim.time_step();
  const auto per_sample =
      std::max<std::uint64_t>(1, std::llround(protocol_.sample_interval_s / dt));
  const bool averaging_before = averaging_;
  mill_->advance(per_sample);
  sim.take_impacts(impacts_);
  if (averaging_before) spectra_.add(impacts_, sim.materials());
  ProbeSample p = sample_probes(sim, probes_, drum_state(), counts_);
  const double t = mill_->time_s();
  p.time_s = t;  // time since the start of rotation (the engine's includes the fill)
  series_.add(p);
  feed_detector(t, p.kinetic_energy_j, p.drum.power_w);
  const double tp = t - protocol_start_s_;  // time of the current protocol
  if (averaging_) {
    window_.add(p);
  } else if (detector_->steady() && tp >= protocol_.min_settle_s - 0.5 * dt) {
    steady_ = true;
    steady_since_s_ = detector_->steady_since_s();
    averaging_ = true;
    average_start_s_ = t;
  } else if (tp >= protocol_.max_time_s - protocol_.average_s - 0.5 * dt) {
    averaging_ = true;  // not settled: average the last window anyway, and say so
    average_start_s_ = t;
  }
  done_ = averaging_ && t >= average_start_s_ + protocol_.average_s - 0.5 * dt;
  return done_;
}

void MillRun::restart_at(double omega_rad_s, const RunProtocol& protocol) {
  protocol.validate();
  protocol_ = protocol;
  mill_->set_omega(omega_rad_s);
  protocol_start_s_ = mill_->time_s();
  schedule_end_s_ = protocol_start_s_;
  window_ = ProbeAccumulator(static_cast<std::size_t>(probes_.zone.bins));
  spectra_ = ImpactSpectra(probes_);
  reset_detector();
  averaging_ = steady_ = done_ = false;
  steady_since_s_ = average_start_s_ = 0.0;
}

const ProbeAccumulator& MillRun::stats_window(bool interrupted, ProbeAccumulator& tail) const {
  if (interrupted && window_.size() == 0) {
    const auto ts = series_.column("t_s");
    tail = series_.tail((ts.empty() ? 0.0 : ts.back()) - protocol_.average_s);
    return tail;
  }
  return window_;
}

MillRunResult MillRun::result(bool interrupted) const {
  ProbeAccumulator tail;
  const ProbeAccumulator& w = stats_window(interrupted, tail);
  MillRunResult r;
  r.omega_rad_s = mill_->omega();
  r.steady = steady_;
  r.steady_since_s = steady_since_s_;
  r.average_start_s =
      &w == &window_ ? average_start_s_ : (w.size() > 0 ? w.column("t_s").front() : 0.0);
  r.average_end_s = mill_->time_s();
  r.average_samples = w.size();
  r.nz_all = w.stat("nz_all");
  r.nz_free = w.stat("nz_free");
  r.nz_bins_all = w.bin_stats(false);
  r.nz_bins_free = w.bin_stats(true);
  r.power_w = w.stat("power_w");
  r.torque_n_m = w.stat("torque_n_m");
  r.kinetic_energy_j = w.stat("kinetic_energy_j");
  r.free_flight_fraction = w.stat("free_flight_fraction");
  r.carried_over_fraction = w.stat("carried_over_fraction");
  const auto angles = shoulder_and_toe(w.mean_band_mass(), probes_.profile_bin_deg,
                                       probes_.profile_threshold, probes_.smooth_bins());
  r.shoulder_deg = angles.first;
  r.toe_deg = angles.second;
  r.full_drum_factor = mill_->full_drum_factor();
  return r;
}

namespace {

nlohmann::json stat_json(const MeanWithError& m, double scale = 1.0) {
  return {{"mean", m.mean * scale},
          {"standard_error", m.standard_error * scale},
          {"samples", m.samples},
          {"batches", m.batches}};
}

}  // namespace

nlohmann::json MillRun::probes_json(bool interrupted) const {
  ProbeAccumulator tail;
  const ProbeAccumulator& window = stats_window(interrupted, tail);
  const auto& z = probes_.zone;
  const double R = probes_.drum_radius_m;
  nlohmann::json bins = nlohmann::json::array();
  const auto all = window.bin_stats(false), free = window.bin_stats(true);
  for (int b = 0; b < z.bins; ++b) {
    const double w = (z.x_max - z.x_min) / z.bins;
    bins.push_back({{"x_min_m", (z.x_min + b * w) * R},
                    {"x_max_m", (z.x_min + (b + 1) * w) * R},
                    {"all", stat_json(all[static_cast<std::size_t>(b)])},
                    {"free_flight", stat_json(free[static_cast<std::size_t>(b)])}});
  }
  const std::vector<double> profile = window.mean_band_mass();
  const auto profile_angles = shoulder_and_toe(profile, probes_.profile_bin_deg,
                                               probes_.profile_threshold, probes_.smooth_bins());
  nlohmann::json spectra = nlohmann::json::array();
  const double span = window.size() * protocol_.sample_interval_s;
  for (const auto& [key, p] : spectra_.pairs()) {
    nlohmann::json edges = nlohmann::json::array(), ci = nlohmann::json::array(),
                   cd = nlohmann::json::array();
    for (std::size_t b = 0; b <= p.impact.bins(); ++b)
      edges.push_back(p.impact.lower_edge(b));
    for (std::size_t b = 0; b < p.impact.bins(); ++b) {
      ci.push_back(p.impact.count(b));
      cd.push_back(p.dissipated.count(b));
    }
    spectra.push_back({{"pair", p.name},
                       {"impacts", p.impacts},
                       {"impacts_per_s", span > 0.0 ? p.impacts / span : 0.0},
                       {"impact_energy_j", p.impact_energy_j},
                       {"dissipated_energy_j", p.dissipated_energy_j},
                       {"bin_edges_j", edges},
                       {"impact_counts", ci},
                       {"dissipated_counts", cd},
                       {"impact_underflow", p.impact.underflow()},
                       {"impact_overflow", p.impact.overflow()},
                       {"dissipated_underflow", p.dissipated.underflow()},
                       {"dissipated_overflow", p.dissipated.overflow()}});
  }
  return {{"dropping_zone",
           {{"region_r",
             {{"x_min", z.x_min},
              {"x_max", z.x_max},
              {"y_min", z.y_min},
              {"y_max", z.y_max},
              {"r_max", z.r_max},
              {"bins", z.bins}}},
            {"region_m",
             {{"x_min", z.x_min * R},
              {"x_max", z.x_max * R},
              {"y_min", z.y_min * R},
              {"y_max", z.y_max * R},
              {"r_max", z.r_max * R}}},
            {"nz_all", stat_json(window.stat("nz_all"))},
            {"nz_free_flight", stat_json(window.stat("nz_free"))},
            {"bins", bins}}},
          {"power_kw", stat_json(window.stat("power_w"), 1e-3)},
          {"torque_kn_m", stat_json(window.stat("torque_n_m"), 1e-3)},
          {"omega_rad_s", stat_json(window.stat("omega_rad_s"))},
          {"kinetic_energy_j", stat_json(window.stat("kinetic_energy_j"))},
          {"contacts", stat_json(window.stat("contacts"))},
          {"free_flight_fraction", stat_json(window.stat("free_flight_fraction"))},
          {"carried_over_fraction", stat_json(window.stat("carried_over_fraction"))},
          {"shoulder_deg", profile_angles.first},
          {"toe_deg", profile_angles.second},
          {"shoulder_deg_per_sample", stat_json(window.stat("shoulder_deg"))},
          {"toe_deg_per_sample", stat_json(window.stat("toe_deg"))},
          {"charge_profile",
           {{"bin_deg", probes_.profile_bin_deg},
            {"band_r", probes_.shell_band},
            {"threshold", probes_.profile_threshold},
            {"smooth_deg", probes_.smooth_bins() * probes_.profile_bin_deg},
            {"first_bin_start_deg", -180.0},
            {"mean_mass_kg", profile}}},
          {"com_angle_deg", stat_json(window.stat("com_angle_deg"))},
          {"com_radius_m", stat_json(window.stat("com_radius_m"))},
          {"impact_spectra", spectra},
          {"angle_convention",
           "degrees from the lowest point of the shell (-y), positive in the direction of rotation "
           "(omega > 0: counter-clockwise seen from +z): shoulder > 0, toe < 0"}};
}

nlohmann::json MillRun::steady_state_json(bool interrupted) const {
  ProbeAccumulator tail;
  const ProbeAccumulator& window = stats_window(interrupted, tail);
  const auto spread = detector_->last_relative_spread();
  const auto& st = protocol_.steady;
  return {{"reached", steady_},
          {"detected_at_s", steady_ ? nlohmann::json(steady_since_s_) : nlohmann::json(nullptr)},
          {"monitored", {"kinetic_energy_j", "power_w"}},
          {"window_s", st.window_s},
          {"windows", st.windows},
          {"relative_tolerance", st.relative_tolerance},
          {"last_relative_spread",
           {{"kinetic_energy_j", spread.size() > 0 ? spread[0] : 0.0},
            {"power_w", spread.size() > 1 ? spread[1] : 0.0}}},
          {"max_time_s", protocol_.max_time_s},
          {"average_start_s", &window == &window_ ? average_start_s_
                              : tail.size() > 0   ? tail.column("t_s").front()
                                                  : 0.0},
          {"average_end_s", mill_->time_s()},
          {"average_samples", window.size()},
          {"interrupted", interrupted},
          {"note", interrupted && !averaging_
                       ? "INTERRUPTED before steady state: probes averaged over the last "
                         "average_s of the samples so far (shoulder/toe: per-sample means)"
                   : interrupted ? "INTERRUPTED while averaging: probes over the samples so far"
                   : steady_     ? "probes averaged over the steady window"
                                 : "DID NOT SETTLE within max_time_s: probes averaged over "
                                   "the last average_s anyway"}};
}

std::string MillRun::timeseries_csv(const std::string& provenance) const {
  std::vector<std::string> header = ProbeSample::columns();
  for (int b = 0; b < probes_.zone.bins; ++b)
    header.push_back("nz_bin_" + std::to_string(b));
  io::CsvWriter csv(header);
  csv.comment(provenance);
  csv.comment(
      "sag_dem probe samples every " + io::format_double(protocol_.sample_interval_s) +
      " s of rotation; drum axis z, gravity -y, omega > 0 counter-clockwise seen from +z; "
      "angles from the bottom of the shell toward the rotation; nz_bin_k counts all particles");
  const auto cols = ProbeSample::columns();
  std::vector<std::vector<double>> data;
  for (const auto& c : cols)
    data.push_back(series_.column(c));
  std::vector<std::vector<double>> bins;
  for (int b = 0; b < probes_.zone.bins; ++b)
    bins.push_back(series_.bin_column(static_cast<std::size_t>(b), false));
  for (std::size_t k = 0; k < series_.size(); ++k) {
    std::vector<double> row;
    for (const auto& c : data)
      row.push_back(c[k]);
    for (const auto& c : bins)
      row.push_back(c[k]);
    csv.row(row);
  }
  return csv.str();
}

void MillRun::save(io::CheckpointFile& f, const std::string& prefix) const {
  mill_->save_state(f);
  series_.save(f, prefix + ".series");
  window_.save(f, prefix + ".window");
  spectra_.save(f, prefix + ".spectra");
  f.put_u64(prefix + ".loop.averaging", averaging_);
  f.put_u64(prefix + ".loop.steady", steady_);
  f.put_f64(prefix + ".loop.steady_since_s", steady_since_s_);
  f.put_f64(prefix + ".loop.average_start_s", average_start_s_);
  f.put_f64(prefix + ".loop.protocol_start_s", protocol_start_s_);
}

void MillRun::restore(const io::CheckpointFile& f, const std::string& prefix) {
  // The protocol's state is read and checked before the mill restores its own (which checks
  // the rest), and moved in after: a refused file leaves the run as it was.
  const detail::StateReader r(f);
  const double engine_time = r.f64_at_least("sim.time", 0.0, " s");
  const double t0 = r.f64_in("mill.t0", 0.0, engine_time, " s");
  const double latest = engine_time - t0;  // the mill's time since the start of rotation
  const auto bins = static_cast<std::size_t>(probes_.zone.bins);
  ProbeAccumulator series(bins), window(bins);
  series.restore(f, prefix + ".series", probes_.profile_bins(), latest);
  window.restore(f, prefix + ".window", probes_.profile_bins(), latest);
  // The samples are this protocol's: one every sample interval (llround(interval / dt)
  // steps, so within dt of it) from the start of rotation to the state's time. Sparser ones
  // would make the steady-state test, fed them again below, close windows for ever
  // (fuzz_checkpoint's second finding: a state time of 1e12 s after samples of 0.2 s).
  {
    const double dt = r.f64_positive("sim.dt", " s");
    const double gap = 2.0 * (protocol_.sample_interval_s + dt);
    const auto t = series.column("t_s");
    double before = 0.0;
    for (std::size_t k = 0; k <= t.size(); ++k) {
      const double next = k < t.size() ? t[k] : latest;
      if (next - before > gap) {
        r.fail(k < t.size() ? prefix + ".series.time" : std::string("sim.time"),
               (k < t.size() ? "sample " + std::to_string(k) + " at " + detail::num(next) + " s"
                             : "the state's time " + detail::num(next) + " s of rotation") +
                   " comes " + detail::num(next - before) + " s after " +
                   (k == 0 ? std::string("the start of rotation") : "the sample before it") +
                   "; the protocol samples every " + detail::num(protocol_.sample_interval_s) +
                   " s (at most " + detail::num(gap) + " s apart)");
      }
      before = next;
    }
  }
  ImpactSpectra spectra(probes_);
  spectra.restore(f, prefix + ".spectra", mill_->simulation().materials());
  const bool averaging = r.flag(prefix + ".loop.averaging");
  const bool steady = r.flag(prefix + ".loop.steady");
  const double steady_since_s = r.f64_in(prefix + ".loop.steady_since_s", 0.0, latest, " s");
  const double average_start_s = r.f64_in(prefix + ".loop.average_start_s", 0.0, latest, " s");
  // Checkpoints written before warm restarts existed have no protocol start: 0.
  const double protocol_start_s =
      r.has(prefix + ".loop.protocol_start_s")
          ? r.f64_in(prefix + ".loop.protocol_start_s", 0.0, latest, " s")
          : 0.0;
  mill_->restore_state(f);
  series_ = std::move(series);
  window_ = std::move(window);
  spectra_ = std::move(spectra);
  averaging_ = averaging;
  steady_ = steady;
  steady_since_s_ = steady_since_s;
  average_start_s_ = average_start_s;
  protocol_start_s_ = protocol_start_s;
  if (protocol_start_s_ > 0.0) schedule_end_s_ = protocol_start_s_;
  // The detector's floor needs the charge mass (restored with the fill report), and the
  // detector is a function of the samples: feed it those of the current protocol again.
  reset_detector();
  const auto t = series_.column("t_s");
  const auto ke = series_.column("kinetic_energy_j");
  const auto pw = series_.column("power_w");
  for (std::size_t k = 0; k < t.size(); ++k)
    feed_detector(t[k], ke[k], pw[k]);
  const double dt = mill_->simulation().time_step();
  done_ = averaging_ && !t.empty() && t.back() >= average_start_s_ + protocol_.average_s - 0.5 * dt;
}

}  // namespace sagmill::dem
