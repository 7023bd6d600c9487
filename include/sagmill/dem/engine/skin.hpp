#pragma once
// The Verlet skin the engine picks, and the least period of a periodic z boundary: written
// once here for Simulation::initialize and for the callers that need them before it runs
// (the Mill sizes a periodic slice's mesh overhang and the mesh cache by the skin, and
// refuses a slice too short for the neighbour grid).
#include "sagmill/dem/engine/simulation.hpp"

namespace sagmill::dem {

/// The skin (m) Simulation::initialize uses for a largest sphere diameter d_max:
/// settings.skin when > 0, else settings.skin_fraction × d_max.
inline double effective_skin(const SimulationSettings& settings, double largest_diameter_m) {
  return settings.skin > 0.0 ? settings.skin : settings.skin_fraction * largest_diameter_m;
}

/// Neighbour-grid cells a periodic period must hold: a cell is at least d_max + skin wide,
/// and with fewer the z-neighbours n_z − 1, 0, 1 of cell 0 are not distinct (a pair could be
/// listed twice).
constexpr int kPeriodicMinCells = 3;

/// The least period (m) of a periodic z boundary: 3 cells of d_max + skin.
inline double periodic_min_period(double largest_diameter_m, double skin_m) {
  return kPeriodicMinCells * (largest_diameter_m + skin_m);
}

/// True when `period_m` holds the 3 cells (false for NaN).
inline bool periodic_period_fits(double period_m, double largest_diameter_m, double skin_m) {
  return period_m >= periodic_min_period(largest_diameter_m, skin_m);
}

}  // namespace sagmill::dem
