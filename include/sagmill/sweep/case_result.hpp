#pragma once
// What the sweep learns about one case (a particle size and number): NZ, power and torque
// at each speed it ran, and the optimal speed found from them. A case result is the unit
// the journal records, shards exchange and the tables are written from.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sagmill/sweep/optimum.hpp"

namespace sagmill::sweep {

/// A mean with its standard error (batch means over the averaging window).
struct Estimate {
  double mean = 0.0;
  double err = 0.0;
};

/// One case of the cross-over test. `index` is its place in the plan (sizes outer,
/// numbers inner); `seed` is derived from the parameters and the sweep's base seed, so a
/// case gives the same result wherever and whenever it runs.
struct Case {
  std::size_t index = 0;
  double size_mm = 0.0;
  std::size_t number = 0;
  std::uint64_t seed = 0;
  /// "size_mm=75,number=10000": the key journals and merges match cases by.
  std::string key() const;
};

/// One speed of one case, measured over the averaging window (figures of the simulated
/// domain: for a slice, of the slice).
struct SpeedPoint {
  double omega_rad_s = 0.0;
  Estimate nz;                    ///< particles in the dropping zone
  Estimate nz_free;               ///< of them, in free flight
  std::vector<Estimate> nz_bins;  ///< per sub-bin along x (the paper's Fig. 6a)
  Estimate power_w;
  Estimate torque_n_m;
  bool steady = false;       ///< the steady-state test passed before averaging
  double settle_s = 0.0;     ///< simulated time before averaging began (transient)
  double average_s = 0.0;    ///< simulated time averaged
  double dem_seconds = 0.0;  ///< simulated time spent on this point (settle + average)
};

enum class CaseStatus { ok, edge, failed };
const char* to_string(CaseStatus s);
/// Inverse of to_string; InputError for anything else.
CaseStatus case_status_from_string(const std::string& s);

struct CaseResult {
  Case c;
  CaseStatus status = CaseStatus::failed;
  std::string reason;  ///< failed: the error; edge: where the maximum lies
  std::string strategy;
  std::vector<SpeedPoint> points;  ///< sorted by speed
  Optimum optimum;
  Estimate power_at_optimum_w;  ///< interpolated at the optimum (ok), else at the argmax
  Estimate torque_at_optimum_n_m;
  double full_drum_factor = 1.0;  ///< slice → full drum factor of extensive figures
  double fill_seconds = 0.0;      ///< simulated time of filling and settling at rest
  double dem_seconds = 0.0;       ///< all simulated time of this case (fill included)
  std::uint64_t steps = 0;        ///< engine steps of this case
  std::size_t particles = 0;      ///< simulated particles (of the slice)
  double wall_s = 0.0;            ///< wall time (not part of any compared output)
  int threads = 0;                ///< OpenMP threads it ran on (ditto)
};

}  // namespace sagmill::sweep
