#pragma once
// Confidence and prediction intervals of a fitted response surface, from the fit itself
// or from a model file that carries the coefficient covariance.
#include <map>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "sagmill/rsm/response_model.hpp"

namespace sagmill::rsm {

/// ŷ ± t·se: the confidence interval of the mean response, se_fit = √(s² xᵀ(XᵀX)⁻¹x), and
/// the prediction interval of one new run, √(s² (1 + xᵀ(XᵀX)⁻¹x)).
struct Interval {
  double estimate = 0.0;
  double se_fit = 0.0;
  double level = 0.95;
  int df = 0;
  double ci_low = 0.0, ci_high = 0.0;
  double pi_low = 0.0, pi_high = 0.0;
};

/// The interval at a point whose term values (in the basis of `xtx_inverse`) are `x0`.
/// InputError when df ≤ 0 or the level is outside (0, 1).
Interval interval_at(double estimate, const Eigen::VectorXd& x0, const Eigen::MatrixXd& xtx_inverse,
                     double residual_ms, int residual_df, double level);

struct ModelPrediction {
  double value = 0.0;
  bool inside_design_region = true;
  std::optional<Interval> interval;  ///< empty when the model file cannot give one
  std::string interval_note;         ///< why the interval is unavailable
};

/// ResponseModel::predict plus its interval when the model file has `covariance` (coded
/// (XᵀX)⁻¹ over named terms) and `residual` ({ss, df} with df > 0), as sag_fit writes.
ModelPrediction predict_with_interval(const ResponseModel& model,
                                      const std::map<std::string, double>& values,
                                      double level = 0.95);

/// Parses "a=1,b=2" into a factor map; InputError for a malformed item or number.
std::map<std::string, double> parse_settings(const std::string& text);

}  // namespace sagmill::rsm
