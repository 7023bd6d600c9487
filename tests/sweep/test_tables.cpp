#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/sweep/tables.hpp"
#include "sample_results.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::sweep;
using sagmill::io::parse_csv;
using sagmill::sweep::test::edge_result;
using sagmill::sweep::test::failed_result;
using sagmill::sweep::test::sample_result;

const std::string kHash = "fnv1a64:00000000deadbeef";

std::vector<CaseResult> sweep_results() {
  std::vector<CaseResult> r;
  for (std::size_t i = 0; i < 9; ++i) {
    if (i == 4) {
      r.push_back(edge_result(i));
    } else if (i == 7) {
      r.push_back(failed_result(i));
    } else {
      r.push_back(sample_result(i, 5 + i % 3, 3 + i % 2));  // bin counts differ: 3 or 4
    }
  }
  return r;
}

TEST(Tables, SameBytesWhateverTheRecordingOrderAndRun) {
  const auto results = sweep_results();
  const std::string speeds = optimal_speeds_csv(results, kHash);
  const std::string curves = nz_curves_csv(results, kHash);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    auto shuffled = results;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (auto& r : shuffled) {  // another run: other wall times and thread counts
      r.wall_s = 1000.0 + 17.0 * trial;
      r.threads = 1 + trial;
    }
    EXPECT_EQ(optimal_speeds_csv(shuffled, kHash), speeds);
    EXPECT_EQ(nz_curves_csv(shuffled, kHash), curves);
  }
}

TEST(Tables, NoWallTimeOrThreads) {
  auto results = sweep_results();
  for (auto& r : results) {
    r.wall_s = 98765.4321;
    r.threads = 977;
  }
  for (const std::string& text :
       {optimal_speeds_csv(results, kHash), nz_curves_csv(results, kHash)}) {
    EXPECT_EQ(text.find("98765"), std::string::npos);
    EXPECT_EQ(text.find("977"), std::string::npos);
    EXPECT_EQ(text.find("wall"), std::string::npos);
    EXPECT_EQ(text.find("thread"), std::string::npos);
  }
}

TEST(Tables, OptimalSpeedsColumnsAndValues) {
  const auto results = sweep_results();
  const std::string text = optimal_speeds_csv(results, kHash);
  EXPECT_EQ(text.rfind(sagmill::io::provenance_comment("sag_sweep", kHash) + "\n", 0), 0u);
  const auto t = parse_csv(text, "optimal_speeds.csv");
  for (const char* c :
       {"size_mm", "number", "optimal_speed_rad_s", "optimal_speed_err_rad_s", "nz_max",
        "nz_max_err", "power_kw", "power_kw_err", "torque_kn_m", "status", "speeds_run",
        "dem_seconds", "full_drum_factor", "power_full_kw", "nz_max_full"})
    EXPECT_TRUE(t.has_column(c)) << c;
  EXPECT_EQ(t.header, optimal_speeds_columns());
  ASSERT_EQ(t.rows.size(), 9u);
  const auto col = [&](const char* name) { return t.column(name); };
  for (std::size_t i = 0; i < 9; ++i) {
    const CaseResult& r = results[i];
    EXPECT_EQ(t.rows[i][col("index")], std::to_string(i));
    EXPECT_EQ(t.number(i, col("size_mm")), r.c.size_mm);
    EXPECT_EQ(t.rows[i][col("number")], std::to_string(r.c.number));
    EXPECT_EQ(t.rows[i][col("status")], to_string(r.status));
    EXPECT_EQ(t.number(i, col("speeds_run")), static_cast<double>(r.points.size()));
    EXPECT_EQ(t.number(i, col("dem_seconds")), r.dem_seconds);
    if (r.status != CaseStatus::ok) {
      for (const char* c : {"optimal_speed_rad_s", "optimal_speed_err_rad_s", "nz_max", "power_kw",
                            "torque_kn_m", "power_full_kw", "nz_max_full"})
        EXPECT_EQ(t.rows[i][col(c)], "") << i << " " << c;
      EXPECT_FALSE(t.rows[i][col("reason")].empty());
      continue;
    }
    EXPECT_EQ(t.number(i, col("optimal_speed_rad_s")), r.optimum.omega_rad_s);  // exact
    EXPECT_EQ(t.number(i, col("optimal_speed_err_rad_s")), r.optimum.omega_err_rad_s);
    EXPECT_EQ(t.number(i, col("nz_max")), r.optimum.nz_max);
    EXPECT_EQ(t.number(i, col("power_kw")), r.power_at_optimum_w.mean / 1000.0);
    EXPECT_EQ(t.number(i, col("torque_kn_m")), r.torque_at_optimum_n_m.mean / 1000.0);
    EXPECT_EQ(t.number(i, col("power_full_kw")),
              r.power_at_optimum_w.mean / 1000.0 * r.full_drum_factor);
    EXPECT_EQ(t.number(i, col("nz_max_full")), r.optimum.nz_max * r.full_drum_factor);
    EXPECT_EQ(t.number(i, col("full_drum_factor")), r.full_drum_factor);
  }
  // The failed case's two-line reason stays in one row (the reader is line based).
  EXPECT_EQ(t.rows[7][col("reason")], "unstable step, at t = 3.2 s particle 17 left the drum");
  EXPECT_EQ(t.number(4, col("argmax_omega_rad_s")), results[4].points.back().omega_rad_s);
  // The largest share of the zone's count in contact, over the case's speeds.
  for (std::size_t i = 0; i < 9; ++i) {
    double expected = 0.0;
    for (const auto& p : results[i].points)
      if (p.nz.mean > 0.0) expected = std::max(expected, 1.0 - p.nz_free.mean / p.nz.mean);
    if (results[i].points.empty()) {
      EXPECT_EQ(t.rows[i][col("nz_in_contact_max")], "");
    } else {
      EXPECT_EQ(t.number(i, col("nz_in_contact_max")), expected) << i;
    }
  }
}

TEST(Tables, NzCurvesOneRowPerSpeedWithAllBins) {
  const auto results = sweep_results();
  const auto t = parse_csv(nz_curves_csv(results, kHash), "nz_curves.csv");
  std::size_t rows = 0;
  for (const auto& r : results)
    rows += r.points.size();
  ASSERT_EQ(t.rows.size(), rows);
  for (const char* c :
       {"size_mm", "number", "omega_rad_s", "nz", "nz_err", "nz_free", "nz_free_err", "power_kw",
        "power_kw_err", "torque_kn_m", "torque_kn_m_err", "steady", "settle_s", "average_s",
        "nz_bin_0", "nz_bin_3", "nz_bin_0_err", "nz_bin_3_err"})
    EXPECT_TRUE(t.has_column(c)) << c;
  EXPECT_FALSE(t.has_column("nz_bin_4"));  // B = 4, the largest bin count

  std::size_t row = 0;
  for (const auto& r : results) {  // already in plan order, points by speed
    for (const auto& p : r.points) {
      EXPECT_EQ(t.number(row, t.column("size_mm")), r.c.size_mm);
      EXPECT_EQ(t.number(row, t.column("omega_rad_s")), p.omega_rad_s);
      EXPECT_EQ(t.number(row, t.column("nz")), p.nz.mean);
      EXPECT_EQ(t.number(row, t.column("nz_free_err")), p.nz_free.err);
      EXPECT_EQ(t.number(row, t.column("power_kw")), p.power_w.mean / 1000.0);
      EXPECT_EQ(t.number(row, t.column("torque_kn_m_err")), p.torque_n_m.err / 1000.0);
      // The full drum's equivalents (a slice × full_drum_factor), as optimal_speeds.csv.
      const double f = r.full_drum_factor;
      EXPECT_EQ(t.number(row, t.column("full_drum_factor")), f);
      EXPECT_EQ(t.number(row, t.column("torque_full_kn_m")), p.torque_n_m.mean / 1000.0 * f);
      EXPECT_EQ(t.number(row, t.column("torque_full_kn_m_err")), p.torque_n_m.err / 1000.0 * f);
      EXPECT_EQ(t.number(row, t.column("power_full_kw")), p.power_w.mean / 1000.0 * f);
      EXPECT_EQ(t.number(row, t.column("power_full_kw_err")), p.power_w.err / 1000.0 * f);
      EXPECT_EQ(t.number(row, t.column("nz_full")), p.nz.mean * f);
      EXPECT_EQ(t.number(row, t.column("nz_full_err")), p.nz.err * f);
      EXPECT_EQ(t.rows[row][t.column("steady")], p.steady ? "1" : "0");
      EXPECT_EQ(t.number(row, t.column("nz_bin_2")), p.nz_bins[2].mean);
      EXPECT_EQ(t.number(row, t.column("nz_bin_2_err")), p.nz_bins[2].err);
      if (p.nz_bins.size() == 3) {
        EXPECT_EQ(t.rows[row][t.column("nz_bin_3")], "");
        EXPECT_EQ(t.rows[row][t.column("nz_bin_3_err")], "");
      }
      ++row;
    }
  }
}

TEST(Tables, PointsAreWrittenInSpeedOrder) {
  std::vector<CaseResult> results = {sample_result(0)};
  auto reversed = results;
  std::reverse(reversed[0].points.begin(), reversed[0].points.end());
  EXPECT_EQ(nz_curves_csv(reversed, kHash), nz_curves_csv(results, kHash));
}

TEST(Tables, WriteSweepTablesWritesBothFiles) {
  sagmill::test::TempDir dir;
  const auto results = sweep_results();
  write_sweep_tables(dir / "out", results, kHash);
  EXPECT_EQ(sagmill::io::read_file(dir / "out" / kOptimalSpeedsFile),
            optimal_speeds_csv(results, kHash));
  EXPECT_EQ(sagmill::io::read_file(dir / "out" / kNzCurvesFile), nz_curves_csv(results, kHash));
}

TEST(Tables, EmptySweepHasHeadersOnly) {
  const auto t = parse_csv(optimal_speeds_csv({}, kHash), "x");
  EXPECT_TRUE(t.rows.empty());
  EXPECT_TRUE(parse_csv(nz_curves_csv({}, kHash), "y").rows.empty());
}

}  // namespace
