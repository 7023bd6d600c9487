#include "sagmill/dem/measure/axial_inertia.hpp"

#include <cmath>

namespace sagmill::dem {

AxialInertia axial_inertia(const ParticleData& p) {
  AxialInertia a;
  a.particles = p.size();
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.mass[i];
    a.mass_kg += m;
    a.inertia_kg_m2 += m * (p.x[i] * p.x[i] + p.y[i] * p.y[i]);
    a.own_inertia_kg_m2 += p.inertia[i];
    mx += m * p.x[i];
    my += m * p.y[i];
  }
  a.inertia_kg_m2 += a.own_inertia_kg_m2;
  if (a.mass_kg > 0.0) {
    a.radius_of_gyration_m = std::sqrt(a.inertia_kg_m2 / a.mass_kg);
    a.centre_of_mass_radius_m = std::hypot(mx, my) / a.mass_kg;
  }
  return a;
}

}  // namespace sagmill::dem
