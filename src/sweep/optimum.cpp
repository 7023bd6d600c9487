#include "sagmill/sweep/optimum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <utility>

#include <Eigen/Dense>

#include "sagmill/io/error.hpp"

// How the optimum is found (and why):
//  1. The points are sorted by ω. Speeds are distinct, so the sorted order, and with it every
//     later step, does not depend on the input order: the result is a pure function of the
//     set of points. No step uses randomness, threads or unordered containers.
//  2. Errors are floored at min_relative_error × the largest error, so one point with a tiny
//     (or zero) error cannot pin the fit. If every error is zero the fit is unweighted and
//     the uncertainty comes from the residual scatter alone.
//  3. The discrete maximum is taken of a locally smoothed curve: the value at each speed of a
//     weighted quadratic fitted to the 2h+1 nearest points (a Savitzky–Golay smoother for
//     uneven grids). A quadratic smoother, unlike a moving average, does not flatten the
//     peak, and it damps the point-to-point noise that would make the raw argmax jump.
//     A smoothed maximum at the first or last speed is an `edge`.
//  4. A weighted least-squares quadratic (weights 1/err², ω centred and scaled to [−1, 1]
//     over the window, solved by column-pivoting Householder QR) is fitted over h points each
//     side of the centre, clipped to the range. The centre follows the vertex (the point
//     nearest to it, kept off the two end points) until it stops moving; the window widens
//     while the curvature is not significantly negative. Both are bounded, and a (centre,
//     width) pair never repeats, so the loop ends.
//  5. Curvature ≥ 0 or a vertex outside [ω_min, ω_max] is an `edge`. Otherwise the vertex and
//     the peak NZ get delta-method errors from the fit's covariance, scaled by the reduced χ²
//     when the residuals scatter more than the stated errors allow (never scaled down).
//  6. A skewed peak biases the quadratic's vertex systematically; when a cubic over the same
//     window has a significant x³ term, its maximum's shift from the vertex is added to the
//     uncertainty. Last, a vertex less than edge_margin uncertainties inside the range is an
//     `edge`: a noisy curve that rises to the end often fits a spurious peak just inside it.

namespace sagmill::sweep {

const char* to_string(OptimumStatus s) {
  switch (s) {
    case OptimumStatus::ok:
      return "ok";
    case OptimumStatus::edge:
      return "edge";
    case OptimumStatus::failed:
      return "failed";
  }
  return "failed";
}

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// A weighted polynomial y ≈ Σ β_k x^k in x = (ω − centre) / scale (degree 2: c, b, a).
struct PolyFit {
  bool ok = false;
  double centre = 0.0;
  double scale = 1.0;
  Eigen::VectorXd beta;
  Eigen::MatrixXd cov;  // (AᵀWA)⁻¹: the covariance the stated errors give
  double chi2 = 0.0;
  std::size_t points = 0;

  double c() const { return beta(0); }
  double b() const { return beta(1); }
  double a() const { return beta(2); }
  std::size_t dof() const { return points - static_cast<std::size_t>(beta.size()); }
  double x_of(double omega) const { return (omega - centre) / scale; }
  double value_at_x(double x) const {
    double v = 0.0;
    for (Eigen::Index k = beta.size(); k-- > 0;)
      v = v * x + beta(k);
    return v;
  }
};

/// Fits points [lo, hi] (inclusive; more than `degree` of them).
PolyFit fit_poly(const std::vector<NzPoint>& p, const std::vector<double>& sigma, std::size_t lo,
                 std::size_t hi, int degree) {
  PolyFit f;
  f.points = hi - lo + 1;
  const auto k = static_cast<Eigen::Index>(degree + 1);
  f.beta = Eigen::VectorXd::Zero(k);
  f.cov = Eigen::MatrixXd::Zero(k, k);
  // Centre and scale so the columns 1, x, x² are of order one: a raw ω ≈ 1.5 with a spread
  // of 0.03 would make 1, ω, ω² nearly collinear.
  f.centre = 0.5 * (p[lo].omega_rad_s + p[hi].omega_rad_s);
  f.scale = 0.5 * (p[hi].omega_rad_s - p[lo].omega_rad_s);
  if (!(f.scale > 0.0) || static_cast<Eigen::Index>(f.points) < k) return f;
  const auto m = static_cast<Eigen::Index>(f.points);
  Eigen::MatrixXd A(m, k);
  Eigen::VectorXd y(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    const std::size_t i = lo + static_cast<std::size_t>(r);
    const double x = f.x_of(p[i].omega_rad_s);
    double col = 1.0 / sigma[i];
    for (Eigen::Index j = 0; j < k; ++j) {
      A(r, j) = col;
      col *= x;
    }
    y(r) = p[i].nz / sigma[i];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < k) return f;
  f.beta = qr.solve(y);
  // (AᵀA)⁻¹ = P R⁻¹ R⁻ᵀ Pᵀ for A P = Q R.
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(k, k).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd Rinv =
      R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(k, k));
  const Eigen::MatrixXd P = qr.colsPermutation();
  f.cov = P * (Rinv * Rinv.transpose()) * P.transpose();
  f.chi2 = (A * f.beta - y).squaredNorm();
  f.ok = f.beta.allFinite() && f.cov.allFinite() && std::isfinite(f.chi2);
  return f;
}

/// The factor the covariance is multiplied by: the reduced χ² when the residuals scatter
/// more than the stated errors allow, never below 1 (a lucky small scatter does not shrink
/// the stated errors); with no stated errors, the reduced χ² itself (NaN without dof).
double covariance_scale(const PolyFit& f, bool no_errors) {
  const std::size_t dof = f.dof();
  if (dof == 0) return no_errors ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  const double chi2_red = f.chi2 / static_cast<double>(dof);
  return no_errors ? chi2_red : std::max(chi2_red, 1.0);
}

/// Window of h points each side of `centre`, clipped to [0, n).
std::pair<std::size_t, std::size_t> clipped_window(std::size_t centre, std::size_t h,
                                                   std::size_t n) {
  const std::size_t lo = centre >= h ? centre - h : 0;
  const std::size_t hi = std::min(n - 1, centre + h);
  return {lo, hi};
}

/// Index of the first maximum (ties go to the lower speed: deterministic).
std::size_t first_argmax(const std::vector<double>& v) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i] > v[k]) k = i;
  return k;
}

void validate_and_sort(std::vector<NzPoint>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const NzPoint& q = points[i];
    if (!std::isfinite(q.omega_rad_s) || !std::isfinite(q.nz) || !std::isfinite(q.nz_err) ||
        q.nz_err < 0.0)
      throw InputError("NZ point " + std::to_string(i) + " (omega=" + fmt(q.omega_rad_s) +
                       " rad/s, nz=" + fmt(q.nz) + ", nz_err=" + fmt(q.nz_err) +
                       "): speed, NZ and error must be finite and the error >= 0");
  }
  std::sort(points.begin(), points.end(),
            [](const NzPoint& l, const NzPoint& r) { return l.omega_rad_s < r.omega_rad_s; });
  for (std::size_t i = 1; i < points.size(); ++i)
    if (points[i].omega_rad_s == points[i - 1].omega_rad_s)
      throw InputError("NZ points: speed " + fmt(points[i].omega_rad_s) +
                       " rad/s appears more than once; speeds must be distinct");
}

}  // namespace

Optimum find_optimum(std::vector<NzPoint> points, const OptimumSettings& settings) {
  validate_and_sort(points);
  const std::size_t n = points.size();
  Optimum out;
  if (n == 0) {
    out.note = "no points";
    return out;
  }
  std::vector<double> raw(n);
  for (std::size_t i = 0; i < n; ++i)
    raw[i] = points[i].nz;
  out.argmax_index = first_argmax(raw);
  out.smoothed_argmax_index = out.argmax_index;
  out.omega_rad_s = points[out.argmax_index].omega_rad_s;
  out.nz_max = points[out.argmax_index].nz;
  out.nz_max_err = points[out.argmax_index].nz_err;
  if (n < 3) {
    out.note = "fewer than 3 speeds (" + std::to_string(n) + "): no quadratic fit";
    return out;
  }

  // Error floor. All zero: the fit is unweighted (σ = 1) and the covariance is scaled by the
  // residual scatter alone.
  double largest = 0.0;
  for (const NzPoint& q : points)
    largest = std::max(largest, q.nz_err);
  const bool no_errors = !(largest > 0.0);
  const double floor_err = no_errors ? 1.0 : std::max(settings.min_relative_error, 0.0) * largest;
  std::vector<double> sigma(n);
  for (std::size_t i = 0; i < n; ++i)
    sigma[i] = no_errors ? 1.0 : std::max(points[i].nz_err, floor_err);

  const std::size_t h0 = std::max<std::size_t>(settings.half_window, 1);
  const std::size_t h_max = std::max(h0, settings.max_half_window);

  // Smoothed curve: each point's value from a quadratic over the 2h0+1 nearest points (a
  // window shifted, not clipped, at the ends so each fit has as many points as it can).
  std::vector<double> smooth(n);
  const std::size_t span = std::min(n, 2 * h0 + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = std::min(i >= h0 ? i - h0 : 0, n - span);
    const PolyFit f = fit_poly(points, sigma, lo, lo + span - 1, 2);
    smooth[i] = f.ok ? f.value_at_x(f.x_of(points[i].omega_rad_s)) : points[i].nz;
  }
  const std::size_t peak = first_argmax(smooth);
  out.smoothed_argmax_index = peak;
  if (peak == 0 || peak == n - 1) {
    out.status = OptimumStatus::edge;
    out.note = std::string("maximum at the ") + (peak == 0 ? "lowest" : "highest") + " speed (" +
               fmt(points[peak].omega_rad_s) + " rad/s): NZ " + (peak == 0 ? "falls" : "rises") +
               " towards that end of the range";
    return out;
  }

  // Fit, recentre on the vertex, widen while the curvature is not significant.
  std::size_t centre = peak;
  std::size_t h = h0;
  std::set<std::pair<std::size_t, std::size_t>> visited;
  PolyFit fit;
  std::size_t lo = 0;
  std::size_t hi = 0;
  std::string how;
  bool converged = false;
  for (std::size_t iter = 0; iter < std::max<std::size_t>(settings.max_iterations, 1); ++iter) {
    visited.insert({centre, h});
    std::tie(lo, hi) = clipped_window(centre, h, n);
    fit = fit_poly(points, sigma, lo, hi, 2);
    if (!fit.ok) {
      out.status = OptimumStatus::failed;
      out.note = "singular quadratic fit over speeds " + fmt(points[lo].omega_rad_s) + ".." +
                 fmt(points[hi].omega_rad_s) + " rad/s";
      return out;
    }
    const double a_err = std::sqrt(covariance_scale(fit, no_errors) * fit.cov(2, 2));
    const bool can_widen = h < h_max && (lo > 0 || hi < n - 1);
    if (can_widen && !(-fit.a() >= settings.min_curvature_significance * a_err)) {
      ++h;
      if (visited.count({centre, h}) != 0) {
        how = "; widening cycled";
        break;
      }
      continue;
    }
    if (!(fit.a() < 0.0)) break;  // edge: decided below
    const double vertex = fit.centre - fit.scale * fit.b() / (2.0 * fit.a());
    if (!(vertex >= points.front().omega_rad_s && vertex <= points.back().omega_rad_s)) break;
    // The interior point nearest the vertex (ties to the lower speed).
    std::size_t nearest = 1;
    for (std::size_t i = 2; i + 1 < n; ++i)
      if (std::fabs(points[i].omega_rad_s - vertex) <
          std::fabs(points[nearest].omega_rad_s - vertex))
        nearest = i;
    if (nearest == centre) {
      converged = true;
      break;
    }
    if (visited.count({nearest, h}) != 0) {
      how = "; recentring cycled";
      break;
    }
    centre = nearest;
  }
  out.points_used = fit.points;

  const std::string window = std::to_string(fit.points) + " points over " +
                             fmt(points[lo].omega_rad_s) + ".." + fmt(points[hi].omega_rad_s) +
                             " rad/s";
  if (!(fit.a() < 0.0)) {
    out.status = OptimumStatus::edge;
    out.note = "curvature not negative (a=" + fmt(fit.a() / (fit.scale * fit.scale)) +
               " per (rad/s)^2) over " + window;
    return out;
  }
  const double x_star = -fit.b() / (2.0 * fit.a());
  const double vertex = fit.centre + fit.scale * x_star;
  if (!(vertex >= points.front().omega_rad_s && vertex <= points.back().omega_rad_s)) {
    out.status = OptimumStatus::edge;
    out.note = "fitted vertex " + fmt(vertex) + " rad/s outside the sampled range " +
               fmt(points.front().omega_rad_s) + ".." + fmt(points.back().omega_rad_s) +
               " rad/s (fit over " + window + ")";
    return out;
  }

  // Delta method. x* = −b/(2a): ∂x*/∂(c, b, a) = (0, −1/(2a), b/(2a²)) = (0, −1/(2a), −x*/a).
  // ŷ* = c + b x* + a x*²: since ∂ŷ/∂x = 0 at the vertex, ∂ŷ*/∂(c, b, a) = (1, x*, x*²).
  const double scale = covariance_scale(fit, no_errors);
  out.reduced_chi2 = fit.dof() > 0 ? fit.chi2 / static_cast<double>(fit.dof()) : 0.0;
  const Eigen::Vector3d gx(0.0, -1.0 / (2.0 * fit.a()), -x_star / fit.a());
  const Eigen::Vector3d gy(1.0, x_star, x_star * x_star);
  double var_x = scale * gx.dot(fit.cov * gx);
  const double var_y = scale * gy.dot(fit.cov * gy);

  // Model error. A skewed peak biases the quadratic's vertex (the cubic part of the curve
  // leaks into b), and neither the stated errors nor the χ² scaling see a systematic shift.
  // If a cubic over the same window has a significant x³ term, the shift between its local
  // maximum and the quadratic's vertex is added in quadrature. Gated on significance so that
  // on a true parabola the (noisier) cubic vertex rarely inflates the error.
  std::string model;
  if (fit.points >= 5) {
    const PolyFit cubic = fit_poly(points, sigma, lo, hi, 3);
    const double d_err = std::sqrt(covariance_scale(cubic, no_errors) * cubic.cov(3, 3));
    if (cubic.ok && std::fabs(cubic.beta(3)) > settings.lack_of_fit_significance * d_err) {
      // Stationary points of c + b x + a x² + d x³: the maximum is x = (−a − s)/(3d) with
      // s = √(a² − 3bd), written as b/(s − a) (no cancellation for a < 0; → −b/(2a) as d → 0).
      const double ac = cubic.beta(2);
      const double bc = cubic.beta(1);
      const double disc = ac * ac - 3.0 * bc * cubic.beta(3);
      double shift = 1.0;  // no local maximum in the cubic: the whole half-window
      if (disc >= 0.0 && std::sqrt(disc) - ac > 0.0)
        shift = std::min(std::fabs(bc / (std::sqrt(disc) - ac) - x_star), 1.0);
      var_x += shift * shift;
      model = "; cubic term significant: model error " + fmt(fit.scale * shift) + " rad/s added";
    }
  }
  const double omega_err = fit.scale * std::sqrt(std::max(var_x, 0.0));
  out.note = "fit over " + window + ", reduced chi2 " + fmt(out.reduced_chi2) +
             (no_errors                ? " (no errors given: uncertainty from the residuals)"
              : out.reduced_chi2 > 1.0 ? " (errors scaled by it)"
                                       : "") +
             model +
             (converged || !how.empty() ? how : "; vertex not centred at the iteration bound");

  // A vertex within edge_margin uncertainties of an end is not resolved as interior: a noisy
  // curve rising to the end of the range often fits a spurious peak just inside it.
  const double margin = settings.edge_margin * omega_err;
  if (vertex - points.front().omega_rad_s < margin || points.back().omega_rad_s - vertex < margin) {
    out.status = OptimumStatus::edge;
    out.note = "fitted vertex " + fmt(vertex) + " +- " + fmt(omega_err) + " rad/s within " +
               fmt(settings.edge_margin) + " uncertainties of the range end (" + out.note + ")";
    return out;
  }
  out.status = OptimumStatus::ok;
  out.omega_rad_s = vertex;
  out.omega_err_rad_s = omega_err;
  out.nz_max = fit.value_at_x(x_star);
  out.nz_max_err = std::sqrt(std::max(var_y, 0.0));
  return out;
}

}  // namespace sagmill::sweep
