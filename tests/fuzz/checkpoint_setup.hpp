#pragma once
// The fixed set-up of the checkpoint fuzz target (fuzz_checkpoint.cpp): a tiny turning mill
// (Φ0.5 × 0.1 m, 12 ore spheres of 40 mm, EPSD rolling so that every section of the engine
// state is present), its probes and protocol. The run's drum is the analytic cylinder with
// its two end plates (three walls), built anew after every accepted restore in about a
// millisecond; the drum mesh (24 shell segments, 4 lifters) costs a second under ASan (its
// BVH's distance field), so its wall is built once and fuzzed on its own: each seed carries
// the mesh wall's state of the same run with the mesh drum in section kMeshWallSection.
//
// The seed corpus (tests/fuzz/checkpoint/) holds checkpoints of this run, written by the
// target itself (SAGMILL_FUZZ_WRITE_SEEDS, tests/fuzz/README.md), and the ordinary suite
// checks that they still restore (tests/dem/test_checkpoint_seeds.cpp), so a change of the
// state format that would leave the fuzzer only the refusals shows up there.
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/dem/measure/probes.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::fuzz {

/// The prefix of the run's own sections in the seeds ("run.series", "run.loop.*", ...).
inline constexpr const char* kCheckpointPrefix = "run";
/// The section of a seed that holds the drum mesh wall's state.
inline constexpr const char* kMeshWallSection = "fuzz.mesh_wall";

/// `wall_type`: "cylinder" (the fuzzed run) or "mesh" (the run whose mesh wall state the
/// seeds carry).
inline dem::MillSpec checkpoint_mill(const std::string& wall_type = "cylinder") {
  dem::MillSpec s;
  s.wall_type = wall_type;
  s.drum.diameter_m = 0.5;
  s.drum.length_m = 0.1;
  s.drum.shell_segments = 24;
  s.drum.axial_segments = 1;
  s.drum.lifters.count = 4;
  s.drum.lifters.height_m = 0.03;
  s.drum.lifters.top_width_m = 0.03;
  s.charge.ore_count = 12;
  s.charge.ore_diameter_m = 0.04;
  s.charge.seed = 3;
  s.charge.settle_max_time_s = 1.0;
  dem::MaterialTable m;
  m.add({"ore", 2678.0, 2.3e7, 0.3});
  m.add({"steel", 7850.0, 1.0e10, 0.3});
  m.add({"liner", 7850.0, 1.0e10, 0.3});
  dem::Interaction i;
  i.restitution = 0.5;
  i.sliding_friction = 0.5;
  i.rolling_friction = 0.05;
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b)
      m.set_interaction(a, b, i);
  }
  s.materials = m;
  s.simulation.model.rolling = "epsd";
  s.speed = dem::OmegaSchedule::constant(4.5);  // 70 % of critical (6.26 rad/s)
  return s;
}

inline dem::ProbeSettings checkpoint_probes() {
  dem::ProbeSettings p;
  p.zone.bins = 4;
  p.impact_bins = 8;
  p.profile_bin_deg = 15.0;
  return p;
}

inline dem::RunProtocol checkpoint_protocol() {
  dem::RunProtocol p;
  p.max_time_s = 0.2;
  p.average_s = 0.06;
  p.sample_interval_s = 0.01;
  p.steady.window_s = 0.03;
  p.steady.windows = 3;
  p.steady.relative_tolerance = 0.5;
  return p;
}

inline std::unique_ptr<dem::MillRun> checkpoint_run(const std::string& wall_type = "cylinder") {
  return std::make_unique<dem::MillRun>(checkpoint_mill(wall_type), checkpoint_probes(),
                                        checkpoint_protocol());
}

/// A drum mesh wall as the mesh run's Mill builds it (at rest: its motion is `motion`).
inline std::unique_ptr<dem::MeshDrumWall> checkpoint_mesh_wall(
    std::shared_ptr<const dem::DrumMotion> motion) {
  const dem::MillSpec spec = checkpoint_mill("mesh");
  return std::make_unique<dem::MeshDrumWall>(dem::generate_drum_mesh(dem::simulated_drum(spec)),
                                             std::move(motion),
                                             spec.materials.id(spec.liner_material));
}

/// Writes a valid payload length and checksum into the header of `bytes` (when it has one):
/// the fuzzer's inputs are crafted files that pass those checks, the threat the engine's
/// own validation answers.
inline void stamp_checksum(std::string& bytes) {
  constexpr std::size_t kHeader = 16 + 4 + 4 + 8 + 8;
  if (bytes.size() < kHeader) return;
  const std::uint64_t length = bytes.size() - kHeader;
  const std::uint64_t sum = io::fnv1a64(std::string_view(bytes).substr(kHeader));
  std::memcpy(bytes.data() + 24, &length, sizeof length);
  std::memcpy(bytes.data() + 32, &sum, sizeof sum);
}

}  // namespace sagmill::fuzz
