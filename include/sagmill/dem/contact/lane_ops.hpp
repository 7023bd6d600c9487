#pragma once
// What the contact kernels need of their number type beyond + - * / and comparisons.
//
// Each kernel of the law (normal_hertz.hpp ... rolling_epsd.hpp, contact_law.hpp) is written
// once, for a lane type T: double for one contact (the walls), or a 2-lane vector for two
// contacts at once (the sphere pairs; its Lanes specialisation is private to the engine,
// src/dem/contact/two_lanes.hpp, so that no SSE2 intrinsic is installed). A branch of the law
// becomes a per-lane select; any()/all() of its mask skip the side no lane needs, which for
// double is the plain branch again.
//
// A trait rather than free overloads: the 2-lane type is a built-in vector, so argument-
// dependent lookup has no namespace to search, and overloads declared after these templates
// would not be found when they are instantiated. 3-vector operations (dot, cross, norm2, the
// operators) are free functions of Vec3 and of the 2-lane vector, found by that lookup.
#include <cmath>
#include <utility>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

/// Specialised for each lane type T: `Vec` (its 3-vector), splat (one double in every lane),
/// sqrt, abs, any/all (of a comparison's mask), select(mask, a, b) of 3-vectors.
template <class T>
struct Lanes;

template <>
struct Lanes<double> {
  using Vec = Vec3;
  static double splat(double a) { return a; }
  static double sqrt(double a) { return std::sqrt(a); }
  static double abs(double a) { return std::fabs(a); }
  static bool any(bool m) { return m; }
  static bool all(bool m) { return m; }
  // Component by component, not `m ? a : b`: that picks a reference, and the vector it
  // points to can then no longer live in registers.
  static Vec3 select(bool m, const Vec3& a, const Vec3& b) {
    return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
  }
};

/// The 3-vector of lane type T.
template <class T>
using LaneVec = typename Lanes<T>::Vec;

/// The lane type of a 3-vector type (what its dot product is).
template <class V>
using LaneOf = decltype(dot(std::declval<const V&>(), std::declval<const V&>()));

}  // namespace sagmill::dem
