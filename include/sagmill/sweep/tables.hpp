#pragma once
// The sweep's result tables, CSV with the provenance comment of io::provenance_comment
// ("sag_sweep", config_hash) as the first line:
//
//   optimal_speeds.csv — one row per case: the optimal speed and the figures at it (the
//     input of sag_fit: `--factors size_mm,number --response optimal_speed_rad_s`).
//     Rows whose status is not "ok" are present with their status and reason, and the
//     optimum cells (optimal speed, NZ max, power, torque and their errors) left empty.
//   nz_curves.csv — one row per (case, speed): NZ, NZ in free flight, per sub-bin NZ,
//     power and torque with their standard errors (the paper's Fig. 6), and the full
//     drum's NZ, power and torque (the torque–speed curve sag_control's DEM load reads).
//
// Extensive figures (NZ, power, torque) are of the simulated domain (for a slice, of the
// slice); the *_full columns are the full drum equivalents (× full_drum_factor). Units:
// kW, kN·m, rad/s, s. The rows are in plan order (Case::index), so the same results give
// the same bytes whatever order they were recorded in; nothing that varies between runs
// (wall time, thread count) is written.
#include <filesystem>
#include <string>
#include <vector>

#include "sagmill/sweep/case_result.hpp"

namespace sagmill::sweep {

inline constexpr const char* kOptimalSpeedsFile = "optimal_speeds.csv";
inline constexpr const char* kNzCurvesFile = "nz_curves.csv";

/// The columns of optimal_speeds.csv, in order.
std::vector<std::string> optimal_speeds_columns();

/// The text of optimal_speeds.csv.
std::string optimal_speeds_csv(const std::vector<CaseResult>& results,
                               const std::string& config_hash);

/// The text of nz_curves.csv. The per-bin columns nz_bin_0 … nz_bin_{B-1} then
/// nz_bin_0_err … nz_bin_{B-1}_err follow the fixed columns, B the largest bin count of
/// any point; cells of bins a point does not have are empty.
std::string nz_curves_csv(const std::vector<CaseResult>& results, const std::string& config_hash);

/// Writes both tables into out_dir (each with io::write_file_atomically).
void write_sweep_tables(const std::filesystem::path& out_dir,
                        const std::vector<CaseResult>& results, const std::string& config_hash);

}  // namespace sagmill::sweep
