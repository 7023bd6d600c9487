#include "sagmill/rsm/canonical.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <nlopt.hpp>

#include "sagmill/io/error.hpp"

namespace sagmill::rsm {

namespace {

Eigen::VectorXd to_actual(const ResponseSurfaceFit& fit, const Eigen::VectorXd& z) {
  Eigen::VectorXd x(z.size());
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const auto& f = fit.data.factors[static_cast<std::size_t>(j)];
    x(j) = coding_centre(f) + coding_half_range(f) * z(j);
  }
  return x;
}

}  // namespace

Interval fit_interval(const ResponseSurfaceFit& fit, const Eigen::VectorXd& z, double level) {
  return interval_at(fit.predict_coded(z), term_vector(z, fit.terms), fit.xtx_inverse,
                     fit.residual_ms(), fit.residual.df, level);
}

CanonicalAnalysis canonical_analysis(const ResponseSurfaceFit& fit, double threshold_fraction) {
  CanonicalAnalysis c;
  if (fit.order != ModelOrder::quadratic) {
    c.note =
        "canonical analysis needs the quadratic model (this fit is " + order_name(fit.order) + ")";
    return c;
  }
  const auto k = static_cast<Eigen::Index>(fit.data.factors.size());
  c.gradient = Eigen::VectorXd::Zero(k);
  c.b = Eigen::MatrixXd::Zero(k, k);
  for (std::size_t t = 1; t < fit.terms.size(); ++t) {
    const Powers& p = fit.terms[t];
    std::vector<Eigen::Index> idx;
    for (std::size_t j = 0; j < p.size(); ++j) {
      for (int e = 0; e < p[j]; ++e)
        idx.push_back(static_cast<Eigen::Index>(j));
    }
    const double b = fit.coded[t].estimate;
    if (idx.size() == 1) {
      c.gradient(idx[0]) = b;
    } else if (idx[0] == idx[1]) {
      c.b(idx[0], idx[0]) = b;
    } else {
      c.b(idx[0], idx[1]) = c.b(idx[1], idx[0]) = 0.5 * b;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c.b);
  c.eigenvalues = eig.eigenvalues();
  c.eigenvectors = eig.eigenvectors();
  const double max_abs = c.eigenvalues.cwiseAbs().maxCoeff();
  c.threshold = threshold_fraction * max_abs;
  if (!(max_abs > 0.0)) {
    c.note = "all second-order coefficients are zero: the surface is a plane, no stationary point";
    c.nature = "ridge";
    return c;
  }
  // z_s = −½ V Λ⁺ Vᵀ g over the eigenvalues above the threshold.
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(k);
  int small = 0, positive = 0, negative = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const double l = c.eigenvalues(i);
    if (std::fabs(l) < c.threshold) {
      ++small;
      continue;
    }
    inv(i) = 1.0 / l;
    (l > 0 ? positive : negative) += 1;
  }
  c.stationary_coded =
      -0.5 * c.eigenvectors * inv.asDiagonal() * c.eigenvectors.transpose() * c.gradient;
  c.stationary_actual = to_actual(fit, c.stationary_coded);
  c.predicted = fit.predict_coded(c.stationary_coded);
  c.inside_design_region = c.stationary_coded.cwiseAbs().maxCoeff() <= 1.0 + 1e-12;
  c.available = true;
  if (small > 0) {
    c.nature = "ridge";
    c.note = std::to_string(small) + " eigenvalue(s) below the threshold " +
             io::format_double(c.threshold) +
             " were treated as zero (a stationary or rising ridge along their eigenvectors)";
  } else if (negative == k) {
    c.nature = "maximum";
  } else if (positive == k) {
    c.nature = "minimum";
  } else {
    c.nature = "saddle";
  }
  return c;
}

namespace {

struct Objective {
  const ResponseSurfaceFit* fit;
  double sign;  // +1 maximise, −1 minimise (NLopt maximises sign·ŷ)
  Eigen::VectorXd beta;
};

double objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto& o = *static_cast<const Objective*>(data);
  const auto k = x.size();
  const Eigen::Map<const Eigen::VectorXd> z(x.data(), static_cast<Eigen::Index>(k));
  const auto& terms = o.fit->terms;
  if (!grad.empty()) {
    std::fill(grad.begin(), grad.end(), 0.0);
    for (std::size_t t = 0; t < terms.size(); ++t) {
      for (std::size_t j = 0; j < k; ++j) {
        if (terms[t][j] == 0) continue;
        // ∂/∂z_j ∏ z_i^{p_i} = p_j z_j^{p_j−1} ∏_{i≠j} z_i^{p_i}
        double d = terms[t][j] * std::pow(z(static_cast<Eigen::Index>(j)), terms[t][j] - 1);
        for (std::size_t i = 0; i < k; ++i) {
          if (i != j) d *= std::pow(z(static_cast<Eigen::Index>(i)), terms[t][i]);
        }
        grad[j] += o.sign * o.beta(static_cast<Eigen::Index>(t)) * d;
      }
    }
  }
  return o.sign * term_vector(z, terms).dot(o.beta);
}

}  // namespace

Optimum find_optimum(const ResponseSurfaceFit& fit, Goal goal, double level) {
  const std::size_t k = fit.data.factors.size();
  Objective obj{&fit, goal == Goal::maximize ? 1.0 : -1.0, fit.coded_estimates()};
  // Starting points: the 3^k grid {−1, 0, 1}^k for k ≤ 6, else centre, axis points and
  // corners from a fixed sequence, so the search is deterministic.
  std::vector<std::vector<double>> starts;
  if (k <= 6) {
    std::size_t count = 1;
    for (std::size_t j = 0; j < k; ++j)
      count *= 3;
    for (std::size_t s = 0; s < count; ++s) {
      std::vector<double> z(k);
      std::size_t r = s;
      for (std::size_t j = 0; j < k; ++j, r /= 3)
        z[j] = static_cast<double>(r % 3) - 1.0;
      starts.push_back(z);
    }
  } else {
    starts.emplace_back(k, 0.0);
    for (std::size_t j = 0; j < k; ++j) {
      for (const double v : {-1.0, 1.0}) {
        std::vector<double> z(k, 0.0);
        z[j] = v;
        starts.push_back(z);
      }
    }
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    for (int s = 0; s < 64; ++s) {
      std::vector<double> z(k);
      for (auto& v : z) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        v = (state >> 63) ? 1.0 : -1.0;
      }
      starts.push_back(z);
    }
  }
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(k));
  opt.set_lower_bounds(std::vector<double>(k, -1.0));
  opt.set_upper_bounds(std::vector<double>(k, 1.0));
  opt.set_max_objective(objective, &obj);
  opt.set_xtol_abs(1e-12);
  opt.set_ftol_abs(1e-15);
  opt.set_maxeval(2000);
  std::vector<double> best;
  double best_value = -INFINITY;
  for (auto z : starts) {
    double value = 0.0;
    try {
      opt.optimize(z, value);
    } catch (const nlopt::roundoff_limited&) {
      // the point reached is as good as double precision allows
    } catch (const std::exception& e) {
      throw SimulationError(std::string("NLopt SLSQP failed on the response surface: ") + e.what());
    }
    for (auto& v : z)
      v = std::clamp(v, -1.0, 1.0);
    std::vector<double> unused;
    value = objective(z, unused, &obj);
    if (value > best_value) {
      best_value = value;
      best = z;
    }
  }
  Optimum o;
  o.goal = goal;
  o.coded = Eigen::Map<const Eigen::VectorXd>(best.data(), static_cast<Eigen::Index>(k));
  o.actual = to_actual(fit, o.coded);
  o.predicted = fit.predict_coded(o.coded);
  o.on_boundary = o.coded.cwiseAbs().maxCoeff() >= 1.0 - 1e-9;
  if (fit.residual.df > 0) o.interval = fit_interval(fit, o.coded, level);
  o.algorithm =
      "NLopt LD_SLSQP, bounds [-1, 1] coded, " + std::to_string(starts.size()) + " starting points";
  return o;
}

}  // namespace sagmill::rsm
