// The sagmill half of the side-by-side with LIGGGHTS 3.8 (scripts/bench/side_by_side.sh):
// one sag_dem config, read by the library exactly as sag_dem reads it, and either
//
//   bench_side_by_side time CONFIG [options]
//       fill, spin up, then time --steps engine steps on OMP_NUM_THREADS threads and print
//       one line "RESULT code=sagmill threads=T particles=N steps=S seconds=X rate=R
//       power_kw=P hash=H" (rate in particle-steps per second, after the spin-up);
//
//   bench_side_by_side liggghts CONFIG DIR [options]
//       fill and spin up the same way, then write the equivalent LIGGGHTS case to DIR:
//       drum.stl (the mesh turned to the drum's current angle), charge.data (every sphere's
//       position, velocity and spin after the spin-up, so both codes time the same
//       charge in the same state), in.drum (materials, Hertz–Mindlin with tangential
//       history, the same rolling model, time step, skin, gravity and rotation) and
//       case.txt (what produced it).
//
// Options: --ore-count N, --ore-size-mm D, --speed W (rad/s), --rolling none|cdt|epsd,
// --spinup S (simulated seconds of rotation before the state is taken, default 3),
// --steps N (timed steps, default 1000), --state FILE (a checkpoint of the spun-up mill:
// restored when it exists, else written after the spin-up). The spin-up is not timed: it is the
// same work for both codes only in distribution, so each code times its own steady window.
//
// What the LIGGGHTS case cannot match: LIGGGHTS starts from the spun-up positions and
// velocities but with empty tangential and rolling springs (it has no reader for them), so
// the script lets it run a warm-up of its own before its timed window; the fill is
// sagmill's. Periodic slices are refused (a LIGGGHTS mesh may not cross a periodic
// boundary); a closed slice or the whole drum are fine.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/dem/measure/output_settings.hpp"
#include "sagmill/dem/measure/probes.hpp"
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
  fs::path state;  ///< checkpoint of the spun-up mill: restored when present, else written
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "bench_side_by_side: %s\nusage: bench_side_by_side time CONFIG [options] | "
               "liggghts CONFIG DIR [options]\n  options: --ore-count N --ore-size-mm D "
               "--speed W --rolling none|cdt|epsd --spinup S --steps N --state FILE\n",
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
    } else if (a == "--state") {
      o.state = value();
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
  } else {
    usage("wrong arguments for mode '" + o.mode + "'");
  }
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
dem::MillSpec load_spec(const Options& o, std::string& config_hash) {
  const std::string text = read_text(o.config);
  const io::Config cfg = io::Config::parse(text, o.config.string());
  const auto root = cfg.root();
  dem::MillSpec spec = dem::read_mill_spec(root, o.config.parent_path());
  (void)dem::ProbeSettings::from_config(root.section("probes"));
  (void)dem::RunProtocol::from_config(root);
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
  const auto t0 = std::chrono::steady_clock::now();
  mill.advance(o.steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& p = mill.simulation().particles();
  std::printf(
      "RESULT code=sagmill threads=%d particles=%zu steps=%llu seconds=%.4f rate=%.5g "
      "power_kw=%.4f hash=%016llx config=%s\n",
      omp_get_max_threads(), p.size(), static_cast<unsigned long long>(o.steps), s,
      static_cast<double>(o.steps) * static_cast<double>(p.size()) / s, 1e-3 * mill.drum_power_w(),
      static_cast<unsigned long long>(state_hash(p)), hash.c_str());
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

int write_liggghts(const Options& o) {
  std::string hash;
  const dem::MillSpec spec = load_spec(o, hash);
  dem::Mill mill(spec);
  if (!mill.mesh()) throw sagmill::InputError("the LIGGGHTS case needs a mesh drum");
  spin_up(mill, o);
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
  std::ostringstream in;
  in.precision(17);
  in << made_by << "\n"
     << "# LIGGGHTS 3.8 twin of a sagmill run: " << o.config.string() << ", after " << o.spinup_s
     << " s of rotation.\n"
     << "#   mpirun -np P liggghts -in in.drum -var pz P -var warm W -var steps N\n"
     << "# (P ranks split along the drum axis z; W untimed steps that build LIGGGHTS' own\n"
     << "# contact history; N timed steps: the last 'Loop time' line.)\n"
     << "atom_style      granular\natom_modify     map array\nboundary        f f f\n"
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
     << "fix             m4 all property/global coefficientFriction peratomtypepair " << mats.size()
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
  const double omega = mill.omega();
  in << "pair_style      gran " << model << "\npair_coeff      * *\n"
     << "timestep        " << sim.time_step() << '\n'
     << "fix             grav all gravity " << g_norm << " vector " << g.x / g_norm << ' '
     << g.y / g_norm << ' ' << g.z / g_norm << '\n'
     << "fix             drum all mesh/surface file drum.stl type " << mill.liner_material() + 1
     << '\n'
     << "fix             walls all wall/gran " << model << " mesh n_meshes 1 meshes drum\n"
     << "fix             integr all nve/sphere\n";
  if (omega != 0.0) {
    in << "fix             spin all move/mesh mesh drum rotate origin 0.0 0.0 0.0 axis 0.0 0.0 "
       << (omega > 0 ? "1.0" : "-1.0") << " period " << 2.0 * M_PI / std::abs(omega) << '\n';
  }
  in << "thermo_style    custom step atoms ke cpu\nthermo          1000\n"
     << "thermo_modify   lost ignore norm no\n"
     << "run             ${warm}\nrun             ${steps}\n";
  io::write_file_atomically(o.dir / "in.drum", in.str());

  std::ostringstream c;
  c.precision(17);
  c << made_by << "\nconfig " << o.config.string() << "\nparticles " << p.size() << "\ntime_step_s "
    << sim.time_step() << "\nskin_m " << sim.skin() << "\nomega_rad_s " << omega << "\nrolling "
    << rolling << "\nspinup_s " << o.spinup_s << '\n';
  io::write_file_atomically(o.dir / "case.txt", c.str());
  std::printf("wrote %s (%zu particles, dt %.4g s, skin %.4g m)\n", o.dir.string().c_str(),
              p.size(), sim.time_step(), sim.skin());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    return o.mode == "time" ? time_steps(o) : write_liggghts(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_side_by_side: %s\n", e.what());
    return 2;
  }
}
