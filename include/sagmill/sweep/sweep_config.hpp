#pragma once
// A validated sweep config: which cases (particle sizes × numbers) at which speeds, on which
// base DEM config, measured how (strategy, averaging, slice, dropping zone).
//
//   [dem] config = "../sag_dem/sweep-slice.toml"    # a sag_dem config: drum, materials,
//                                                  # charge, probes, run protocol, slice
//   [sweep] strategy = "ladder", seed = 1
//   [sweep.sizes_mm]     values = [50, 75, 100]   |  from = 50, to = 100, step = 5
//   [sweep.numbers]      values = [...]           |  from = 5000, to = 15000, step = 500
//   [sweep.speeds_rad_s] values = [...]           |  from = 1.28, to = 1.64, step = 0.005
//   [grid]   the paper's protocol: an independent run per speed ([run]/[steady_state] of
//            the base config)
//   [ladder] transient_s, average_s: one run per case, settled once at the first speed,
//            then stepped through the speeds (warm-started), discarding a transient each
//   [search] coarse_step, refine_*: bracket the maximum on a coarse ladder, then refine
//   [slice]  overrides the base config's slice; [dropping_zone] how the zone is placed
//
// Every key is checked before any work: errors name the file and the key (InputError).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/dem/measure/probes.hpp"
#include "sagmill/sweep/case_result.hpp"
#include "sagmill/sweep/optimum.hpp"

namespace sagmill::sweep {

/// How the dropping zone is placed for each case.
struct ZonePlacement {
  /// "fixed": the base config's [probes.dropping_zone] for every case; "follow_charge": its
  /// x range and r_max, with the floor raised above the charge's bed (below).
  std::string mode = "follow_charge";
  /// follow_charge: the zone's floor y_min sits this many particle diameters above the
  /// free surface of the charge at rest (computed from the fill), and never below the
  /// base zone's y_min.
  double clearance_diameters = 2.0;
  /// follow_charge: the zone keeps at least this height (fraction of R) above its floor.
  double min_height_r = 0.3;
};

/// The ladder: one fill and one settle per case, then the speeds in order, each after a
/// discarded transient.
struct LadderSettings {
  /// Rotation from rest at the first speed before its averaging: the charge's spin-up
  /// (a few revolutions), discarded.
  double spinup_s = 6.0;
  double transient_s = 2.0;  ///< after each change of speed, not averaged
  double average_s = 5.0;    ///< averaged at each speed
};

/// The search: a coarse ladder to bracket the maximum, then finer speeds around it with
/// longer averaging until the optimum's uncertainty meets the target (or the budget ends).
struct SearchSettings {
  double coarse_step_rad_s = 0.04;  ///< spacing of the bracketing ladder
  double spinup_s = 6.0;            ///< as LadderSettings::spinup_s
  double transient_s = 2.0;
  double coarse_average_s = 4.0;
  double refine_step_rad_s = 0.01;        ///< spacing of the refinement points
  double refine_half_width_rad_s = 0.03;  ///< refinement points span ω_max ± this
  double refine_average_s = 8.0;
  double target_err_rad_s = 0.005;  ///< stop refining when the optimum is this certain
  std::size_t max_rounds = 3;       ///< refinement rounds (each adds averaging at the points)
};

struct SweepConfig {
  std::string source;  ///< the sweep file
  std::string text;    ///< its text
  std::filesystem::path base_config;
  std::string base_text;
  /// content_hash of the sweep text, the base config text and the materials text: the
  /// identity journals, shards and outputs are checked against.
  std::string config_hash;
  dem::MillSpec base_mill;
  dem::ProbeSettings base_probes;
  dem::RunProtocol protocol;  ///< the base config's [run] and [steady_state] (grid)
  std::vector<double> sizes_mm;
  std::vector<std::size_t> numbers;
  std::vector<double> speeds_rad_s;  ///< sorted ascending
  std::string strategy = "ladder";   ///< "grid" | "ladder" | "search"
  std::uint64_t seed = 1;
  LadderSettings ladder;
  SearchSettings search;
  OptimumSettings optimum;
  ZonePlacement zone;
};

/// Reads and checks a sweep config (and its base DEM config). `strategy_override`
/// (sag_sweep --strategy) replaces [sweep] strategy and is part of the hash.
SweepConfig read_sweep_config(const std::filesystem::path& path,
                              const std::string& strategy_override = "");

/// The cases in plan order: sizes outer, numbers inner; seeds from the parameters.
std::vector<Case> plan_cases(const SweepConfig& config);

/// The seed of a case: a hash of the sweep's seed, the size and the number (so a case's
/// result does not depend on where or when it runs).
std::uint64_t case_seed(std::uint64_t sweep_seed, double size_mm, std::size_t number);

/// The mill of a case at a constant speed: the base mill with the case's ore size, count
/// and seed.
dem::MillSpec case_mill(const SweepConfig& config, const Case& c, double omega_rad_s);

/// The probes of a case: the base probes with the dropping zone placed for its charge.
dem::ProbeSettings case_probes(const SweepConfig& config, const Case& c);

/// The bulk fill of a charge at rest (solid volume / 0.6 packing / drum volume), and the
/// height of its free surface above the lowest point of the shell (m), flat-bed
/// approximation (circular segment of the same area as the bulk cross-section).
double bed_depth_m(double radius_m, double bulk_fraction);

}  // namespace sagmill::sweep
