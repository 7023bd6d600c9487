// The sweep's plan, its zone placement and its strategies: a ladder (warm-started speeds)
// measures the same NZ as independent runs within their errors, a search finds the
// optimum of a grid with far fewer speeds, and the geometry of the bed agrees with the
// closed-form circular segment.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/run_case.hpp"
#include "sagmill/sweep/sweep_config.hpp"
#include "test_support.hpp"

namespace sagmill::sweep {
namespace {

const std::string kSmall = std::string(SAGMILL_TEST_INTEGRATION_DATA) + "/sweep-small.toml";

TEST(SweepPlan, CasesComeSizesOuterNumbersInnerWithSeedsFromTheirParameters) {
  const SweepConfig c = read_sweep_config(kSmall);
  const auto cases = plan_cases(c);
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].size_mm, 36.0);
  EXPECT_EQ(cases[0].number, 200u);
  EXPECT_EQ(cases[1].size_mm, 36.0);
  EXPECT_EQ(cases[1].number, 260u);
  EXPECT_EQ(cases[3].key(), "size_mm=40,number=260");
  std::set<std::uint64_t> seeds;
  for (const auto& k : cases) {
    EXPECT_EQ(k.seed, case_seed(5, k.size_mm, k.number));
    seeds.insert(k.seed);
  }
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_NE(case_seed(5, 36.0, 200), case_seed(6, 36.0, 200));  // the sweep's seed counts
  ASSERT_EQ(c.speeds_rad_s.size(), 5u);
  EXPECT_NEAR(c.speeds_rad_s.back(), 4.2, 1e-12);
}

TEST(SweepPlan, ThePapersGridHas231CasesOf73Speeds) {
  const SweepConfig c =
      read_sweep_config(std::string(SAGMILL_TEST_SOURCE_DATA) + "/sweeps/paper.toml");
  EXPECT_EQ(c.sizes_mm.size(), 11u);
  EXPECT_EQ(c.numbers.size(), 21u);
  EXPECT_EQ(plan_cases(c).size(), 231u);
  EXPECT_EQ(c.speeds_rad_s.size(), 73u);
  EXPECT_NEAR(c.speeds_rad_s.front(), 1.28, 1e-12);
  EXPECT_NEAR(c.speeds_rad_s.back(), 1.64, 1e-12);
  EXPECT_EQ(c.strategy, "grid");
  EXPECT_EQ(
      read_sweep_config(std::string(SAGMILL_TEST_SOURCE_DATA) + "/sweeps/paper.toml", "search")
          .strategy,
      "search");
  EXPECT_NE(
      c.config_hash,
      read_sweep_config(std::string(SAGMILL_TEST_SOURCE_DATA) + "/sweeps/paper.toml", "search")
          .config_hash);
}

TEST(SweepZone, TheBedDepthIsTheCircularSegmentOfTheBulkArea) {
  const double R = 3.0;
  EXPECT_NEAR(bed_depth_m(R, 0.5), R, 1e-9);        // half full: the axis
  EXPECT_NEAR(bed_depth_m(R, 1.0), 2.0 * R, 1e-9);  // full
  EXPECT_NEAR(bed_depth_m(R, 0.0), 0.0, 1e-9);
  // A shallow segment: A ≈ (4/3) h √(2 R h) for h ≪ R.
  const double f = 1e-4;
  const double h = bed_depth_m(R, f);
  EXPECT_NEAR(4.0 / 3.0 * h * std::sqrt(2.0 * R * h) / (f * M_PI * R * R), 1.0, 0.01);
}

TEST(SweepZone, TheZoneFloorRisesAboveTheBedOfEveryCaseOfThePapersGrid) {
  const SweepConfig c =
      read_sweep_config(std::string(SAGMILL_TEST_SOURCE_DATA) + "/sweeps/paper.toml");
  const double R = 0.5 * c.base_mill.drum.diameter_m;
  double lowest = 1.0, highest = -1.0;
  for (const auto& k : plan_cases(c)) {
    const auto p = case_probes(c, k);
    const double d = 1e-3 * k.size_mm;
    const double solid = k.number * M_PI / 6.0 * d * d * d;
    const double bulk = solid / 0.6 / (M_PI * R * R * c.base_mill.drum.length_m);
    const double bed_top = -R + bed_depth_m(R, bulk);
    // The floor is at least the clearance above the bed at rest, never below the base zone.
    EXPECT_GE(p.zone.y_min * R, bed_top + c.zone.clearance_diameters * d - 1e-9) << k.key();
    EXPECT_GE(p.zone.y_min, c.base_probes.zone.y_min);
    EXPECT_GE(p.zone.y_max - p.zone.y_min, c.zone.min_height_r - 1e-12);
    lowest = std::min(lowest, p.zone.y_min);
    highest = std::max(highest, p.zone.y_min);
  }
  // Over the paper's grid (bulk fill ≤ 11.6 %) the base zone already clears every bed; a
  // heavier charge (60,000 × 100 mm, bulk fill 46 %) lifts the floor above it.
  EXPECT_EQ(lowest, c.base_probes.zone.y_min);
  EXPECT_EQ(highest, c.base_probes.zone.y_min);
  Case heavy = plan_cases(c).back();
  heavy.number = 60000;
  const auto p = case_probes(c, heavy);
  EXPECT_GT(p.zone.y_min, c.base_probes.zone.y_min);
  EXPECT_NEAR(
      p.zone.y_min * R,
      -R + bed_depth_m(R, 60000 * M_PI / 6.0 * 1e-3 / 0.6 / (M_PI * R * R * 4.0)) + 2.0 * 0.1,
      1e-9);
}

// A sweep of one case in dir (sweep.toml over dem.toml, with a copy of the Table 1 materials)
// on a Φ1 × 0.3 m drum; `drum` and `charge` are added to those sections. Returns the path of
// the materials file copied.
std::string write_small_sweep(const std::filesystem::path& dir, const std::string& drum,
                              const std::string& charge) {
  const std::string materials =
      std::string(SAGMILL_TEST_SOURCE_DATA) + "/materials/paper-table1.toml";
  io::write_file_atomically(dir / "materials.toml", io::read_file(materials));
  io::write_file_atomically(dir / "dem.toml",
                            "materials_file = \"materials.toml\"\n[drum]\ndiameter_m = 1.0\n"
                            "length_m = 0.3\n[drum.lifters]\ncount = 6\nheight_m = 0.05\n"
                            "top_width_m = 0.04\n" +
                                drum + "[charge]\nore_count = 100\nore_size_mm = 40.0\n" + charge);
  io::write_file_atomically(dir / "sweep.toml",
                            "[dem]\nconfig = \"dem.toml\"\n[sweep.sizes_mm]\nvalues = [40.0]\n"
                            "[sweep.numbers]\nvalues = [100]\n[sweep.speeds_rad_s]\n"
                            "values = [3.0, 3.5, 4.0]\n");
  return materials;
}

// The config hash covers what the runs read besides the configs: an edited materials file
// or drum mesh makes another sweep (a journal of the old one is then refused).
TEST(SweepPlan, TheConfigHashCoversTheMaterialsFileAndAnImportedMesh) {
  test::TempDir dir;
  dem::DrumParameters d;
  d.diameter_m = 1.0;
  d.length_m = 0.3;
  d.shell_segments = 48;
  d.axial_segments = 2;
  d.lifters.count = 6;
  d.lifters.height_m = 0.05;
  d.lifters.top_width_m = 0.04;
  const auto write_mesh = [&](double lifter_height) {
    d.lifters.height_m = lifter_height;
    dem::write_mesh(dir / "drum.stl", dem::generate_drum_mesh(d), dem::MeshFileFormat::stl_binary,
                    "test drum");
  };
  const std::string materials =
      write_small_sweep(dir.path(), "[drum.mesh]\nfile = \"drum.stl\"\n", "");
  write_mesh(0.05);
  const std::string h0 = read_sweep_config(dir / "sweep.toml").config_hash;
  EXPECT_EQ(read_sweep_config(dir / "sweep.toml").config_hash, h0);  // same inputs, same hash
  write_mesh(0.06);
  const std::string h1 = read_sweep_config(dir / "sweep.toml").config_hash;
  EXPECT_NE(h1, h0);
  io::write_file_atomically(dir / "materials.toml",
                            io::read_file(materials) + "\n# an edit that changes no value\n");
  EXPECT_NE(read_sweep_config(dir / "sweep.toml").config_hash, h1);
}

TEST(SweepPlan, ABaseChargeWithASizeDistributionIsRefused) {
  test::TempDir dir;
  (void)write_small_sweep(dir.path(), "", "ore_size_max_mm = 60.0\n");
  try {
    (void)read_sweep_config(dir / "sweep.toml");
    FAIL() << "a distributed base charge was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ore_size_max_mm gives the ore a size distribution, but "
                                         "the sweep's particle size is one size per case"),
              std::string::npos)
        << e.what();
  }
}

TEST(SweepStrategies, CoarseSpeedsAreAnEvenSubsetWithBothEnds) {
  std::vector<double> s;
  for (int k = 0; k <= 72; ++k)
    s.push_back(1.28 + 0.005 * k);
  const auto c = coarse_speeds(s, 0.04);
  EXPECT_EQ(c.front(), s.front());
  EXPECT_EQ(c.back(), s.back());
  EXPECT_EQ(c.size(), 10u);  // 0.36 / 0.04 = 9 steps
  for (std::size_t k = 1; k < c.size(); ++k)
    EXPECT_NEAR(c[k] - c[k - 1], 0.04, 0.0025 + 1e-12);
}

TEST(SweepStrategies, PoolingTwoWindowsIsTheirTimeWeightedMean) {
  SpeedPoint a, b;
  a.average_s = 1.0;
  a.nz = {10.0, 2.0};
  b.average_s = 3.0;
  b.nz = {14.0, 1.0};
  const SpeedPoint p = pool(a, b);
  EXPECT_DOUBLE_EQ(p.nz.mean, 13.0);
  EXPECT_DOUBLE_EQ(p.nz.err, std::sqrt(1.0 * 4.0 + 9.0 * 1.0) / 4.0);
  EXPECT_DOUBLE_EQ(p.average_s, 4.0);
}

// The ladder's warm-started NZ at each speed against independent runs (fill, spin-up,
// average) of the same case: they differ only by their sampling noise.
TEST(SweepStrategies, ALadderMatchesIndependentRunsWithinTheirErrors) {
  SweepConfig c = read_sweep_config(kSmall);
  c.speeds_rad_s = {3.0, 3.6, 4.2};
  c.ladder.spinup_s = 1.0;
  c.ladder.transient_s = 0.5;
  c.ladder.average_s = 1.5;
  c.protocol.min_settle_s = 1.0;  // the grid: the same spin-up, the same window
  c.protocol.average_s = 1.5;
  c.protocol.max_time_s = 2.5;
  const Case k = plan_cases(c)[3];
  c.strategy = "ladder";
  const CaseResult ladder = run_case(c, k);
  c.strategy = "grid";
  const CaseResult grid = run_case(c, k);
  ASSERT_EQ(ladder.points.size(), 3u) << ladder.reason;
  ASSERT_EQ(grid.points.size(), 3u) << grid.reason;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& a = ladder.points[i];
    const auto& b = grid.points[i];
    EXPECT_EQ(a.omega_rad_s, b.omega_rad_s);
    const double sigma = std::hypot(a.nz.err, b.nz.err);
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(std::abs(a.nz.mean - b.nz.mean), 3.0 * sigma + 0.5)
        << "omega " << a.omega_rad_s << ": ladder " << a.nz.mean << " ± " << a.nz.err
        << ", independent " << b.nz.mean << " ± " << b.nz.err;
    const double sp = std::hypot(a.power_w.err, b.power_w.err);
    EXPECT_LT(std::abs(a.power_w.mean - b.power_w.mean), 3.0 * sp + 0.05 * b.power_w.mean)
        << "omega " << a.omega_rad_s;
  }
  // The ladder spent less simulated time: one fill and one spin-up instead of three.
  EXPECT_LT(ladder.dem_seconds, grid.dem_seconds);
  EXPECT_EQ(ladder.strategy, "ladder");
}

TEST(SweepStrategies, ACaseThatCannotRunIsRecordedAsFailedWithItsReason) {
  SweepConfig c = read_sweep_config(kSmall);
  Case k = plan_cases(c)[0];
  k.number = 200000;  // cannot fit into the Φ1 × 0.3 m drum
  const CaseResult r = run_case(c, k);
  EXPECT_EQ(r.status, CaseStatus::failed);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.points.empty());
}

TEST(SweepStrategies, AStopRequestInterruptsTheCaseWithoutAResult) {
  const SweepConfig c = read_sweep_config(kSmall);
  const Case k = plan_cases(c)[0];
  int calls = 0;
  EXPECT_THROW(run_case(c, k, [&](double, double) { return ++calls > 5; }), CaseInterrupted);
}

}  // namespace
}  // namespace sagmill::sweep
