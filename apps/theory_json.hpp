#pragma once
// The JSON of one ball trajectory as sag_theory --json prints it (docs/sag_theory.md); the
// Python module's sagmill.theory returns the same object as a dict.
#include <cmath>

#include <nlohmann/json.hpp>

#include "sagmill/analytic/ball_trajectory.hpp"
#include "sagmill/analytic/critical_speed.hpp"

namespace sagmill::app {

inline nlohmann::json to_json(const analytic::BallTrajectory& t) {
  const double deg = 180.0 / M_PI;
  return {
      {"radius_m", t.radius_m},
      {"speed_rad_s", t.omega_rad_s},
      {"speed_rpm", t.omega_rad_s * 60.0 / (2.0 * M_PI)},
      {"critical_speed_rad_s", t.critical_speed_rad_s},
      {"critical_speed_rpm", t.critical_speed_rad_s * 60.0 / (2.0 * M_PI)},
      {"paper_critical_speed_rpm", sagmill::analytic::paper_critical_speed_rpm(t.radius_m)},
      {"fraction_of_critical", t.fraction_of_critical},
      {"detachment_angle_rad", t.detachment_angle_rad},
      {"detachment_angle_deg", t.detachment_angle_rad * deg},
      {"launch_speed_m_s", t.launch_speed_m_s},
      {"apex_x_m", t.apex_from_a.x},
      {"apex_y_m", t.apex_from_a.y},
      {"landing_x_m", t.landing_from_a.x},
      {"landing_y_m", t.landing_from_a.y},
      {"detachment_drum_m", {t.detachment_drum.x, t.detachment_drum.y}},
      {"landing_drum_m", {t.landing_drum.x, t.landing_drum.y}},
      {"detachment_polar_angle_deg", t.detachment_polar_angle_rad * deg},
      {"landing_polar_angle_deg", t.landing_polar_angle_rad * deg},
      {"apex_time_s", t.apex_time_s},
      {"flight_time_s", t.flight_time_s},
      {"drop_height_m", t.drop_height_m},
      {"impact_vx_m_s", t.impact_vx_m_s},
      {"impact_vy_m_s", t.impact_vy_m_s},
      {"impact_speed_m_s", t.impact_speed_m_s},
      {"impact_energy_per_kg_J", t.impact_energy_per_kg_J},
      {"ball_mass_kg", t.mass_kg},
      {"impact_energy_J", t.impact_energy_J},
  };
}

}  // namespace sagmill::app
