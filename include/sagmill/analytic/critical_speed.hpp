#pragma once
// Critical speed of a tumbling mill: the speed at which a particle on the shell
// (no slip, particle size neglected) is held by centrifugal force at the top,
// m ω² R = m g, so ω_c = √(g/R).

namespace sagmill::analytic {

/// Standard gravity (m/s²), the default everywhere in sagmill.
inline constexpr double kStandardGravity = 9.80665;

/// ω_c = √(g/R) in rad/s. InputError for non-positive or non-finite R or g.
double critical_speed_rad_s(double radius_m, double gravity_m_s2 = kStandardGravity);

/// n_c = ω_c · 60 / (2π) in revolutions per minute.
double critical_speed_rpm(double radius_m, double gravity_m_s2 = kStandardGravity);

/// The paper's rule of thumb n_c = 30/√R (rpm, R in m); it takes √g ≈ π, so it is
/// 0.3 % above the exact value for g = 9.80665 m/s².
double paper_critical_speed_rpm(double radius_m);

/// ω / ω_c.
double fraction_of_critical(double omega_rad_s, double radius_m,
                            double gravity_m_s2 = kStandardGravity);

}  // namespace sagmill::analytic
