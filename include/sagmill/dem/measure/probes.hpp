#pragma once
// Mill probes: what a DEM run of a SAG mill measures (docs/sag_dem.md has every
// definition with its equation).
//
// Frame: drum axis z through the origin, gravity −y, ω > 0 counter-clockwise seen from +z,
// so the charge is lifted on the right (x > 0), the shoulder is upper right and the toe lower
// left. Angles φ are measured from the lowest point of the shell (−y), positive in the
// direction of rotation: φ = atan2(x, −y) (shoulder φ > 0, toe φ < 0 for ω > 0).
//
//  * dropping zone NZ: particles inside a rectangle of the cross-section (over the whole
//    drum length) given in fractions of the drum radius R and clipped to r ≤ r_max R,
//    sub-binned along x (the paper's Fig. 6a); counted all, and only in free flight (no
//    contact);
//  * drum torque and power (from the drum wall's contact loads);
//  * shoulder and toe angles from the charge profile in the band r ≥ (1 − band) R at the
//    shell; charge centre-of-mass angle and radius;
//  * kinetic energy, contacts, fraction of particles in free flight, fraction carried over
//    the top (in contact in the band, x < 0, y > 0);
//  * collision spectra: log-binned impact energy (normal relative kinetic energy ½ m* v_n²
//    at contact onset) and the normal energy the restitution law dissipates in it,
//    (1 − e²) ½ m* v_n², per material pair (and per particle material against a wall).
//
// Samples are taken at a fixed interval; ProbeAccumulator keeps them for the steady window
// and reports means with batch-means standard errors. Everything is summed in particle
// index order: the same bits for any thread count.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/measure/batch_means.hpp"
#include "sagmill/dem/measure/log_histogram.hpp"

namespace sagmill::io {
class ConfigSection;
class CheckpointFile;
}  // namespace sagmill::io

namespace sagmill::dem {

/// The dropping zone, in fractions of the drum radius R (world frame: it does not turn).
struct DroppingZone {
  double x_min = -0.85;
  double x_max = 0.35;
  double y_min = -0.55;
  double y_max = 0.15;
  double r_max = 0.92;  ///< points farther than r_max R from the axis are outside
  int bins = 12;        ///< equal sub-bins along x

  /// Reads [probes.dropping_zone] (x_min_r, x_max_r, y_min_r, y_max_r, r_max_r, bins).
  static DroppingZone from_config(const io::ConfigSection& section);
  /// InputError unless min < max, r_max in (0, 1], bins in [1, 1000].
  void validate(const std::string& where = "dropping zone") const;
  /// Sub-bin index of the point (x, y) (m) for drum radius R, or -1 when outside.
  int bin_of(double x, double y, double radius_m) const;
};

struct ProbeSettings {
  double drum_radius_m = 3.0;  ///< shell radius R (between lifters)
  double drum_length_m = 4.0;
  double drum_volume_m3 = 0.0;  ///< interior volume (0: π R² L)
  DroppingZone zone;
  double shell_band = 0.12;        ///< band r ≥ (1 − band) R for the charge profile
  double profile_bin_deg = 5.0;    ///< angular bins of the charge profile
  double profile_threshold = 0.5;  ///< bins ≥ this fraction of the fullest bin are charge
  /// Box-filter width of the profile (deg); 0: one bin; sag_dem sets -1 to the lifter spacing.
  double profile_smooth_deg = 0.0;
  int smooth_bins() const;
  /// Angular bins of the charge profile: 360 / profile_bin_deg, rounded.
  std::size_t profile_bins() const;
  double impact_energy_min_j = 1e-6;  ///< log-binned collision spectra
  double impact_energy_max_j = 1e4;
  int impact_bins = 50;

  /// Reads [probes] (shell_band_r, profile_bin_deg, profile_threshold, impact_energy_min_j,
  /// impact_energy_max_j, impact_bins, [probes.dropping_zone]); the drum sizes come from
  /// the drum, not the config.
  static ProbeSettings from_config(const io::ConfigSection& section);
  void validate() const;
};

/// Drum state at a sample, from the drum wall.
struct DrumState {
  double omega_rad_s = 0.0;
  double angle_rad = 0.0;
  double torque_z_n_m = 0.0;  ///< torque of the charge on the drum about +z
  double power_w = 0.0;       ///< power the drum puts into the charge
};

/// One sample of every scalar probe.
struct ProbeSample {
  double time_s = 0.0;
  DrumState drum;
  double nz_all = 0.0;   ///< particles in the dropping zone
  double nz_free = 0.0;  ///< of them, in free flight
  std::vector<double> nz_bins_all, nz_bins_free;
  double kinetic_energy_j = 0.0;
  double contacts = 0.0;  ///< pair + wall contacts
  double free_flight_fraction = 0.0;
  double carried_over_fraction = 0.0;
  double shoulder_deg = 0.0;   ///< φ of the shoulder (from the bottom, toward the rotation)
  double toe_deg = 0.0;        ///< φ of the toe
  double com_angle_deg = 0.0;  ///< φ of the charge's centre of mass
  double com_radius_m = 0.0;
  /// Mass (kg) in each angular bin of the shell band, bin b covering
  /// φ ∈ [−180° + b Δ, −180° + (b + 1) Δ).
  std::vector<double> band_mass;

  /// Column names and values of the scalar part (CSV time series).
  static std::vector<std::string> columns();
  std::vector<double> values() const;
};

/// Charge profile at the shell: mass per angular bin of the band, smoothed by a circular
/// box filter of `smooth_bins` bins (the lifter spacing, so that the pockets between lifters
/// do not break the charge into pieces), then shoulder and toe as the ends of the run of
/// bins, around the fullest one, that hold at least `threshold` of its mass.
/// Returns {shoulder φ, toe φ} in degrees.
std::pair<double, double> shoulder_and_toe(const std::vector<double>& band_mass_per_bin,
                                           double bin_deg, double threshold, int smooth_bins = 1);

/// Takes a sample of the simulation's current state. `counts` is scratch.
ProbeSample sample_probes(const Simulation& sim, const ProbeSettings& settings,
                          const DrumState& drum, std::vector<std::uint32_t>& counts);

/// The same sample from a state that did not come from this engine (a frame of another
/// code's dump, tests/bench/bench_side_by_side.cpp): `contact_counts[i]` is particle i's
/// pair plus wall contacts (0: in free flight), `contacts` their total. The overload above
/// calls this one, so both sides of a comparison go through the same definitions.
ProbeSample sample_probes(const ParticleData& particles,
                          const std::vector<std::uint32_t>& contact_counts, std::size_t contacts,
                          double time_s, const ProbeSettings& settings, const DrumState& drum);

/// Collision spectra per material pair: impact energy and normal dissipation.
class ImpactSpectra {
 public:
  explicit ImpactSpectra(const ProbeSettings& settings = {}) : settings_(settings) {}
  /// Adds impacts; `materials` gives each pair's restitution and names.
  void add(const std::vector<ImpactEvent>& events, const MaterialTable& materials);
  struct Pair {
    std::string name;  ///< "ore-steel", "steel-wall(liner)"
    LogHistogram impact, dissipated;
    double impacts = 0.0;
    double impact_energy_j = 0.0;      ///< Σ ½ m* v_n²
    double dissipated_energy_j = 0.0;  ///< Σ (1 − e²) ½ m* v_n²
  };
  /// Keyed by (material a ≤ b, wall flag).
  const std::map<std::tuple<int, int, int>, Pair>& pairs() const { return pairs_; }
  void save(io::CheckpointFile& f, const std::string& prefix) const;
  /// Untrusted input: InputError naming the file, section, value and bound unless every
  /// pair names materials of `materials` once and every count and sum is finite and >= 0.
  /// A refused file leaves the spectra as they were.
  void restore(const io::CheckpointFile& f, const std::string& prefix,
               const MaterialTable& materials);

 private:
  Pair& pair(int a, int b, bool wall, const MaterialTable& materials);
  ProbeSettings settings_;
  std::map<std::tuple<int, int, int>, Pair> pairs_;
};

/// The samples of the averaging window, and their statistics.
class ProbeAccumulator {
 public:
  explicit ProbeAccumulator(std::size_t zone_bins = 0) : bins_(zone_bins) {}
  void add(const ProbeSample& s);
  std::size_t size() const { return time_.size(); }
  /// Batch-means estimate of a scalar column (ProbeSample::columns()).
  MeanWithError stat(const std::string& column, std::size_t batches = 10) const;
  /// Per sub-bin means of NZ (all or free flight).
  std::vector<MeanWithError> bin_stats(bool free_flight, std::size_t batches = 10) const;
  /// The samples of a scalar column, and of one sub-bin.
  std::vector<double> column(const std::string& name) const;
  std::vector<double> bin_column(std::size_t bin, bool free_flight) const;
  /// Time-averaged charge profile at the shell (mean band_mass per bin).
  std::vector<double> mean_band_mass() const;
  /// The samples at t ≥ t_from (scalar columns and sub-bins; the profile sum is not split,
  /// so the tail has none).
  ProbeAccumulator tail(double t_from) const;
  void clear();
  void save(io::CheckpointFile& f, const std::string& prefix) const;
  /// Untrusted input: InputError naming the file, section, value and bound unless the zone
  /// has this accumulator's bins, the profile sum none or `profile_bins`, every series one
  /// finite value per sample and the times never decrease and lie in [0, latest_time_s].
  /// A refused file leaves the accumulator as it was.
  void restore(const io::CheckpointFile& f, const std::string& prefix, std::size_t profile_bins,
               double latest_time_s);

 private:
  std::size_t column_index(const std::string& name) const;
  std::size_t bins_;
  std::vector<double> time_;
  std::vector<std::vector<double>> columns_;               // per scalar column
  std::vector<std::vector<double>> bins_all_, bins_free_;  // per bin
  std::vector<double> band_sum_;                           // Σ band_mass
};

}  // namespace sagmill::dem
