#pragma once
// The optional periodic boundary along z (an axially periodic drum slice), shared by the
// settings, the neighbour list and the pair pass.
#include <cmath>

namespace sagmill::dem {

/// An optional periodic boundary along z: the slab [lo, hi) repeats with period hi − lo
/// (an axially periodic slice of a drum). x and y stay open.
struct PeriodicZ {
  bool enabled = false;
  double lo = 0.0;
  double hi = 0.0;

  double period() const { return hi - lo; }
  /// Minimum image of a z separation (|d| < 1.5 periods): d ∓ period beyond half a period.
  double image(double d) const {
    const double l = hi - lo;
    return d > 0.5 * l ? d - l : (d < -0.5 * l ? d + l : d);
  }
  /// z moved into [lo, hi) by a whole number of periods (z itself when already inside).
  double wrap(double z) const {
    if (z >= lo && z < hi) return z;
    const double l = hi - lo;
    double w = z - l * std::floor((z - lo) / l);
    if (w >= hi) w -= l;  // rounding of the product
    if (w < lo) w = lo;
    return w;
  }
};

}  // namespace sagmill::dem
