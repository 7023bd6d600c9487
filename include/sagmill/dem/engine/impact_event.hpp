#pragma once
// A contact onset, as the engine records it for the impact spectra (a low header: the
// pair kernel and the probes need the record, not the Simulation).
#include <cstdint>

namespace sagmill::dem {

/// A contact onset (impact), recorded when Simulation::set_record_impacts is on.
struct ImpactEvent {
  std::int32_t material_a = 0;  ///< material of the particle (the lower-index one for a pair)
  std::int32_t material_b = 0;  ///< partner's material, or the wall's
  std::int32_t wall = -1;       ///< wall index for a particle–wall impact, -1 for a pair
  /// Normal relative kinetic energy at onset, ½ m* v_n² (J), v_n = (v_i − v_j)·n at the
  /// first force pass that sees the overlap.
  double normal_energy = 0.0;
};

}  // namespace sagmill::dem
