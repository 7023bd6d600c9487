// scripts/pipeline.sh — the README's main job — end to end on a tiny config (the Φ1 m drum,
// a 3 × 3 sweep of nine speeds, two drive scenarios): every table and figure is written, the
// fitted model predicts the sweep's own optimal speeds within its residual standard
// deviation, and each control target is the gear ratio times the model's prediction at its
// case. A second run with the same inputs reuses the sweep's journal.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "sagmill/io/csv.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using sagmill::test::app_path;
using sagmill::test::run_command;
using sagmill::test::TempDir;

const std::string kSource = SAGMILL_TEST_SOURCE_DIR;
const std::string kData = SAGMILL_TEST_INTEGRATION_DATA;

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

double predict(const fs::path& model, double size_mm, double number) {
  const auto r = run_command(app_path("sag_fit") + " predict --model " + model.string() +
                             " --set size_mm=" + std::to_string(size_mm) +
                             ",number=" + std::to_string(number) + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  return j["value"].get<double>();
}

TEST(Pipeline, RunsEndToEndOnATinyConfigAndTiesTheStagesTogether) {
  TempDir dir;
  const fs::path out = dir / "out";
  const std::string env =
      "SAGMILL_BUILD_DIR=" + fs::path(app_path("sag_dem")).parent_path().parent_path().string() +
      " SAGMILL_OUT_DIR=" + out.string() + " SAGMILL_JOBS=2" + " SAGMILL_DEM_CONFIG=" + kSource +
      "/data/sag_dem/small-drum.toml" + " SAGMILL_DEM_ARGS='--max-time 1.5 --average 0.5'" +
      " SAGMILL_SWEEP_CONFIG=" + kData + "/pipeline-sweep.toml" + " SAGMILL_SCENARIOS='" + kData +
      "/pipeline-mill.toml " + kData + "/pipeline-paper.toml'";
  const auto r = run_command(env + " bash " + kSource + "/scripts/pipeline.sh");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (int stage = 1; stage <= 5; ++stage)
    EXPECT_NE(r.out.find("stage " + std::to_string(stage) + " took"), std::string::npos) << r.out;

  // Every table and figure.
  for (const char* f :
       {"index.html", "stage_times.tsv", "dem/summary.json", "sweep/optimal_speeds.csv",
        "sweep/nz_curves.csv", "sweep/fig7.png", "sweep/fig6-size40-number240.png",
        "fit/model.json", "fit/anova.txt", "fit/fitted-surface.png", "fit/fitted-contour.png",
        "fit/eq13-surface.png", "fit/eq13-contour.png", "control/fitted/tiny-mill_metrics.json",
        "control/fitted/tiny-mill_speed.png", "control/fitted/tiny-paper_speed.png",
        "control/eq13/tiny-mill_speed.png", "control/eq13/tiny-paper_metrics.json"}) {
    EXPECT_TRUE(fs::exists(out / f) && fs::file_size(out / f) > 0) << f;
  }
  const std::string page = read(out / "index.html");
  for (const char* link : {"sweep/fig7.png", "fit/fitted-contour.png", "dem/snapshot.png",
                           "control/fitted/tiny-mill_speed.png"}) {
    // The small drum config writes no snapshot PNG (png = false): the page says so.
    if (std::string(link) == "dem/snapshot.png") continue;
    EXPECT_NE(page.find(link), std::string::npos) << link;
  }

  // The fitted model predicts the sweep's own optimal speeds within its residual SD.
  const auto model = nlohmann::json::parse(read(out / "fit/model.json"));
  const auto table = sagmill::io::read_csv(out / "sweep/optimal_speeds.csv");
  double sum_sq = 0.0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    if (table.rows[i][table.column("status")] != "ok") continue;
    const double size = table.number(i, table.column("size_mm"));
    const double number = table.number(i, table.column("number"));
    const double v = table.number(i, table.column("optimal_speed_rad_s"));
    const double p = predict(out / "fit/model.json", size, number);
    sum_sq += (p - v) * (p - v);
    ++used;
  }
  ASSERT_GE(used, 7u) << "too few optima for a quadratic with a residual";
  // Least squares: the RMS of the residuals is sd × √((n − p)/n) ≤ sd (the residual
  // standard deviation); a model that is not the fit of this table breaks it.
  const double sd = model["std_dev"].get<double>();
  EXPECT_LE(std::sqrt(sum_sq / static_cast<double>(used)), sd * (1.0 + 1e-9));
  EXPECT_EQ(model["n"].get<std::size_t>(), used);

  // Each control target is the gear ratio times the model's prediction at its case.
  for (const char* name : {"tiny-mill", "tiny-paper"}) {
    const auto m = nlohmann::json::parse(
        read(out / "control" / "fitted" / (std::string(name) + "_metrics.json")));
    const auto& t = m["scenario"]["target"];
    const double expected =
        t["gear_ratio"].get<double>() *
        predict(out / "fit/model.json", t["size_mm"].get<double>(), t["number"].get<double>());
    EXPECT_NEAR(t["target_speed_rad_s"].get<double>(), expected, 1e-9 * expected) << name;
    for (const auto& run : m["runs"])
      EXPECT_NEAR(run["target_speed_rad_s"].get<double>(), expected, 1e-9 * expected) << name;
  }

  // A second run reuses the DEM run and the sweep's journal.
  const auto again = run_command(env + " bash " + kSource + "/scripts/pipeline.sh");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("reused: "), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("9 were already done"), std::string::npos) << again.out;
}

}  // namespace
