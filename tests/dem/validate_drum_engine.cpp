// Validation of the drum in the full engine against closed forms:
//  * a sphere sliding and rolling on a floor of many triangles (MeshDrumWall) feels, step by
//    step, the force and torque of one analytic plane (PlaneWall), to 1e-9 relative;
//  * a sphere released at the paper's detachment point A with the wall's speed lands at the
//    paper's point B (Eq. 5, analytic::ball_trajectory) within 1 % of R, for the mesh drum
//    and the analytic cylinder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "dem_test_setup.hpp"
#include "mesh_test_util.hpp"
#include "sagmill/analytic/ball_trajectory.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/drum/cylinder_wall.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"

namespace sagmill::dem {
namespace {

double rel(const Vec3& a, const Vec3& b) {
  const double s = std::max(norm(a), norm(b));
  return s > 0.0 ? norm(a - b) / s : 0.0;
}

TEST(ValidateDrumEngine, SphereOnManyTrianglesFeelsOneAnalyticPlane) {
  // Floor z = 0 of 2 × 20 × 20 irregular triangles, 0.1 m cells; gravity −z.
  SimulationSettings s;
  s.gravity = {0.0, 0.0, -sagmill::analytic::kStandardGravity};
  s.model.rolling = "cdt";
  s.time_step = 2e-5;
  const MaterialTable mat = test::table1(test::pair(0.5, 0.4, 0.05));
  Simulation mesh_sim(s, mat), plane_sim(s, mat);
  const TriangleMesh floor =
      tm::flat_grid(20, 1.0, 5, tm::Rotation::about({0, 0, 1}, 0.0), Vec3{0, 0, 0});
  mesh_sim.add_wall(
      std::make_unique<MeshDrumWall>(floor, std::make_shared<DrumMotion>(), test::kLiner));
  plane_sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, test::kLiner));
  const double r = 0.04;
  ParticleSpec p;
  p.position = {-0.8, -0.6, r - 4e-4};  // pressed in: it bounces, then slides and rolls
  p.velocity = {1.6, 1.2, 0.0};
  p.angular_velocity = {-5.0, 12.0, 3.0};
  p.radius = r;
  p.material = test::kOre;
  mesh_sim.add_particle(p);
  plane_sim.add_particle(p);
  double max_f = 0.0, max_t = 0.0;
  int in_contact = 0;
  for (int k = 0; k < 40000; ++k) {  // 0.8 s
    mesh_sim.step();
    plane_sim.step();
    const ParticleData& a = mesh_sim.particles();
    const ParticleData& b = plane_sim.particles();
    max_f = std::max(max_f, rel(a.force(0), b.force(0)));
    max_t = std::max(max_t, rel(a.torque(0), b.torque(0)));
    in_contact += plane_sim.wall_contact_count() > 0 ? 1 : 0;
    ASSERT_EQ(mesh_sim.wall_contact_count(), plane_sim.wall_contact_count()) << "step " << k;
  }
  const ParticleData& a = mesh_sim.particles();
  // It crossed many cells (edges and vertices) while in contact.
  const double travelled = std::hypot(a.x[0] + 0.8, a.y[0] + 0.6);
  std::printf("mesh vs plane: max relative force %.2e, torque %.2e over %d contact steps, %.2f m\n",
              max_f, max_t, in_contact, travelled);
  EXPECT_GT(travelled, 0.5);  // > 5 cells
  EXPECT_GT(in_contact, 20000);
  EXPECT_LT(max_f, 1e-9);
  EXPECT_LT(max_t, 1e-9);
  EXPECT_LT(rel(a.position(0), plane_sim.particles().position(0)), 1e-9);
}

// Releases a sphere at A and returns its centre when it first touches the shell again; the
// wall turns with `motion`, which the engine's pre-force hook advances.
Vec3 land(std::unique_ptr<Wall> wall, const std::shared_ptr<DrumMotion>& motion,
          const analytic::BallTrajectory& b, double r, double omega) {
  SimulationSettings s;
  s.gravity = {0.0, -sagmill::analytic::kStandardGravity, 0.0};
  s.time_step = 2e-5;
  Simulation sim(s, test::table1(test::pair(0.5, 0.5)));
  sim.add_wall(std::move(wall));
  sim.set_pre_force_hook([motion](Simulation&, double t) { motion->advance_to(t); }, false);
  ParticleSpec p;
  // 1 mm inside the centre's circle so that the release is clear of the polygon shell.
  const double k = (b.radius_m - 1e-3) / b.radius_m;
  p.position = {k * b.detachment_drum.x, k * b.detachment_drum.y, 0.15};
  p.velocity = {-omega * b.detachment_drum.y, omega * b.detachment_drum.x, 0.0};
  p.radius = r;
  p.material = test::kOre;
  sim.add_particle(p);
  sim.initialize();
  EXPECT_EQ(sim.wall_contact_count(), 0u);
  for (int n = 0; n < 200000; ++n) {
    sim.step();
    if (sim.wall_contact_count() > 0) return sim.particles().position(0);
  }
  ADD_FAILURE() << "never landed";
  return {};
}

TEST(ValidateDrumEngine, ReleasedAtALandsAtBOfEquation5) {
  const double R = 3.0, r = 0.02, omega = 1.5;
  const analytic::BallTrajectory b =
      analytic::ball_trajectory(R - r, omega, 1.0, sagmill::analytic::kStandardGravity);
  DrumParameters d;
  d.diameter_m = 2.0 * R;
  d.length_m = 0.3;
  d.axial_segments = 1;
  d.lifters.count = 0;
  const auto mesh_motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(omega));
  const Vec3 mesh_b =
      land(std::make_unique<MeshDrumWall>(generate_drum_mesh(d), mesh_motion, test::kLiner),
           mesh_motion, b, r, omega);
  const auto cyl_motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(omega));
  const Vec3 cyl_b =
      land(std::make_unique<CylinderWall>(R, test::kLiner, cyl_motion), cyl_motion, b, r, omega);
  const double e_mesh = std::hypot(mesh_b.x - b.landing_drum.x, mesh_b.y - b.landing_drum.y);
  const double e_cyl = std::hypot(cyl_b.x - b.landing_drum.x, cyl_b.y - b.landing_drum.y);
  std::printf("landing error: mesh %.4f %% of R, cylinder %.4f %% of R (B = %.4f, %.4f)\n",
              100.0 * e_mesh / R, 100.0 * e_cyl / R, b.landing_drum.x, b.landing_drum.y);
  EXPECT_LT(e_mesh, 0.01 * R);
  EXPECT_LT(e_cyl, 0.01 * R);
  // B is well away from A (a real flight, not a touch at the release).
  EXPECT_GT(
      std::hypot(b.landing_drum.x - b.detachment_drum.x, b.landing_drum.y - b.detachment_drum.y),
      R);
}

}  // namespace
}  // namespace sagmill::dem
