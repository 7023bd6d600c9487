#pragma once
// The Rayleigh time: how long a Rayleigh surface wave takes to cross a sphere, the usual
// DEM time-step scale (EDEM, LIGGGHTS).
namespace sagmill::dem {

/// T_R = π R √(ρ/G) / (0.1631 ν + 0.8766). InputError on non-physical input.
double rayleigh_time(double radius, double density, double shear_modulus, double poisson);

}  // namespace sagmill::dem
