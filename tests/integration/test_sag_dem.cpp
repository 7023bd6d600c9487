// sag_dem run as a user runs it, on a small drum (Φ1 m × 0.2 m, 12 lifters, 200 ore
// particles of 40 mm) so that each run takes seconds; the summary is checked against
// physics, checkpoints against an uninterrupted run byte for byte, bad input against its
// error messages.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using sagmill::test::app_path;
using sagmill::test::data_path;
using sagmill::test::run_command;
using sagmill::test::TempDir;

// The critical speed of the test drum: sqrt(g / R) with R = 0.5 m.
const double kCritical = sagmill::analytic::critical_speed_rad_s(0.5);

std::string small_config(const std::string& extra = "") {
  return "materials_file = \"" + data_path("materials/paper-table1.toml") +
         "\"\n"
         "[drum]\ndiameter_m = 1.0\nlength_m = 0.2\nshell_segments = 96\naxial_segments = 2\n"
         "[drum.lifters]\ncount = 12\nheight_m = 0.03\ntop_width_m = 0.03\n"
         "[charge]\nore_count = 200\nore_size_mm = 40.0\nseed = 3\n"
         "[speed]\nomega_rad_s = 3.0\n"
         "[run]\nmax_time_s = 2.5\naverage_s = 1.0\n"
         "[steady_state]\nwindow_s = 0.4\nwindows = 3\nrelative_tolerance = 0.2\n" +
         extra;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string dem(const std::string& args) {
  return app_path("sag_dem") + " " + args;
}

// One run per speed, shared by the tests that need it.
const nlohmann::json& summary_at(double omega) {
  static std::mutex m;
  static std::map<double, nlohmann::json> cache;
  static TempDir dir;
  std::lock_guard<std::mutex> lock(m);
  auto it = cache.find(omega);
  if (it != cache.end()) return it->second;
  const fs::path cfg = dir / "small.toml";
  sagmill::io::write_file_atomically(cfg, small_config("[output]\nvtk = false\npng = false\n"));
  const fs::path out = dir / ("w" + std::to_string(omega));
  const auto r = run_command(dem("run " + cfg.string() + " --speed " + std::to_string(omega) +
                                 " --out " + out.string() + " --quiet"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return cache[omega] = nlohmann::json::parse(read(out / "summary.json"));
}

double mean(const nlohmann::json& j) {
  return j["mean"].get<double>();
}
double se(const nlohmann::json& j) {
  return j["standard_error"].get<double>();
}

// A periodic slice of a Φ1 × 0.8 m drum (800 ore over the full length): the summary says
// what its figures are of, inserts the slice's share of the charge at the full drum's fill
// and scales the extensive figures by L/ℓ in full_drum_equivalent (and nowhere else).
TEST(SagDem, APeriodicSliceReportsItsOwnFiguresAndTheFullDrumEquivalent) {
  TempDir dir;
  const fs::path cfg = dir / "slice.toml";
  std::string text = replaced(small_config("[output]\nvtk = false\npng = false\n"
                                           "[slice]\nenabled = true\nlength_m = 0.2\n"
                                           "periodic = true\n"),
                              "length_m = 0.2\nshell", "length_m = 0.8\nshell");
  text = replaced(text, "ore_count = 200", "ore_count = 800");
  sagmill::io::write_file_atomically(cfg, text);
  const auto r = run_command(dem("run " + cfg.string() + " --out " + (dir / "out").string() +
                                 " --quiet --max-time 1.5 --average 0.5"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read(dir / "out" / "summary.json"));
  const auto& sl = j["drum"]["slice"];
  EXPECT_TRUE(sl["enabled"].get<bool>());
  EXPECT_TRUE(sl["periodic"].get<bool>());
  EXPECT_DOUBLE_EQ(sl["length_m"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(sl["full_drum_length_m"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(sl["full_drum_factor"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["drum"]["length_m"].get<double>(), 0.2);
  EXPECT_EQ(j["fill"]["inserted"].get<int>(), 200);
  EXPECT_EQ(j["fill"]["full_drum_ore_count"].get<int>(), 800);
  const auto& f = j["full_drum_equivalent"];
  const auto& p = j["probes"];
  EXPECT_GT(mean(p["power_kw"]), 0.0);
  EXPECT_DOUBLE_EQ(mean(f["power_kw"]), 4.0 * mean(p["power_kw"]));
  EXPECT_DOUBLE_EQ(se(f["power_kw"]), 4.0 * se(p["power_kw"]));
  EXPECT_DOUBLE_EQ(mean(f["torque_kn_m"]), 4.0 * mean(p["torque_kn_m"]));
  EXPECT_DOUBLE_EQ(mean(f["nz_all"]), 4.0 * mean(p["dropping_zone"]["nz_all"]));
  EXPECT_DOUBLE_EQ(f["charge_mass_kg"].get<double>(),
                   4.0 * j["fill"]["charge_mass_kg"].get<double>());
  // A whole-drum run has no such block.
  EXPECT_FALSE(summary_at(0.0).contains("full_drum_equivalent"));
  EXPECT_FALSE(summary_at(0.0)["drum"]["slice"]["enabled"].get<bool>());
}

TEST(SagDem, AtRestNothingFallsIntoTheDroppingZoneAndNoPowerIsDrawn) {
  const auto& j = summary_at(0.0);
  const auto& p = j["probes"];
  EXPECT_EQ(mean(p["dropping_zone"]["nz_all"]), 0.0);
  EXPECT_EQ(mean(p["dropping_zone"]["nz_free_flight"]), 0.0);
  for (const auto& b : p["dropping_zone"]["bins"])
    EXPECT_EQ(mean(b["all"]), 0.0);
  EXPECT_EQ(mean(p["power_kw"]), 0.0);
  // The settled bed rests at the bottom: centre of mass below the axis, near φ = 0, nothing
  // carried over the top, almost nothing airborne.
  EXPECT_LT(std::abs(mean(p["com_angle_deg"])), 15.0);
  EXPECT_EQ(mean(p["carried_over_fraction"]), 0.0);
  EXPECT_LT(mean(p["free_flight_fraction"]), 0.05);
  EXPECT_LT(p["toe_deg"].get<double>(), 0.0);
  EXPECT_GT(p["shoulder_deg"].get<double>(), 0.0);
  EXPECT_TRUE(j["steady_state"]["reached"].get<bool>());
}

TEST(SagDem, DroppingZoneFillsAsTheSpeedRisesThroughTheCataractingRange) {
  // 35 %, 55 % and 75 % of critical: from cascading into cataracting.
  const double f[3] = {0.35, 0.55, 0.75};
  double nz[3], err[3], power[3];
  for (int k = 0; k < 3; ++k) {
    const auto& j = summary_at(std::round(f[k] * kCritical * 100.0) / 100.0);
    nz[k] = mean(j["probes"]["dropping_zone"]["nz_all"]);
    err[k] = se(j["probes"]["dropping_zone"]["nz_all"]);
    power[k] = mean(j["probes"]["power_kw"]);
    EXPECT_GT(power[k], 0.0) << f[k];  // the drum lifts the charge: it draws power
    EXPECT_GE(mean(j["probes"]["dropping_zone"]["nz_all"]),
              mean(j["probes"]["dropping_zone"]["nz_free_flight"]));
  }
  // From cascading (35 %) to cataracting (55 %, 75 %) the zone fills, by more than two
  // standard errors of the difference; from 55 % to 75 % the mean still grows (by about
  // one standard error in this small, light charge: the rise flattens towards the optimum).
  // The runs are bit-reproducible, so these comparisons are not subject to chance.
  for (int k = 1; k < 3; ++k) {
    EXPECT_GT(nz[k], nz[0] + 2.0 * std::hypot(err[0], err[k]))
        << f[0] << " -> " << f[k] << ": " << nz[0] << " ± " << err[0] << " vs " << nz[k] << " ± "
        << err[k];
  }
  EXPECT_GT(nz[2], nz[1]) << nz[1] << " ± " << err[1] << " vs " << nz[2] << " ± " << err[2];
}

TEST(SagDem, SummaryCarriesProvenanceAndEveryProbe) {
  const auto& j = summary_at(std::round(0.55 * kCritical * 100.0) / 100.0);
  EXPECT_EQ(j["generator"]["tool"], "sag_dem");
  EXPECT_EQ(j["generator"]["config_hash"].get<std::string>().rfind("fnv1a64:", 0), 0u);
  EXPECT_TRUE(j["generator"].contains("version"));
  EXPECT_GE(j["timings"]["threads"].get<int>(), 1);
  // Where the rotation's time went: the engine's passes and the loop around them, within
  // the rotation's wall time (two clocks: a millisecond of slack).
  const auto& prof = j["timings"]["profile"];
  const double engine = prof["engine_s"].get<double>();
  EXPECT_GT(engine, 0.0);
  EXPECT_GT(prof["engine_pair_s"].get<double>(), 0.0);
  EXPECT_GE(prof["sampling_s"].get<double>(), -1e-3);
  EXPECT_LE(engine + prof["sampling_s"].get<double>() + prof["vtk_s"].get<double>() +
                prof["checkpoint_s"].get<double>(),
            j["timings"]["rotate_wall_s"].get<double>() + 1e-3);
  const auto& p = j["probes"];
  for (const char* k : {"power_kw", "torque_kn_m", "kinetic_energy_j", "contacts",
                        "free_flight_fraction", "carried_over_fraction", "com_angle_deg",
                        "shoulder_deg_per_sample", "toe_deg_per_sample"}) {
    ASSERT_TRUE(p.contains(k)) << k;
    EXPECT_GT(p[k]["samples"].get<int>(), 50) << k;
  }
  EXPECT_EQ(p["dropping_zone"]["bins"].size(), 12u);
  // Torque and power agree: P = T ω.
  EXPECT_NEAR(mean(p["power_kw"]),
              mean(p["torque_kn_m"]) * j["speed"]["final_omega_rad_s"].get<double>(),
              1e-9 + 1e-9 * mean(p["power_kw"]));
  // Rising side: shoulder above the toe, charge centre of mass on the rising side.
  EXPECT_GT(p["shoulder_deg"].get<double>(), p["toe_deg"].get<double>());
  EXPECT_GT(mean(p["com_angle_deg"]), 0.0);
  // Impact spectra: ore on ore and ore on the liner, with energies above zero.
  ASSERT_GE(p["impact_spectra"].size(), 2u);
  for (const auto& s : p["impact_spectra"]) {
    EXPECT_GT(s["impacts"].get<double>(), 0.0) << s["pair"];
    EXPECT_LT(s["dissipated_energy_j"].get<double>(), s["impact_energy_j"].get<double>());
  }
  EXPECT_NEAR(j["fill"]["bulk_fraction"].get<double>(),
              200 * M_PI / 6 * 0.04 * 0.04 * 0.04 / 0.6 / j["drum"]["volume_m3"].get<double>(),
              1e-12);
}

// Outputs of a run with checkpoints, VTK frames and time series.
struct Outputs {
  std::string csv, vtk_last, probes;
};

Outputs outputs(const fs::path& dir) {
  Outputs o;
  o.csv = read(dir / "timeseries.csv");
  auto j = nlohmann::json::parse(read(dir / "summary.json"));
  o.probes = j["probes"].dump() + j["steady_state"].dump() + j["simulation"].dump();
  std::string last;
  for (const auto& e : fs::directory_iterator(dir / "vtk")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("particles_", 0) == 0 && n > last) last = n;
  }
  o.vtk_last = read(dir / "vtk" / last);
  return o;
}

TEST(SagDem, ResumeFromACheckpointIsBitIdenticalToAnUninterruptedRun) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg,
      small_config("[output]\nvtk_interval_s = 0.5\npng = false\ncheckpoint_interval_s = 0.7\n"));
  const std::string speed = " --speed " + std::to_string(0.75 * kCritical);
  // A: never stopped (writes checkpoints at 0.7, 1.4, ... s; the last one stays).
  const auto a_start = std::chrono::steady_clock::now();
  auto a = run_command(dem("run " + cfg.string() + speed + " --out " + (dir / "a").string() +
                           " --quiet --threads 2"));
  const double a_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - a_start).count();
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_TRUE(fs::exists(dir / "a" / "checkpoint.sgck"));
  // B: continued from A's last periodic checkpoint, with another thread count.
  auto b = run_command(dem("resume " + (dir / "a" / "checkpoint.sgck").string() + " --out " +
                           (dir / "b").string() + " --quiet --threads 1"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Outputs oa = outputs(dir / "a"), ob = outputs(dir / "b");
  EXPECT_FALSE(oa.csv.empty());
  EXPECT_TRUE(oa.csv == ob.csv) << "time series differ after resume";
  EXPECT_TRUE(oa.vtk_last == ob.vtk_last) << "final particle states differ after resume";
  EXPECT_EQ(oa.probes, ob.probes);
  const auto jb = nlohmann::json::parse(read(dir / "b" / "summary.json"));
  EXPECT_EQ(jb["timings"]["sessions"].get<int>(), 2);

  // C: interrupted by SIGINT part way (wherever that falls), then resumed. The signal comes
  // at a fraction of A's own run time, so that a faster engine or machine does not outrun it.
  // A run that finished first (exit 0), or that the signal reached before sag_dem installed
  // its handler (killed, 128 + SIGINT), proves nothing: the next fraction is tried. An
  // interrupted run exits with 3.
  fs::path c_dir;
  int tried = 0;
  for (const double fraction : {0.5, 0.3, 0.7, 0.2, 0.85}) {
    const fs::path out = dir / ("c" + std::to_string(tried++));
    auto c = run_command(
        "timeout --preserve-status -s INT " + std::to_string(fraction * a_seconds) + " " +
        dem("run " + cfg.string() + speed + " --out " + out.string() + " --quiet"));
    if (c.exit_code != 3) continue;  // 3: interrupted (docs/security.md)
    EXPECT_NE(c.err.find("interrupted by signal"), std::string::npos) << c.err;
    ASSERT_TRUE(fs::exists(out / "checkpoint.sgck")) << c.err;
    c_dir = out;
    break;
  }
  ASSERT_FALSE(c_dir.empty()) << "no run was interrupted (A took " << a_seconds << " s)";
  auto c2 = run_command(dem("resume " + (c_dir / "checkpoint.sgck").string() + " --quiet"));
  ASSERT_EQ(c2.exit_code, 0) << c2.err;
  const Outputs oc = outputs(c_dir);
  EXPECT_TRUE(oa.csv == oc.csv) << "time series differ after SIGINT and resume";
  EXPECT_TRUE(oa.vtk_last == oc.vtk_last);
  EXPECT_EQ(oa.probes, oc.probes);
}

// The same for a periodic slice (wrapped positions, straddling pairs, the open mesh), resumed
// on another thread count.
TEST(SagDem, ResumeOfAPeriodicSliceIsBitIdenticalToAnUninterruptedRun) {
  TempDir dir;
  const fs::path cfg = dir / "s.toml";
  std::string text = replaced(
      small_config("[output]\nvtk_interval_s = 0.5\npng = false\ncheckpoint_interval_s = 0.7\n"
                   "[slice]\nenabled = true\nlength_m = 0.2\nperiodic = true\n"),
      "length_m = 0.2\nshell", "length_m = 0.4\nshell");
  text = replaced(text, "ore_count = 200", "ore_count = 400");
  sagmill::io::write_file_atomically(cfg, text);
  auto a = run_command(
      dem("run " + cfg.string() + " --out " + (dir / "a").string() + " --quiet --threads 2"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_TRUE(fs::exists(dir / "a" / "checkpoint.sgck"));
  auto b = run_command(dem("resume " + (dir / "a" / "checkpoint.sgck").string() + " --out " +
                           (dir / "b").string() + " --quiet --threads 1"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Outputs oa = outputs(dir / "a"), ob = outputs(dir / "b");
  EXPECT_FALSE(oa.csv.empty());
  EXPECT_TRUE(oa.csv == ob.csv) << "time series differ after resume";
  EXPECT_TRUE(oa.vtk_last == ob.vtk_last) << "final particle states differ after resume";
  EXPECT_EQ(oa.probes, ob.probes);
  const auto ja = nlohmann::json::parse(read(dir / "a" / "summary.json"));
  EXPECT_TRUE(ja["drum"]["slice"]["periodic"].get<bool>());
  EXPECT_EQ(ja["fill"]["inserted"].get<int>(), 200);
}

TEST(SagDem, ACorruptOrForeignCheckpointIsRefused) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg,
      replaced(small_config("[output]\nvtk = false\npng = false\ncheckpoint_interval_s = 0.3\n"),
               "max_time_s = 2.5\naverage_s = 1.0", "max_time_s = 0.6\naverage_s = 0.3"));
  auto a = run_command(dem("run " + cfg.string() + " --out " + (dir / "a").string() + " --quiet"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const fs::path ck = dir / "a" / "checkpoint.sgck";
  std::string bytes = read(ck);
  ASSERT_GT(bytes.size(), 1000u);
  bytes[bytes.size() / 2] ^= 0x20;
  sagmill::io::write_file_atomically(dir / "bad.sgck", bytes);
  auto r =
      run_command(dem("resume " + (dir / "bad.sgck").string() + " --out " + (dir / "x").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
  sagmill::io::write_file_atomically(dir / "foreign.sgck", "[drum]\ndiameter_m = 6\n");
  r = run_command(dem("resume " + (dir / "foreign.sgck").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(r.err.empty());
  EXPECT_FALSE(fs::exists(dir / "x"));
}

// Issue 18, defect 3: a checkpoint with a valid checksum but a crafted engine state (here
// neighbour offsets that decrease, which crashed both verbs with SIGSEGV) is refused by
// resume and report with exit code 2 and a message naming the file, the section and the
// values; a loop time far below 0 (resume would add intervals for ever) likewise.
TEST(SagDem, ACraftedCheckpointWithAValidChecksumIsRefusedByResumeAndReport) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg,
      replaced(small_config("[output]\nvtk = false\npng = false\ncheckpoint_interval_s = 0.3\n"),
               "max_time_s = 2.5\naverage_s = 1.0", "max_time_s = 0.6\naverage_s = 0.3"));
  auto a = run_command(dem("run " + cfg.string() + " --out " + (dir / "a").string() + " --quiet"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto good = sagmill::io::CheckpointFile::read(dir / "a" / "checkpoint.sgck");
  auto crafted = [&](const std::string& section, const std::string& bytes) {
    sagmill::io::CheckpointFile f;
    for (const auto& name : good.names())
      f.put(name, name == section ? bytes : good.get(name));
    return f;
  };
  auto offsets = good.get_array<std::uint32_t>("sim.nl.offsets");
  ASSERT_GT(offsets.size(), 10u);
  std::size_t i = 1;
  while (i + 1 < offsets.size() && !(offsets[i] > 0 && offsets[i + 1] > offsets[i]))
    ++i;
  ASSERT_LT(i + 1, offsets.size());
  offsets[i] = offsets[i + 1] + 1;
  const fs::path bad = dir / "bad" / "checkpoint.sgck";
  fs::create_directories(bad.parent_path());
  crafted("sim.nl.offsets", std::string(reinterpret_cast<const char*>(offsets.data()),
                                        offsets.size() * sizeof(std::uint32_t)))
      .write(bad);
  for (const std::string verb : {"resume", "report"}) {
    const auto r = run_command(dem(verb + " " + bad.string() + " --out " + (dir / "x").string()));
    EXPECT_EQ(r.exit_code, 2) << verb << ": " << r.err;
    EXPECT_NE(r.err.find(bad.string()), std::string::npos) << verb << ": " << r.err;
    EXPECT_NE(r.err.find("section 'sim.nl.offsets'"), std::string::npos) << verb << ": " << r.err;
    EXPECT_NE(
        r.err.find("entry " + std::to_string(i + 1) + " is " + std::to_string(offsets[i + 1])),
        std::string::npos)
        << verb << ": " << r.err;
    EXPECT_NE(r.err.find("must not decrease"), std::string::npos) << verb << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "x")) << verb;
  }
  const double far = -1e300;
  crafted("app.loop.next_vtk_s", std::string(reinterpret_cast<const char*>(&far), sizeof far))
      .write(bad);
  const auto r = run_command(dem("resume " + bad.string() + " --quiet"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("section 'app.loop.next_vtk_s'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-1e+300 s"), std::string::npos) << r.err;
}

TEST(SagDem, UnknownKeyIsRefusedWithTheNearestKnownOneAndNothingIsWritten) {
  TempDir dir;
  const fs::path cfg = dir / "bad.toml";
  sagmill::io::write_file_atomically(cfg, small_config("[probes.dropping_zone]\nbinz = 4\n"));
  const auto r = run_command(dem("run " + cfg.string() + " --out " + (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("binz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bins"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(SagDem, OutOfRangeValuesNameTheKeyTheValueAndTheRange) {
  TempDir dir;
  const fs::path cfg = dir / "bad.toml";
  sagmill::io::write_file_atomically(cfg,
                                     replaced(small_config(), "average_s = 1.0", "average_s = -3"));
  auto r = run_command(dem("run " + cfg.string() + " --out " + (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("run.average_s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-3"), std::string::npos) << r.err;
  sagmill::io::write_file_atomically(cfg, small_config("[probes.dropping_zone]\nr_max_r = 1.5\n"));
  r = run_command(dem("run " + cfg.string() + " --out " + (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("r_max_r"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1.5"), std::string::npos) << r.err;
  sagmill::io::write_file_atomically(cfg, small_config());
  r = run_command(dem("run " + cfg.string() + " --speed 50 --out " + (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--speed 50"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("allowed range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(SagDem, MeshCommandWritesTheDefaultDrum) {
  TempDir dir;
  const auto r = run_command(dem("mesh --out " + (dir / "drum.stl").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The shipped default is the paper's drum of docs/drum.md: 8160 triangles, binary STL.
  EXPECT_EQ(fs::file_size(dir / "drum.stl"), 84u + 50u * 8160u);
  EXPECT_NE(r.out.find("8160 triangles"), std::string::npos) << r.out;
}

// The configs docs/validation.md runs are valid as shipped, and the no-lifter drum is the
// default drum's plain shell: no vertex inside the shell radius but on the end walls' fan.
TEST(SagDem, TheValidationConfigsAreValidAndTheNoLifterDrumHasNoLifters) {
  TempDir dir;
  auto min_shell_radius = [&](const std::string& config) {
    const fs::path obj = dir / (fs::path(config).stem().string() + ".obj");
    const auto r = run_command(dem("mesh " + data_path(config) + " --out " + obj.string()));
    EXPECT_EQ(r.exit_code, 0) << config << ": " << r.err;
    std::ifstream in(obj);
    std::string tag;
    double x = 0, y = 0, z = 0, smallest = 1e9;
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream l(line);
      if (!(l >> tag) || tag != "v" || !(l >> x >> y >> z)) continue;
      const double rho = std::hypot(x, y);
      if (rho > 1.0) smallest = std::min(smallest, rho);  // the shell and lifters, not the fan
    }
    return smallest;
  };
  EXPECT_NEAR(min_shell_radius("validation/sag_dem-no-lifters.toml"), 3.0, 1e-9);
  // The default drum's lifters stand 0.15 m off the shell (their tops' corners a little less).
  EXPECT_LT(min_shell_radius("validation/sag_dem-no-liner-rolling.toml"), 2.9);
}

TEST(SagDem, VtkFramesAndSnapshotAreWritten) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, replaced(small_config("[output]\nvtk_interval_s = 0.25\npng = true\n"),
                    "max_time_s = 2.5\naverage_s = 1.0", "max_time_s = 0.5\naverage_s = 0.2"));
  const auto r = run_command(
      dem("run " + cfg.string() + " --out " + (dir / "o").string() + " --quiet --speed 3"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string first = read(dir / "o" / "vtk" / "particles_000000.vtk");
  EXPECT_EQ(first.rfind("# vtk DataFile Version", 0), 0u);
  EXPECT_NE(first.find("generated by sag_dem"), std::string::npos);
  for (const char* field : {"velocity_m_s", "radius_m", "material", "contacts"})
    EXPECT_NE(first.find(field), std::string::npos) << field;
  EXPECT_NE(first.find("POINTS 200 "), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "o" / "vtk" / "drum_000000.vtk"));
  EXPECT_TRUE(fs::exists(dir / "o" / "vtk" / "particles_000002.vtk"));  // 0, 0.25, 0.5 s
  const std::string csv = read(dir / "o" / "timeseries.csv");
  EXPECT_EQ(csv.rfind("# generated by sag_dem", 0), 0u);
  if (fs::exists("/usr/bin/python3") &&
      run_command("/usr/bin/python3 -c 'import matplotlib'").exit_code == 0) {
    EXPECT_TRUE(fs::exists(dir / "o" / "snapshot.png")) << r.err;
  }
}

// --- outputs, inputs and exit codes under faults (issue 18) -----------------------------------

// Every file under `dir` (relative path → bytes).
std::map<std::string, std::string> snapshot_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read(e.path());
  }
  return files;
}

std::string short_run_config(const std::string& output = "") {
  return replaced(small_config(output), "max_time_s = 2.5\naverage_s = 1.0",
                  "max_time_s = 0.6\naverage_s = 0.3");
}

// Defect 1: a read-only verb writes nowhere in the run's folder.
TEST(SagDem, ReportOfAFinishedRunLeavesItsFolderByteForByteAsItWas) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, short_run_config("[output]\nvtk_interval_s = 0.25\npng = false\n"
                            "checkpoint_interval_s = 0.2\n"));
  const fs::path run = dir / "run";
  auto a = run_command(dem("run " + cfg.string() + " --out " + run.string() + " --quiet"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const fs::path ck = run / "checkpoint.sgck";
  ASSERT_TRUE(fs::exists(ck));
  const auto before = snapshot_of(run);
  const auto r = run_command(dem("report " + ck.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("NZ all"), std::string::npos) << r.out;  // the report, on stdout
  EXPECT_TRUE(snapshot_of(run) == before) << "report modified the run's folder";
  // As JSON on stdout: the summary a run writes, marked as a checkpoint's state.
  const auto rj = run_command(dem("report " + ck.string() + " --json"));
  ASSERT_EQ(rj.exit_code, 0) << rj.err;
  const auto j = nlohmann::json::parse(rj.out);
  EXPECT_TRUE(j["steady_state"]["interrupted"].get<bool>());
  EXPECT_TRUE(j.contains("probes"));
  // --out must be another folder than the run's.
  const auto same = run_command(dem("report " + ck.string() + " --out " + run.string()));
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.err.find("the run's own folder"), std::string::npos) << same.err;
  const auto same2 =
      run_command(dem("report " + ck.string() + " --out " + (run / "." / "").string()));
  EXPECT_EQ(same2.exit_code, 2);
  EXPECT_TRUE(snapshot_of(run) == before) << "report modified the run's folder";
  const auto other = run_command(dem("report " + ck.string() + " --out " + (dir / "r").string()));
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_TRUE(fs::exists(dir / "r" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "r" / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(dir / "r" / "checkpoint.sgck"));
  EXPECT_TRUE(snapshot_of(run) == before);
}

// Defect 2: resume refuses a run whose inputs changed, naming the file.
TEST(SagDem, ResumeRefusesChangedInputsAndNamesTheFile) {
  TempDir dir;
  const fs::path materials = dir / "materials.toml";
  const std::string original = read(data_path("materials/paper-table1.toml"));
  sagmill::io::write_file_atomically(materials, original);
  const fs::path cfg = dir / "c.toml";
  const std::string text = replaced(
      short_run_config("[output]\nvtk = false\npng = false\ncheckpoint_interval_s = 0.2\n"),
      data_path("materials/paper-table1.toml"), materials.string());
  sagmill::io::write_file_atomically(cfg, text);
  const fs::path run = dir / "run";
  auto a = run_command(dem("run " + cfg.string() + " --out " + run.string() + " --quiet"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  // The summary names every file the run read, with its hash.
  const auto j = nlohmann::json::parse(read(run / "summary.json"));
  ASSERT_TRUE(j.contains("inputs")) << j.dump(2).substr(0, 400);
  bool has_materials = false;
  for (const auto& f : j["inputs"]) {
    if (f["role"] == "materials") {
      has_materials = true;
      EXPECT_EQ(f["path"], materials.string());
      EXPECT_EQ(f["hash"].get<std::string>().rfind("fnv1a64:", 0), 0u);
    }
  }
  EXPECT_TRUE(has_materials) << j["inputs"].dump();
  const fs::path ck = run / "checkpoint.sgck";
  // Unchanged inputs: resume goes on.
  auto same =
      run_command(dem("resume " + ck.string() + " --out " + (dir / "same").string() + " --quiet"));
  EXPECT_EQ(same.exit_code, 0) << same.err;
  // The materials file edited (another restitution): refused, the file named.
  const std::string physics = replaced(original, "restitution = 0.5", "restitution = 0.8");
  ASSERT_NE(physics, original);
  sagmill::io::write_file_atomically(materials, physics);
  const auto before = snapshot_of(run);
  auto r = run_command(dem("resume " + ck.string() + " --quiet"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(materials.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("changed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--allow-changed-inputs"), std::string::npos) << r.err;
  EXPECT_TRUE(snapshot_of(run) == before);
  // Told otherwise, it goes on (and says so).
  r = run_command(dem("resume " + ck.string() + " --quiet --allow-changed-inputs --out " +
                      (dir / "allowed").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("changed"), std::string::npos) << r.err;
  // The config file edited after the run began: refused too.
  sagmill::io::write_file_atomically(materials, original);
  sagmill::io::write_file_atomically(cfg, text + "# edited\n");
  r = run_command(dem("resume " + ck.string() + " --quiet --out " + (dir / "cfg").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(cfg.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "cfg"));
  // A checkpoint of app format 1 recorded no input hashes: it needs the flag.
  sagmill::io::write_file_atomically(cfg, text);
  const auto now = sagmill::io::CheckpointFile::read(ck);
  sagmill::io::CheckpointFile old;
  for (const auto& name : now.names()) {
    if (name != "app.format" && name != "app.inputs") old.put(name, now.get(name));
  }
  old.put_u64("app.format", 1);
  old.write(dir / "old.sgck");
  r = run_command(
      dem("resume " + (dir / "old.sgck").string() + " --quiet --out " + (dir / "old").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("app format 1"), std::string::npos) << r.err;
  r = run_command(dem("resume " + (dir / "old.sgck").string() +
                      " --quiet --allow-changed-inputs --out " + (dir / "old").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// Defect 5: an output folder of another run is refused (which files, how to overwrite or
// resume); --force replaces that run's outputs, leaving none of its frames.
TEST(SagDem, AFolderHoldingAnotherRunsOutputsIsRefusedAndForceReplacesThem) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, short_run_config("[output]\nvtk_interval_s = 0.1\npng = false\n"
                            "checkpoint_interval_s = 0.2\n"));
  const fs::path out = dir / "out";
  auto a = run_command(dem("run " + cfg.string() + " --out " + out.string() + " --quiet"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_TRUE(fs::exists(out / "vtk" / "particles_000006.vtk"));
  sagmill::io::write_file_atomically(out / "notes.txt", "mine");
  const auto before = snapshot_of(out);
  auto r = run_command(dem("run " + cfg.string() + " --out " + out.string() + " --quiet"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("summary.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sag_dem resume"), std::string::npos) << r.err;
  EXPECT_TRUE(snapshot_of(out) == before);
  // --force: the earlier run's outputs go (all of its frames, its checkpoint), not other files.
  sagmill::io::write_file_atomically(
      cfg, short_run_config("[output]\nvtk_interval_s = 0.5\npng = false\n"));
  r = run_command(dem("run " + cfg.string() + " --out " + out.string() + " --quiet --force"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "vtk" / "particles_000001.vtk"));
  EXPECT_FALSE(fs::exists(out / "vtk" / "particles_000006.vtk"));
  EXPECT_FALSE(fs::exists(out / "checkpoint.sgck"));  // this run wrote none
  EXPECT_EQ(read(out / "notes.txt"), "mine");
}

TEST(SagDem, AnEmptyOutPathOrTheCurrentFolderIsRefused) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(cfg, short_run_config("[output]\nvtk = false\npng = false\n"));
  fs::create_directories(dir / "cwd");
  auto r = run_command("cd " + (dir / "cwd").string() + " && " +
                       dem("run " + cfg.string() + " --out '' --quiet"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  r = run_command("cd " + (dir / "cwd").string() + " && " +
                  dem("run " + cfg.string() + " --out . --quiet"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("current folder"), std::string::npos) << r.err;
  r = run_command("cd " + (dir / "cwd").string() + " && " +
                  dem("run " + cfg.string() + " --out " + (dir / "cwd").string() + " --quiet"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(fs::is_empty(dir / "cwd"));
}

// Errors found only once the run is set up (here the mill's own check of a periodic slice)
// leave no folder behind.
TEST(SagDem, AnErrorFoundAfterTheChecksLeavesNoFolderBehind) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, short_run_config("[output]\npng = false\n"
                            "[slice]\nenabled = true\nlength_m = 0.1\nperiodic = true\n"));
  const auto r = run_command(dem("run " + cfg.string() + " --out " + (dir / "o").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("periodic slice"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

// A checkpoint write killed half way (SIGKILL) leaves its temporary file; the next start in
// that folder removes it (when its process is gone) and leaves a live writer's alone.
TEST(SagDem, TemporaryFilesOfAKilledWriteAreRemovedAtTheNextStart) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, short_run_config("[output]\nvtk = false\npng = false\ncheckpoint_interval_s = 0.2\n"));
  const fs::path run = dir / "run";
  auto a = run_command(dem("run " + cfg.string() + " --out " + run.string() + " --quiet"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  // pid 999999999 is above any pid_max: that writer is gone.
  const fs::path dead = run / ".checkpoint.sgck.tmp.999999999.5f3a";
  const fs::path live = run / (".summary.json.tmp." + std::to_string(::getpid()) + ".77");
  sagmill::io::write_file_atomically(dead, "half a checkpoint");
  sagmill::io::write_file_atomically(live, "being written");
  auto r = run_command(dem("resume " + (run / "checkpoint.sgck").string() + " --quiet"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
}

// Defect 9: results go to stdout whether or not it is a terminal, --quiet or not; a run that
// did not settle says so on stderr.
TEST(SagDem, PrintsItsResultsToABatchLogAndSaysWhenItDidNotSettle) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, replaced(short_run_config("[output]\nvtk = false\npng = false\n"),
                    "relative_tolerance = 0.2", "relative_tolerance = 1e-9"));
  for (const std::string quiet : {"", " --quiet"}) {
    const auto r = run_command(dem("run " + cfg.string() + " --out " +
                                   (dir / ("o" + std::to_string(quiet.size()))).string() + quiet));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("NZ all"), std::string::npos) << quiet << ": " << r.out;
    EXPECT_NE(r.out.find("power"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("NOT SETTLED"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("DID NOT SETTLE"), std::string::npos) << quiet << ": " << r.err;
    EXPECT_EQ(r.err.find("\r"), std::string::npos) << "a progress line in a log";
  }
}

// Defect 8: the config's speed is checked up front against the range --speed has.
TEST(SagDem, AConfigSpeedOutOfRangeIsRefusedUpFrontLikeTheOption) {
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, replaced(short_run_config(), "omega_rad_s = 3.0", "omega_rad_s = 1e6"));
  const auto r = run_command(dem("run " + cfg.string() + " --out " + (dir / "o").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("omega_rad_s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("allowed range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(SagDem, AFolderGivenAsAnInputFileIsReportedAsAFolder) {
  TempDir dir;
  fs::create_directories(dir / "cfg.toml");
  auto r =
      run_command(dem("run " + (dir / "cfg.toml").string() + " --out " + (dir / "o").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  r = run_command(dem("resume " + (dir / "cfg.toml").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  r = run_command(dem("run " + (dir / "nothing.toml").string() + " --out " + (dir / "o").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
}

// Defect 8: an unwritable output is a clear message and exit code 2, before any work.
TEST(SagDem, AnUnwritableOutputIsRefusedBeforeTheWorkWithExitCode2) {
  TempDir dir;
  sagmill::io::write_file_atomically(dir / "file", "a file, not a folder");
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(cfg, short_run_config("[output]\nvtk = false\npng = false\n"));
  auto r = run_command(dem("mesh --out " + (dir / "file" / "drum.stl").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
  r = run_command(dem("run " + cfg.string() + " --out " + (dir / "file" / "o").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("filling"), std::string::npos) << "the work started: " << r.err;
  if (fs::is_directory("/sys/kernel")) {  // read-only even for root
    r = run_command(dem("run " + cfg.string() + " --out /sys/kernel/sagmill-test"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  }
}

TEST(SagDem, AMeshFileOverTheTriangleLimitIsRefusedFromItsHeaderWithExitCode2) {
  // Issue 18, defect 4: a binary STL claiming 1e7 triangles (500 MB, here a sparse file)
  // was read whole by assimp before the limit was applied.
  TempDir dir;
  std::string header(80, ' ');
  const std::uint32_t n = 10'000'000;
  for (int i = 0; i < 4; ++i)
    header.push_back(static_cast<char>((n >> (8 * i)) & 0xffu));
  sagmill::io::write_file_atomically(dir / "huge.stl", header);
  ASSERT_EQ(truncate((dir / "huge.stl").c_str(), static_cast<off_t>(84 + 50ull * n)), 0);
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, replaced(small_config("[output]\nvtk = false\npng = false\n"), "[drum.lifters]",
                    "[drum.mesh]\nfile = \"huge.stl\"\n[drum.lifters]"));
  const auto r = run_command(dem("run " + cfg.string() + " --out " + (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "huge.stl").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the binary STL header says 10000000 triangles, more than the limit of "
                       "5000000 ([drum.mesh] max_triangles"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(SagDem, ExitCodesFollowTheConvention) {
  EXPECT_EQ(run_command(dem("--help")).exit_code, 0);
  EXPECT_EQ(run_command(dem("--version")).exit_code, 0);
  EXPECT_EQ(run_command(dem("")).exit_code, 2);  // no command
  EXPECT_EQ(run_command(dem("run --no-such-flag")).exit_code, 2);
  EXPECT_EQ(run_command(dem("frobnicate")).exit_code, 2);
  // 1 (a failed run) and 3 (interrupted) are tested by the runs above.
}

}  // namespace
