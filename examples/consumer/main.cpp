// sagmill as a library: the three stages of the toolkit called from an outside program
// through the installed public headers only.
//
//   (a) DEM: a short measurement of a small mill with the run protocol sag_dem uses;
//   (b) response surface: a quadratic fitted to a table, as sag_fit does;
//   (c) control: a shipped speed-control scenario, as sag_control runs it.
//
// Shipped data (materials, scenarios, models) is looked up by io::find_data_file, so set
// SAGMILL_DATA_DIR=<prefix>/share/sagmill/data when the program does not live in
// <prefix>/bin.
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>

#include "sagmill/control/metrics.hpp"
#include "sagmill/control/scenario.hpp"
#include "sagmill/control/simulation.hpp"
#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/rsm/design_data.hpp"
#include "sagmill/rsm/fit.hpp"
#include "sagmill/version.hpp"

namespace {

namespace dem = sagmill::dem;
namespace rsm = sagmill::rsm;
namespace ctl = sagmill::control;
namespace io = sagmill::io;

// (a) A Φ1 m × 0.3 m drum with 8 lifters and 150 ore of 40 mm: small enough to fill and
// turn for a couple of simulated seconds in a few seconds of wall time, large enough to
// lift a charge.
void dem_run() {
  dem::MillSpec spec;
  spec.drum.diameter_m = 1.0;
  spec.drum.length_m = 0.3;
  spec.drum.shell_segments = 96;  // a coarse mesh is plenty for 40 mm spheres
  spec.drum.axial_segments = 2;
  spec.drum.lifters.count = 8;
  spec.drum.lifters.height_m = 0.05;
  spec.drum.lifters.top_width_m = 0.05;
  spec.charge.ore_count = 150;
  spec.charge.ore_diameter_m = 0.04;
  spec.charge.seed = 7;  // same charge every run
  spec.charge.settle_max_time_s = 5.0;
  // The paper's Table 1 materials as shipped, the same file sag_dem uses by default.
  spec.materials = dem::load_materials(io::find_data_file("materials/paper-table1.toml"));
  // 3.5 rad/s is 79 % of this drum's critical speed √(g/R) = 4.43 rad/s: ore is thrown.
  spec.speed = dem::OmegaSchedule::constant(3.5);

  // A protocol far shorter than sag_dem's (40 s / 10 s): the steady-state test gets
  // 3 windows of 0.2 s, and a run that has not settled by 1.2 s averages its last
  // second anyway (result.steady says which).
  dem::RunProtocol protocol;
  protocol.max_time_s = 2.2;
  protocol.average_s = 1.0;
  protocol.sample_interval_s = 0.01;
  protocol.steady.window_s = 0.2;
  protocol.steady.windows = 3;
  protocol.steady.relative_tolerance = 0.15;

  // The probes take the drum's size from the mill; the defaults are sag_dem's zone.
  dem::MillRun run(spec, dem::ProbeSettings{}, protocol);
  run.fill();
  while (!run.advance_sample()) {
    // Between samples a caller may write VTK frames, checkpoints or progress.
  }
  const dem::MillRunResult r = run.result();
  std::printf("DEM: omega %.2f rad/s, %s, averaged %.2f-%.2f s (%zu samples)\n", r.omega_rad_s,
              r.steady ? "steady" : "not steady", r.average_start_s, r.average_end_s,
              r.average_samples);
  // Errors are batch-means standard errors: samples 10 ms apart are correlated.
  std::printf("DEM: NZ %.2f +- %.2f particles, power %.1f +- %.1f W\n", r.nz_all.mean,
              r.nz_all.standard_error, r.power_w.mean, r.power_w.standard_error);
}

// (b) The optimal speed as a function of ore size and count, fitted from a table. The
// table is synthetic (the paper's Eq. 13 plus a little deterministic "noise") on a
// face-centred design with replicated centre runs, so the fit has pure error to test
// lack of fit against. A real table would come from sag_sweep's optimal_speeds.csv.
void response_surface() {
  std::ostringstream csv;
  csv.precision(10);
  csv << "size_mm,number,v_op_rad_s\n";
  int run = 0;
  for (const double size : {50.0, 75.0, 100.0}) {
    for (const double number : {5000.0, 10000.0, 15000.0}) {
      const bool centre = size == 75.0 && number == 10000.0;
      for (int rep = 0; rep < (centre ? 4 : 1); ++rep, ++run) {
        const double eq13 = 1.52698 + 8.785e-6 * number + 3.25734e-4 * size +
                            2.2246e-8 * number * size - 3.79146e-10 * number * number +
                            1.69618e-7 * size * size;
        csv << size << ',' << number << ',' << eq13 + 0.002 * std::sin(7.0 * run) << '\n';
      }
    }
  }
  // Through the CSV reader on purpose: the same path (and checks) as a user's file.
  const rsm::DesignData data = rsm::design_from_table(io::parse_csv(csv.str(), "synthetic.csv"),
                                                      {"size_mm", "number"}, "v_op_rad_s");
  const rsm::ResponseSurfaceFit fit = rsm::fit_response_surface(data, rsm::ModelOrder::quadratic);

  std::printf("RSM: %zu runs, quadratic in actual units:\n", data.runs());
  for (const rsm::Coefficient& c : fit.actual)
    std::printf("RSM:   %-16s %+.6e\n", c.key.c_str(), c.estimate);
  std::printf("RSM: R^2 %.4f, adjusted R^2 %.4f\n", fit.stats.r2, fit.stats.adj_r2);
}

// (c) The paper's start-up case: from rest to gear ratio × V_op(90 mm, 7500), with the
// target taken from the shipped Eq. (13) model. Each controller the scenario lists is
// one closed-loop run, as `sag_control run` does it.
void control_scenario() {
  const ctl::Scenario sc = ctl::load_scenario(io::find_data_file("scenarios/paper-start.toml"));
  std::printf("control: %s, target %.3f rad/s\n", sc.name.c_str(), sc.target.target_speed_rad_s);
  for (const ctl::ControllerKind kind : sc.controllers) {
    const ctl::SimulationResult r = ctl::simulate(ctl::setup_for(sc, kind));
    const ctl::Metrics m = ctl::compute_metrics(r.series, sc.metrics);
    std::printf("control: %-12s settling time %.4f s, overshoot %.3f %%\n",
                ctl::to_string(kind).c_str(), m.settling_time_s, m.overshoot_pct);
  }
}

}  // namespace

int main() {
  std::printf("sagmill %s (%s)\n", sagmill::kVersion, sagmill::kGitRevision);
  try {
    dem_run();
    response_surface();
    control_scenario();
  } catch (const sagmill::InputError& e) {  // bad input: the user can fix it
    std::fprintf(stderr, "input error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // a run that could not go on
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
