// sag_dem: one DEM run of one charge in the SAG mill at one speed (or a speed schedule),
// measured the way the paper measures it (dropping zone NZ, power, shoulder and toe, impact
// spectra), with steady-state detection, ParaView output and bit-identical checkpoints.
//   sag_dem run [CONFIG.toml] [--speed W] [--out DIR] [--force] [--threads N] [--quiet]
//   sag_dem resume CHECKPOINT [--out DIR] [--allow-changed-inputs] [--threads N] [--quiet]
//   sag_dem report CHECKPOINT [--json] [--out DIR]
//   sag_dem mesh [CONFIG.toml] --out drum.stl
// docs/sag_dem.md is the user guide, docs/security.md the exit codes and output policy.
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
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

#include "dem_session.hpp"

namespace {

using namespace sagmill::app::dem_session;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) {
  g_signal = s;
}

void catch_signals() {
  // From here on SIGINT/SIGTERM only set a flag; the run checkpoints at the next sample
  // boundary (after the fill, if it arrives during the fill) and exits with code 3.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

// The app's hooks: the signal noted by on_signal stops the run; once the last sample is done
// a signal ends the app at once (the outputs are written atomically).
Run::Hooks app_hooks() {
  Run::Hooks h;
  h.signal = [] { return static_cast<int>(g_signal); };
  h.loop_ended = [] {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  };
  return h;
}

bool show_progress(bool quiet) {
  return !quiet && isatty(fileno(stderr));
}

int cmd_run(const std::optional<std::string>& config, const Overrides& ov, const std::string& out,
            bool quiet, bool force) {
  Setup s = load_setup_file(config, ov);  // every key checked before any work
  io::OutputFolder folder(out, run_policy(out, force));
  folder.check();  // refuses, writing nothing
  Run run(std::move(s), folder.path(), show_progress(quiet), app_hooks());  // the mill's own checks
  folder.prepare();  // made, writable, cleaned
  catch_signals();
  return run.start();
}

int cmd_resume(const std::string& checkpoint, const std::optional<std::string>& out, bool quiet,
               bool force, bool allow_changed) {
  Restored r = read_checkpoint(checkpoint, allow_changed);
  const fs::path own = fs::path(checkpoint).parent_path().empty()
                           ? fs::path(".")
                           : fs::path(checkpoint).parent_path();
  // Into the run's own folder (its outputs are this run's), or into a new one under the
  // folder policy.
  const bool into_own = !out || io::same_path(*out, own);
  io::OutputPolicy policy = run_policy(into_own ? own : fs::path(*out), force);
  if (into_own) {
    policy.own_run = true;
    policy.option = "the checkpoint's folder";
  }
  io::OutputFolder folder(into_own ? own : fs::path(*out), policy);
  folder.check();
  Run run(std::move(r.setup), folder.path(), show_progress(quiet), app_hooks());
  run.restore(r.file);
  if (!r.changed.empty()) {
    warn_changed(r.changed);
    run.set_inputs_changed(r.changed);
  }
  folder.prepare();
  catch_signals();
  return run.resume();
}

int cmd_report(const std::string& checkpoint, const std::optional<std::string>& out, bool json,
               bool force, bool allow_changed) {
  Restored r = read_checkpoint(checkpoint, allow_changed);
  const fs::path own = fs::path(checkpoint).parent_path().empty()
                           ? fs::path(".")
                           : fs::path(checkpoint).parent_path();
  if (out && io::same_path(*out, own)) {
    throw sagmill::InputError("--out " + *out +
                              " is the run's own folder: report writes nowhere in it (it "
                              "prints to stdout); give another folder, or leave out --out");
  }
  std::optional<io::OutputFolder> folder;
  if (out) {
    folder.emplace(*out, run_policy(*out, force));
    folder->check();
  }
  Run run(std::move(r.setup), out ? fs::path(*out) : fs::path(), false);
  run.restore(r.file);
  if (!r.changed.empty()) {
    warn_changed(r.changed);
    run.set_inputs_changed(r.changed);
  }
  if (folder) folder->prepare();
  const sagmill::app::DeferInterrupts whole;  // --out's files are all written, or none
  run.report(json, out.has_value());
  return sagmill::app::kOk;
}

int cmd_mesh(const std::optional<std::string>& config, const std::string& out) {
  const Setup s = load_setup_file(config, Overrides{});
  if (s.mill.wall_type != "mesh") {
    throw sagmill::InputError(s.config_source + ": [drum] wall = \"" + s.mill.wall_type +
                              "\" has no mesh to write");
  }
  const fs::path path(out);
  const std::string ext = path.extension().string();
  dem::MeshFileFormat format;
  if (ext == ".stl") {
    format = dem::MeshFileFormat::stl_binary;
  } else if (ext == ".obj") {
    format = dem::MeshFileFormat::obj;
  } else if (ext == ".vtk") {
    format = dem::MeshFileFormat::vtk;
  } else {
    throw sagmill::InputError("--out " + out + ": the extension must be .stl, .obj or .vtk");
  }
  std::vector<fs::path> inputs;
  for (const auto& f : s.inputs)
    inputs.push_back(f.path);
  io::check_output_file(path, "--out", inputs);
  dem::write_mesh(path, s.mill.mesh, format, io::provenance_comment(kTool, s.config_hash));
  std::printf("wrote %s: %zu triangles, drum frame (axis z, 0 <= z <= L)\n", out.c_str(),
              s.mill.mesh.num_triangles());
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sag_dem: one DEM run of a SAG mill charge at one speed (or a speed schedule): dropping "
      "zone NZ, power, shoulder/toe, impact spectra, VTK output, checkpoints.\n"
      "Exit codes: 0 done, 1 the run failed, 2 bad input or usage, 3 interrupted (resume it)."};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "print the version and exit");
  std::optional<std::string> config;
  Overrides ov;
  std::string out = "sag_dem_out";
  std::optional<std::string> resume_out;
  std::optional<int> threads;
  bool quiet = false, force = false, allow_changed = false, json = false;
  std::string checkpoint;

  auto* run_cmd = app.add_subcommand("run", "fill the drum, turn it, measure, write DIR");
  run_cmd->add_option("config", config, "config TOML (default: data/sag_dem.toml)");
  run_cmd->add_option("--speed", ov.speed, "constant drum speed (rad/s), overrides [speed]");
  run_cmd->add_option("--max-time", ov.max_time_s, "overrides [run] max_time_s (s)");
  run_cmd->add_option("--average", ov.average_s, "overrides [run] average_s (s)");
  run_cmd->add_option("--out", out, "output folder (default: sag_dem_out)");
  run_cmd->add_flag("--force", force, "replace the outputs of an earlier run in --out");
  run_cmd->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  run_cmd->add_flag("--quiet", quiet, "no progress line (the results are printed all the same)");

  auto* resume_cmd = app.add_subcommand("resume", "continue a run from its checkpoint");
  resume_cmd->add_option("checkpoint", checkpoint, "checkpoint.sgck of a run")->required();
  resume_cmd->add_option("--out", resume_out, "output folder (default: the checkpoint's)");
  resume_cmd->add_flag("--force", force, "replace the outputs of an earlier run in --out");
  resume_cmd->add_flag("--allow-changed-inputs", allow_changed,
                       "go on although the materials file, mesh or config changed");
  resume_cmd->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  resume_cmd->add_flag("--quiet", quiet, "no progress line (the results are printed all the same)");

  auto* report_cmd = app.add_subcommand(
      "report",
      "print the summary of a checkpoint (no stepping); writes nowhere in the run's folder");
  report_cmd->add_option("checkpoint", checkpoint, "checkpoint.sgck of a run")->required();
  report_cmd->add_flag("--json", json, "print summary.json's content instead of the text");
  report_cmd->add_option("--out", resume_out,
                         "also write summary, time series and snapshot into this folder (not "
                         "the run's)");
  report_cmd->add_flag("--force", force, "replace the outputs of an earlier run in --out");
  report_cmd->add_flag("--allow-changed-inputs", allow_changed,
                       "report although the materials file, mesh or config changed");

  std::string mesh_out;
  auto* mesh_cmd = app.add_subcommand("mesh", "write the drum mesh of a config (STL, OBJ, VTK)");
  mesh_cmd->add_option("config", config, "config TOML (default: data/sag_dem.toml)");
  mesh_cmd->add_option("--out", mesh_out, "drum.stl | drum.obj | drum.vtk")->required();

  if (const auto code = sagmill::app::parse_command_line(app, argc, argv)) return *code;
  // report and mesh stop at once on a signal (exit code 3); run and resume catch it and
  // checkpoint first (catch_signals).
  sagmill::app::exit_on_interrupt(kTool);
  if (version) {
    sagmill::app::print_version("sag_dem");
    return sagmill::app::kOk;
  }
  if (app.get_subcommands().empty()) {
    std::cerr << app.help();
    return sagmill::app::kBadInput;
  }
  if (threads) omp_set_num_threads(*threads);
  if (*run_cmd) return cmd_run(config, ov, out, quiet, force);
  if (*resume_cmd) return cmd_resume(checkpoint, resume_out, quiet, force, allow_changed);
  if (*report_cmd) return cmd_report(checkpoint, resume_out, json, force, allow_changed);
  return cmd_mesh(config, mesh_out);
}

}  // namespace

int main(int argc, char** argv) {
  return sagmill::app::run_guarded(kTool, [&] { return run(argc, argv); });
}
