#pragma once
// The optimal speed of one case: the speed of maximum NZ (particles in the dropping zone),
// refined below the speed spacing by a weighted local quadratic fit, with an uncertainty
// propagated from the NZ standard errors. A curve whose maximum is not interior to the
// sampled speed range is an `edge` case: never reported as an optimum.
#include <cstddef>
#include <string>
#include <vector>

namespace sagmill::sweep {

/// One measured point of NZ(ω): the mean NZ over the averaging window and its standard
/// error (batch means).
struct NzPoint {
  double omega_rad_s = 0.0;
  double nz = 0.0;
  double nz_err = 0.0;  ///< standard error of nz (> 0; a zero error is floored, see below)
};

enum class OptimumStatus {
  ok,      ///< an interior maximum: omega_rad_s ± omega_err_rad_s
  edge,    ///< NZ(ω) has no interior maximum in the sampled range (rises or falls to an end,
           ///< or the fitted vertex is not resolved inside it)
  failed,  ///< too few points, or the fit is degenerate
};

/// "ok", "edge", "failed".
const char* to_string(OptimumStatus s);

struct OptimumSettings {
  /// Points on each side of the discrete maximum used by the local quadratic fit (the
  /// window is clipped to the sampled range and needs at least 3 points in all).
  std::size_t half_window = 3;
  /// Standard errors below this fraction of the largest error (or exactly zero) are
  /// raised to it, so a single point with a tiny error cannot pin the fit.
  double min_relative_error = 0.05;
  /// While the fitted curvature is not significantly negative (−a/σ_a below
  /// min_curvature_significance) the window widens by one point each side, up to this many
  /// points each side: on a dense, noisy grid a narrow window sees mostly noise. A value
  /// not above half_window disables widening.
  std::size_t max_half_window = 12;
  double min_curvature_significance = 5.0;
  /// `edge` unless the vertex lies at least this many uncertainties inside the range.
  double edge_margin = 3.0;
  /// A cubic over the final window whose x³ term exceeds this many standard errors adds the
  /// shift of its maximum from the quadratic's vertex to the uncertainty (skewed peaks).
  double lack_of_fit_significance = 2.0;
  /// Bound on the fit/recentre/widen iterations (each changes the window).
  std::size_t max_iterations = 32;
};

struct Optimum {
  OptimumStatus status = OptimumStatus::failed;
  double omega_rad_s = 0.0;  ///< vertex of the local fit (ok), else the discrete argmax
  /// Standard uncertainty of omega_rad_s (ok only): from the stated errors, scaled up by the
  /// reduced χ² when the residuals scatter more; when every stated error is zero, from the
  /// residual scatter alone (NaN if the fit has no residual degree of freedom); plus, in
  /// quadrature, a model error when a cubic shows the peak is skewed (see settings).
  double omega_err_rad_s = 0.0;
  double nz_max = 0.0;  ///< fitted NZ at the vertex (ok), else the largest point
  double nz_max_err = 0.0;
  std::size_t argmax_index = 0;  ///< index (in the sorted points) of the largest NZ
  /// Index of the maximum of the locally smoothed curve (robust to noise): where the fit
  /// starts, and what the first/last-speed `edge` test looks at.
  std::size_t smoothed_argmax_index = 0;
  double reduced_chi2 = 0.0;    ///< of the final fit (0 without residual degrees of freedom)
  std::size_t points_used = 0;  ///< points in the final fit window
  std::string note;             ///< why edge/failed, or how the fit went
};

/// The optimum of NZ(ω) from points in any order (sorted by ω inside). Speeds must be
/// distinct and finite, NZ and errors finite, errors ≥ 0 (InputError otherwise); fewer than
/// 3 points give `failed`. A pure function of the set of points: any order, same bits.
Optimum find_optimum(std::vector<NzPoint> points, const OptimumSettings& settings = {});

}  // namespace sagmill::sweep
