#pragma once
// The 2-lane type of the contact law (lane_ops.hpp): two contacts in one SSE2 register,
// lane 0 of every value belonging to one, lane 1 to the other.
//
// Why: the law in double keeps ~40 values live and the baseline x86-64 target has 16 XMM
// registers, so a third of its instructions were spills, reloads and copies. With both
// contacts in one register each instruction does the work of two, and the pressure per
// contact halves. Each lane performs exactly the operations of the double instantiation in
// the same order, so the sphere pairs and the walls share the bits of one law.
// GCC/Clang vector extensions: SSE2 on x86-64 (baseline, no -march), plain scalar code
// where the target has no 2 x double vectors.
#include <cmath>

#include "sagmill/dem/contact/lane_ops.hpp"
#include "sagmill/dem/vec3.hpp"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sagmill::dem {
namespace detail {

using v2d = double __attribute__((vector_size(16)));
using v2m = long long __attribute__((vector_size(16)));  ///< lane masks of comparisons

inline v2d lanes(double a, double b) {
  return v2d{a, b};
}

/// Vec3 with two lanes per component; the operations are those of vec3.hpp.
struct V3 {
  v2d x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(const V3& a, const V3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator-(const V3& a) {
  return {-a.x, -a.y, -a.z};
}
inline V3 operator*(const V3& a, v2d s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline v2d dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline v2d norm2(const V3& a) {
  return dot(a, a);
}
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

inline V3 lanes(const double* a, const double* b) {
  return {lanes(a[0], b[0]), lanes(a[1], b[1]), lanes(a[2], b[2])};
}
inline void store_lane(const V3& v, int lane, double* out) {
  out[0] = v.x[lane];
  out[1] = v.y[lane];
  out[2] = v.z[lane];
}
inline Vec3 lane(const V3& v, int k) {
  return {v.x[k], v.y[k], v.z[k]};
}

}  // namespace detail

template <>
struct Lanes<detail::v2d> {
  using v2d = detail::v2d;
  using v2m = detail::v2m;
  using Vec = detail::V3;
  static v2d splat(double a) { return v2d{a, a}; }
  static v2d sqrt(v2d a) {
#if defined(__SSE2__)
    return _mm_sqrt_pd(a);
#else
    return v2d{std::sqrt(a[0]), std::sqrt(a[1])};
#endif
  }
  /// |a| by clearing the sign bit, as std::fabs does (also for -0).
  static v2d abs(v2d a) {
    constexpr long long kMagnitude = 0x7fffffffffffffffLL;
    return (v2d)((v2m)a & v2m{kMagnitude, kMagnitude});
  }
  /// Whether a lane comparison holds in some lane / in both lanes.
  template <class Mask>
  static bool any(Mask m) {
#if defined(__SSE2__)
    return _mm_movemask_pd((__m128d)m) != 0;
#else
    return m[0] != 0 || m[1] != 0;
#endif
  }
  template <class Mask>
  static bool all(Mask m) {
#if defined(__SSE2__)
    return _mm_movemask_pd((__m128d)m) == 3;
#else
    return m[0] != 0 && m[1] != 0;
#endif
  }
  /// a where the mask m (a lane comparison) is set, else b.
  template <class Mask>
  static Vec select(Mask m, const Vec& a, const Vec& b) {
    return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
  }
};

}  // namespace sagmill::dem
