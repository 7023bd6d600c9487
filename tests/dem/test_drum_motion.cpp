// The drum's motion: θ(t) from ω(t) (constant, ramp, schedule, driven), world ↔ drum
// transforms, and the wall velocity ω ẑ × r.
#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/dem/drum/drum_motion.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

TEST(DrumMotion, ConstantRampAndScheduleAnglesAreExactIntegrals) {
  const OmegaSchedule c = OmegaSchedule::constant(1.5);
  EXPECT_DOUBLE_EQ(c.angle(2.0), 3.0);
  EXPECT_DOUBLE_EQ(c.omega(10.0), 1.5);
  const OmegaSchedule r = OmegaSchedule::ramp(0.0, 1.6, 1.0, 3.0);
  EXPECT_DOUBLE_EQ(r.angle(1.0), 0.0);
  EXPECT_DOUBLE_EQ(r.omega(2.0), 0.8);
  EXPECT_NEAR(r.angle(2.0), 0.5 * 0.8 * 1.0, 1e-15);  // ½ a t², a = 0.8 rad/s²
  EXPECT_NEAR(r.angle(5.0), 0.5 * 1.6 * 2.0 + 1.6 * 2.0, 1e-14);
  const OmegaSchedule s =
      OmegaSchedule::piecewise_linear({0.0, 1.0, 2.0, 4.0}, {1.0, 2.0, 0.5, 0.5});
  // Against a fine midpoint sum of ω(t).
  for (double T : {0.3, 1.0, 1.7, 3.2, 6.0}) {
    double sum = 0.0;
    const int n = 200000;
    for (int k = 0; k < n; ++k)
      sum += s.omega((k + 0.5) * T / n) * T / n;
    EXPECT_NEAR(s.angle(T), sum, 1e-9) << T;
  }
  EXPECT_DOUBLE_EQ(s.max_abs_omega(), 2.0);
  EXPECT_THROW(OmegaSchedule::piecewise_linear({0.0, 0.0}, {1.0, 1.0}), InputError);
  EXPECT_THROW(OmegaSchedule::piecewise_linear({0.0}, {1.0, 1.0}), InputError);
}

TEST(DrumMotion, TransformsRoundTripAndWallVelocityIsOmegaCrossR) {
  DrumMotion f(OmegaSchedule::constant(1.5));
  f.advance_to(0.7);
  EXPECT_DOUBLE_EQ(f.angle(), 1.05);
  const Vec3 p{1.2, -2.5, 3.3};
  const Vec3 back = f.to_world(f.to_drum(p));
  EXPECT_LE(norm(back - p), 1e-15);
  // θ > 0 is counter-clockwise seen from +z: the drum's +x axis is at angle θ in the world.
  const Vec3 ex = f.to_world({1, 0, 0});
  EXPECT_NEAR(ex.x, std::cos(1.05), 1e-15);
  EXPECT_NEAR(ex.y, std::sin(1.05), 1e-15);
  EXPECT_EQ(f.to_drum(p).z, p.z);
  const Vec3 v = f.wall_velocity(p);
  EXPECT_EQ(v, (Vec3{-1.5 * p.y, 1.5 * p.x, 0.0}));
  EXPECT_NEAR(dot(v, Vec3{p.x, p.y, 0}), 0.0, 1e-15);
  // A point fixed in the drum moves with exactly that velocity (central difference).
  DrumMotion g(OmegaSchedule::ramp(0.5, 1.5, 0.0, 2.0));
  const Vec3 q_drum{2.0, 1.0, 0.5};
  const double t = 0.9, h = 1e-6;
  g.advance_to(t + h);
  const Vec3 a = g.to_world(q_drum);
  g.advance_to(t - h);
  const Vec3 b = g.to_world(q_drum);
  g.advance_to(t);
  const Vec3 fd = (a - b) / (2 * h);
  EXPECT_LE(norm(fd - g.wall_velocity(g.to_world(q_drum))), 1e-8);
}

TEST(DrumMotion, DrivenModeFollowsTheCallerStepByStep) {
  DrumMotion f;
  EXPECT_EQ(f.mode(), DrumMotion::Mode::driven);
  EXPECT_EQ(f.omega(), 0.0);
  f.set_speed(1.0);
  f.advance_to(0.5);
  f.set_speed(2.0);
  f.advance_to(1.0);
  EXPECT_DOUBLE_EQ(f.angle(), 0.5 + 1.0);
  EXPECT_DOUBLE_EQ(f.omega(), 2.0);
  EXPECT_THROW(f.advance_to(0.9), InputError);
  EXPECT_THROW(f.set_speed(std::nan("")), InputError);
  f.set_state(10.0, 3.0, 0.25);
  EXPECT_EQ(f.angle(), 3.0);
  EXPECT_EQ(f.omega(), 0.25);
}

// A drive taking over a scheduled drum: from the schedule's time and angle on, at its ω.
TEST(DrumMotion, ADriveTakesOverAScheduledDrumWhereItIs) {
  DrumMotion p(OmegaSchedule::constant(1.0));
  EXPECT_EQ(p.mode(), DrumMotion::Mode::scheduled);
  p.advance_to(2.0);
  const double theta = p.angle();
  const Vec3 q = p.to_world({1.0, 0.0, 0.0});
  p.set_speed(2.0);
  EXPECT_TRUE(p.driven());
  EXPECT_EQ(p.time(), 2.0);
  EXPECT_EQ(p.angle(), theta);
  EXPECT_EQ(p.to_world({1.0, 0.0, 0.0}), q);  // the pose is the same
  EXPECT_EQ(p.omega(), 2.0);
  p.advance_to(2.5);
  EXPECT_DOUBLE_EQ(p.angle(), theta + 2.0 * 0.5);
}

TEST(DrumMotion, FromConfig) {
  auto load = [](const std::string& text) {
    const io::Config c = io::Config::parse(text, "m.toml");
    DrumMotion f = DrumMotion::from_config(c.root().section("motion"));
    c.reject_unknown_keys();
    return f;
  };
  EXPECT_DOUBLE_EQ(load("[motion]\nomega_rad_s = 1.5\n").schedule().omega(3.0), 1.5);
  const DrumMotion r =
      load("[motion]\nmode = \"ramp\"\nomega_rad_s = 1.6\nramp_start_s = 0.0\nramp_end_s = 2.0\n");
  EXPECT_DOUBLE_EQ(r.schedule().omega(1.0), 0.8);
  const DrumMotion s = load(
      "[motion]\nmode = \"schedule\"\nschedule_time_s = [0, 1, 2]\n"
      "schedule_omega_rad_s = [0, 1.5, 1.5]\n");
  EXPECT_DOUBLE_EQ(s.schedule().omega(0.5), 0.75);
  EXPECT_EQ(load("[motion]\nmode = \"driven\"\nomega_rad_s = 0.3\n").omega(), 0.3);
  EXPECT_THROW(load("[motion]\nmode = \"spin\"\n"), InputError);
  EXPECT_THROW(
      load("[motion]\nmode = \"ramp\"\nomega_rad_s = 1\nramp_start_s = 3\nramp_end_s = 2\n"),
      InputError);
  EXPECT_THROW(load("[motion]\nomgea_rad_s = 1.5\n"), InputError);
}

}  // namespace
}  // namespace sagmill::dem
