#include "sagmill/analytic/critical_speed.hpp"

#include <cmath>
#include <string>

#include "sagmill/io/error.hpp"

namespace sagmill::analytic {
namespace {

void require_positive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(std::string(name) + " must be a positive finite number, got " +
                     std::to_string(value));
  }
}

}  // namespace

double critical_speed_rad_s(double radius_m, double gravity_m_s2) {
  require_positive(radius_m, "drum radius (m)");
  require_positive(gravity_m_s2, "gravity (m/s^2)");
  return std::sqrt(gravity_m_s2 / radius_m);
}

double critical_speed_rpm(double radius_m, double gravity_m_s2) {
  return critical_speed_rad_s(radius_m, gravity_m_s2) * 60.0 / (2.0 * M_PI);
}

double paper_critical_speed_rpm(double radius_m) {
  require_positive(radius_m, "drum radius (m)");
  return 30.0 / std::sqrt(radius_m);
}

double fraction_of_critical(double omega_rad_s, double radius_m, double gravity_m_s2) {
  if (!std::isfinite(omega_rad_s)) throw InputError("speed (rad/s) must be finite");
  return omega_rad_s / critical_speed_rad_s(radius_m, gravity_m_s2);
}

}  // namespace sagmill::analytic
