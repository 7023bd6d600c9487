#pragma once
// One sag_dem run as an object: its set-up read and checked from a config (the file or its
// text), the run over dem::MillRun with its VTK frames, checkpoints and output folder, and
// the reading of a checkpoint to resume. sag_dem and the Python module (python/) both drive
// it, so that a run from Python is the same run, with the same checkpoint, as the app's.
// Signals are not caught here: the caller polls them (Run::Hooks).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_common.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/dem/measure/output_settings.hpp"
#include "sagmill/dem/measure/run_inputs.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/input_files.hpp"
#include "sagmill/io/output_folder.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/io/vtk_writer.hpp"

namespace sagmill::app::dem_session {

namespace dem = sagmill::dem;
namespace io = sagmill::io;
namespace analytic = sagmill::analytic;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr const char* kTool = "sag_dem";
// Format 2 adds app.inputs (every file the run read, hashed); format 1 is still read.
constexpr std::uint64_t kAppStateFormat = 2;
constexpr const char* kCheckpointName = "checkpoint.sgck";

// What a run writes into its folder: the outputs the folder policy refuses to mix with.
inline const std::vector<std::string> kRunOutputs = {
    "summary.json", "timeseries.csv",       "snapshot.csv",
    "snapshot.png", "snapshot.png.tmp.png", kCheckpointName,
    "plot_dem.log", "vtk/particles_*.vtk",  "vtk/drum_*.vtk"};

// --- configuration ----------------------------------------------------------------------------

using dem::OutputSettings;

struct Overrides {
  std::optional<double> speed;       ///< --speed
  std::optional<double> max_time_s;  ///< --max-time
  std::optional<double> average_s;   ///< --average
};

struct Setup {
  std::string config_source;  ///< file name (or "(default)")
  std::string config_text;
  fs::path base_dir;
  std::optional<double> speed;  ///< --speed override
  Overrides overrides;
  std::string config_hash;
  std::vector<io::InputFile> inputs;  ///< every file the run reads: config, materials, mesh
  dem::MillSpec mill;
  dem::ProbeSettings probes;
  dem::RunProtocol protocol;
  OutputSettings output;
};

// Everything is read and checked here, before any work or output.
inline Setup load_setup(const std::string& source, const std::string& text,
                        const fs::path& base_dir, const Overrides& ov) {
  const std::optional<double> speed = ov.speed;
  Setup s;
  s.config_source = source;
  s.config_text = text;
  s.base_dir = base_dir;
  s.speed = speed;
  const io::Config cfg = io::Config::parse(text, source);
  const auto root = cfg.root();
  s.mill = dem::read_mill_spec(root, base_dir);
  s.probes = dem::ProbeSettings::from_config(root.section("probes"));
  s.protocol = dem::RunProtocol::from_config(root);
  s.output = dem::read_output_settings(root);
  cfg.reject_unknown_keys();
  s.inputs = {io::input_from_text("config", source, text)};
  for (auto& f : dem::mill_input_files(root, base_dir))
    s.inputs.push_back(std::move(f));
  if (!speed) dem::check_speed_range(s.mill, source);  // the same range as --speed
  s.overrides = ov;
  if (ov.max_time_s) {
    if (!(*ov.max_time_s > 0.0 && *ov.max_time_s <= 1e6)) {
      throw sagmill::InputError("--max-time " + io::format_double(*ov.max_time_s) +
                                " s: allowed range (0, 1e6] s");
    }
    s.protocol.max_time_s = *ov.max_time_s;
  }
  if (ov.average_s) {
    if (!(*ov.average_s > 0.0 && *ov.average_s <= 1e6)) {
      throw sagmill::InputError("--average " + io::format_double(*ov.average_s) +
                                " s: allowed range (0, 1e6] s");
    }
    s.protocol.average_s = *ov.average_s;
  }
  s.protocol.validate(source);
  if (speed) {
    const double limit = dem::max_drum_speed_rad_s(s.mill);
    if (!std::isfinite(*speed) || *speed < 0.0 || *speed > limit) {
      throw sagmill::InputError("--speed " + io::format_double(*speed) +
                                " rad/s: allowed range [0, " + io::format_double(limit) +
                                "] rad/s (3 × the critical speed of this drum)");
    }
    s.mill.speed = dem::OmegaSchedule::constant(*speed);
    s.mill.driven = false;
  }
  std::string hashed = text;
  if (speed) hashed += "\n# --speed " + io::format_double(*speed);
  if (ov.max_time_s) hashed += "\n# --max-time " + io::format_double(*ov.max_time_s);
  if (ov.average_s) hashed += "\n# --average " + io::format_double(*ov.average_s);
  s.config_hash = io::content_hash(hashed);
  return s;
}

inline Setup load_setup_file(const std::optional<std::string>& config, const Overrides& ov) {
  const fs::path path =
      config ? fs::path(*config) : io::find_data_file("sag_dem.toml");  // the shipped default
  const std::string text = io::read_file(path, 16u << 20);
  return load_setup(path.string(), text, fs::absolute(path).parent_path(), ov);
}

// --- the run ----------------------------------------------------------------------------------

/// The app's own loop state (the protocol's is in dem::MillRun).
struct LoopState {
  double next_vtk_s = 0.0;
  std::uint64_t vtk_frames = 0;
  double next_checkpoint_s = 0.0;
  double fill_wall_s = 0.0;
  double rotate_wall_s = 0.0;  ///< over all sessions before this one
  std::uint64_t rotate_steps = 0;
  std::uint64_t sessions = 1;
};

/// Where this session's rotation time went (summary.json "timings.profile"): the engine's
/// passes, the sampling between them (probes, impacts, steady-state detector), VTK frames and
/// checkpoints. Wall-clock seconds of this session only; not checkpointed.
struct SessionProfile {
  dem::PhaseTimes engine_at_start;
  double advance_s = 0.0;  ///< advance_sample: the engine's steps and the sampling
  double vtk_s = 0.0;
  double checkpoint_s = 0.0;
};

// The front end over dem::MillRun: VTK frames, checkpoints, signals, progress and the
// output files. Constructing it builds the mill (which checks the set-up as a whole), so that
// an error found there comes before the output folder is made.
class Run {
 public:
  /// What the caller does between samples. The run polls `signal` before each sample: a
  /// non-zero signal number stops it there (checkpoint, partial summary, kInterrupted).
  struct Hooks {
    std::function<int()> signal;             ///< empty: never stops
    std::function<void(double t_s)> sample;  ///< after each sample (and its VTK frame)
    std::function<void()> loop_ended;        ///< the last sample is done; outputs come next
    bool echo = true;                        ///< print the summary on stdout
  };

  /// `progress`: the progress line on stderr (a terminal, no --quiet). Results go to stdout
  /// unless hooks.echo is false.
  Run(Setup setup, fs::path out, bool progress, Hooks hooks)
      : s_(std::move(setup)),
        out_(std::move(out)),
        progress_(progress),
        hooks_(std::move(hooks)),
        run_(std::make_unique<dem::MillRun>(s_.mill, s_.probes, s_.protocol)) {}
  Run(Setup setup, fs::path out, bool progress)
      : Run(std::move(setup), std::move(out), progress, Hooks{}) {}

  int start() {
    const auto t0 = Clock::now();
    if (progress_) std::fprintf(stderr, "sag_dem: filling the drum ...\n");
    run_->fill();
    state_.fill_wall_s = seconds_since(t0);
    state_.next_vtk_s = 0.0;
    state_.next_checkpoint_s = s_.output.checkpoint_interval_s;
    return loop();
  }

  /// The state of a checkpoint (InputError when it does not fit the set-up, or any part of
  /// it is inconsistent: the file is untrusted input, checked whole before it is used).
  void restore(const io::CheckpointFile& f) {
    // The loop's own times are seconds >= 0 (a time far below 0 would make the loop add
    // intervals for ever).
    auto seconds = [&](const std::string& name) {
      const double v = f.get_f64(name);
      if (!(std::isfinite(v) && v >= 0.0)) {
        throw sagmill::InputError(f.source() + ": checkpoint section '" + name +
                                  "': " + io::format_double(v) + " s; it must be finite and >= 0");
      }
      return v;
    };
    LoopState state;
    state.next_vtk_s = seconds("app.loop.next_vtk_s");
    state.vtk_frames = f.get_u64("app.loop.vtk_frames");
    state.next_checkpoint_s = seconds("app.loop.next_checkpoint_s");
    state.fill_wall_s = seconds("app.loop.fill_wall_s");
    state.rotate_wall_s = seconds("app.loop.rotate_wall_s");
    state.rotate_steps = f.get_u64("app.loop.rotate_steps");
    const std::uint64_t sessions = f.get_u64("app.loop.sessions");
    if (sessions >= (std::uint64_t{1} << 62)) {
      throw sagmill::InputError(f.source() + ": checkpoint section 'app.loop.sessions': " +
                                std::to_string(sessions) + " sessions, beyond any run's");
    }
    state.sessions = sessions + 1;
    run_->restore(f, "app");
    state_ = state;
  }

  /// Continues a restored run to its end (or the next signal).
  int resume() { return loop(); }

  /// summary.json's content (without "outputs") for the state the run is in.
  nlohmann::json summary_json(bool interrupted = false) const { return summary(interrupted); }
  const dem::MillRun& mill_run() const { return *run_; }
  const Setup& setup() const { return s_; }
  const fs::path& out_dir() const { return out_; }

  /// The summary of a restored state without stepping: printed (as text, or as the JSON of
  /// summary.json), and written into out_ only when `write` (never into the run's folder).
  void report(bool json, bool write) {
    nlohmann::json j = summary(true);
    if (write) write_outputs(j);
    if (json) {
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      print_summary(j);
    }
  }

 private:
  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  dem::Mill& mill() { return run_->mill(); }
  const dem::Mill& mill() const { return run_->mill(); }

  int loop() {
    dem::Simulation& sim = mill().simulation();
    // No initialize() here: the engine is initialised by the fill or by restore_state, and a
    // second one would rebuild (and reorder) the neighbour list, which a resumed run must not.
    const double dt = sim.time_step();
    const auto session_start = Clock::now();
    const std::uint64_t step0 = sim.step_count();
    profile_ = SessionProfile{};
    profile_.engine_at_start = sim.phase_times();
    for (;;) {
      const int signal = hooks_.signal ? hooks_.signal() : 0;
      if (signal != 0) {
        state_.rotate_wall_s += seconds_since(session_start);
        state_.rotate_steps += sim.step_count() - step0;
        write_checkpoint();
        if (progress_) std::fprintf(stderr, "\n");
        finish(true);  // a partial summary of what there is, marked as interrupted
        std::fprintf(stderr,
                     "sag_dem: interrupted by signal %d at t = %.4f s; checkpoint %s written; "
                     "continue with: sag_dem resume %s\n",
                     signal, run_->time_s(), (out_ / kCheckpointName).string().c_str(),
                     (out_ / kCheckpointName).string().c_str());
        return sagmill::app::kInterrupted;
      }
      auto lap = Clock::now();
      const bool done = run_->advance_sample();
      profile_.advance_s += seconds_since(lap);
      const double t = run_->time_s();
      if (s_.output.vtk && s_.output.vtk_interval_s > 0.0 && t >= state_.next_vtk_s - 0.5 * dt) {
        lap = Clock::now();
        write_vtk(state_.vtk_frames++);
        profile_.vtk_s += seconds_since(lap);
        while (state_.next_vtk_s <= t + 0.5 * dt)
          state_.next_vtk_s += s_.output.vtk_interval_s;
      }
      if (hooks_.sample) hooks_.sample(t);
      if (done) break;
      if (s_.output.checkpoint_interval_s > 0.0 && t >= state_.next_checkpoint_s - 0.5 * dt) {
        while (state_.next_checkpoint_s <= t + 0.5 * dt)
          state_.next_checkpoint_s += s_.output.checkpoint_interval_s;
        const double wall = state_.rotate_wall_s;
        const auto steps = state_.rotate_steps;
        state_.rotate_wall_s += seconds_since(session_start);
        state_.rotate_steps += sim.step_count() - step0;
        lap = Clock::now();
        write_checkpoint();
        profile_.checkpoint_s += seconds_since(lap);
        state_.rotate_wall_s = wall;
        state_.rotate_steps = steps;
      }
      progress(t, sim.step_count() - step0, seconds_since(session_start));
    }
    if (hooks_.loop_ended) hooks_.loop_ended();
    state_.rotate_wall_s += seconds_since(session_start);
    state_.rotate_steps += sim.step_count() - step0;
    if (progress_) std::fprintf(stderr, "\n");
    finish();
    return 0;
  }

  void progress(double t, std::uint64_t steps, double wall) {
    if (!progress_) return;
    const auto now = Clock::now();
    if (printed_ && now - last_print_ < std::chrono::milliseconds(250)) return;  // ≤ 4 Hz
    printed_ = true;
    last_print_ = now;
    const double end = run_->planned_end_s();
    const double rate = wall > 0.0 ? static_cast<double>(steps) / wall : 0.0;
    const double sim_rate = wall > 0.0 ? (t - start_t_) / wall : 0.0;
    if (start_t_ < 0.0) start_t_ = t;
    const double eta = sim_rate > 0.0 ? (end - t) / sim_rate : 0.0;
    std::fprintf(
        stderr, "\rsag_dem: t = %8.3f s of <= %.1f s  %s  %9.0f steps/s  ETA %6.0f s   ", t, end,
        run_->averaging() ? (run_->steady() ? "averaging" : "averaging (unsettled)") : "settling ",
        rate, eta);
    std::fflush(stderr);
  }

  std::string title(const std::string& what) const {
    return io::provenance_comment(kTool, s_.config_hash).substr(2) + "; " + what;
  }

  void write_vtk(std::uint64_t frame) const {
    const dem::Simulation& sim = mill().simulation();
    const dem::ParticleData& p = sim.particles();
    std::vector<std::uint32_t> counts;
    sim.particle_contact_counts(counts);
    io::VtkPolyData d;
    char t[64];
    std::snprintf(t, sizeof t, "t = %.6g s, omega = %.6g rad/s", mill().time_s(), mill().omega());
    d.title = title(std::string("particles, ") + t);
    io::VtkPolyData::Vectors vel{"velocity_m_s", {}}, omega{"angular_velocity_rad_s", {}};
    io::VtkPolyData::Scalars radius{"radius_m", {}}, mat{"material", {}}, nc{"contacts", {}},
        speed{"speed_m_s", {}}, id{"id", {}};
    for (std::size_t i = 0; i < p.size(); ++i) {
      d.points.push_back({p.x[i], p.y[i], p.z[i]});
      vel.values.push_back({p.vx[i], p.vy[i], p.vz[i]});
      omega.values.push_back({p.wx[i], p.wy[i], p.wz[i]});
      radius.values.push_back(p.radius[i]);
      mat.values.push_back(p.material[i]);
      nc.values.push_back(counts[i]);
      speed.values.push_back(std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]));
      id.values.push_back(static_cast<double>(p.id[i]));
    }
    d.point_vectors = {vel, omega};
    d.point_scalars = {radius, mat, nc, speed, id};
    char name[64];
    std::snprintf(name, sizeof name, "particles_%06llu.vtk",
                  static_cast<unsigned long long>(frame));
    io::write_vtk_polydata(out_ / "vtk" / name, d);
    if (const dem::TriangleMesh* mesh = mill().mesh()) {
      std::snprintf(name, sizeof name, "drum_%06llu.vtk", static_cast<unsigned long long>(frame));
      dem::write_mesh(out_ / "vtk" / name, dem::rotated_about_z(*mesh, mill().drum_angle_rad()),
                      dem::MeshFileFormat::vtk, title(std::string("drum mesh, ") + t));
    }
  }

  void write_checkpoint() const {
    io::CheckpointFile f;
    f.put_string("app.kind", "sag_dem run");
    f.put_u64("app.format", kAppStateFormat);
    f.put_string("app.generator", io::provenance_json(kTool, s_.config_hash).dump());
    f.put_string("app.config_source", s_.config_source);
    f.put_string("app.config_text", s_.config_text);
    f.put_string("app.base_dir", s_.base_dir.string());
    f.put_string("app.config_hash", s_.config_hash);
    f.put_string("app.inputs", io::input_files_json(s_.inputs).dump());
    const Overrides& ov = s_.overrides;
    f.put_u64("app.speed_override", ov.speed ? 1 : 0);
    f.put_f64("app.speed", ov.speed.value_or(0.0));
    f.put_u64("app.max_time_override", ov.max_time_s ? 1 : 0);
    f.put_f64("app.max_time_s", ov.max_time_s.value_or(0.0));
    f.put_u64("app.average_override", ov.average_s ? 1 : 0);
    f.put_f64("app.average_s", ov.average_s.value_or(0.0));
    run_->save(f, "app");
    f.put_f64("app.loop.next_vtk_s", state_.next_vtk_s);
    f.put_u64("app.loop.vtk_frames", state_.vtk_frames);
    f.put_f64("app.loop.next_checkpoint_s", state_.next_checkpoint_s);
    f.put_f64("app.loop.fill_wall_s", state_.fill_wall_s);
    f.put_f64("app.loop.rotate_wall_s", state_.rotate_wall_s);
    f.put_u64("app.loop.rotate_steps", state_.rotate_steps);
    f.put_u64("app.loop.sessions", state_.sessions);
    f.write(out_ / kCheckpointName);
  }

  // Writes the outputs and prints the results. `interrupted`: a run stopped by a signal
  // before its end; when it had not begun averaging, the probes are averaged over the last
  // average_s of what there is, and the summary says so.
  void finish(bool interrupted = false) {
    nlohmann::json j = summary(interrupted);
    write_outputs(j);
    if (hooks_.echo) print_summary(j);
    if (!interrupted && !run_->steady()) {
      const auto& sp = j["steady_state"]["last_relative_spread"];
      std::fprintf(stderr,
                   "sag_dem: warning: DID NOT SETTLE within max_time_s = %g s: the probes are "
                   "averaged over the last %g s anyway (last window spreads: kinetic energy "
                   "%.3g, power %.3g; relative_tolerance %g)\n",
                   s_.protocol.max_time_s, s_.protocol.average_s,
                   sp["kinetic_energy_j"].get<double>(), sp["power_w"].get<double>(),
                   s_.protocol.steady.relative_tolerance);
    }
  }

  // summary.json's content (without "outputs"), for the state the run is in.
  nlohmann::json summary(bool interrupted) const {
    const dem::Simulation& sim = mill().simulation();
    const auto fr = mill().fill_report();
    const auto cs = mill().charge_state();
    const double R = mill().radius_m();
    const double critical =
        analytic::critical_speed_rad_s(R, dem::norm(mill().simulation().settings().gravity));
    const int threads = omp_get_max_threads();
    const double total_rotate = state_.rotate_wall_s;
    nlohmann::json j = {
        {"generator", io::provenance_json(kTool, s_.config_hash)},
        {"config", s_.config_source},
        {"inputs", io::input_files_json(s_.inputs)},
        {"speed_override_rad_s", s_.speed ? nlohmann::json(*s_.speed) : nlohmann::json(nullptr)},
        {"conventions",
         "SI units; drum axis z through the origin from z = 0 to L, gravity -y, omega > 0 turns "
         "the drum counter-clockwise seen from +z (shoulder upper right, toe lower left)"},
        {"drum",
         {{"wall", s_.mill.wall_type},
          {"radius_m", R},
          {"inner_radius_m", mill().inner_radius_m()},
          {"length_m", mill().length_m()},
          {"volume_m3", mill().volume_m3()},
          {"critical_speed_rad_s", critical},
          {"slice",
           {{"enabled", fr.slice},
            {"periodic", fr.periodic},
            {"length_m", fr.length_m},
            {"full_drum_length_m", fr.full_drum_length_m},
            {"full_drum_factor", fr.full_drum_factor},
            {"note", !fr.slice ? "the whole drum is simulated"
                     : fr.periodic
                         ? "axially periodic slice [0, length_m) of the drum's middle, no end "
                           "walls; fill, probes and time series are of the slice; "
                           "full_drum_equivalent = slice figures x full_drum_factor"
                         : "closed short drum of length_m with end walls (their friction "
                           "lifts the charge: not the drum's middle); figures are of the "
                           "slice; full_drum_equivalent = slice figures x full_drum_factor"}}}}},
        {"speed",
         {{"schedule_time_s", s_.mill.speed.times()},
          {"schedule_omega_rad_s", s_.mill.speed.omegas()},
          {"final_omega_rad_s", mill().omega()},
          {"fraction_of_critical", mill().omega() / critical}}},
        {"fill",
         {{"method", fr.method},
          {"ore_count", fr.ore_count},
          {"ore_size_range_mm",
           {1e3 * s_.mill.charge.ore_diameter_m, 1e3 * s_.mill.charge.largest_ore_diameter_m()}},
          {"ore_size_exponent", s_.mill.charge.ore_polydisperse()
                                    ? nlohmann::json(s_.mill.charge.ore_size_exponent)
                                    : nlohmann::json(nullptr)},
          {"ball_count", fr.ball_count},
          {"inserted", fr.inserted},
          {"full_drum_ore_count", fr.full_ore_count},
          {"full_drum_ball_count", fr.full_ball_count},
          {"solid_fraction", fr.solid_fraction},
          {"bulk_fraction", fr.bulk_fraction},
          {"charge_mass_kg", fr.charge_mass_kg},
          {"settled", fr.settled},
          {"settle_time_s", fr.settle_time_s}}},
        {"simulation",
         {{"time_step_s", sim.time_step()},
          {"rayleigh_time_s", sim.rayleigh_time()},
          {"rotation_time_s", mill().time_s()},
          {"steps", sim.step_count()},
          {"neighbor_rebuilds", sim.neighbor_rebuilds()},
          {"stale_wall_queries", mill().stale_queries()}}},
        {"steady_state", run_->steady_state_json(interrupted)},
        {"probes", run_->probes_json(interrupted)},
        {"charge_state_final",
         {{"centre_of_mass_m", {cs.centre_of_mass.x, cs.centre_of_mass.y, cs.centre_of_mass.z}},
          {"fraction_at_shell", cs.fraction_at_shell},
          {"fraction_above_axis", cs.fraction_above_axis},
          {"fraction_riding_over_top", cs.fraction_riding_over_top},
          {"mean_speed_m_s", cs.mean_speed_m_s}}},
        {"timings",
         {{"fill_wall_s", state_.fill_wall_s},
          {"rotate_wall_s", total_rotate},
          {"total_wall_s", state_.fill_wall_s + total_rotate},
          {"rotate_steps", state_.rotate_steps},
          {"steps_per_s", total_rotate > 0 ? state_.rotate_steps / total_rotate : 0.0},
          {"sessions", state_.sessions},
          {"threads", threads},
          {"profile", profile_json()}}},
    };
    if (fr.slice) {
      // Extensive figures scaled to the full drum (length ratio): estimates, not measured.
      const double k = fr.full_drum_factor;
      const auto& pr = j["probes"];
      auto scaled = [k](const nlohmann::json& v) {
        nlohmann::json o = v;
        o["mean"] = k * v["mean"].get<double>();
        o["standard_error"] = k * v["standard_error"].get<double>();
        return o;
      };
      j["full_drum_equivalent"] = {
          {"factor", k},
          {"note",
           "slice figures x (full drum length / slice length): the power, torque, mass and "
           "NZ of the full drum if every slice of it behaved like this one (no end-wall "
           "effects)"},
          {"power_kw", scaled(pr["power_kw"])},
          {"torque_kn_m", scaled(pr["torque_kn_m"])},
          {"nz_all", scaled(pr["dropping_zone"]["nz_all"])},
          {"nz_free_flight", scaled(pr["dropping_zone"]["nz_free_flight"])},
          {"charge_mass_kg", k * fr.charge_mass_kg}};
    }
    if (!inputs_changed_.empty()) j["inputs_changed_on_resume"] = inputs_changed_;
    return j;
  }

  // Writes summary.json (with "outputs"), timeseries.csv, snapshot.csv, the final VTK frame
  // and the PNG into out_.
  void write_outputs(nlohmann::json& j) {
    std::vector<std::pair<fs::path, std::string>> files;
    files.emplace_back(
        out_ / "timeseries.csv",
        run_->timeseries_csv(io::provenance_comment(kTool, s_.config_hash).substr(2)));
    // Cross-section snapshot of the final state (for the PNG).
    {
      const dem::ParticleData& p = mill().simulation().particles();
      io::CsvWriter snap({"x_m", "y_m", "z_m", "speed_m_s", "radius_m", "material"});
      snap.comment(io::provenance_comment(kTool, s_.config_hash).substr(2));
      snap.comment("final state at t = " + io::format_double(mill().time_s()) +
                   " s, omega = " + io::format_double(mill().omega()) + " rad/s");
      for (std::size_t i = 0; i < p.size(); ++i) {
        snap.row(std::vector<double>{
            p.x[i], p.y[i], p.z[i],
            std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]), p.radius[i],
            static_cast<double>(p.material[i])});
      }
      files.emplace_back(out_ / "snapshot.csv", snap.str());
    }
    if (s_.output.vtk) write_vtk(state_.vtk_frames++);  // the final frame
    nlohmann::json outputs = {{"summary", "summary.json"},
                              {"timeseries", "timeseries.csv"},
                              {"snapshot", "snapshot.csv"},
                              {"vtk_frames", s_.output.vtk ? state_.vtk_frames : 0}};
    j["outputs"] = outputs;
    files.emplace_back(out_ / "summary.json", j.dump(2) + "\n");
    for (const auto& [path, text] : files)
      io::write_file_atomically(path, text);
    if (s_.output.png) plot();
  }

 public:
  /// Lines saying which inputs changed since the run began (resumed anyway).
  void set_inputs_changed(std::vector<std::string> lines) { inputs_changed_ = std::move(lines); }

 private:
  void plot() const {
    sagmill::app::run_plot_script(
        kTool, (fs::path(SAGMILL_SOURCE_DIR) / "scripts" / "plot_dem.py").string(),
        "SAGMILL_PLOT_DEM", out_.string(), "PNG snapshot");
  }

  static void print_summary(const nlohmann::json& j) {
    const auto& p = j["probes"];
    auto ms = [](const nlohmann::json& v, const char* f) {
      char b[96];
      std::snprintf(b, sizeof b, f, v["mean"].get<double>(), v["standard_error"].get<double>());
      return std::string(b);
    };
    std::printf("%s\n", j["generator"].dump().c_str());
    std::printf("omega %.4f rad/s (%.1f %% of critical), %s, averaged %.3f .. %.3f s\n",
                j["speed"]["final_omega_rad_s"].get<double>(),
                100.0 * j["speed"]["fraction_of_critical"].get<double>(),
                j["steady_state"]["reached"].get<bool>() ? "steady" : "NOT SETTLED",
                j["steady_state"]["average_start_s"].get<double>(),
                j["steady_state"]["average_end_s"].get<double>());
    std::printf("NZ all %s, free flight %s%s\n",
                ms(p["dropping_zone"]["nz_all"], "%.2f ± %.2f").c_str(),
                ms(p["dropping_zone"]["nz_free_flight"], "%.2f ± %.2f").c_str(),
                j.contains("full_drum_equivalent")
                    ? (" (in the slice; full-drum equivalent " +
                       ms(j["full_drum_equivalent"]["nz_all"], "%.1f ± %.1f") + ")")
                          .c_str()
                    : "");
    std::printf("power %s kW, torque %s kN m", ms(p["power_kw"], "%.3f ± %.3f").c_str(),
                ms(p["torque_kn_m"], "%.3f ± %.3f").c_str());
    if (j.contains("full_drum_equivalent")) {
      const auto& f = j["full_drum_equivalent"];
      std::printf(" (of the %s slice of %.3g m; full-drum equivalent x %.4g: %s kW, %s kN m)\n",
                  j["drum"]["slice"]["periodic"].get<bool>() ? "periodic" : "closed",
                  j["drum"]["slice"]["length_m"].get<double>(), f["factor"].get<double>(),
                  ms(f["power_kw"], "%.3f ± %.3f").c_str(),
                  ms(f["torque_kn_m"], "%.3f ± %.3f").c_str());
    } else {
      std::printf("\n");
    }
    std::printf("shoulder %.1f deg, toe %.1f deg (mean profile), centre of mass %s deg\n",
                p["shoulder_deg"].get<double>(), p["toe_deg"].get<double>(),
                ms(p["com_angle_deg"], "%.1f ± %.1f").c_str());
    std::printf("free flight %s, carried over the top %s, bulk fill %.2f %%\n",
                ms(p["free_flight_fraction"], "%.4f ± %.4f").c_str(),
                ms(p["carried_over_fraction"], "%.4f ± %.4f").c_str(),
                100.0 * j["fill"]["bulk_fraction"].get<double>());
    std::printf("wall time %.1f s (fill %.1f s), %d threads\n",
                j["timings"]["total_wall_s"].get<double>(),
                j["timings"]["fill_wall_s"].get<double>(), j["timings"]["threads"].get<int>());
  }

  // This session's profile: the engine's passes since the loop began, then what the loop
  // did around them.
  nlohmann::json profile_json() const {
    const dem::PhaseTimes& now = mill().simulation().phase_times();
    const dem::PhaseTimes& t0 = profile_.engine_at_start;
    const double engine = now.total_s() - t0.total_s();
    return {
        {"note", "wall-clock seconds of this session's rotation, by pass (docs/performance.md)"},
        {"engine_kick_drift_s", now.kick_drift_s - t0.kick_drift_s},
        {"engine_rebuild_s", now.rebuild_s - t0.rebuild_s},
        {"engine_rebuild_list_s", now.rebuild_list_s - t0.rebuild_list_s},
        {"engine_rebuild_walls_s", now.rebuild_walls_s - t0.rebuild_walls_s},
        {"engine_pair_s", now.pair_s - t0.pair_s},
        {"engine_wall_s", now.wall_s - t0.wall_s},
        {"engine_bookkeeping_s", now.bookkeeping_s - t0.bookkeeping_s},
        {"engine_hook_s", now.hook_s - t0.hook_s},
        {"engine_s", engine},
        {"sampling_s", profile_.advance_s - engine},
        {"vtk_s", profile_.vtk_s},
        {"checkpoint_s", profile_.checkpoint_s}};
  }

  Setup s_;
  fs::path out_;
  bool progress_;
  Hooks hooks_;
  std::unique_ptr<dem::MillRun> run_;
  std::vector<std::string> inputs_changed_;
  double start_t_ = -1.0;
  bool printed_ = false;
  Clock::time_point last_print_;
  LoopState state_;
  SessionProfile profile_;
};

inline io::OutputPolicy run_policy(const fs::path& out, bool force) {
  io::OutputPolicy p{"--out", kRunOutputs, force, "--force", ""};
  std::error_code ec;
  if (fs::exists(out / kCheckpointName, ec)) {
    p.resume_hint = "continue that run with: sag_dem resume " + (out / kCheckpointName).string();
  }
  return p;
}

struct Restored {
  io::CheckpointFile file;
  Setup setup;
  std::vector<std::string> changed;  ///< inputs that changed since the run began
};

// Reads a checkpoint and rebuilds its set-up; refuses a run whose inputs changed unless
// `allow_changed`.
inline Restored read_checkpoint(const std::string& checkpoint, bool allow_changed) {
  io::CheckpointFile f = io::CheckpointFile::read(checkpoint);
  if (!f.has("app.kind") || f.get("app.kind") != "sag_dem run") {
    throw sagmill::InputError(checkpoint +
                              ": not a sag_dem checkpoint (no 'app.kind' = 'sag_dem run')");
  }
  const std::uint64_t format = f.get_u64("app.format");
  if (format != kAppStateFormat && format != 1) {
    throw sagmill::InputError(checkpoint + ": sag_dem checkpoint format " + std::to_string(format) +
                              ", this build reads 1 and " + std::to_string(kAppStateFormat));
  }
  Overrides ov;
  if (f.get_u64("app.speed_override") != 0) ov.speed = f.get_f64("app.speed");
  if (f.get_u64("app.max_time_override") != 0) ov.max_time_s = f.get_f64("app.max_time_s");
  if (f.get_u64("app.average_override") != 0) ov.average_s = f.get_f64("app.average_s");
  Setup s =
      load_setup(f.get("app.config_source"), f.get("app.config_text"), f.get("app.base_dir"), ov);
  if (s.config_hash != f.get("app.config_hash")) {
    throw sagmill::InputError(checkpoint + ": the stored config does not hash to the stored hash");
  }
  // Every file the run read must still be what it was: else the run would go on with other
  // physics (an edited materials file) and never say so.
  std::vector<std::string> changed;
  if (format >= 2) {
    std::vector<io::InputFile> recorded;
    try {
      recorded = io::input_files_from_json(nlohmann::json::parse(f.get("app.inputs")), checkpoint);
    } catch (const nlohmann::json::exception&) {
      throw sagmill::InputError(checkpoint + ": app.inputs is not a list of input files");
    }
    // The config file itself: the run goes on with the stored text, but an edited file
    // means the user may think otherwise. Gone (moved) is fine: the text is stored.
    std::vector<io::InputFile> check;
    for (const auto& r : recorded) {
      std::error_code ec;
      if (r.role == "config" && !fs::exists(r.path, ec)) continue;
      check.push_back(r);
    }
    changed = io::changed_input_files(check);
  } else {
    changed.push_back(
        "every input file: the checkpoint was written by a sag_dem that recorded no input "
        "hashes (app format 1), so the materials file and mesh cannot be checked");
  }
  if (!changed.empty() && !allow_changed) {
    std::string list;
    for (const auto& c : changed)
      list += "\n  " + c;
    throw sagmill::InputError(
        checkpoint + ": the run's inputs changed since it began:" + list +
        "\nresuming would continue it with other inputs than it began with (the config goes "
        "on from the text stored in the checkpoint; the materials and mesh are read again). "
        "Restore the files, start a new run, or pass --allow-changed-inputs to go on anyway");
  }
  return {std::move(f), std::move(s), std::move(changed)};
}

inline void warn_changed(const std::vector<std::string>& changed) {
  for (const auto& c : changed)
    std::fprintf(stderr, "sag_dem: warning: --allow-changed-inputs: going on although %s changed\n",
                 c.c_str());
}

}  // namespace sagmill::app::dem_session
