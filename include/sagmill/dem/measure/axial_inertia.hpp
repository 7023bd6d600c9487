#pragma once
// The moment of inertia of the particles about the drum axis (z through the origin), as a
// rigid body frozen in its present positions: I_z = Σ m_i (x_i² + y_i²) + Σ I_i, where
// I_i is each sphere's own moment about its centre (2/5 m r² for a solid sphere, as the
// engine stores it). The drive reads it as the charge's share of the mill's inertia
// (control::MillInertia); a live co-simulation can read it from the state at any step.
// Summed in particle index order: the same bits for any thread count.
#include "sagmill/dem/engine/particles.hpp"

namespace sagmill::dem {

struct AxialInertia {
  double mass_kg = 0.0;
  double inertia_kg_m2 = 0.0;         ///< about the z axis, own moments included
  double own_inertia_kg_m2 = 0.0;     ///< Σ I_i alone (the spheres' spin about their centres)
  double radius_of_gyration_m = 0.0;  ///< √(I_z / m); 0 for no particles
  /// Distance of the centre of mass from the axis (m): a point mass there is the least
  /// I_z the same mass could have (m r_cm² ≤ I_z).
  double centre_of_mass_radius_m = 0.0;
  std::size_t particles = 0;
};

/// I_z of every particle in `p` about the z axis.
AxialInertia axial_inertia(const ParticleData& p);

}  // namespace sagmill::dem
