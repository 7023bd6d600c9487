#pragma once
// The Verlet skin the engine picks: written once here for Simulation::initialize and for
// the callers that need it before it runs (the Mill sizes a periodic slice's mesh overhang
// and the mesh cache by the skin). The least period of a periodic z boundary is beside
// PeriodicZ (periodic_z.hpp).
#include "sagmill/dem/engine/periodic_z.hpp"
#include "sagmill/dem/engine/simulation.hpp"

namespace sagmill::dem {

/// The skin (m) Simulation::initialize uses for a largest sphere diameter d_max:
/// settings.skin when > 0, else settings.skin_fraction × d_max.
inline double effective_skin(const SimulationSettings& settings, double largest_diameter_m) {
  return settings.skin > 0.0 ? settings.skin : settings.skin_fraction * largest_diameter_m;
}

}  // namespace sagmill::dem
