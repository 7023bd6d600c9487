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

/// Neighbour-grid cells a periodic period must hold: a cell is at least d_max + skin wide,
/// and with fewer the z-neighbours n_z − 1, 0, 1 of cell 0 are not distinct (a pair could be
/// listed twice).
constexpr int kPeriodicMinCells = 3;

/// The least period (m) of a periodic z boundary: 3 cells of d_max + skin.
inline double periodic_min_period(double largest_diameter_m, double skin_m) {
  return kPeriodicMinCells * (largest_diameter_m + skin_m);
}

/// True when `period_m` holds the 3 cells (false for NaN).
inline bool periodic_period_fits(double period_m, double largest_diameter_m, double skin_m) {
  return period_m >= periodic_min_period(largest_diameter_m, skin_m);
}

}  // namespace sagmill::dem
