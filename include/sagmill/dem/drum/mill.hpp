#pragma once
// The SAG mill as a library: a drum (mesh with lifters, or an analytic cylinder) in the DEM
// engine, filled with a charge of ore and steel balls, settled at rest, then turned at ω(t).
//
// Workflow:
//   MillSpec spec = read_mill_spec(config.root(), config_dir);  // or fill it in code
//   config.reject_unknown_keys();
//   Mill mill(spec);
//   mill.fill();                       // insert (packing or factory) + settle at rest
//   mill.rotate(10.0, 0.01);           // ω from spec.speed, samples every 10 ms
//   // or drive it: mill.set_omega(w); mill.advance(steps); mill.drum_power_w() ...
//
// Conventions (sagmill's): drum axis z from 0 to L through the origin, gravity −y, ω > 0
// turns the drum counter-clockwise seen from +z. Torque and power are those the drive puts
// into the charge: T_z = −(torque of the particles on the drum about z, rolling couples
// included), P = T_z·ω. The contact power Σ F·v_wall equals T_z·ω up to round-off when
// there is no rolling resistance (it misses the rolling couples' work; docs/drum.md §9).
// A slice (spec.slice) simulates [0, ℓ] of the drum with the full drum's fill; every figure
// is then of the slice (× full_drum_factor() for the full-drum equivalent; §11).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/drum_motion.hpp"
#include "sagmill/dem/drum/triangle_mesh.hpp"
#include "sagmill/dem/engine/simulation.hpp"

namespace sagmill::io {
class ConfigSection;
class CheckpointFile;
}  // namespace sagmill::io

namespace sagmill::dem {

class MeshDrumWall;

/// SimulationSettings with the mill's defaults (skin_fraction = 0.5).
inline SimulationSettings mill_simulation_defaults() {
  SimulationSettings s;
  s.skin_fraction = 0.5;
  return s;
}

/// The charge: ore of one size or of a size distribution, plus an optional steel-ball charge.
struct ChargeSpec {
  std::size_t ore_count = 10000;
  double ore_diameter_m = 0.075;  ///< the ore's size, or the smallest of a distribution
  /// A size distribution of the ore when larger than ore_diameter_m: each ore diameter is
  /// drawn from a Gates–Gaudin–Schuhmann distribution truncated to [ore_diameter_m, this]
  /// (mass fraction finer than d ∝ d^m − d_min^m, m = ore_size_exponent; m = 1: equal mass
  /// in every diameter interval), seeded by `seed`. 0 (default): every ore sphere is
  /// ore_diameter_m.
  double ore_diameter_max_m = 0.0;
  double ore_size_exponent = 1.0;  ///< the distribution's Schuhmann modulus m (> 0)
  /// Default: no balls (see docs/drum.md §10: steel's stiffness cuts the time step ~25×).
  std::size_t ball_count = 0;
  double ball_diameter_m = 0.1;
  std::string fill_method = "packing";  ///< "packing" (jittered lattice) | "factory" (roof)
  std::uint64_t seed = 1;
  /// Packing: lattice spacing = (1 + gap) × largest diameter; sites jittered by up to
  /// jitter × the gap (so spheres never overlap).
  double packing_gap_fraction = 0.05;
  double packing_jitter_fraction = 0.9;
  /// Factory: particles inserted per second (rate-limited), in a slab near the roof of
  /// height factory_height_m (0: 3 × the largest diameter), falling at factory_speed_m_s.
  double factory_rate_per_s = 5000.0;
  double factory_height_m = 0.0;
  double factory_speed_m_s = 0.0;
  /// Settling stops when the kinetic energy per kilogram of charge drops below this
  /// (J/kg; 1e-3 ≈ an rms speed of 4.5 cm/s) or after settle_max_time_s.
  double settle_ke_per_kg = 1e-3;
  double settle_max_time_s = 30.0;
  /// Minimum settling time before the energy test applies (s).
  double settle_min_time_s = 0.2;

  /// True when the ore has a size distribution (ore_diameter_max_m > ore_diameter_m).
  bool ore_polydisperse() const { return ore_diameter_max_m > ore_diameter_m; }
  /// The largest ore diameter (m): ore_diameter_max_m for a distribution.
  double largest_ore_diameter_m() const {
    return ore_polydisperse() ? ore_diameter_max_m : ore_diameter_m;
  }
  /// The largest diameter of the charge (m): of the ore or the balls, whichever there are.
  double largest_diameter_m() const {
    return std::max(ore_count > 0 ? largest_ore_diameter_m() : 0.0,
                    ball_count > 0 ? ball_diameter_m : 0.0);
  }
};

/// The ore diameters of the charge q (m), q.ore_count of them: all q.ore_diameter_m, or
/// drawn from its size distribution (seeded by q.seed: the same q gives the same sizes).
std::vector<double> ore_diameters(const ChargeSpec& q);

struct MillSpec {
  DrumParameters drum;  ///< generator parameters (also used for the cylinder wall)
  /// The drum mesh; empty = generate from `drum` (read_mill_spec fills it, also for an
  /// imported [drum.mesh] file).
  TriangleMesh mesh;
  bool mesh_imported = false;
  std::string wall_type = "mesh";  ///< "mesh" | "cylinder" (analytic, no lifters)
  /// Axial slice: the mill simulates the drum over [0, slice_length_m] instead of its
  /// full `drum.length_m`, with the charge scaled to the same fill (simulated_charge()).
  /// periodic = false: a short closed drum (end walls as configured); periodic = true: no
  /// end walls, the mesh overhangs [0, ℓ] and the engine's z boundary is periodic over
  /// [0, ℓ) (simulated_drum(); docs/drum.md §11).
  bool slice = false;
  double slice_length_m = 0.5;
  bool periodic = false;
  /// The charge of the full drum (drum.length_m); a slice inserts its share.
  ChargeSpec charge;
  OmegaSchedule speed = OmegaSchedule::constant(1.5);
  /// Driven: ω is set by the caller (set_omega); the schedule only gives ω(0).
  bool driven = false;
  /// Engine settings; the mill's default Verlet skin is half a diameter (skin_fraction
  /// 0.5, the engine's own default is 0.1): spheres riding with the drum move ωR·dt per
  /// step in the world frame (1.2 mm at 1.5 rad/s in the Φ6 m drum), and a thin skin would
  /// rebuild the list (and the mesh cache) every two steps.
  SimulationSettings simulation = mill_simulation_defaults();
  MaterialTable materials;
  std::string ore_material = "ore";
  std::string ball_material = "steel";
  std::string liner_material = "liner";
  /// Rebuild the neighbour list early when more than this fraction of the particles had
  /// to query the BVH directly (stale mesh-wall cache) since the last rebuild.
  double stale_rebuild_fraction = 0.02;
  /// Rotation allowance of the mesh-wall cache, in skins (MeshDrumWallOptions): the reach
  /// of the cache is r + skin + allowance. Spheres riding with the drum do not use it (the
  /// cache lives in the drum frame); a quarter skin covers the drum's turn between the
  /// engine's rebuilds, and a stale cache falls back to the BVH (counted, never wrong).
  double rotation_allowance_skins = 0.25;
};

/// Reads [drum] (DrumParameters keys, plus wall = "mesh"|"cylinder", liner_material,
/// [drum.mesh] for an imported mesh), materials_file (root key, relative to base_dir; else
/// [[material]]/[[interaction]] tables in the root; else data/materials/paper-table1.toml),
/// [charge] (ore_count, ore_size_mm, ball_count, ball_size_mm, fill, seed, ore_material,
/// ball_material, packing_gap, packing_jitter, factory_rate_per_s, factory_height_m,
/// factory_speed_m_s, settle_ke_j_per_kg, settle_max_s, settle_min_s), [speed]
/// (DrumMotion::from_config keys: mode, omega_rad_s, ramp/schedule keys), [simulation]
/// (read_simulation_settings) and [slice] (enabled, length_m, periodic; [drum] and [charge]
/// stay those of the full drum). Every value is range-checked; the caller runs
/// reject_unknown_keys().
MillSpec read_mill_spec(const io::ConfigSection& root, const std::filesystem::path& base_dir);

/// The drum the mill simulates: spec.drum, or for a slice the same cross-section over
/// [0, slice_length_m]. A periodic slice has no end walls (whatever drum.end_walls says)
/// and an axial overhang of max(drum.axial_overhang_m, largest radius + skin) at each end,
/// so no sphere of [0, ℓ) meets the open rim. A slice keeps the full drum's axial segment
/// length (axial_segments × (ℓ + 2 overhang) / L, rounded up).
DrumParameters simulated_drum(const MillSpec& spec);

/// The charge the mill inserts: spec.charge, or for a slice the full drum's fill fraction:
/// ore and ball counts × ℓ / L_drum, rounded to the nearest integer and at least 1 where
/// the full charge has any.
ChargeSpec simulated_charge(const MillSpec& spec);

/// How full the drum is.
struct FillReport {
  std::string method;
  std::size_t ore_count = 0;
  std::size_t ball_count = 0;
  std::size_t inserted = 0;
  double drum_volume_m3 = 0.0;   ///< interior volume the charge may occupy
  double solid_volume_m3 = 0.0;  ///< Σ π d³/6
  double solid_fraction = 0.0;   ///< solid / drum volume
  double bulk_fraction = 0.0;    ///< solid / 0.6 / drum volume (nominal random packing)
  double charge_mass_kg = 0.0;
  double settle_time_s = 0.0;     ///< simulated time of insertion + settling
  double kinetic_energy_j = 0.0;  ///< at the end of settling
  bool settled = false;           ///< the energy criterion was met
  std::uint64_t steps = 0;        ///< engine steps spent filling
  // Everything above is of the simulated drum (the slice, for a slice). For a slice:
  bool slice = false;
  bool periodic = false;
  double length_m = 0.0;            ///< simulated length (the slice's ℓ, or L)
  double full_drum_length_m = 0.0;  ///< L_drum
  std::size_t full_ore_count = 0;   ///< the configured charge of the full drum
  std::size_t full_ball_count = 0;
  /// L_drum / ℓ (1 without a slice): multiply the slice's extensive figures (mass, power,
  /// torque, NZ) by it for the full-drum equivalent.
  double full_drum_factor = 1.0;
};

/// Where the charge is (for regime detection: centrifuging, riding over the top).
struct ChargeState {
  Vec3 centre_of_mass;
  double fraction_at_shell = 0.0;    ///< centre within (lifter height + 1 diameter) of R
  double fraction_above_axis = 0.0;  ///< y > 0
  /// At the shell and above the axis: packed between lifters riding over the top.
  double fraction_riding_over_top = 0.0;
  double mean_speed_m_s = 0.0;
};

/// One sample of the drum's time series.
struct MillSample {
  double time_s = 0.0;
  double angle_rad = 0.0;
  double omega_rad_s = 0.0;
  double torque_z_n_m = 0.0;  ///< drive torque about the axis
  double power_w = 0.0;       ///< T_z·ω (drive → charge)
  double kinetic_energy_j = 0.0;
};

class Mill {
 public:
  explicit Mill(const MillSpec& spec);
  ~Mill();
  Mill(const Mill&) = delete;
  Mill& operator=(const Mill&) = delete;

  Simulation& simulation() { return *sim_; }
  const Simulation& simulation() const { return *sim_; }
  /// The spec as given (full drum and full charge; see drum() and charge()).
  const MillSpec& spec() const { return spec_; }
  /// What is simulated: simulated_drum(spec()), simulated_charge(spec()).
  const DrumParameters& drum() const { return drum_; }
  const ChargeSpec& charge() const { return charge_; }
  /// L_drum / ℓ for a slice, else 1 (FillReport::full_drum_factor).
  double full_drum_factor() const { return report_.full_drum_factor; }
  bool periodic() const { return spec_.slice && spec_.periodic; }

  /// Inserts the charge (spec.charge.fill_method) and settles it with the drum at rest.
  /// InputError (with the fill fraction) when the charge cannot fit. Time restarts at 0
  /// for the rotation: the schedule's t = 0 is the end of filling.
  void fill();
  bool filled() const { return filled_; }

  /// Runs the engine n steps with the drum turning (schedule or caller's ω).
  void advance(std::uint64_t steps);
  /// Runs `duration_s` and appends a sample every `sample_every_s` (≥ one step) to history().
  void rotate(double duration_s, double sample_every_s);

  /// Caller-driven speed from now on (DrumMotion::set_speed: switches a scheduled drum to
  /// driven mode; InputError unless finite).
  void set_omega(double omega_rad_s);
  /// Called at every step before forces, with the mill time since the start of rotation:
  /// the place for a controller to call set_omega().
  /// The hook may read the particles (the engine then stores their state every step).
  void set_control_hook(std::function<void(Mill&, double t)> hook);

  /// The drum's rotation: the one DrumMotion every drum wall reads. The mill advances it
  /// once per step, from the engine's pre-force hook, before the control hook runs.
  const DrumMotion& motion() const { return *motion_; }
  double omega() const;
  double drum_angle_rad() const;
  /// Time since the start of rotation (s).
  double time_s() const;
  double drum_torque_z_n_m() const;
  /// Drive power T_z·ω (W).
  double drum_power_w() const;
  /// Σ F_wall→particle · v_wall over the drum's contacts (W).
  double contact_power_w() const;
  /// contact_power_w() − drum_power_w(): −ω × the rolling couples on the drum (0 without
  /// rolling resistance, up to round-off).
  double power_mismatch_w() const;
  MillSample sample() const;
  const std::vector<MillSample>& history() const { return history_; }
  void clear_history() { history_.clear(); }

  FillReport fill_report() const { return report_; }
  ChargeState charge_state() const;

  /// The drum mesh (null for the cylinder wall).
  const TriangleMesh* mesh() const;
  double radius_m() const { return radius_; }
  /// Simulated length (the slice's ℓ for a slice; the periodic box is [0, ℓ)).
  double length_m() const { return length_; }
  /// Radius of the lifter tops (= radius_m() without lifters or for imported meshes:
  /// the smallest vertex distance from the axis on the shell side).
  double inner_radius_m() const { return inner_radius_; }
  double volume_m3() const { return volume_; }
  int ore_material() const { return ore_; }
  int ball_material() const { return ball_; }
  int liner_material() const { return liner_; }

  /// Mesh-wall cache: BVH fallbacks (stale queries) over all find_contacts calls since
  /// fill(), and rebuilds the mill requested because of them.
  std::size_t stale_queries() const { return stale_total_; }
  std::size_t wall_queries() const { return queries_total_; }
  std::size_t stale_rebuilds() const { return stale_rebuilds_; }

  /// Checkpoints (defined in mill_checkpoint.cpp): the engine state plus the mill's own
  /// (drum motion, rotation start, fill report, counters) as sections "sim.*" and
  /// "mill.*". restore_state() goes into a Mill built from the same spec, not filled. The
  /// file is untrusted input: the mill checks its own sections (the charge and fill method
  /// of this spec, times that are finite and consistent with the engine's) and the engine
  /// the rest, every particle within state_bounds(); InputError naming the file, section,
  /// value and bound, and a refused file leaves the mill as it was.
  void save_state(io::CheckpointFile& file) const;
  void restore_state(const io::CheckpointFile& file);
  /// Where a restored particle may be: the drum's bounding box enlarged by its largest
  /// side (StateBounds' default speed limit).
  StateBounds state_bounds() const;

 private:
  // mill.cpp: the drum walls, the hook, the start of rotation.
  void add_mesh_wall();
  void add_cylinder_walls();
  void init_fill_report();
  void register_hook();
  void hook(double engine_time);
  void start_rotation();
  // mill_fill.cpp
  void fill_packing();
  void fill_factory();
  void settle(double t_start);
  void refuse(const std::string& why) const;
  std::vector<double> charge_diameters() const;

  MillSpec spec_;
  DrumParameters drum_;  // simulated_drum(spec_)
  ChargeSpec charge_;    // simulated_charge(spec_)
  // The drum's rotation: advanced here (hook), read by the drum walls (which share it).
  std::shared_ptr<DrumMotion> motion_;
  std::unique_ptr<Simulation> sim_;
  MeshDrumWall* mesh_wall_ = nullptr;  // (null for the cylinder)
  std::size_t wall_index_ = 0;         // the first drum wall; the rest follow it
  bool rotating_ = false;
  bool filled_ = false;
  double t0_ = 0.0;  // engine time at the start of rotation
  double radius_ = 0.0, length_ = 0.0, inner_radius_ = 0.0, volume_ = 0.0;
  int ore_ = 0, ball_ = 0, liner_ = 0;
  FillReport report_;
  std::vector<MillSample> history_;
  std::function<void(Mill&, double)> control_;
  std::size_t stale_total_ = 0, queries_total_ = 0, stale_rebuilds_ = 0;
  std::size_t stale_seen_ = 0;  // stale count of the wall already added to stale_total_
};

}  // namespace sagmill::dem
