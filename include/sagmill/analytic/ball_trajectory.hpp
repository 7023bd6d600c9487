#pragma once
// The paper's §2 model of a grinding ball thrown from the shell (Eqs. 1–12): the ball
// rides the shell without slip until the wall's normal force vanishes at the
// detachment point A, then flies on a parabola until it meets the shell again at B.
//
// Two frames are reported:
//  * paper frame (Fig. 4): the mill turns clockwise seen from the reader, A is at
//    (−R sin α, R cos α) about the centre O, and "from A" coordinates are taken with
//    the origin at A, x toward the flight direction, y up;
//  * drum frame (sagmill's convention): axis along z through O, gravity along −y,
//    ω > 0 turns counter-clockwise seen from +z, so A is at (+R sin α, R cos α) and
//    the ball flies toward −x. It is the paper frame mirrored in x.

namespace sagmill::analytic {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct BallTrajectory {
  // Inputs.
  double radius_m = 0.0;
  double omega_rad_s = 0.0;
  double mass_kg = 0.0;
  double gravity_m_s2 = 0.0;

  double critical_speed_rad_s = 0.0;
  double fraction_of_critical = 0.0;
  double launch_speed_m_s = 0.0;      ///< v = ωR, tangential speed at A
  double detachment_angle_rad = 0.0;  ///< α = γ: angle of OA from the vertical, cos α = ω²R/g

  Point2 apex_from_a;       ///< D − A, paper axes (Eq. 7)
  Point2 landing_from_a;    ///< B − A, paper axes (Eq. 5)
  Point2 detachment_paper;  ///< A about O, paper frame
  Point2 landing_paper;     ///< B about O, paper frame
  Point2 detachment_drum;   ///< A about O, drum frame
  Point2 landing_drum;      ///< B about O, drum frame
  /// Polar angles (atan2, counter-clockwise from +x) of A and B in the drum frame.
  double detachment_polar_angle_rad = 0.0;
  double landing_polar_angle_rad = 0.0;

  double apex_time_s = 0.0;    ///< A → D
  double flight_time_s = 0.0;  ///< A → B
  double drop_height_m = 0.0;  ///< H = |y_B| + y_D = 4.5 R sin²α cos α (Eq. 8)

  double impact_vx_m_s = 0.0;           ///< v cos α, horizontal (Eq. 9)
  double impact_vy_m_s = 0.0;           ///< 3 v sin α, downward (Eq. 9)
  double impact_speed_m_s = 0.0;        ///< v √(9 − 8 cos²α) (Eq. 11)
  double impact_energy_per_kg_J = 0.0;  ///< ½ v_B² (Eq. 12 per unit mass)
  double impact_energy_J = 0.0;         ///< ½ m v_B² (Eq. 12)
};

/// Detachment angle α from cos α = ω²R/g (Eq. 2 with v = ωR). InputError unless
/// 0 ≤ ω < ω_c and R, g are positive and finite.
double detachment_angle_rad(double radius_m, double omega_rad_s, double gravity_m_s2);

/// The whole §2 trajectory for drum radius R, speed ω and ball mass m.
/// InputError for ω at or above critical, negative ω, non-positive R, m or g, and
/// non-finite input.
BallTrajectory ball_trajectory(double radius_m, double omega_rad_s, double mass_kg,
                               double gravity_m_s2);

}  // namespace sagmill::analytic
