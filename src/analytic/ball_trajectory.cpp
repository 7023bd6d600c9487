#include "sagmill/analytic/ball_trajectory.hpp"

#include <cmath>
#include <sstream>

#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::analytic {

double detachment_angle_rad(double radius_m, double omega_rad_s, double gravity_m_s2) {
  const double omega_c = critical_speed_rad_s(radius_m, gravity_m_s2);
  if (!std::isfinite(omega_rad_s) || omega_rad_s < 0.0) {
    std::ostringstream msg;
    msg << "speed must be a finite number >= 0 rad/s, got " << omega_rad_s;
    throw InputError(msg.str());
  }
  if (omega_rad_s >= omega_c) {
    std::ostringstream msg;
    msg << "speed " << omega_rad_s << " rad/s is at or above the critical speed " << omega_c
        << " rad/s of a drum of radius " << radius_m
        << " m: the ball never leaves the shell (centrifuging), so there is no trajectory";
    throw InputError(msg.str());
  }
  // Eq. (2): m g cos α = m v²/R with v = ωR.
  const double cos_alpha = omega_rad_s * omega_rad_s * radius_m / gravity_m_s2;
  return std::acos(cos_alpha);
}

BallTrajectory ball_trajectory(double radius_m, double omega_rad_s, double mass_kg,
                               double gravity_m_s2) {
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) {
    std::ostringstream msg;
    msg << "ball mass must be a positive finite number (kg), got " << mass_kg;
    throw InputError(msg.str());
  }
  BallTrajectory t;
  t.radius_m = radius_m;
  t.omega_rad_s = omega_rad_s;
  t.mass_kg = mass_kg;
  t.gravity_m_s2 = gravity_m_s2;
  t.detachment_angle_rad = detachment_angle_rad(radius_m, omega_rad_s, gravity_m_s2);
  t.critical_speed_rad_s = critical_speed_rad_s(radius_m, gravity_m_s2);
  t.fraction_of_critical = omega_rad_s / t.critical_speed_rad_s;

  const double R = radius_m;
  const double g = gravity_m_s2;
  const double v = omega_rad_s * R;
  const double s = std::sin(t.detachment_angle_rad);
  const double c = std::cos(t.detachment_angle_rad);
  t.launch_speed_m_s = v;

  // Eq. (7): apex D, where dy/dx of the parabola (Eq. 6) vanishes.
  t.apex_from_a = {R * s * c * c, 0.5 * R * s * s * c};
  // Eq. (5): B, the second intersection of the parabola (Eq. 4) with the shell (Eq. 3).
  t.landing_from_a = {4.0 * R * s * c * c, -4.0 * R * s * s * c};

  t.detachment_paper = {-R * s, R * c};
  t.landing_paper = {t.detachment_paper.x + t.landing_from_a.x,
                     t.detachment_paper.y + t.landing_from_a.y};
  t.detachment_drum = {-t.detachment_paper.x, t.detachment_paper.y};
  t.landing_drum = {-t.landing_paper.x, t.landing_paper.y};
  t.detachment_polar_angle_rad = std::atan2(t.detachment_drum.y, t.detachment_drum.x);
  t.landing_polar_angle_rad = std::atan2(t.landing_drum.y, t.landing_drum.x);

  // Horizontal motion is uniform at v cos α; v sin α / g to the apex.
  t.apex_time_s = v > 0.0 ? v * s / g : 0.0;
  t.flight_time_s = v > 0.0 ? t.landing_from_a.x / (v * c) : 0.0;

  // Eq. (8).
  t.drop_height_m = std::abs(t.landing_from_a.y) + t.apex_from_a.y;
  // Eq. (9)–(11): at B the vertical speed is v sin α − g t_B = −3 v sin α exactly.
  t.impact_vx_m_s = v * c;
  t.impact_vy_m_s = 3.0 * v * s;
  t.impact_speed_m_s = v * std::sqrt(9.0 - 8.0 * c * c);
  // Eq. (12).
  t.impact_energy_per_kg_J = 0.5 * t.impact_speed_m_s * t.impact_speed_m_s;
  t.impact_energy_J = mass_kg * t.impact_energy_per_kg_J;
  // Inputs at the edge of a double's range (a speed of 1e-320 rad/s, a mass of 1e308 kg)
  // give an overflowing or undefined result: refused, never printed as inf or null.
  for (const double v : {t.fraction_of_critical, t.detachment_angle_rad, t.apex_from_a.x,
                         t.apex_from_a.y, t.landing_from_a.x, t.landing_from_a.y, t.apex_time_s,
                         t.flight_time_s, t.drop_height_m, t.impact_speed_m_s,
                         t.impact_energy_per_kg_J, t.impact_energy_J, t.landing_polar_angle_rad}) {
    if (!std::isfinite(v)) {
      std::ostringstream msg;
      msg << "the trajectory at R = " << radius_m << " m, speed " << omega_rad_s << " rad/s, mass "
          << mass_kg << " kg, g = " << gravity_m_s2
          << " m/s^2 is not finite (the inputs are at the edge of a double's range)";
      throw InputError(msg.str());
    }
  }
  return t;
}

}  // namespace sagmill::analytic
