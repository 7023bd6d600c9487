// sag_theory: the paper's §2 ball-trajectory model for one speed or a speed table.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app_common.hpp"
#include "sagmill/analytic/ball_trajectory.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/analytic/theory_config.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"
#include "theory_json.hpp"

namespace {

using sagmill::InputError;
using sagmill::analytic::BallTrajectory;
using sagmill::app::to_json;

struct TheoryInputs {
  double radius_m = 3.0;
  double gravity_m_s2 = sagmill::analytic::kStandardGravity;
  double mass_kg = 1.0;
  std::vector<double> speeds_rad_s;
  std::string config_hash;
};

void print_table(const TheoryInputs& in, const std::vector<BallTrajectory>& rows) {
  const double omega_c = sagmill::analytic::critical_speed_rad_s(in.radius_m, in.gravity_m_s2);
  std::printf("%s\n", sagmill::io::provenance_comment("sag_theory", in.config_hash).c_str());
  std::printf("# drum radius R = %.4g m, g = %.6g m/s^2, ball mass %.4g kg\n", in.radius_m,
              in.gravity_m_s2, in.mass_kg);
  std::printf("# critical speed: %.4f rad/s = %.3f rpm (paper's 30/sqrt(R): %.3f rpm)\n", omega_c,
              omega_c * 60.0 / (2.0 * M_PI),
              sagmill::analytic::paper_critical_speed_rpm(in.radius_m));
  std::printf("# paper frame (Fig. 4): landing B relative to detachment A, x along the flight\n");
  std::printf("%9s %7s %6s %8s %8s %8s %7s %8s %9s %10s\n", "w[rad/s]", "rpm", "%crit", "alpha[°]",
              "xB[m]", "yB[m]", "H[m]", "t_fl[s]", "vB[m/s]", "E/m[J/kg]");
  for (const auto& t : rows) {
    std::printf("%9.4f %7.3f %6.1f %8.3f %8.4f %8.4f %7.4f %8.4f %9.4f %10.4f\n", t.omega_rad_s,
                t.omega_rad_s * 60.0 / (2.0 * M_PI), 100.0 * t.fraction_of_critical,
                t.detachment_angle_rad * 180.0 / M_PI, t.landing_from_a.x, t.landing_from_a.y,
                t.drop_height_m, t.flight_time_s, t.impact_speed_m_s, t.impact_energy_per_kg_J);
  }
}

int run(int argc, char** argv) {
  CLI::App app{
      "sag_theory: the paper's §2 ball-trajectory model (Eqs. 1-12), SI units.\n"
      "With no arguments: the paper's 6 m drum over its swept speed range.\n"
      "Exit codes: 0 done, 1 failed, 2 bad input or usage."};
  std::optional<double> radius, diameter, speed, from, to, step, mass, gravity;
  std::string config_path;
  bool json = false;
  bool version = false;
  app.add_option("--config", config_path, "TOML defaults (default: data/theory.toml)");
  app.add_option("--radius", radius, "drum radius R (m)");
  app.add_option("--diameter", diameter, "drum diameter (m); alternative to --radius")
      ->excludes("--radius");
  app.add_option("--speed", speed, "one drum speed (rad/s)");
  app.add_option("--from", from, "first speed of a table (rad/s)")->excludes("--speed");
  app.add_option("--to", to, "last speed of a table (rad/s)")->excludes("--speed");
  app.add_option("--step", step, "speed step of a table (rad/s)")->excludes("--speed");
  app.add_option("--mass", mass, "ball mass (kg); default from the config's ball");
  app.add_option("--gravity", gravity, "gravitational acceleration (m/s^2)");
  app.add_flag("--json", json, "print JSON instead of a text table");
  app.add_flag("--version", version, "print the version and exit");
  if (const auto code = sagmill::app::parse_command_line(app, argc, argv)) return *code;
  sagmill::app::exit_on_interrupt("sag_theory");
  if (version) {
    sagmill::app::print_version("sag_theory");
    return 0;
  }

  const auto cfg = sagmill::io::Config::load_file(config_path.empty()
                                                      ? sagmill::io::find_data_file("theory.toml")
                                                      : std::filesystem::path(config_path));
  const auto root = cfg.root();
  const auto tc = sagmill::analytic::read_theory_config(root);
  cfg.reject_unknown_keys();

  // Every option within the range the config's keys have (TheoryRanges).
  using R = sagmill::analytic::TheoryRanges;
  const auto check = [](const char* option, const std::optional<double>& v,
                        const sagmill::io::Range& range, double scale = 1.0) {
    if (v && !range.contains(*v * scale)) {
      sagmill::io::Range shown = range;
      shown.min /= scale;
      shown.max /= scale;
      throw InputError(std::string(option) + " " + sagmill::io::format_double(*v) + ": allowed " +
                       shown.describe());
    }
  };
  check("--radius", radius, R::diameter_m(), 2.0);
  check("--diameter", diameter, R::diameter_m());
  check("--speed", speed, R::speed_rad_s());
  check("--from", from, R::speed_rad_s());
  check("--to", to, R::speed_rad_s());
  check("--step", step, R::step_rad_s());
  check("--mass", mass, R::mass_kg());
  check("--gravity", gravity, R::gravity_m_s2());

  TheoryInputs in;
  in.radius_m = radius ? *radius : (diameter ? *diameter : tc.diameter_m) / 2.0;
  in.gravity_m_s2 = gravity.value_or(tc.gravity_m_s2);
  in.mass_kg = mass.value_or(tc.ball_density_kg_m3 * M_PI / 6.0 * tc.ball_diameter_m *
                             tc.ball_diameter_m * tc.ball_diameter_m);
  if (speed) {
    in.speeds_rad_s = {*speed};
  } else {
    const double lo = from.value_or(tc.min_rad_s), hi = to.value_or(tc.max_rad_s),
                 dw = step.value_or(tc.step_rad_s);
    if (!(dw > 0.0) || !std::isfinite(dw)) throw InputError("--step must be > 0");
    if (!(hi >= lo)) throw InputError("--to must be >= --from");
    const auto n = static_cast<long>(std::floor((hi - lo) / dw + 1e-9));
    if (n > 100000) throw InputError("the table would have more than 100000 rows");
    for (long i = 0; i <= n; ++i)
      in.speeds_rad_s.push_back(lo + static_cast<double>(i) * dw);
  }
  // The hash covers the config text and every effective input.
  char effective[256];
  std::snprintf(effective, sizeof effective, "|R=%.17g|g=%.17g|m=%.17g|n=%zu|w0=%.17g", in.radius_m,
                in.gravity_m_s2, in.mass_kg, in.speeds_rad_s.size(), in.speeds_rad_s.front());
  in.config_hash = sagmill::io::content_hash(cfg.text() + effective);

  std::vector<BallTrajectory> rows;
  for (const double w : in.speeds_rad_s) {
    rows.push_back(sagmill::analytic::ball_trajectory(in.radius_m, w, in.mass_kg, in.gravity_m_s2));
  }
  if (json) {
    const auto generator = sagmill::io::provenance_json("sag_theory", in.config_hash);
    nlohmann::json out;
    if (speed) {
      out = to_json(rows.front());
    } else {
      out["rows"] = nlohmann::json::array();
      for (const auto& t : rows)
        out["rows"].push_back(to_json(t));
    }
    out["generator"] = generator;
    std::cout << out.dump(2) << '\n';
  } else {
    print_table(in, rows);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sagmill::app::run_guarded("sag_theory", [&] { return run(argc, argv); });
}
