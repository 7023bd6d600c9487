// sag_sweep: the cross-over test — DEM runs over particle size, number and drum speed, and
// the optimal speed (maximum NZ) of each case — from one machine to an HPC cluster.
//   sag_sweep plan CONFIG [--strategy S] [--measure-s T]
//   sag_sweep run CONFIG --out DIR [--shard i/n] [--mpi] [--strategy S] [--threads N]
//   sag_sweep status DIR
//   sag_sweep merge DIR... --out DIR
//   sag_sweep report DIR
// docs/sweep.md is the user guide, docs/hpc.md the cluster guide.
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app_common.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/output_folder.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/sweep/case_json.hpp"
#include "sagmill/sweep/journal.hpp"
#include "sagmill/sweep/merge.hpp"
#include "sagmill/sweep/run_case.hpp"
#include "sagmill/sweep/sweep_config.hpp"
#include "sagmill/sweep/sweep_runner.hpp"
#include "sagmill/sweep/tables.hpp"

#include "sweep_session.hpp"

namespace {

namespace dem = sagmill::dem;
namespace io = sagmill::io;
namespace sw = sagmill::sweep;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using sagmill::InputError;
using namespace sagmill::app::sweep_session;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) {
  g_signal = s;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string hms(double s) {
  char b[32];
  const long t = std::lround(std::max(0.0, s));
  std::snprintf(b, sizeof b, "%ldh%02ldm%02lds", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

// --- plan -------------------------------------------------------------------------------------

/// Simulated seconds a case needs by the strategy (upper bounds where the steady-state
/// test may end a run early), and the number of DEM runs.
struct CaseBudget {
  double dem_seconds = 0.0;
  std::size_t runs = 0;
  std::size_t speeds = 0;
};

CaseBudget budget(const sw::SweepConfig& c, double fill_s) {
  CaseBudget b;
  const std::size_t n = c.speeds_rad_s.size();
  if (c.strategy == "grid") {
    b.runs = n;
    b.speeds = n;
    b.dem_seconds = static_cast<double>(n) * (fill_s + c.protocol.max_time_s);
  } else if (c.strategy == "ladder") {
    b.runs = 1;
    b.speeds = n;
    b.dem_seconds = fill_s + c.ladder.spinup_s - c.ladder.transient_s +
                    static_cast<double>(n) * (c.ladder.transient_s + c.ladder.average_s);
  } else {
    const auto& s = c.search;
    const std::size_t coarse = sw::coarse_speeds(c.speeds_rad_s, s.coarse_step_rad_s).size();
    const double spacing =
        (c.speeds_rad_s.back() - c.speeds_rad_s.front()) / static_cast<double>(n - 1);
    const long step = std::max(1L, std::lround(s.refine_step_rad_s / spacing));
    const long half = std::max(step, std::lround(s.refine_half_width_rad_s / spacing));
    const std::size_t refine = static_cast<std::size_t>(2 * (half / step) + 1);
    b.runs = 1;
    b.speeds = coarse + refine;
    b.dem_seconds =
        fill_s + c.protocol.max_time_s +
        static_cast<double>(coarse - 1) * (s.transient_s + s.coarse_average_s) +
        static_cast<double>(s.max_rounds * refine) * (s.transient_s + s.refine_average_s);
  }
  return b;
}

/// A short measured run of a case: fill, then `seconds` of rotation at the middle speed.
struct Measured {
  double fill_s = 0.0;  ///< simulated fill time
  double time_step_s = 0.0;
  std::size_t particles = 0;
  double particle_steps_per_s = 0.0;  ///< on this process's threads, rotation only
};

Measured measure_case(const sw::SweepConfig& c, const sw::Case& k, double seconds) {
  const double omega = c.speeds_rad_s[c.speeds_rad_s.size() / 2];
  dem::RunProtocol p = c.protocol;
  p.max_time_s = seconds;
  p.average_s = std::min(p.average_s, seconds);
  p.min_settle_s = 0.0;
  dem::MillRun run(sw::case_mill(c, k, omega), sw::case_probes(c, k), p);
  run.fill();
  const auto t0 = Clock::now();
  const auto s0 = run.mill().simulation().step_count();
  while (!run.advance_sample()) {
  }
  const double wall = seconds_since(t0);
  Measured m;
  m.fill_s = run.mill().fill_report().settle_time_s;
  m.time_step_s = run.mill().simulation().time_step();
  m.particles = run.mill().fill_report().inserted;
  m.particle_steps_per_s = static_cast<double>(m.particles) *
                           static_cast<double>(run.mill().simulation().step_count() - s0) / wall;
  return m;
}

int cmd_plan(const std::string& config, const std::string& strategy, double measure_s,
             std::size_t jobs, bool json_out) {
  const sw::SweepConfig c = sw::read_sweep_config(config, strategy);
  const auto cases = sw::plan_cases(c);
  // Measure the two ends of the grid (smallest and largest charge); interpolate the rest
  // by particle count and time step, which set the cost of a step.
  const sw::Case& small = cases.front();
  const sw::Case& large = cases.back();
  // Measured as one job of `run --jobs J` runs: on its share of the threads.
  const int threads = omp_get_max_threads();
  const int per_job = std::max(1, threads / static_cast<int>(jobs));
  omp_set_num_threads(per_job);
  std::fprintf(stderr,
               "sag_sweep plan: measuring %g s of rotation of two cases on %d thread(s) ...\n",
               measure_s, per_job);
  const Measured ms = measure_case(c, small, measure_s);
  const Measured ml = measure_case(c, large, measure_s);
  double dem_total = 0.0, core_hours = 0.0, wall_total = 0.0;
  std::size_t runs = 0, speeds = 0;
  for (const auto& k : cases) {
    // Cost ∝ particles × steps; steps = DEM seconds / time step (Rayleigh time ∝ size).
    const double frac = cases.size() > 1
                            ? static_cast<double>(k.index) / static_cast<double>(cases.size() - 1)
                            : 0.0;
    const double fill_s = ms.fill_s + frac * (ml.fill_s - ms.fill_s);
    const CaseBudget b = budget(c, fill_s);
    const double size_ratio = k.size_mm / small.size_mm;
    const double dt = ms.time_step_s * size_ratio;
    const double particles = static_cast<double>(ms.particles) * static_cast<double>(k.number) /
                             static_cast<double>(small.number);
    // The rate by particle count, between the two measured charges.
    const double span = static_cast<double>(ml.particles) - static_cast<double>(ms.particles);
    const double w = span > 0.0 ? (particles - static_cast<double>(ms.particles)) / span : 0.0;
    const double rate =
        ms.particle_steps_per_s + w * (ml.particle_steps_per_s - ms.particle_steps_per_s);
    const double wall = particles * (b.dem_seconds / dt) / rate;
    dem_total += b.dem_seconds;
    wall_total += wall / static_cast<double>(jobs);  // jobs run side by side
    core_hours += wall * per_job / 3600.0;
    runs += b.runs;
    speeds += b.speeds;
  }
  nlohmann::json j = {
      {"generator", io::provenance_json(kTool, c.config_hash)},
      {"config", c.source},
      {"strategy", c.strategy},
      {"cases", cases.size()},
      {"sizes_mm", c.sizes_mm},
      {"numbers", c.numbers},
      {"speeds", c.speeds_rad_s.size()},
      {"dem_runs", runs},
      {"speed_points", speeds},
      {"dem_seconds", dem_total},
      {"threads", threads},
      {"jobs", jobs},
      {"threads_per_job", per_job},
      {"estimated_wall_s", wall_total},
      {"estimated_core_hours", core_hours},
      {"measured",
       {{"smallest_case", small.key()},
        {"largest_case", large.key()},
        {"particles", {ms.particles, ml.particles}},
        {"time_step_s", {ms.time_step_s, ml.time_step_s}},
        {"fill_s", {ms.fill_s, ml.fill_s}},
        {"particle_steps_per_s", {ms.particle_steps_per_s, ml.particle_steps_per_s}}}},
      {"note",
       "dem_seconds is an upper bound (grid and the first ladder speed stop early once steady); "
       "wall and core-hours scale the measured particle-steps/s of the smallest and largest "
       "case by particle count and time step"}};
  if (json_out) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s\n", j["generator"].dump().c_str());
  std::printf("sweep %s, strategy %s: %zu cases (%zu sizes x %zu numbers), %zu speeds\n",
              c.source.c_str(), c.strategy.c_str(), cases.size(), c.sizes_mm.size(),
              c.numbers.size(), c.speeds_rad_s.size());
  std::printf("DEM runs %zu, speed points %zu, simulated time <= %.0f s (%.1f s per case)\n", runs,
              speeds, dem_total, dem_total / static_cast<double>(cases.size()));
  std::printf(
      "measured: %zu particles %.3g particle-steps/s (%s), %zu particles %.3g (%s), %d "
      "thread(s) per job\n",
      ms.particles, ms.particle_steps_per_s, small.key().c_str(), ml.particles,
      ml.particle_steps_per_s, large.key().c_str(), per_job);
  std::printf("estimate: wall %s on this machine (%zu job(s) x %d thread(s)), %.2f core-hours\n",
              hms(wall_total).c_str(), jobs, per_job, core_hours);
  return 0;
}

// --- run --------------------------------------------------------------------------------------

void catch_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

int cmd_run(const std::string& config, const std::string& out_arg,
            const std::optional<std::string>& shard_text, const std::string& strategy, bool mpi,
            std::size_t jobs, bool quiet, bool plots, sw::MpiSession& session) {
  const sw::SweepConfig c = sw::read_sweep_config(config, strategy);  // all checked first
  std::optional<sw::Shard> shard;
  if (shard_text) shard = sw::Shard::parse(*shard_text);
  if (shard && mpi) throw InputError("--shard and --mpi: choose one way to distribute");
  if (mpi && jobs > 1) throw InputError("--jobs and --mpi: with MPI, run one rank per job");
  const auto all = sw::plan_cases(c);
  const auto cases = shard ? sw::select_shard(all, *shard) : all;
  const fs::path out(out_arg);
  const bool root = session.rank() == 0;
  // The folder policy (sweep_session::open_folder), on the rank that writes.
  std::optional<io::OutputFolder> folder;
  if (root) open_folder(folder, out, c, shard);
  quiet = quiet || !isatty(fileno(stderr)) || !root;
  catch_signals();

  std::optional<sw::Journal> journal;
  if (root) {
    io::write_file_atomically(out / kPlanName, plan_json(c, cases, shard).dump(2) + "\n");
    journal.emplace(sw::Journal::open(out / kJournalName, c.config_hash));
    if (journal->dropped_bytes() > 0 && !quiet) {
      std::fprintf(stderr, "sag_sweep: dropped a torn last journal line (%zu bytes)\n",
                   journal->dropped_bytes());
    }
  }
  const auto t0 = Clock::now();
  auto last_print = Clock::now() - std::chrono::seconds(1);
  std::size_t done_now = 0;
  double dem_now = 0.0;
  sw::RunnerEvents ev;
  ev.stop_requested = [] { return g_signal != 0; };
  ev.recorded = [&](const sw::CaseResult& r, std::size_t done, std::size_t total) {
    ++done_now;
    dem_now += r.dem_seconds;
    if (quiet) return;
    const double el = seconds_since(t0);
    const double eta = el / static_cast<double>(done_now) * static_cast<double>(total - done);
    std::fprintf(
        stderr, "\rsag_sweep: %zu/%zu cases  last %s: %s%s  ETA %s        \n", done, total,
        r.c.key().c_str(), sw::to_string(r.status),
        r.status == sw::CaseStatus::ok
            ? (" " + io::format_double(std::round(r.optimum.omega_rad_s * 1e4) / 1e4) + " rad/s")
                  .c_str()
            : "",
        hms(eta).c_str());
  };
  ev.sampling = [&](const sw::Case& k, double omega, double dem_seconds) {
    if (quiet) return;
    const auto now = Clock::now();
    if (now - last_print < std::chrono::milliseconds(250)) return;
    last_print = now;
    std::fprintf(stderr, "\rsag_sweep: case %s  omega %.3f rad/s  t %.1f s  wall %s   ",
                 k.key().c_str(), omega, dem_seconds, hms(seconds_since(t0)).c_str());
    std::fflush(stderr);
  };
  sw::RunnerSummary s;
  if (mpi) {
    s = sw::run_cases_mpi(c, cases, journal ? &*journal : nullptr, ev);
  } else {
    s = sw::run_cases(c, cases, *journal, ev, jobs);
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!root) return s.interrupted ? sagmill::app::kInterrupted : 0;
  if (!quiet) std::fprintf(stderr, "\n");
  // Only the cases of this plan go into the tables (a journal holds nothing else).
  write_outputs(out, journal->cases(), c.config_hash, cases.size(), c.strategy,
                plots && !s.interrupted);
  const auto totals = totals_json(journal->cases(), cases.size());
  std::printf(
      "sag_sweep: %s%zu of %zu cases recorded (%zu ok, %zu edge, %zu failed; %zu were "
      "already done); %.0f DEM-seconds, wall %s this run; outputs in %s\n",
      shard ? ("shard " + shard->str() + ": ").c_str() : "", totals["recorded"].get<std::size_t>(),
      cases.size(), totals["ok"].get<std::size_t>(), totals["edge"].get<std::size_t>(),
      totals["failed"].get<std::size_t>(), s.already_done, dem_now, hms(seconds_since(t0)).c_str(),
      out.string().c_str());
  if (mpi) {
    std::printf(
        "sag_sweep: %d MPI ranks; %zu of the %zu cases run now came from ranks other than 0\n",
        session.size(), s.from_other_ranks, s.run);
  }
  if (s.interrupted) {
    std::fprintf(stderr,
                 "sag_sweep: interrupted by signal %d; finished cases are in %s; continue with "
                 "the same command\n",
                 static_cast<int>(g_signal), (out / kJournalName).string().c_str());
    return sagmill::app::kInterrupted;
  }
  return 0;
}

// --- status, merge, report --------------------------------------------------------------------

int cmd_status(const std::string& dir, bool json_out) {
  const nlohmann::json j = status_json(dir);
  const auto& totals = j["totals"];
  const auto& failed = j["failed"];
  const auto& edge = j["edge"];
  const auto& plan = j;  // config_hash, strategy and shard, as the plan has them
  if (json_out) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf(
      "%s: %s, strategy %s%s\n", dir.c_str(), plan["config_hash"].get<std::string>().c_str(),
      plan["strategy"].get<std::string>().c_str(),
      plan["shard"].is_null() ? "" : (", shard " + plan["shard"].get<std::string>()).c_str());
  std::printf(
      "done %zu of %zu (ok %zu, edge %zu, failed %zu), left %zu; %.0f DEM-seconds, %.3f "
      "core-hours so far\n",
      totals["recorded"].get<std::size_t>(), totals["planned"].get<std::size_t>(),
      totals["ok"].get<std::size_t>(), totals["edge"].get<std::size_t>(),
      totals["failed"].get<std::size_t>(), totals["left"].get<std::size_t>(),
      totals["dem_seconds"].get<double>(), totals["core_hours"].get<double>());
  for (const auto& f : failed)
    std::printf("failed %s: %s\n", f["case"].get<std::string>().c_str(),
                f["reason"].get<std::string>().c_str());
  for (const auto& f : edge)
    std::printf("edge %s: %s\n", f["case"].get<std::string>().c_str(),
                f["reason"].get<std::string>().c_str());
  return 0;
}

int cmd_merge(const std::vector<std::string>& dirs, const std::string& out_arg, bool plots) {
  std::vector<fs::path> journals;
  std::vector<nlohmann::json> plans;
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& d : dirs) {
    plans.push_back(read_plan(d));
    for (const auto& k : plans.back()["cases"])
      keys.push_back(k);
    journals.push_back(fs::path(d) / kJournalName);
  }
  const nlohmann::json& first_plan = plans.front();
  const sw::MergedSweep m = sw::merge_journals(journals);  // refuses mixed configs
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    if (plans[k]["config_hash"] != m.config_hash) {
      throw InputError(dirs[k] + ": its plan's config hash differs from its journal's");
    }
  }
  const fs::path out(out_arg);
  for (const auto& d : dirs) {
    std::error_code ec;
    if (fs::equivalent(d, out, ec)) throw InputError("--out " + out_arg + " is one of the inputs");
  }
  check_out_dir(out, m.config_hash);
  if (fs::exists(out / kJournalName)) {
    throw InputError("--out " + out_arg + " already holds a journal; merge into a new folder");
  }
  io::OutputFolder folder(out, {"--out", kSweepOutputs, false, "", ""});
  folder.prepare();  // a new folder (or one without sweep outputs), writable
  const sagmill::app::DeferInterrupts whole;  // a merged folder is written whole, or not
  // The merged plan: the union of the shards' cases, in plan order.
  std::vector<std::string> sorted;
  for (const auto& k : keys)
    sorted.push_back(k.get<std::string>());
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  nlohmann::json plan = first_plan;
  plan["generator"] = io::provenance_json(kTool, m.config_hash);
  plan["shard"] = nullptr;
  plan["merged_from"] = dirs;
  plan["cases"] = sorted;
  io::write_file_atomically(out / kPlanName, plan.dump(2) + "\n");
  sw::Journal j = sw::Journal::open(out / kJournalName, m.config_hash);
  for (const auto& r : m.cases)
    j.append(r);
  write_outputs(out, j.cases(), m.config_hash, sorted.size(), plan["strategy"], plots);
  std::printf("sag_sweep merge: %zu cases from %zu folders into %s\n", m.cases.size(), dirs.size(),
              out_arg.c_str());
  return 0;
}

int cmd_report(const std::string& dir, bool plots) {
  const auto plan = read_plan(dir);
  const auto cases = sw::Journal::read(fs::path(dir) / kJournalName, plan["config_hash"]);
  const sagmill::app::DeferInterrupts whole;  // the tables are written whole, or not
  write_outputs(dir, cases, plan["config_hash"], plan["cases"].size(), plan["strategy"], plots);
  std::printf("sag_sweep report: %zu cases, tables%s in %s\n", cases.size(),
              plots ? " and plots" : "", dir.c_str());
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sag_sweep: the cross-over test (DEM runs over size, number and speed) and the "
      "optimal speed of each case; shards and MPI for clusters, resumable.\n"
      "Exit codes: 0 done, 1 failed, 2 bad input or usage, 3 interrupted (run it again)."};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "print the version and exit");
  std::string config, out, strategy;
  std::optional<std::string> shard;
  std::optional<int> threads;
  bool quiet = false, mpi = false, json_out = false, no_plots = false;
  double measure_s = 1.0;
  std::size_t jobs = 1;
  std::vector<std::string> dirs;

  auto* plan_cmd = app.add_subcommand("plan", "count runs and DEM-seconds, estimate core-hours");
  plan_cmd->add_option("config", config, "sweep config TOML")->required();
  plan_cmd->add_option("--strategy", strategy, "grid | ladder | search (overrides [sweep])");
  plan_cmd->add_option("--measure-s", measure_s, "simulated seconds of the measured runs")
      ->check(CLI::Range(0.05, 60.0));
  plan_cmd->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  plan_cmd->add_option("--jobs", jobs, "cases at a time, as for run --jobs")
      ->check(CLI::Range(1, 1024));
  plan_cmd->add_flag("--json", json_out, "JSON output");

  auto* run_cmd = app.add_subcommand("run", "run the cases (resumes a folder's journal)");
  run_cmd->add_option("config", config, "sweep config TOML")->required();
  run_cmd->add_option("--out", out, "output folder")->required();
  run_cmd->add_option("--shard", shard, "i/n: this process runs shard i of n (array jobs)");
  run_cmd->add_flag("--mpi", mpi, "distribute over MPI ranks (mpirun -np N sag_sweep run --mpi)");
  run_cmd->add_option("--strategy", strategy, "grid | ladder | search (overrides [sweep])");
  run_cmd->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  run_cmd->add_option("--jobs", jobs, "cases at a time in this process (threads shared out)")
      ->check(CLI::Range(1, 1024));
  run_cmd->add_flag("--quiet", quiet, "no progress line");
  run_cmd->add_flag("--no-plots", no_plots, "tables only");

  auto* status_cmd = app.add_subcommand("status", "what is done, failed and left");
  status_cmd->add_option("dir", out, "output folder of a run")->required();
  status_cmd->add_flag("--json", json_out, "JSON output");

  auto* merge_cmd = app.add_subcommand("merge", "join shard folders into one");
  merge_cmd->add_option("dirs", dirs, "shard output folders")->required();
  merge_cmd->add_option("--out", out, "merged output folder")->required();
  merge_cmd->add_flag("--no-plots", no_plots, "tables only");

  auto* report_cmd = app.add_subcommand("report", "write the tables and plots of a folder again");
  report_cmd->add_option("dir", out, "output folder of a run")->required();
  report_cmd->add_flag("--no-plots", no_plots, "tables only");

  // MPI must be initialised before anything else parses argv (mpirun may add arguments).
  bool want_mpi = false;
  for (int k = 1; k < argc; ++k)
    want_mpi = want_mpi || std::string(argv[k]) == "--mpi";
  sw::MpiSession session(argc, argv, want_mpi);
  if (const auto code = sagmill::app::parse_command_line(app, argc, argv)) return *code;
  // plan, status, merge and report stop at once on a signal (exit code 3; merge and report
  // finish their writes first); run catches it and keeps every finished case (catch_signals).
  sagmill::app::exit_on_interrupt(kTool);
  if (version) {
    sagmill::app::print_version(kTool);
    return sagmill::app::kOk;
  }
  if (app.get_subcommands().empty()) {
    std::cerr << app.help();
    return sagmill::app::kBadInput;
  }
  if (threads) omp_set_num_threads(*threads);
  if (*plan_cmd) return cmd_plan(config, strategy, measure_s, jobs, json_out);
  if (*run_cmd) return cmd_run(config, out, shard, strategy, mpi, jobs, quiet, !no_plots, session);
  if (*status_cmd) return cmd_status(out, json_out);
  if (*merge_cmd) return cmd_merge(dirs, out, !no_plots);
  return cmd_report(out, !no_plots);
}

}  // namespace

int main(int argc, char** argv) {
  return sagmill::app::run_guarded(kTool, [&] { return run(argc, argv); });
}
