#pragma once
// Least-squares fit of a polynomial response surface in coded variables, with the
// analysis R's rsm and Design-Expert report: coefficients in coded and actual units
// (standard error, t, p, VIF), ANOVA with partial (Type III) and sequential (Type I)
// sums of squares, lack of fit against pure error, and the fit statistics.
//
// The model matrix is built from coded factors (−1…+1 over each factor's range) and
// solved by Householder QR; the normal equations are never formed. Rank is checked
// with column-pivoted QR.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sagmill/rsm/design_data.hpp"
#include "sagmill/rsm/model_terms.hpp"

namespace sagmill::rsm {

/// Upper tail P(F > f) of the F distribution with (df1, df2) degrees of freedom
/// (Boost.Math); nullopt when a df is not positive or f is not a number.
std::optional<double> f_upper_tail(double f, double df1, double df2);
/// Two-sided P(|T| > |t|) for Student's t with df degrees of freedom (Boost.Math).
std::optional<double> t_two_sided(double t, double df);
/// The t quantile with upper-tail probability (1 − level)/2, for a two-sided interval.
double t_critical(double level, double df);

/// One line of an ANOVA table. `f` and `p` are empty when not testable (no residual
/// degrees of freedom, an infinite F, or a row that is not tested).
struct AnovaRow {
  std::string source;  ///< label as printed ("Model", "A-size_mm", "Residual", …)
  std::string key;     ///< model-file key ("size_mm", "size_mm*number", …) or ""
  double ss = 0.0;
  int df = 0;
  std::optional<double> f;
  std::optional<double> p;
  double ms() const { return df > 0 ? ss / df : 0.0; }
};

/// Fills `f` = (ss/df)/ms_error and `p` from F(df, df_error) when testable.
void set_f_test(AnovaRow& row, double ms_error, int df_error);

struct Coefficient {
  std::string key;      ///< model-file key
  std::string letters;  ///< Design-Expert label ("A", "AB", "A^2")
  double estimate = 0.0;
  std::optional<double> std_error, t, p;
  std::optional<double> vif;  ///< empty for the intercept
};

struct FitStatistics {
  double std_dev = 0.0;  ///< √(residual mean square)
  double mean = 0.0;     ///< mean response
  double cv_percent = 0.0;
  double r2 = 0.0, adj_r2 = 0.0;
  std::optional<double> pred_r2, press;  ///< empty when a point has leverage 1
  std::optional<double> adeq_precision;  ///< range of ŷ over √(mean prediction variance)
};

struct ResponseSurfaceFit {
  DesignData data;
  ModelOrder order = ModelOrder::quadratic;
  std::vector<Powers> terms;
  std::vector<Coefficient> coded;   ///< coefficients in coded units (VIF here)
  std::vector<Coefficient> actual;  ///< the same polynomial in actual units
  Eigen::MatrixXd xtx_inverse;      ///< (XᵀX)⁻¹ in coded units (unscaled covariance)
  Eigen::MatrixXd coded_to_actual;  ///< T with β_actual = T β_coded
  Eigen::VectorXd fitted, residuals, leverage;
  std::size_t distinct_points = 0;

  AnovaRow model, residual, cor_total, pure_error;
  std::optional<AnovaRow> lack_of_fit;  ///< empty without pure error or LOF df
  std::vector<AnovaRow> type3;          ///< partial SS of each term (Design-Expert)
  std::vector<AnovaRow> type1;          ///< sequential SS of each term in order
  std::vector<AnovaRow> type1_groups;   ///< R rsm's FO / TWI / PQ sequential table
  FitStatistics stats;
  std::vector<std::string> warnings;

  Eigen::VectorXd coded_estimates() const;
  double residual_ms() const { return residual.ms(); }
  /// Prediction at a point given in coded units.
  double predict_coded(const Eigen::VectorXd& z) const;
};

/// Fits `order` to `data`. InputError when there are fewer distinct design points than
/// terms, or the model matrix is rank deficient (terms aliased).
ResponseSurfaceFit fit_response_surface(const DesignData& data, ModelOrder order);

/// Design-Expert's fit summary: the orders compared by sequential SS, lack of fit and
/// summary statistics.
struct OrderSummary {
  ModelOrder order = ModelOrder::linear;
  bool aliased = false;  ///< not estimable from this design
  std::string note;      ///< why it is aliased
  AnovaRow sequential;   ///< "<order> vs <previous>", F against this order's residual
  std::optional<AnovaRow> lack_of_fit;
  FitStatistics stats;
};

struct FitSummary {
  AnovaRow mean_vs_total;
  std::vector<OrderSummary> orders;
  AnovaRow residual;  ///< of the highest estimable order
  std::optional<AnovaRow> pure_error;
  std::string suggested;  ///< highest order whose added terms are significant (p < 0.05)
};

FitSummary summarize_orders(const DesignData& data);

}  // namespace sagmill::rsm
