#pragma once
// Canonical analysis of a second-order surface and the best point inside the design
// region.
//
// In coded units ŷ = b₀ + zᵀg + zᵀBz with B_ii = b_ii and B_ij = b_ij/2. The stationary
// point is z_s = −½ B⁻¹ g; the eigenvalues of B = VΛVᵀ say what it is (all negative: a
// maximum, all positive: a minimum, mixed: a saddle; some |λ| below the threshold: a
// ridge, for which, as R rsm's canonical(), those directions are left out of B⁻¹).
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "sagmill/rsm/fit.hpp"
#include "sagmill/rsm/prediction.hpp"

namespace sagmill::rsm {

struct CanonicalAnalysis {
  bool available = false;
  std::string note;                   ///< why not available, or what was left out
  Eigen::VectorXd gradient;           ///< g (coded)
  Eigen::MatrixXd b;                  ///< B (coded)
  Eigen::VectorXd eigenvalues;        ///< ascending
  Eigen::MatrixXd eigenvectors;       ///< columns, coded units
  double threshold = 0.0;             ///< |λ| below this counts as zero
  Eigen::VectorXd stationary_coded;   ///< z_s
  Eigen::VectorXd stationary_actual;  ///< c + h ∘ z_s
  double predicted = 0.0;             ///< ŷ(z_s)
  bool inside_design_region = false;  ///< every |z_s,j| ≤ 1
  std::string nature;                 ///< "maximum", "minimum", "saddle", "ridge"
};

/// Canonical analysis of a quadratic fit; `available` false for other orders. The
/// threshold is `threshold_fraction` × max |λ| (R rsm's default 0.1).
CanonicalAnalysis canonical_analysis(const ResponseSurfaceFit& fit,
                                     double threshold_fraction = 0.1);

enum class Goal { maximize, minimize };

struct Optimum {
  Goal goal = Goal::maximize;
  Eigen::VectorXd coded, actual;
  double predicted = 0.0;
  std::optional<Interval> interval;  ///< empty without residual degrees of freedom
  bool on_boundary = false;          ///< some coordinate at ±1 (coded)
  std::string algorithm;             ///< NLopt algorithm and number of starts
};

/// The best predicted response inside the coded box [−1, 1]^k, found with NLopt's
/// bounded SLSQP (analytic gradient) from a grid of starting points.
Optimum find_optimum(const ResponseSurfaceFit& fit, Goal goal, double level = 0.95);

/// The interval of a fit's prediction at a point in coded units.
Interval fit_interval(const ResponseSurfaceFit& fit, const Eigen::VectorXd& z, double level);

}  // namespace sagmill::rsm
