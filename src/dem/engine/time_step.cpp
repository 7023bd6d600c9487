#include "sagmill/dem/engine/time_step.hpp"

#include <cmath>
#include <string>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {

double rayleigh_time(double radius, double density, double shear_modulus, double poisson) {
  if (!(radius > 0.0) || !(density > 0.0) || !(shear_modulus > 0.0) || !(poisson > -1.0) ||
      !(poisson < 0.5) || !std::isfinite(radius * density * shear_modulus)) {
    throw InputError("Rayleigh time: needs R > 0, rho > 0, G > 0 and -1 < nu < 0.5 (got R = " +
                     std::to_string(radius) + ", rho = " + std::to_string(density) + ", G = " +
                     std::to_string(shear_modulus) + ", nu = " + std::to_string(poisson) + ")");
  }
  return M_PI * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766);
}

}  // namespace sagmill::dem
