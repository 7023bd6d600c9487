// Mill probes on states whose answers are known: placed spheres, a synthetic charge
// profile, a sphere dropped on a plane.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "dem_test_setup.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/engine/walls.hpp"
#include "sagmill/dem/measure/probes.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::dem;
using namespace sagmill::dem::test;

TEST(DroppingZone, BinsAlongXInFractionsOfTheRadius) {
  DroppingZone z;  // x in [-0.85, 0.35) R, y in [-0.55, 0.15) R, r <= 0.92 R, 12 bins
  const double R = 3.0;
  EXPECT_EQ(z.bin_of(-0.85 * R + 1e-9, -0.2 * R, R), 0);
  EXPECT_EQ(z.bin_of(0.35 * R - 1e-9, -0.2 * R, R), 11);
  EXPECT_EQ(z.bin_of(-0.25 * R + 1e-9, 0.0, R), 6);  // 0.6 R from the left edge: bin 6
  EXPECT_EQ(z.bin_of(0.0, 0.2 * R, R), -1);          // above
  EXPECT_EQ(z.bin_of(0.0, -0.6 * R, R), -1);         // below (the charge bed at rest)
  EXPECT_EQ(z.bin_of(0.5 * R, 0.0, R), -1);          // right of it
  EXPECT_EQ(z.bin_of(-0.84 * R, -0.54 * R, R), -1);  // in the rectangle, but r > 0.92 R
  // Scaling: the same relative point in a drum half the size falls in the same bin.
  EXPECT_EQ(z.bin_of(-0.3 * 1.5, -0.1 * 1.5, 1.5), z.bin_of(-0.3 * R, -0.1 * R, R));
}

TEST(DroppingZone, ConfigIsValidated) {
  auto cfg = sagmill::io::Config::parse("[z]\nx_min_r = 0.5\nx_max_r = 0.1\n", "t.toml");
  EXPECT_THROW(DroppingZone::from_config(cfg.root().section("z")), sagmill::InputError);
  auto ok = sagmill::io::Config::parse("[z]\nbins = 4\ny_max_r = 0.3\n", "t.toml");
  const auto z = DroppingZone::from_config(ok.root().section("z"));
  EXPECT_EQ(z.bins, 4);
  EXPECT_EQ(z.y_max, 0.3);
  auto out = sagmill::io::Config::parse("[z]\nr_max_r = 1.5\n", "t.toml");
  EXPECT_THROW(DroppingZone::from_config(out.root().section("z")), sagmill::InputError);
}

TEST(ChargeProfile, ShoulderAndToeAreTheEndsOfTheFullRun) {
  // 72 bins of 5°: bin b covers φ in [-180 + 5b, -175 + 5b). Charge from φ = -40° to 60°.
  std::vector<double> m(72, 0.0);
  for (int b = 28; b < 48; ++b)
    m[static_cast<std::size_t>(b)] = 10.0 + (b == 30 ? 5.0 : 0.0);
  m[50] = 2.0;  // a few thrown particles beyond the shoulder: below the threshold
  m[10] = 3.0;
  auto [shoulder, toe] = shoulder_and_toe(m, 5.0, 0.5);
  EXPECT_DOUBLE_EQ(shoulder, 60.0);
  EXPECT_DOUBLE_EQ(toe, -40.0);
  // A run across φ = ±180° (charge carried over the top) is followed through the seam.
  std::vector<double> w(72, 0.0);
  for (int b : {68, 69, 70, 71, 0, 1, 2})
    w[static_cast<std::size_t>(b)] = 1.0;
  std::tie(shoulder, toe) = shoulder_and_toe(w, 5.0, 0.5);
  EXPECT_DOUBLE_EQ(shoulder, 195.0);  // -180 + 3 * 5 + 360
  EXPECT_DOUBLE_EQ(toe, 160.0);
}

TEST(Probes, SampleOfPlacedSpheresInFreeFlight) {
  Simulation sim(no_gravity(), table1(pair(0.5, 0.5)));
  const double R = 1.0, r = 0.02;
  // Three in the zone (bins 1, 1 and 11 of 12 over [-0.85, 0.35)), one far above, one at
  // the bottom of the shell band; all well apart, so none touches.
  sim.add_particle({{-0.7, -0.2, 0}, {1, 0, 0}, {}, r, kOre});
  sim.add_particle({{-0.72, 0.0, 0}, {0, 2, 0}, {}, r, kOre});
  sim.add_particle({{0.25, -0.3, 0}, {}, {}, r, kSteel});
  sim.add_particle({{0.0, 0.6, 0}, {}, {}, r, kOre});
  sim.add_particle({{0.1, -0.95, 0}, {}, {}, r, kOre});
  sim.initialize();
  ProbeSettings s;
  s.drum_radius_m = R;
  std::vector<std::uint32_t> counts;
  const ProbeSample p = sample_probes(sim, s, DrumState{1.5, 0.0, -10.0, 15.0}, counts);
  EXPECT_EQ(p.nz_all, 3.0);
  EXPECT_EQ(p.nz_free, 3.0);
  EXPECT_EQ(p.nz_bins_all[1], 2.0);
  EXPECT_EQ(p.nz_bins_all[11], 1.0);
  EXPECT_EQ(p.free_flight_fraction, 1.0);
  EXPECT_EQ(p.carried_over_fraction, 0.0);
  EXPECT_EQ(p.contacts, 0.0);
  const double m_ore = 2678.0 * 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(p.kinetic_energy_j, 0.5 * m_ore * (1.0 + 4.0), 1e-12);
  // Centre of mass (mass-weighted) and its angle from the bottom toward the rotation.
  const double m_st = m_ore * 7850.0 / 2678.0, M = 4 * m_ore + m_st;
  const double cx = (m_ore * (-0.7 - 0.72 + 0.0 + 0.1) + m_st * 0.25) / M;
  const double cy = (m_ore * (-0.2 + 0.0 + 0.6 - 0.95) + m_st * -0.3) / M;
  EXPECT_NEAR(p.com_angle_deg, std::atan2(cx, -cy) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(p.com_radius_m, std::hypot(cx, cy), 1e-12);
  EXPECT_EQ(p.drum.power_w, 15.0);
}

TEST(Probes, ParticlesResTingInContactAreNotInFreeFlight) {
  SimulationSettings st;
  Simulation sim(st, table1(pair(0.5, 0.5)));
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, -0.3, 0}, Vec3{0, 1, 0}, kLiner));
  sim.add_particle({{-0.5, -0.3 + 0.0199, 0}, {}, {}, 0.02, kOre});  // pressed into the plane
  sim.add_particle({{0.0, 0.5, 0}, {}, {}, 0.02, kOre});
  sim.initialize();
  ProbeSettings s;
  s.drum_radius_m = 1.0;
  std::vector<std::uint32_t> counts;
  const ProbeSample p = sample_probes(sim, s, DrumState{}, counts);
  EXPECT_EQ(counts[sim.index_of(0)], 1u);
  EXPECT_EQ(counts[sim.index_of(1)], 0u);
  EXPECT_EQ(p.nz_all, 1.0);   // (-0.5, -0.28) is in the zone
  EXPECT_EQ(p.nz_free, 0.0);  // but touches the plane
  EXPECT_EQ(p.free_flight_fraction, 0.5);
}

// The overload that takes another code's frame (bench_side_by_side measure-liggghts) must
// give the engine's sample when handed the engine's own particles and contact counts.
TEST(Probes, FrameOverloadGivesTheEngineSample) {
  SimulationSettings st;
  Simulation sim(st, table1(pair(0.5, 0.5)));
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, -0.3, 0}, Vec3{0, 1, 0}, kLiner));
  sim.add_particle({{-0.5, -0.3 + 0.0199, 0}, {0.3, 0, 0}, {0, 0, 2}, 0.02, kOre});
  sim.add_particle({{-0.5, -0.3 + 0.0597, 0}, {}, {}, 0.02, kOre});  // on top of the first
  sim.add_particle({{0.2, 0.5, 0}, {0, -1, 0}, {}, 0.02, kSteel});
  sim.add_particle({{0.9, -0.1, 0}, {}, {}, 0.02, kOre});  // in the shell band
  sim.initialize();
  ProbeSettings s;
  s.drum_radius_m = 1.0;
  const DrumState drum{1.5, 0.25, 30.0, 45.0};
  std::vector<std::uint32_t> counts;
  const ProbeSample a = sample_probes(sim, s, drum, counts);
  const ProbeSample b =
      sample_probes(sim.particles(), counts, sim.contact_count(), sim.time(), s, drum);
  EXPECT_EQ(a.values(), b.values());
  EXPECT_EQ(a.nz_bins_all, b.nz_bins_all);
  EXPECT_EQ(a.nz_bins_free, b.nz_bins_free);
  EXPECT_EQ(a.band_mass, b.band_mass);
  EXPECT_EQ(a.free_flight_fraction, 0.5);  // the pair touching each other and the plane
  std::vector<std::uint32_t> wrong(counts.size() + 1, 0);
  EXPECT_THROW(sample_probes(sim.particles(), wrong, 0, 0.0, s, drum), std::invalid_argument);
}

TEST(ImpactSpectrum, DroppedSphereHitsWithItsFallEnergy) {
  SimulationSettings st;
  Simulation sim(st, table1(pair(0.5, 0.5)));
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 1, 0}, kLiner));
  const double r = 0.0375, v0 = 3.0;
  sim.add_particle({{0, r + 0.01, 0}, {0, -v0, 0}, {}, r, kOre});
  sim.set_record_impacts(true);
  sim.initialize();
  ImpactSpectra spectra;
  std::vector<ImpactEvent> ev;
  for (int k = 0; k < 400; ++k) {
    sim.step(1);
    sim.take_impacts(ev);
    spectra.add(ev, sim.materials());
  }
  const double m = 2678.0 * 4.0 / 3.0 * M_PI * r * r * r;
  // Speed at the plane after falling 1 cm from 3 m/s.
  const double v = std::sqrt(v0 * v0 + 2 * sagmill::analytic::kStandardGravity * 0.01);
  ASSERT_EQ(spectra.pairs().size(), 1u);
  const auto& p = spectra.pairs().begin()->second;
  EXPECT_EQ(p.name, "ore-wall(liner)");
  // The first rebound (e = 0.5, 0.75 m/s up, ~0.03 m) lands again within 400 steps of
  // 0.27 ms? No: flight 2 x 0.77/9.81 = 0.16 s > 0.11 s, so exactly one impact.
  EXPECT_EQ(p.impacts, 1.0);
  EXPECT_NEAR(p.impact_energy_j, 0.5 * m * v * v, 0.02 * 0.5 * m * v * v);
  EXPECT_NEAR(p.dissipated_energy_j, 0.75 * p.impact_energy_j, 1e-12);
  EXPECT_EQ(p.impact.total(), 1.0);
  // Checkpointed spectra come back with the same bins.
  sagmill::io::CheckpointFile f;
  spectra.save(f, "sp");
  ImpactSpectra back;
  back.restore(f, "sp", sim.materials());
  const auto& q = back.pairs().begin()->second;
  for (std::size_t b = 0; b < p.impact.bins(); ++b)
    EXPECT_EQ(q.impact.count(b), p.impact.count(b));
  EXPECT_EQ(q.impact_energy_j, p.impact_energy_j);
}

}  // namespace
