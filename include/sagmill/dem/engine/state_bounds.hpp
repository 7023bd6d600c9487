#pragma once
// What a restored state is held to besides the set-up it must match. A checkpoint is
// untrusted input (docs/security.md): Simulation::restore_state refuses a state whose
// particles lie outside the domain or move faster than any granular flow before it uses
// any of it.
#include <algorithm>
#include <cmath>
#include <string>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

struct StateBounds {
  /// The box every particle centre (and every reference position of the neighbour list)
  /// must lie in (m). The default, ±10 km about the origin, suits any set-up; a caller that
  /// knows its domain passes that with a margin (the Mill: the drum's bounding box enlarged
  /// by its largest side).
  Vec3 lo{-1e4, -1e4, -1e4};
  Vec3 hi{1e4, 1e4, 1e4};
  /// The fastest a particle centre, or its surface by its spin, may move (m/s): the speed of
  /// sound in steel is 6 km/s, the impacts of a tumbling mill stay below 20 m/s.
  double max_speed_m_s = 1e4;
  /// What the box is, for messages.
  std::string what = "the engine's default bounds, 10 km about the origin";

  bool contains(const Vec3& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  double largest_side() const { return std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}); }
};

}  // namespace sagmill::dem
