// The sagmill half of the side-by-side with LIGGGHTS 3.8 (scripts/bench/side_by_side.sh):
// one sag_dem config, read by the library exactly as sag_dem reads it, and either
//
//   bench_side_by_side time CONFIG [options]
//       fill, spin up, then time --steps engine steps on OMP_NUM_THREADS threads and print
//       one line "RESULT code=sagmill threads=T particles=N steps=S seconds=X rate=R
//       power_kw=P hash=H config=K pair_s=A neigh_s=B rest_s=C" (rate in particle-steps
//       per second, after the spin-up; A, B, C the engine's pair pass, neighbour list and
//       the rest of the timed seconds, for LIGGGHTS' Pair, Neigh and other sections; of
//       the rest, gather_s=G wall_cache_s=W: the gather and the walls' caches; then the
//       list rebuilds of the timed steps and, at the last step, the listed pairs, the
//       touching pairs and the wall contacts);
//
//   bench_side_by_side liggghts CONFIG DIR [options]
//       fill and spin up the same way, then write the equivalent LIGGGHTS case to DIR:
//       drum.stl (the mesh turned to the drum's current angle), charge.data (every sphere's
//       position, velocity and spin after the spin-up, so both codes time the same
//       charge in the same state), in.drum (materials, Hertz–Mindlin with tangential
//       history, the same rolling model, time step, skin, gravity and rotation) and
//       case.txt (what produced it).
//
//       It also writes in.physics: the same case with the drum as a mesh/surface/stress
//       (torque about the axis through the origin), the wall force stored per particle, the
//       pair contacts per particle (compute contact/atom) and, every probe sample interval
//       of the config, one dump frame and one torque line, for --settle + --average s;
//
//   bench_side_by_side measure CONFIG OUT.json [options]
//       restore (or make) the same spun-up state, run --settle + --average s, take the
//       probes every sample interval with sagmill's own probe code and write the statistics
//       of the averaging window (the last --average s) to OUT.json, the series to OUT.csv;
//
//   bench_side_by_side measure-liggghts CONFIG DIR OUT.json [options]
//       read DIR/dump.txt and DIR/torque.txt of an in.physics run frame by frame, put each
//       frame into a ParticleData and feed it through the same sample_probes(), the same
//       accumulator, batch means and steady-state test as `measure`: nothing is computed
//       twice. Free flight needs the contacts the dump lacks: a particle is in contact when
//       LIGGGHTS' contact/atom count is > 0 (pairs with overlap > 0) or its stored wall
//       force is non-zero (a wall contact with overlap > 0), sagmill's definition (pairs
//       touching in the last force pass plus wall contacts).
//
//   bench_side_by_side edge CONFIG DIR [--edge-speed V] [--steps N] [--rolling R]
//       the edge test: one ore sphere launched across the lowest lifter's top in the drum at
//       rest, N steps written to DIR/sagmill-edge.csv, the same start to DIR/in.edge for
//       LIGGGHTS (scripts/bench/edge_contact.sh runs both and compares them);
//
// Options: --ore-count N, --ore-size-mm D, --speed W (rad/s), --rolling none|cdt|epsd,
// --spinup S (simulated seconds of rotation before the state is taken, default 3),
// --steps N (timed steps, default 1000), --settle S and --average A (simulated seconds after
// the spin-up that are discarded, then averaged; defaults 1 and 4), --state FILE (a
// checkpoint of the spun-up mill:
// restored when it exists, else written after the spin-up). The spin-up is not timed: it is the
// same work for both codes only in distribution, so each code times its own steady window.
//
// What the LIGGGHTS case cannot match: LIGGGHTS starts from the spun-up positions and
// velocities but with empty tangential and rolling springs (it has no reader for them), so
// the script lets it run a warm-up of its own before its timed window; the fill is
// sagmill's. Periodic slices are refused (a LIGGGHTS mesh may not cross a periodic
// boundary); a closed slice or the whole drum are fine.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/dem/measure/output_settings.hpp"
#include "sagmill/dem/measure/probes.hpp"
#include "sagmill/dem/measure/steady_state.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"

namespace {

namespace dem = sagmill::dem;
namespace io = sagmill::io;
namespace fs = std::filesystem;

struct Options {
  std::string mode;
  fs::path config;
  fs::path dir;
  long ore_count = -1;
  double ore_size_mm = -1.0;
  double speed = -1.0;
  std::string rolling;
  double spinup_s = 3.0;
  std::uint64_t steps = 1000;
  double settle_s = 1.0;    ///< measure: discarded after the spin-up
  double average_s = 4.0;   ///< measure: averaged after the settling
  fs::path out;             ///< measure: OUT.json
  fs::path state;           ///< checkpoint of the spun-up mill: restored when present, else written
  double edge_speed = 0.5;  ///< edge: the sphere's launch speed across the lifter top (m/s)
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "bench_side_by_side: %s\nusage: bench_side_by_side time CONFIG [options] | "
               "liggghts CONFIG DIR [options] | measure CONFIG OUT.json [options] | "
               "measure-liggghts CONFIG DIR OUT.json [options] | edge CONFIG DIR [options]\n"
               "  options: --ore-count N "
               "--ore-size-mm D --speed W --rolling none|cdt|epsd --spinup S --steps N "
               "--settle S --average A --state FILE --edge-speed V\n",
               why.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> pos;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) usage(a + " needs a value");
      return argv[++k];
    };
    if (a == "--ore-count") {
      o.ore_count = std::stol(value());
    } else if (a == "--ore-size-mm") {
      o.ore_size_mm = std::stod(value());
    } else if (a == "--speed") {
      o.speed = std::stod(value());
    } else if (a == "--rolling") {
      o.rolling = value();
    } else if (a == "--spinup") {
      o.spinup_s = std::stod(value());
    } else if (a == "--steps") {
      o.steps = std::stoull(value());
    } else if (a == "--settle") {
      o.settle_s = std::stod(value());
    } else if (a == "--average") {
      o.average_s = std::stod(value());
    } else if (a == "--state") {
      o.state = value();
    } else if (a == "--edge-speed") {
      o.edge_speed = std::stod(value());
    } else if (a.rfind("--", 0) == 0) {
      usage("unknown option " + a);
    } else {
      pos.push_back(a);
    }
  }
  if (pos.empty()) usage("no mode");
  o.mode = pos[0];
  if (o.mode == "time" && pos.size() == 2) {
    o.config = pos[1];
  } else if (o.mode == "liggghts" && pos.size() == 3) {
    o.config = pos[1];
    o.dir = pos[2];
  } else if (o.mode == "measure" && pos.size() == 3) {
    o.config = pos[1];
    o.out = pos[2];
  } else if (o.mode == "edge" && pos.size() == 3) {
    o.config = pos[1];
    o.dir = pos[2];
  } else if (o.mode == "measure-liggghts" && pos.size() == 4) {
    o.config = pos[1];
    o.dir = pos[2];
    o.out = pos[3];
  } else {
    usage("wrong arguments for mode '" + o.mode + "'");
  }
  if (!(o.settle_s >= 0.0) || !(o.average_s > 0.0)) usage("--settle >= 0 and --average > 0");
  return o;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw sagmill::InputError("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The spec as sag_dem reads it (every section validated, unknown keys refused), with the
// command line's overrides.
struct Setup {
  dem::ProbeSettings probes;
  dem::RunProtocol protocol;
};

dem::MillSpec load_spec(const Options& o, std::string& config_hash, Setup* setup = nullptr) {
  const std::string text = read_text(o.config);
  const io::Config cfg = io::Config::parse(text, o.config.string());
  const auto root = cfg.root();
  dem::MillSpec spec = dem::read_mill_spec(root, o.config.parent_path());
  const dem::ProbeSettings probes = dem::ProbeSettings::from_config(root.section("probes"));
  const dem::RunProtocol protocol = dem::RunProtocol::from_config(root);
  if (setup) *setup = {probes, protocol};
  (void)dem::read_output_settings(root);
  cfg.reject_unknown_keys();
  std::ostringstream ov;
  if (o.ore_count >= 0) {
    spec.charge.ore_count = static_cast<std::size_t>(o.ore_count);
    ov << " ore_count=" << o.ore_count;
  }
  if (o.ore_size_mm > 0) {
    spec.charge.ore_diameter_m = 1e-3 * o.ore_size_mm;
    ov << " ore_size_mm=" << o.ore_size_mm;
  }
  if (o.speed >= 0) {
    spec.speed = dem::OmegaSchedule::constant(o.speed);
    ov << " speed=" << o.speed;
  }
  if (!o.rolling.empty()) {
    spec.simulation.model.rolling = o.rolling;
    ov << " rolling=" << o.rolling;
  }
  if (spec.slice && spec.periodic) {
    throw sagmill::InputError(
        "a periodic slice has no LIGGGHTS equivalent here (its mesh would cross the periodic "
        "boundary); use a closed slice or the whole drum");
  }
  config_hash = io::content_hash(text + ov.str());
  return spec;
}

std::uint64_t state_hash(const dem::ParticleData& p) {
  std::vector<std::size_t> slot(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    slot[p.id[k]] = k;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, in stable-id order
  for (std::size_t s : slot) {
    for (double v : {p.x[s], p.y[s], p.z[s], p.vx[s], p.vy[s], p.vz[s]}) {
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      h = (h ^ b) * 1099511628211ull;
    }
  }
  return h;
}

// Fills and spins up, or restores the spun-up state of an earlier call with the same
// options (--state), so that repeated timings start from one state without paying for
// the spin-up each time.
void spin_up(dem::Mill& mill, const Options& o) {
  if (!o.state.empty() && fs::exists(o.state)) {
    mill.restore_state(io::CheckpointFile::read(o.state));
    return;
  }
  mill.fill();
  const double dt = mill.simulation().time_step();
  mill.advance(static_cast<std::uint64_t>(std::ceil(o.spinup_s / dt)));
  if (!o.state.empty()) {
    io::CheckpointFile f;
    mill.save_state(f);
    f.write(o.state);
  }
}

int time_steps(const Options& o) {
  std::string hash;
  dem::Mill mill(load_spec(o, hash));
  spin_up(mill, o);
  const dem::Simulation& sim = mill.simulation();
  const dem::PhaseTimes before = sim.phase_times();
  const std::size_t rebuilds_before = sim.neighbor_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  mill.advance(o.steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const dem::PhaseTimes& after = sim.phase_times();
  // The engine's own split of the timed steps, in LIGGGHTS' sections (side_by_side.sh reads
  // its Pair and Neigh times): the pair pass, the neighbour list, and the rest (walls and
  // their caches, integration, bookkeeping, what the timers miss).
  const double pair_s = after.pair_s - before.pair_s;
  const double list_s = after.rebuild_list_s - before.rebuild_list_s;
  // Of the rest: the gather (wall contacts, sums, the other particles' integration) and the
  // walls' caches.
  const double gather_s = after.wall_s - before.wall_s;
  const double cache_s = after.rebuild_walls_s - before.rebuild_walls_s;
  // What the passes work on, at the last step: listed and touching pairs, wall contacts.
  const auto& p = sim.particles();
  std::printf(
      "RESULT code=sagmill threads=%d particles=%zu steps=%llu seconds=%.4f rate=%.5g "
      "power_kw=%.4f hash=%016llx config=%s pair_s=%.4f neigh_s=%.4f rest_s=%.4f "
      "gather_s=%.4f wall_cache_s=%.4f rebuilds=%zu listed_pairs=%zu touching_pairs=%zu "
      "wall_contacts=%zu\n",
      omp_get_max_threads(), p.size(), static_cast<unsigned long long>(o.steps), s,
      static_cast<double>(o.steps) * static_cast<double>(p.size()) / s, 1e-3 * mill.drum_power_w(),
      static_cast<unsigned long long>(state_hash(p)), hash.c_str(), pair_s, list_s,
      s - pair_s - list_s, gather_s, cache_s, sim.neighbor_rebuilds() - rebuilds_before,
      sim.neighbor_list().pair_count(), sim.pair_contact_count(), sim.wall_contact_count());
  return 0;
}

// Which contacts keep the particles out of free flight, per sample: the fractions of the
// charge with no pair contact, with a wall contact, and with a wall contact only. Free
// flight = no pair and no wall contact, so a free-flight difference between the codes
// splits into the pair part (no_pair) and the wall part (wall_only).
// Where the wall contacts are: `wall_by_place[0]` the fraction of the charge touching the
// mesh within 2 radii of an end wall; bin k >= 1 the others by their distance from the axis,
// kPlaceBins bins of kPlaceStep_m up to the shell radius (the lifters' tops in the first
// bins, their faces between, the shell in the last).
constexpr std::size_t kPlaceBins = 15;
constexpr double kPlaceStep_m = 0.015;

struct ContactSplit {
  double no_pair_fraction = 0.0;
  double wall_fraction = 0.0;
  double wall_only_fraction = 0.0;
  std::vector<double> wall_by_place;
  double shell_radius_m = 0.0;
};

// The drum the places are measured in: its length (end walls at z = 0 and L) and radius.
struct DrumPlaces {
  double length_m = 0.0;
  double radius_m = 0.0;
};

DrumPlaces drum_places(const dem::Mill& mill) {
  return {mill.spec().drum.length_m, 0.5 * mill.spec().drum.diameter_m};
}

ContactSplit contact_split(const std::vector<std::uint32_t>& pair_counts,
                           const std::vector<std::uint8_t>& touches_wall,
                           const dem::ParticleData& p, const DrumPlaces& drum) {
  ContactSplit c;
  const std::size_t n = pair_counts.size();
  c.wall_by_place.assign(kPlaceBins + 1, 0.0);
  c.shell_radius_m = drum.radius_m;
  if (n == 0) return c;
  const double inner = drum.radius_m - static_cast<double>(kPlaceBins) * kPlaceStep_m;
  for (std::size_t i = 0; i < n; ++i) {
    if (touches_wall[i] == 0) continue;
    std::size_t bin = 0;
    const double r2 = 2.0 * p.radius[i];
    if (p.z[i] > r2 && p.z[i] < drum.length_m - r2) {
      const double rho = std::hypot(p.x[i], p.y[i]);
      const double k = std::floor((rho - inner) / kPlaceStep_m);
      bin = 1 + static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(kPlaceBins - 1)));
    }
    c.wall_by_place[bin] += 1.0 / static_cast<double>(n);
  }
  std::size_t no_pair = 0, wall = 0, wall_only = 0;
  for (std::size_t i = 0; i < n; ++i) {
    no_pair += pair_counts[i] == 0 ? 1 : 0;
    wall += touches_wall[i] != 0 ? 1 : 0;
    wall_only += pair_counts[i] == 0 && touches_wall[i] != 0 ? 1 : 0;
  }
  const auto f = [n](std::size_t k) { return static_cast<double>(k) / static_cast<double>(n); };
  c.no_pair_fraction = f(no_pair);
  c.wall_fraction = f(wall);
  c.wall_only_fraction = f(wall_only);
  return c;
}

// The sampling both codes share: a sample every steps_per_sample steps (the config's
// sample interval rounded to whole steps, as MillRun does), the first settle_samples
// discarded, the next average_samples averaged.
struct MeasurePlan {
  std::uint64_t steps_per_sample = 1;
  std::uint64_t settle_samples = 0;
  std::uint64_t total_samples = 0;
};

MeasurePlan measure_plan(const Options& o, const dem::RunProtocol& protocol, double dt) {
  MeasurePlan m;
  m.steps_per_sample = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(protocol.sample_interval_s / dt)));
  const double interval = static_cast<double>(m.steps_per_sample) * dt;
  m.settle_samples = static_cast<std::uint64_t>(std::llround(o.settle_s / interval));
  m.total_samples =
      m.settle_samples +
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(o.average_s / interval)));
  return m;
}

// The samples of one code's run after the spin-up, and their statistics: the averaging
// window in sagmill's ProbeAccumulator (batch means, 10 batches), the whole series in
// sagmill's SteadyStateDetector (kinetic energy and power, the config's [steady_state]).
class Recorder {
 public:
  Recorder(const dem::ProbeSettings& probes, const dem::RunProtocol& protocol,
           const MeasurePlan& plan, double t0_s, double charge_mass_kg)
      : probes_(probes),
        plan_(plan),
        t0_(t0_s),
        window_(static_cast<std::size_t>(probes.zone.bins)),
        detector_(steady_settings(protocol, charge_mass_kg),
                  std::vector<std::string>{"kinetic_energy_j", "power_w"}) {}

  // contact_power_w: Σ F·v_wall over the drum's contacts, the drive power without the
  // rolling couples on the drum (what LIGGGHTS' mesh/surface/stress torque holds).
  void add(const dem::ProbeSample& s, double mass_kg, double contact_power_w,
           const ContactSplit& split) {
    ++count_;
    detector_.add(s.time_s, {s.kinetic_energy_j, s.drum.power_w});
    std::vector<double> row = s.values();
    row.push_back(mass_kg);
    row.push_back(contact_power_w);
    row.push_back(split.no_pair_fraction);
    row.push_back(split.wall_fraction);
    row.push_back(split.wall_only_fraction);
    for (const double f : split.wall_by_place)
      row.push_back(f);
    csv_rows_.push_back(row);
    if (count_ <= plan_.settle_samples) return;
    window_.add(s);
    band_.push_back(s.band_mass);
    mass_.push_back(mass_kg);
    contact_power_.push_back(contact_power_w);
    no_pair_.push_back(split.no_pair_fraction);
    wall_.push_back(split.wall_fraction);
    wall_only_.push_back(split.wall_only_fraction);
    shell_radius_ = split.shell_radius_m;
    if (place_.size() < split.wall_by_place.size()) place_.resize(split.wall_by_place.size());
    for (std::size_t b = 0; b < split.wall_by_place.size(); ++b)
      place_[b].push_back(split.wall_by_place[b]);
  }
  std::size_t count() const { return count_; }

  nlohmann::json result(const std::string& code, const std::string& rolling, double omega,
                        std::size_t particles) const {
    auto stat = [](const dem::MeanWithError& m) {
      return nlohmann::json{{"mean", m.mean}, {"se", m.standard_error}, {"samples", m.samples}};
    };
    nlohmann::json q;
    for (const char* c : {"power_w", "torque_n_m", "nz_all", "nz_free", "free_flight_fraction",
                          "carried_over_fraction", "kinetic_energy_j", "contacts"}) {
      q[c] = stat(window_.stat(c));
    }
    q["mass_kg"] = stat(dem::batch_means(mass_));
    q["contact_power_w"] = stat(dem::batch_means(contact_power_));
    q["no_pair_fraction"] = stat(dem::batch_means(no_pair_));
    q["wall_fraction"] = stat(dem::batch_means(wall_));
    q["wall_only_fraction"] = stat(dem::batch_means(wall_only_));
    nlohmann::json places = nlohmann::json::array();
    for (const auto& series : place_)
      places.push_back(stat(dem::batch_means(series)));
    q["wall_by_place"] = {{"end_walls_within_radii", 2.0},
                          {"rho_bin_m", kPlaceStep_m},
                          {"rho_bins", kPlaceBins},
                          {"shell_radius_m", shell_radius_},
                          {"fractions", places}};
    // Shoulder and toe as sag_dem reports them (from the window's mean profile); their
    // error by the same batch means: the profile of each of 10 contiguous batches.
    const auto mean_angles =
        dem::shoulder_and_toe(window_.mean_band_mass(), probes_.profile_bin_deg,
                              probes_.profile_threshold, probes_.smooth_bins());
    const std::size_t batches = 10, per = band_.size() / batches;
    std::vector<double> shoulders, toes;
    for (std::size_t b = 0; b < batches && per > 0; ++b) {
      std::vector<double> mean(band_.front().size(), 0.0);
      for (std::size_t k = b * per; k < (b + 1) * per; ++k)
        for (std::size_t j = 0; j < mean.size(); ++j)
          mean[j] += band_[k][j] / static_cast<double>(per);
      const auto a = dem::shoulder_and_toe(mean, probes_.profile_bin_deg, probes_.profile_threshold,
                                           probes_.smooth_bins());
      shoulders.push_back(a.first);
      toes.push_back(a.second);
    }
    auto angle = [&](double value, const std::vector<double>& per_batch) {
      const dem::MeanWithError m = dem::batch_means(per_batch, per_batch.size());
      return nlohmann::json{{"mean", value}, {"se", m.standard_error}, {"samples", band_.size()}};
    };
    q["shoulder_deg"] = angle(mean_angles.first, shoulders);
    q["toe_deg"] = angle(mean_angles.second, toes);
    const auto spread = detector_.last_relative_spread();
    const double interval = csv_rows_.size() > 1 ? csv_rows_[1][0] - csv_rows_[0][0] : 0.0;
    return {{"code", code},
            {"omega_rad_s", omega},
            {"rolling", rolling},
            {"particles", particles},
            {"start_s", t0_},
            {"sample_interval_s", interval},
            {"average_from_s", t0_ + static_cast<double>(plan_.settle_samples) * interval},
            {"average_to_s", csv_rows_.empty() ? t0_ : csv_rows_.back()[0]},
            {"samples", count_},
            {"window_samples", window_.size()},
            {"steady", detector_.steady()},
            {"steady_since_s", detector_.steady_since_s()},
            {"last_spread_ke", spread.size() > 0 ? spread[0] : -1.0},
            {"last_spread_power", spread.size() > 1 ? spread[1] : -1.0},
            {"probes", q}};
  }

  std::string csv() const {
    std::ostringstream o;
    o.precision(10);
    const auto cols = dem::ProbeSample::columns();
    for (std::size_t c = 0; c < cols.size(); ++c)
      o << cols[c] << ',';
    o << "mass_kg,contact_power_w,no_pair_fraction,wall_fraction,wall_only_fraction";
    for (std::size_t b = 0; b <= kPlaceBins; ++b)
      o << ",wall_place_" << b;
    o << '\n';
    for (const auto& r : csv_rows_) {
      for (std::size_t c = 0; c < r.size(); ++c)
        o << (c ? "," : "") << r[c];
      o << '\n';
    }
    return o.str();
  }

 private:
  static dem::SteadyStateSettings steady_settings(const dem::RunProtocol& p, double mass_kg) {
    dem::SteadyStateSettings st = p.steady;  // the floor as MillRun sets it
    st.absolute_floor = std::max(st.absolute_floor, p.steady_floor_per_kg * mass_kg);
    return st;
  }
  dem::ProbeSettings probes_;
  MeasurePlan plan_;
  double t0_;
  std::size_t count_ = 0;
  dem::ProbeAccumulator window_;
  dem::SteadyStateDetector detector_;
  std::vector<std::vector<double>> band_;
  std::vector<double> mass_, contact_power_, no_pair_, wall_, wall_only_;
  std::vector<std::vector<double>> place_;  // per place bin, the window's series
  double shell_radius_ = 0.0;
  std::vector<std::vector<double>> csv_rows_;
};

double total_mass(const dem::ParticleData& p) {
  double m = 0.0;
  for (double v : p.mass)
    m += v;
  return m;
}

void write_result(const Options& o, const Recorder& r, const nlohmann::json& j) {
  io::write_file_atomically(o.out, j.dump(2) + "\n");
  fs::path csv = o.out;
  csv.replace_extension(".csv");
  io::write_file_atomically(csv, r.csv());
  std::printf("wrote %s and %s (%zu samples)\n", o.out.string().c_str(), csv.string().c_str(),
              r.count());
}

// The MillRun of the config (its probe settings as sag_dem completes them: drum radius,
// length, profile smoothing of one lifter spacing), in the spun-up state.
std::unique_ptr<dem::MillRun> spun_up_run(const Options& o, MeasurePlan& plan) {
  std::string hash;
  Setup setup;
  dem::MillSpec spec = load_spec(o, hash, &setup);
  auto run = std::make_unique<dem::MillRun>(std::move(spec), setup.probes, setup.protocol);
  spin_up(run->mill(), o);
  plan = measure_plan(o, setup.protocol, run->mill().simulation().time_step());
  return run;
}

int measure_sagmill(const Options& o) {
  MeasurePlan plan;
  auto run = spun_up_run(o, plan);
  dem::Mill& mill = run->mill();
  const dem::Simulation& sim = mill.simulation();
  Recorder rec(run->probes(), run->protocol(), plan, mill.time_s(), total_mass(sim.particles()));
  std::vector<std::uint32_t> counts, pairs;
  const DrumPlaces places = drum_places(mill);
  for (std::uint64_t k = 0; k < plan.total_samples; ++k) {
    mill.advance(plan.steps_per_sample);
    const dem::DrumState drum{mill.omega(), mill.drum_angle_rad(), mill.drum_torque_z_n_m(),
                              mill.drum_power_w()};
    dem::ProbeSample s = dem::sample_probes(sim, run->probes(), drum, counts);
    s.time_s = mill.time_s();
    // The engine's per-particle count holds pairs and wall contacts; its pairs alone tell
    // them apart.
    sim.particle_pair_contact_counts(pairs);
    std::vector<std::uint8_t> wall(pairs.size(), 0);
    for (std::size_t i = 0; i < pairs.size(); ++i)
      wall[i] = counts[i] > pairs[i] ? 1 : 0;
    rec.add(s, total_mass(sim.particles()), mill.contact_power_w(),
            contact_split(pairs, wall, sim.particles(), places));
  }
  write_result(o, rec,
               rec.result("sagmill", sim.contact_model().spec().rolling, mill.omega(),
                          sim.particles().size()));
  return 0;
}

// LIGGGHTS' fix ave/time file: "step v1 v2 v3" lines after '#' comments.
std::unordered_map<std::uint64_t, std::vector<double>> read_torque(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw sagmill::InputError("cannot read " + file.string());
  std::unordered_map<std::uint64_t, std::vector<double>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream l(line);
    std::uint64_t step = 0;
    std::vector<double> v(3, 0.0);
    if (!(l >> step >> v[0] >> v[1] >> v[2])) {
      throw sagmill::InputError(file.string() + ": bad line '" + line + "'");
    }
    out[step] = v;
  }
  return out;
}

int measure_liggghts(const Options& o) {
  MeasurePlan plan;
  auto run = spun_up_run(o, plan);
  const dem::Mill& mill = run->mill();
  const dem::Simulation& sim = mill.simulation();
  const dem::ParticleData& ref = sim.particles();  // radius, mass, inertia, material by id
  std::unordered_map<std::uint64_t, std::size_t> slot;
  for (std::size_t k = 0; k < ref.size(); ++k)
    slot[ref.id[k] + 1] = k;  // LIGGGHTS ids are sagmill's + 1 (charge.data)
  const double t0 = mill.time_s(), dt = sim.time_step(), omega = mill.omega();
  const double angle0 = mill.drum_angle_rad();
  const auto torque = read_torque(o.dir / "torque.txt");
  const DrumPlaces places = drum_places(mill);
  Recorder rec(run->probes(), run->protocol(), plan, t0, total_mass(ref));

  const fs::path dump = o.dir / "dump.txt";
  std::ifstream in(dump);
  if (!in) throw sagmill::InputError("cannot read " + dump.string());
  auto fail = [&](const std::string& why) {
    throw sagmill::InputError(dump.string() + ": " + why);
  };
  std::string line;
  std::vector<std::uint32_t> counts;
  dem::ParticleData frame;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) continue;
    std::uint64_t step = 0;
    std::size_t n = 0;
    if (!(in >> step)) fail("no timestep");
    std::getline(in, line);
    std::getline(in, line);  // ITEM: NUMBER OF ATOMS
    if (!(in >> n)) fail("no atom count");
    std::getline(in, line);
    for (int k = 0; k < 4; ++k)
      std::getline(in, line);  // ITEM: BOX BOUNDS + 3 lines
    std::getline(in, line);    // ITEM: ATOMS id x y z vx vy vz omegax ... c_cn f_force_walls[1..3]
    if (line.rfind("ITEM: ATOMS id x y z vx vy vz omegax omegay omegaz c_cn f_force_walls", 0) !=
        0) {
      fail("unexpected columns: " + line);
    }
    frame = dem::ParticleData{};
    counts.clear();
    std::vector<std::uint32_t> pairs;
    std::vector<std::uint8_t> walls;
    std::size_t contacts2 = 0, wall = 0;  // 2 × pair contacts, wall contacts
    for (std::size_t a = 0; a < n; ++a) {
      std::uint64_t id = 0;
      double x, y, z, vx, vy, vz, wx, wy, wz, cn, f1, f2, f3;
      if (!(in >> id >> x >> y >> z >> vx >> vy >> vz >> wx >> wy >> wz >> cn >> f1 >> f2 >> f3)) {
        fail("short frame at step " + std::to_string(step));
      }
      const auto it = slot.find(id);
      if (it == slot.end()) fail("unknown atom id " + std::to_string(id));
      const std::size_t r = it->second;
      frame.push_back({x, y, z}, {vx, vy, vz}, {wx, wy, wz}, ref.radius[r], ref.mass[r],
                      ref.inertia[r], ref.material[r], ref.id[r]);
      const bool touches_wall = f1 != 0.0 || f2 != 0.0 || f3 != 0.0;
      counts.push_back(static_cast<std::uint32_t>(std::lround(cn)) + (touches_wall ? 1u : 0u));
      pairs.push_back(static_cast<std::uint32_t>(std::lround(cn)));
      walls.push_back(touches_wall ? 1 : 0);
      contacts2 += static_cast<std::size_t>(std::lround(cn));
      wall += touches_wall ? 1 : 0;
    }
    if (step == 0) continue;  // the handed-over state itself, not a sample
    const auto tq = torque.find(step);
    if (tq == torque.end()) fail("no torque line for step " + std::to_string(step));
    const double t = t0 + static_cast<double>(step) * dt;
    // f_drum[6]: the torque of the charge on the mesh; sagmill's is the drum's on the charge.
    const double tz = -tq->second[2];
    const dem::DrumState drum{omega, angle0 + omega * (t - t0), tz, tz * omega};
    rec.add(dem::sample_probes(frame, counts, contacts2 / 2 + wall, t, run->probes(), drum),
            total_mass(frame), tz * omega, contact_split(pairs, walls, frame, places));
  }
  if (rec.count() != plan.total_samples) {
    fail(std::to_string(rec.count()) + " frames after step 0, expected " +
         std::to_string(plan.total_samples) +
         " (a run of in.physics written with the same options)");
  }
  write_result(o, rec,
               rec.result("liggghts", sim.contact_model().spec().rolling, omega, ref.size()));
  return 0;
}

// n × n matrix of a per-pair value, LIGGGHTS' peratomtypepair order (row-major).
template <class F>
std::string pair_matrix(const dem::MaterialTable& t, F&& value) {
  std::ostringstream o;
  o.precision(17);
  for (std::size_t a = 0; a < t.size(); ++a) {
    for (std::size_t b = 0; b < t.size(); ++b)
      o << ' ' << value(t.interaction(static_cast<int>(a), static_cast<int>(b)));
  }
  return o.str();
}

// Writes the LIGGGHTS twin of `mill` in its present state to o.dir: drum.stl,
// charge.data, in.drum, in.physics, case.txt, and (edge test) in.edge.
void write_liggghts_case(const Options& o, const dem::Mill& mill, const std::string& hash,
                         const Setup& setup);

int write_liggghts(const Options& o) {
  std::string hash;
  Setup setup;
  const dem::MillSpec spec = load_spec(o, hash, &setup);
  dem::Mill mill(spec);
  if (!mill.mesh()) throw sagmill::InputError("the LIGGGHTS case needs a mesh drum");
  spin_up(mill, o);
  write_liggghts_case(o, mill, hash, setup);
  return 0;
}

void write_liggghts_case(const Options& o, const dem::Mill& mill, const std::string& hash,
                         const Setup& setup) {
  fs::create_directories(o.dir);
  const dem::Simulation& sim = mill.simulation();
  const dem::MaterialTable& mats = sim.materials();
  const std::string made_by = io::provenance_comment("bench_side_by_side", hash);

  const dem::TriangleMesh turned = dem::rotated_about_z(*mill.mesh(), mill.drum_angle_rad());
  dem::write_mesh(o.dir / "drum.stl", turned, dem::MeshFileFormat::stl_ascii, made_by);

  // The box holds the mesh with a margin (LIGGGHTS refuses mesh elements outside it).
  const dem::Aabb box = turned.bounds();
  const double margin = 0.05;
  const auto& p = sim.particles();
  std::ostringstream data;
  data.precision(17);
  data << "LIGGGHTS data file, " << made_by << "\n\n"
       << p.size() << " atoms\n"
       << mats.size() << " atom types\n\n"
       << box.min.x - margin << ' ' << box.max.x + margin << " xlo xhi\n"
       << box.min.y - margin << ' ' << box.max.y + margin << " ylo yhi\n"
       << box.min.z - margin << ' ' << box.max.z + margin << " zlo zhi\n\nAtoms\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    data << p.id[i] + 1 << ' ' << p.material[i] + 1 << ' ' << 2.0 * p.radius[i] << ' '
         << mats[p.material[i]].density << ' ' << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] << '\n';
  }
  data << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    data << p.id[i] + 1 << ' ' << p.vx[i] << ' ' << p.vy[i] << ' ' << p.vz[i] << ' ' << p.wx[i]
         << ' ' << p.wy[i] << ' ' << p.wz[i] << '\n';
  }
  io::write_file_atomically(o.dir / "charge.data", data.str());

  const std::string rolling = sim.contact_model().spec().rolling;
  if (sim.contact_model().spec().damping != "restitution" ||
      sim.contact_model().spec().tangential != "mindlin") {
    throw sagmill::InputError(
        "the LIGGGHTS case is written for restitution damping and "
        "Mindlin tangential history only");
  }
  const std::string model = std::string("model hertz tangential history") +
                            (rolling == "none" ? "" : " rolling_friction " + rolling);
  const dem::Vec3 g = sim.settings().gravity;
  const double g_norm = norm(g);
  const double omega = mill.omega();
  const MeasurePlan plan = measure_plan(o, setup.protocol, sim.time_step());
  // physics: in.physics (probes: dump frames, torque); edge: in.edge (one frame every step
  // for o.steps steps: the edge test); else in.drum (timing).
  auto deck = [&](bool physics, bool edge = false) {
    std::ostringstream in;
    in.precision(17);
    in << made_by << "\n"
       << "# LIGGGHTS 3.8 twin of a sagmill run: " << o.config.string() << ", after " << o.spinup_s
       << " s of rotation.\n";
    if (edge) {
      in << "#   liggghts -in in.edge -var pz 1\n"
         << "# (the edge test: " << o.steps << " steps, one frame each: edge.txt.)\n";
    } else if (physics) {
      in << "#   liggghts -in in.physics -var pz 1\n"
         << "# (" << plan.total_samples << " samples of " << plan.steps_per_sample
         << " steps: dump.txt and torque.txt for bench_side_by_side measure-liggghts.)\n";
    } else {
      in << "#   mpirun -np P liggghts -in in.drum -var pz P -var warm W -var steps N\n"
         << "# (P ranks split along the drum axis z; W untimed steps that build LIGGGHTS' own\n"
         << "# contact history; N timed steps: the last 'Loop time' line.)\n";
    }
    in << "atom_style      granular\natom_modify     map array\nboundary        f f f\n"
       << "newton          off\ncommunicate     single vel yes\nunits           si\n"
       << "hard_particles  yes\n"
       << "processors      1 1 ${pz}\nread_data       charge.data\n"
       << "neighbor        " << sim.skin() << " bin\nneigh_modify    delay 0\n";
    std::ostringstream e, nu;
    e.precision(17);
    nu.precision(17);
    for (std::size_t m = 0; m < mats.size(); ++m) {
      e << ' ' << mats[static_cast<int>(m)].youngs_modulus();
      nu << ' ' << mats[static_cast<int>(m)].poisson;
    }
    in << "fix             m1 all property/global youngsModulus peratomtype" << e.str() << '\n'
       << "fix             m2 all property/global poissonsRatio peratomtype" << nu.str() << '\n'
       << "fix             m3 all property/global coefficientRestitution peratomtypepair "
       << mats.size() << pair_matrix(mats, [](const dem::Interaction& i) { return i.restitution; })
       << '\n'
       << "fix             m4 all property/global coefficientFriction peratomtypepair "
       << mats.size()
       << pair_matrix(mats, [](const dem::Interaction& i) { return i.sliding_friction; }) << '\n';
    if (rolling != "none") {
      in << "fix             m5 all property/global coefficientRollingFriction peratomtypepair "
         << mats.size()
         << pair_matrix(mats, [](const dem::Interaction& i) { return i.rolling_friction; }) << '\n';
    }
    if (rolling == "epsd") {
      in << "fix             m6 all property/global coefficientRollingViscousDamping "
            "peratomtypepair "
         << mats.size()
         << pair_matrix(mats, [](const dem::Interaction& i) { return i.rolling_damping; }) << '\n';
    }
    in << "pair_style      gran " << model << "\npair_coeff      * *\n"
       << "timestep        " << sim.time_step() << '\n'
       << "fix             grav all gravity " << g_norm << " vector " << g.x / g_norm << ' '
       << g.y / g_norm << ' ' << g.z / g_norm << '\n'
       << "fix             drum all mesh/surface" << (physics ? "/stress" : "")
       << " file drum.stl type " << mill.liner_material() + 1
       << (physics ? " stress on reference_point 0.0 0.0 0.0" : "") << '\n'
       << "fix             walls all wall/gran " << model << " mesh n_meshes 1 meshes drum"
       << (physics ? " store_force yes" : "") << "\n"
       << "fix             integr all nve/sphere\n";
    if (omega != 0.0) {
      in << "fix             spin all move/mesh mesh drum rotate origin 0.0 0.0 0.0 axis 0.0 0.0 "
         << (omega > 0 ? "1.0" : "-1.0") << " period " << 2.0 * M_PI / std::abs(omega) << '\n';
    }
    in << "thermo_style    custom step atoms ke cpu\nthermo          1000\n"
       << "thermo_modify   lost ignore norm no\n";
    if (edge) {
      in << "dump            frames all custom 1 edge.txt id x y z vx vy vz omegax omegay "
            "omegaz f_force_walls[1] f_force_walls[2] f_force_walls[3]\n"
         << "dump_modify     frames sort id format \"%d" <<
          [] {
            std::string f;
            for (int k = 0; k < 12; ++k)
              f += " %.17g";
            return f;
          }()
         << "\"\n"
         << "run             " << o.steps << '\n';
    } else if (physics) {
      // The torque of the charge on the mesh about the origin (f_drum[4..6]) and one frame
      // per probe sample, at the steps sagmill samples (measure_plan).
      const std::uint64_t every = plan.steps_per_sample;
      in << "compute         cn all contact/atom\n"
         << "fix             tq all ave/time " << every << " 1 " << every
         << " f_drum[4] f_drum[5] f_drum[6] file torque.txt\n"
         << "dump            frames all custom " << every
         << " dump.txt id x y z vx vy vz omegax omegay omegaz c_cn f_force_walls[1] "
            "f_force_walls[2] f_force_walls[3]\n"
         << "dump_modify     frames sort id\n"
         << "run             " << every * plan.total_samples << '\n';
    } else {
      in << "run             ${warm}\nrun             ${steps}\n";
    }
    return in.str();
  };
  io::write_file_atomically(o.dir / "in.drum", deck(false));
  io::write_file_atomically(o.dir / "in.physics", deck(true));
  if (o.mode == "edge") io::write_file_atomically(o.dir / "in.edge", deck(true, true));

  std::ostringstream c;
  c.precision(17);
  c << made_by << "\nconfig " << o.config.string() << "\nparticles " << p.size() << "\ntime_step_s "
    << sim.time_step() << "\nskin_m " << sim.skin() << "\nomega_rad_s " << omega << "\nrolling "
    << rolling << "\nspinup_s " << o.spinup_s << '\n';
  io::write_file_atomically(o.dir / "case.txt", c.str());
  std::printf("wrote %s (%zu particles, dt %.4g s, skin %.4g m)\n", o.dir.string().c_str(),
              p.size(), sim.time_step(), sim.skin());
}

// The edge test (docs/validation.md): one ore sphere on the top of the lowest lifter of the
// drum at rest, launched at --edge-speed m/s across the top towards the lifter's +x edge,
// over which it tips and falls onto the lifter's face and the shell. sagmill steps it here,
// one line per step to DIR/sagmill-edge.csv; the same start goes to DIR/in.edge for
// LIGGGHTS (edge.txt), and scripts/bench/edge_contact.sh compares the two step by step.
int edge_test(Options o) {
  o.ore_count = 1;
  o.speed = 0.0;
  std::string hash;
  Setup setup;
  const dem::MillSpec spec = load_spec(o, hash, &setup);
  dem::Mill mill(spec);
  if (!mill.mesh()) throw sagmill::InputError("the edge test needs a mesh drum");
  mill.fill();
  // The lowest lifter's top: of the mesh vertices near x = 0 below the axis, those highest
  // up that are more than half a lifter height inside the shell (and not on the end walls'
  // inner fan).
  const dem::TriangleMesh& mesh = *mill.mesh();
  const double radius_shell = 0.5 * spec.drum.diameter_m;
  const double h = spec.drum.lifters.height_m;
  double y_top = -radius_shell, x_lo = 0.0, x_hi = 0.0;
  for (const dem::Vec3& v : mesh.vertices()) {
    if (std::abs(v.x) > 0.3 || v.y > 0.0) continue;
    const double rho = std::hypot(v.x, v.y);
    if (rho > radius_shell - 0.5 * h || rho < radius_shell - 2.0 * h) continue;
    if (v.y > y_top + 1e-9) y_top = v.y, x_lo = v.x, x_hi = v.x;
    if (std::abs(v.y - y_top) <= 1e-9) x_lo = std::min(x_lo, v.x), x_hi = std::max(x_hi, v.x);
  }
  if (!(x_hi > x_lo)) throw sagmill::InputError("edge test: no lifter top found below the axis");
  dem::Simulation& sim = mill.simulation();
  const dem::ParticleData& p = sim.particles();
  const double r = p.radius[0];
  const dem::Vec3 start{x_lo + 0.3 * (x_hi - x_lo), y_top + r, 0.5 * spec.drum.length_m};
  sim.set_particle_state(p.id[0], start, {o.edge_speed, 0.0, 0.0}, {});
  write_liggghts_case(o, mill, hash, setup);
  std::ostringstream csv;
  csv.precision(17);
  csv << "step,t_s,x,y,z,vx,vy,vz,wx,wy,wz,fx_wall,fy_wall,fz_wall,wall_contacts\n";
  for (std::uint64_t k = 1; k <= o.steps; ++k) {
    sim.step(1);
    const dem::WallLoad& w = sim.wall_load(0);
    // (the load is the charge's force on the wall: the sphere feels its negative)
    csv << k << ',' << sim.time() << ',' << p.x[0] << ',' << p.y[0] << ',' << p.z[0] << ','
        << p.vx[0] << ',' << p.vy[0] << ',' << p.vz[0] << ',' << p.wx[0] << ',' << p.wy[0] << ','
        << p.wz[0] << ',' << -w.force.x << ',' << -w.force.y << ',' << -w.force.z << ','
        << w.contacts << '\n';
  }
  io::write_file_atomically(o.dir / "sagmill-edge.csv", csv.str());
  std::printf(
      "edge test: lifter top y = %.6f m, x in [%.6f, %.6f] m; start (%.6f, %.6f, %.6f), "
      "%.3g m/s; %llu steps -> %s\n",
      y_top, x_lo, x_hi, start.x, start.y, start.z, o.edge_speed,
      static_cast<unsigned long long>(o.steps), (o.dir / "sagmill-edge.csv").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    if (o.mode == "time") return time_steps(o);
    if (o.mode == "measure") return measure_sagmill(o);
    if (o.mode == "measure-liggghts") return measure_liggghts(o);
    if (o.mode == "edge") return edge_test(o);
    return write_liggghts(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_side_by_side: %s\n", e.what());
    return 2;
  }
}
