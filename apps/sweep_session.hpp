#pragma once
// sag_sweep's output folder as functions: its plan, journal, tables, sweep.json and status,
// and the folder policy. sag_sweep and the Python module (python/) both use them, so that
// a sweep run from Python writes the folder the app writes (and `sag_sweep status` reads).
#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_common.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/output_folder.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/sweep/journal.hpp"
#include "sagmill/sweep/sweep_config.hpp"
#include "sagmill/sweep/sweep_runner.hpp"
#include "sagmill/sweep/tables.hpp"

namespace sagmill::app::sweep_session {

namespace io = sagmill::io;
namespace sw = sagmill::sweep;
namespace fs = std::filesystem;
using sagmill::InputError;
constexpr const char* kTool = "sag_sweep";
constexpr const char* kJournalName = "journal.jsonl";
constexpr const char* kPlanName = "plan.json";

// What a sweep writes into its folder (the folder policy: a folder holding these without this
// sweep's plan is another run's).
inline const std::vector<std::string> kSweepOutputs = {
    kPlanName,    kJournalName, "sweep.json",     "optimal_speeds.csv", "nz_curves.csv",
    "fig6-*.png", "fig7.png",   "plot_sweep.log", ".plot-*.png"};

inline nlohmann::json plan_json(const sw::SweepConfig& c, const std::vector<sw::Case>& cases,
                                const std::optional<sw::Shard>& shard) {
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& k : cases)
    keys.push_back(k.key());
  return {{"generator", io::provenance_json(kTool, c.config_hash)},
          {"config", fs::absolute(c.source).string()},
          {"config_hash", c.config_hash},
          {"strategy", c.strategy},
          {"shard", shard ? nlohmann::json(shard->str()) : nlohmann::json(nullptr)},
          {"cases", keys}};
}

/// Refuses an output folder of another sweep (or of another shard of this one) before
/// anything is written.
inline void check_out_dir(const fs::path& out, const std::string& hash,
                          const nlohmann::json* shard = nullptr) {
  if (out.empty()) throw InputError("--out: an output folder is required");
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw InputError("--out " + out.string() + ": exists and is not a folder");
  }
  const fs::path plan = out / kPlanName;
  if (fs::exists(plan)) {
    const auto j = nlohmann::json::parse(io::read_file(plan, 64u << 20), nullptr, false);
    if (j.is_discarded() || !j.contains("config_hash")) {
      throw InputError(plan.string() + ": not a sag_sweep plan; choose another --out");
    }
    if (j["config_hash"] != hash) {
      throw InputError("--out " + out.string() + " holds a sweep of another config (" +
                       j["config_hash"].get<std::string>() + ", this one is " + hash +
                       "); choose another folder or delete it");
    }
    if (shard && j.contains("shard") && j["shard"] != *shard) {
      throw InputError("--out " + out.string() + " holds shard " +
                       (j["shard"].is_null() ? std::string("(none: the whole sweep)")
                                             : j["shard"].get<std::string>()) +
                       " of this sweep; give each shard its own folder");
    }
  }
}

inline void plot(const fs::path& out) {
  sagmill::app::run_plot_script(
      kTool, (fs::path(SAGMILL_SOURCE_DIR) / "scripts" / "plot_sweep.py").string(),
      "SAGMILL_PLOT_SWEEP", out.string(), "Fig. 6/7 plots");
}

/// Totals over recorded cases (DEM seconds, wall, core-hours, statuses).
inline nlohmann::json totals_json(const std::vector<sw::CaseResult>& cases, std::size_t planned) {
  double dem = 0.0, wall = 0.0, core_h = 0.0;
  std::size_t ok = 0, edge = 0, failed = 0, speeds = 0;
  for (const auto& r : cases) {
    dem += r.dem_seconds;
    wall += r.wall_s;
    core_h += r.wall_s * std::max(1, r.threads) / 3600.0;
    speeds += r.points.size();
    ok += r.status == sw::CaseStatus::ok;
    edge += r.status == sw::CaseStatus::edge;
    failed += r.status == sw::CaseStatus::failed;
  }
  return {{"planned", planned},
          {"recorded", cases.size()},
          {"left", planned > cases.size() ? planned - cases.size() : 0},
          {"ok", ok},
          {"edge", edge},
          {"failed", failed},
          {"speed_points", speeds},
          {"dem_seconds", dem},
          {"dem_seconds_per_case", cases.empty() ? 0.0 : dem / static_cast<double>(cases.size())},
          {"wall_s", wall},
          {"core_hours", core_h}};
}

/// Tables, summary and plots of what the journal holds.
inline void write_outputs(const fs::path& out, const std::vector<sw::CaseResult>& cases,
                          const std::string& hash, std::size_t planned, const std::string& strategy,
                          bool plots) {
  sw::write_sweep_tables(out, cases, hash);
  nlohmann::json j = {{"generator", io::provenance_json(kTool, hash)},
                      {"strategy", strategy},
                      {"totals", totals_json(cases, planned)},
                      {"outputs",
                       {{"optimal_speeds", sw::kOptimalSpeedsFile},
                        {"nz_curves", sw::kNzCurvesFile},
                        {"journal", kJournalName}}}};
  io::write_file_atomically(out / "sweep.json", j.dump(2) + "\n");
  if (plots) plot(out);
}

inline nlohmann::json read_plan(const fs::path& dir) {
  const fs::path plan = dir / kPlanName;
  if (!fs::exists(plan))
    throw InputError(dir.string() + ": no " + kPlanName + " (not a sag_sweep output folder)");
  const auto j = nlohmann::json::parse(io::read_file(plan, 64u << 20), nullptr, false);
  if (j.is_discarded() || !j.contains("config_hash") || !j.contains("cases")) {
    throw InputError(plan.string() + ": not a sag_sweep plan");
  }
  return j;
}

/// What `sag_sweep status DIR --json` prints: the plan's config hash, strategy and shard,
/// the totals, and the failed, edge and left cases.
inline nlohmann::json status_json(const std::string& dir) {
  const auto plan = read_plan(dir);
  const auto cases = sw::Journal::read(fs::path(dir) / kJournalName, plan["config_hash"]);
  auto totals = totals_json(cases, plan["cases"].size());
  nlohmann::json failed = nlohmann::json::array(), edge = nlohmann::json::array(),
                 left = nlohmann::json::array();
  for (const auto& r : cases) {
    if (r.status == sw::CaseStatus::failed)
      failed.push_back({{"case", r.c.key()}, {"reason", r.reason}});
    if (r.status == sw::CaseStatus::edge)
      edge.push_back({{"case", r.c.key()}, {"reason", r.reason}});
  }
  for (const auto& k : plan["cases"]) {
    bool found = false;
    for (const auto& r : cases)
      found = found || r.c.key() == k.get<std::string>();
    if (!found) left.push_back(k);
  }
  nlohmann::json j = {{"folder", dir},
                      {"config_hash", plan["config_hash"]},
                      {"strategy", plan["strategy"]},
                      {"shard", plan["shard"]},
                      {"totals", totals},
                      {"failed", failed},
                      {"edge", edge},
                      {"left", left}};
  return j;
}

/// The folder policy of a run (docs/security.md): this sweep's own folder is resumed; any
/// other holding sweep outputs is refused; made and proven writable before any case runs.
inline void open_folder(std::optional<io::OutputFolder>& folder, const fs::path& out,
                        const sw::SweepConfig& c, const std::optional<sw::Shard>& shard) {
  const nlohmann::json this_shard = shard ? nlohmann::json(shard->str()) : nlohmann::json();
  io::OutputPolicy policy{"--out", kSweepOutputs, false, "", ""};
  std::error_code ec;
  policy.own_run = !out.empty() && fs::exists(out / kPlanName, ec);
  io::OutputFolder(out, policy).check();
  check_out_dir(out, c.config_hash, &this_shard);  // a plan of this config and shard
  folder.emplace(out, policy);
  folder->prepare();
}

}  // namespace sagmill::app::sweep_session
