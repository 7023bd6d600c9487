#pragma once
// Synthetic case results for the sweep tests (no DEM run).
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "sagmill/sweep/case_result.hpp"

namespace sagmill::sweep::test {

/// A plausible result of plan index `index` (sizes outer, numbers inner) with `points`
/// speeds and `bins` sub-bins; every double is distinct and not round in decimal.
inline CaseResult sample_result(std::size_t index, std::size_t points = 5, std::size_t bins = 4) {
  static const double sizes[] = {60.0, 75.0, 90.0};
  static const std::size_t numbers[] = {7000, 10000, 13000};
  CaseResult r;
  r.c.index = index;
  r.c.size_mm = sizes[(index / 3) % 3];
  r.c.number = numbers[index % 3] + 100 * (index / 9);
  r.c.seed = 0x9e3779b97f4a7c15ull ^ (index * 0x100000001b3ull);
  r.status = CaseStatus::ok;
  r.strategy = "grid";
  r.reason = "";
  for (std::size_t i = 0; i < points; ++i) {
    SpeedPoint p;
    const double w = 1.1 + 0.1 * static_cast<double>(i) + 0.001 * static_cast<double>(index);
    p.omega_rad_s = w;
    const double nz = 300.0 - 400.0 * (w - 1.3) * (w - 1.3) + 0.37 * static_cast<double>(index);
    p.nz = {nz, 2.0 + 0.01 * static_cast<double>(i)};
    p.nz_free = {0.6 * nz, 1.3};
    for (std::size_t k = 0; k < bins; ++k)
      p.nz_bins.push_back({nz / static_cast<double>(bins) + 0.1 * static_cast<double>(k), 0.7});
    p.power_w = {1.0e5 / 3.0 + 1000.0 * w, 123.456};
    p.torque_n_m = {p.power_w.mean / w, 98.7};
    p.steady = i % 2 == 0;
    p.settle_s = 2.5;
    p.average_s = 4.0 / 3.0;
    p.dem_seconds = p.settle_s + p.average_s;
    r.points.push_back(p);
  }
  r.optimum.status = OptimumStatus::ok;
  r.optimum.omega_rad_s = 1.3 + 0.001 * static_cast<double>(index) + 1e-3 / 7.0;
  r.optimum.omega_err_rad_s = 0.0123;
  r.optimum.nz_max = 300.0 + 0.37 * static_cast<double>(index);
  r.optimum.nz_max_err = 1.1;
  r.optimum.argmax_index = points > 2 ? 2 : 0;
  r.optimum.points_used = points;
  r.optimum.note = "weighted quadratic over 5 points";
  r.power_at_optimum_w = {1.0e5 / 3.0 + 1300.0, 120.0};
  r.torque_at_optimum_n_m = {(1.0e5 / 3.0 + 1300.0) / 1.3, 90.0};
  r.full_drum_factor = 12.5;
  r.fill_seconds = 1.75;
  r.dem_seconds = r.fill_seconds + 6.5 * static_cast<double>(points);
  r.steps = 1234567 + index;
  r.particles = r.c.number / 4;
  r.wall_s = 61.25 + static_cast<double>(index);
  r.threads = 2;
  return r;
}

/// An edge case: NZ still rising at the fastest speed; no optimum.
inline CaseResult edge_result(std::size_t index) {
  CaseResult r = sample_result(index);
  r.status = CaseStatus::edge;
  r.reason = "NZ rises to the fastest speed, 1.5 rad/s";
  r.optimum.status = OptimumStatus::edge;
  r.optimum.omega_rad_s = r.points.back().omega_rad_s;
  r.optimum.argmax_index = r.points.size() - 1;
  r.optimum.note = "maximum at the last point";
  return r;
}

/// A failed case: the DEM run stopped; no points.
inline CaseResult failed_result(std::size_t index) {
  CaseResult r = sample_result(index, 0, 0);
  r.status = CaseStatus::failed;
  r.reason = "unstable step, at t = 3.2 s\nparticle 17 left the drum";
  r.optimum = Optimum{};
  r.optimum.note = "no points";
  r.power_at_optimum_w = {std::nan(""), std::nan("")};
  return r;
}

}  // namespace sagmill::sweep::test
