#pragma once
// The drum's rotation about the z axis (through the origin). One DrumMotion per drum: the
// owner turning the drum (the Mill) advances it, and every wall of the drum (CylinderWall,
// EndPlate, MeshDrumWall) holds it as std::shared_ptr<const DrumMotion> and only reads it.
// ω > 0 turns the drum counter-clockwise seen from +z. The drum frame is the world frame
// turned by θ(t):
//   r_world = Rz(θ) r_drum,   r_drum = Rz(−θ) r_world,
// and a point fixed to the drum moves with v = ω ẑ × r = ω (−y, x, 0).
#include <string>
#include <vector>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::io {
class ConfigSection;
}

namespace sagmill::dem {

/// A prescribed ω(t), piecewise linear: constant before the first and after the last
/// point. θ(t) = ∫₀ᵗ ω dt is integrated exactly (trapezoids between the points).
class OmegaSchedule {
 public:
  OmegaSchedule() : t_{0.0}, w_{0.0}, theta_{0.0} {}  // ω = 0
  static OmegaSchedule constant(double omega_rad_s);
  /// ω0 until t0, linear to ω1 at t1, ω1 after.
  static OmegaSchedule ramp(double omega0_rad_s, double omega1_rad_s, double t0_s, double t1_s);
  /// Points (t_k, ω_k) with strictly increasing t_k; InputError otherwise.
  static OmegaSchedule piecewise_linear(std::vector<double> t_s, std::vector<double> omega_rad_s);

  double omega(double t) const;
  double angle(double t) const;
  double max_abs_omega() const;
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& omegas() const { return w_; }

 private:
  std::vector<double> t_;
  std::vector<double> w_;
  std::vector<double> theta_;  // θ at each t_k
};

/// The drum's time, angle θ and speed ω, in one of two modes:
///  * scheduled: ω(t) and θ(t) of an OmegaSchedule;
///  * driven: a drive (a speed controller, a co-simulated motor) sets ω with set_speed();
///    it holds until the next set_speed(), and θ advances by ω·Δt.
/// advance_to() is the one place where either mode moves the drum: its owner calls it once
/// per step before the forces (the Mill from the engine's pre-force hook); a drive then
/// sets the speed for the next step. Copyable: assigning a new DrumMotion to the owner's
/// object re-configures the drum under the walls that read it.
class DrumMotion {
 public:
  enum class Mode { scheduled, driven };

  /// Driven, at rest: ω = 0 until set_speed().
  DrumMotion();
  /// Scheduled, at t = 0.
  explicit DrumMotion(OmegaSchedule schedule);

  /// Reads [drum.motion]: mode = "constant" (omega_rad_s), "ramp" (omega_start_rad_s,
  /// omega_rad_s, ramp_start_s, ramp_end_s), "schedule" (schedule_time_s,
  /// schedule_omega_rad_s arrays) or "driven" (omega_rad_s = initial ω).
  static DrumMotion from_config(const io::ConfigSection& motion);

  Mode mode() const { return mode_; }
  bool driven() const { return mode_ == Mode::driven; }
  /// Moves the drum to time t. Scheduled: θ(t) and ω(t) of the schedule. Driven: θ
  /// advances by ω·(t − time()) with the ω set last; t must not go backwards (InputError).
  void advance_to(double t);
  /// The drive's speed from now on (InputError unless finite). A scheduled motion becomes
  /// driven at its present time and angle (its schedule is dropped).
  void set_speed(double omega_rad_s);
  /// Restores a state (checkpoints): time, angle and, when driven, ω (scheduled: ω(t)).
  void set_state(double t, double theta, double omega_rad_s);

  double time() const { return t_; }
  double angle() const { return theta_; }
  double omega() const { return omega_; }
  /// The schedule (scheduled mode; ω = 0 when driven).
  const OmegaSchedule& schedule() const { return schedule_; }

  Vec3 to_drum(const Vec3& world) const { return rotate(world, cos_, -sin_); }
  Vec3 to_world(const Vec3& drum) const { return rotate(drum, cos_, sin_); }
  /// Velocity of the drum surface at a world point: ω ẑ × r.
  Vec3 wall_velocity(const Vec3& world) const { return {-omega_ * world.y, omega_ * world.x, 0.0}; }
  /// The drum's angular velocity ω ẑ.
  Vec3 angular_velocity() const { return {0.0, 0.0, omega_}; }

 private:
  static Vec3 rotate(const Vec3& p, double c, double s) {
    return {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
  }
  void update_trig();

  Mode mode_;
  OmegaSchedule schedule_;
  double t_ = 0.0;
  double theta_ = 0.0;
  double omega_ = 0.0;
  double cos_ = 1.0;
  double sin_ = 0.0;
};

}  // namespace sagmill::dem
