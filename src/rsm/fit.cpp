#include "sagmill/rsm/fit.hpp"

#include <algorithm>
#include <cmath>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::rsm {

std::optional<double> f_upper_tail(double f, double df1, double df2) {
  if (!(df1 > 0.0) || !(df2 > 0.0) || std::isnan(f)) return std::nullopt;
  if (std::isinf(f)) return 0.0;
  if (f <= 0.0) return 1.0;
  const boost::math::fisher_f dist(df1, df2);
  return boost::math::cdf(boost::math::complement(dist, f));
}

std::optional<double> t_two_sided(double t, double df) {
  if (!(df > 0.0) || std::isnan(t)) return std::nullopt;
  if (std::isinf(t)) return 0.0;
  const boost::math::students_t dist(df);
  return 2.0 * boost::math::cdf(boost::math::complement(dist, std::fabs(t)));
}

double t_critical(double level, double df) {
  if (!(level > 0.0 && level < 1.0)) throw InputError("confidence level must lie in (0, 1)");
  const boost::math::students_t dist(df);
  return boost::math::quantile(boost::math::complement(dist, 0.5 * (1.0 - level)));
}

void set_f_test(AnovaRow& row, double ms_error, int df_error) {
  row.f.reset();
  row.p.reset();
  if (row.df <= 0 || df_error <= 0 || !(ms_error >= 0.0)) return;
  const double f = ms_error > 0.0 ? row.ms() / ms_error : INFINITY;
  if (!std::isfinite(f)) return;  // an exact fit: F is not a number worth printing
  row.f = f;
  row.p = f_upper_tail(f, row.df, df_error);
}

Eigen::VectorXd ResponseSurfaceFit::coded_estimates() const {
  Eigen::VectorXd b(static_cast<Eigen::Index>(coded.size()));
  for (std::size_t i = 0; i < coded.size(); ++i)
    b(static_cast<Eigen::Index>(i)) = coded[i].estimate;
  return b;
}

double ResponseSurfaceFit::predict_coded(const Eigen::VectorXd& z) const {
  return term_vector(z, terms).dot(coded_estimates());
}

namespace {

// Pure-error sum of squares: scatter of replicated runs about their point means.
struct PureError {
  double ss = 0.0;
  int df = 0;
  std::size_t points = 0;
};

PureError pure_error_of(const DesignData& d) {
  PureError pe;
  const auto groups = d.replicate_groups();
  pe.points = groups.size();
  for (const auto& rows : groups) {
    double mean = 0.0;
    for (const auto i : rows)
      mean += d.y(i);
    mean /= static_cast<double>(rows.size());
    for (const auto i : rows)
      pe.ss += (d.y(i) - mean) * (d.y(i) - mean);
    pe.df += static_cast<int>(rows.size()) - 1;
  }
  return pe;
}

// Why a term set cannot be estimated from this design, or "" when it can.
std::string estimability(const Eigen::MatrixXd& x, std::size_t distinct,
                         const std::vector<Powers>& terms, const std::vector<Factor>& factors,
                         ModelOrder order) {
  const std::size_t p = terms.size();
  if (distinct < p) {
    return "the " + order_name(order) + " model has " + std::to_string(p) +
           " terms but the data have only " + std::to_string(distinct) +
           " distinct design points; add design points or choose a lower order (--model)";
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  qr.setThreshold(1e-10);
  if (static_cast<std::size_t>(qr.rank()) < p) {
    std::string aliased;
    const auto& perm = qr.colsPermutation().indices();
    for (auto j = qr.rank(); j < static_cast<Eigen::Index>(p); ++j) {
      aliased += (aliased.empty() ? "" : ", ") +
                 term_key(terms[static_cast<std::size_t>(perm(j))], factors);
    }
    return "the " + order_name(order) + " model is aliased in this design (model matrix rank " +
           std::to_string(qr.rank()) + " < " + std::to_string(p) +
           " terms; not estimable: " + aliased + ")";
  }
  return "";
}

FitStatistics statistics(const Eigen::VectorXd& y, const Eigen::VectorXd& fitted,
                         const Eigen::VectorXd& e, const Eigen::VectorXd& h, std::size_t p) {
  FitStatistics s;
  const auto n = static_cast<double>(y.size());
  const double pd = static_cast<double>(p);
  s.mean = y.mean();
  const double ss_tot = (y.array() - s.mean).square().sum();
  const double ss_res = e.squaredNorm();
  const double df_res = n - pd;
  const double ms_res = df_res > 0 ? ss_res / df_res : NAN;
  s.std_dev = std::sqrt(ms_res);
  s.cv_percent = 100.0 * s.std_dev / s.mean;
  s.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : NAN;
  s.adj_r2 = (ss_tot > 0 && df_res > 0) ? 1.0 - ms_res / (ss_tot / (n - 1.0)) : NAN;
  if (h.maxCoeff() < 1.0 - 1e-9) {
    s.press = (e.array() / (1.0 - h.array())).square().sum();
    if (ss_tot > 0) s.pred_r2 = 1.0 - *s.press / ss_tot;
  }
  if (ms_res > 0) {
    s.adeq_precision = (fitted.maxCoeff() - fitted.minCoeff()) / std::sqrt(pd * ms_res / n);
  }
  return s;
}

}  // namespace

ResponseSurfaceFit fit_response_surface(const DesignData& data, ModelOrder order) {
  ResponseSurfaceFit fit;
  fit.data = data;
  fit.order = order;
  const std::size_t k = data.factors.size();
  fit.terms = model_terms(k, order);
  const std::size_t p = fit.terms.size();
  const auto pi = static_cast<Eigen::Index>(p);
  const Eigen::MatrixXd x = model_matrix(data.coded(), fit.terms);
  const Eigen::Index n = x.rows();
  fit.distinct_points = data.distinct_points();
  if (const auto why = estimability(x, fit.distinct_points, fit.terms, data.factors, order);
      !why.empty()) {
    throw InputError(data.source + ": " + why);
  }

  // Householder QR, X = Q R: β = R⁻¹ Q₁ᵀ y; (XᵀX)⁻¹ = R⁻¹ R⁻ᵀ; leverages are the squared
  // row norms of Q₁; the effects Qᵀy give the sequential sums of squares.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::MatrixXd q1 = qr.householderQ() * Eigen::MatrixXd::Identity(n, pi);
  const Eigen::MatrixXd r = qr.matrixQR().topLeftCorner(pi, pi).triangularView<Eigen::Upper>();
  const Eigen::VectorXd effects = q1.transpose() * data.y;
  const Eigen::VectorXd beta = r.triangularView<Eigen::Upper>().solve(effects);
  const Eigen::MatrixXd r_inv =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(pi, pi));
  fit.xtx_inverse = r_inv * r_inv.transpose();
  fit.fitted = x * beta;
  fit.residuals = data.y - fit.fitted;
  fit.leverage = q1.rowwise().squaredNorm();

  const double mean = data.y.mean();
  const int df_res = static_cast<int>(n) - static_cast<int>(p);
  fit.cor_total = {"Cor Total", "", (data.y.array() - mean).square().sum(), static_cast<int>(n) - 1,
                   {},          {}};
  fit.residual = {"Residual", "", fit.residuals.squaredNorm(), df_res, {}, {}};
  fit.model = {"Model", "", (fit.fitted.array() - mean).square().sum(), static_cast<int>(p) - 1,
               {},      {}};
  // Numbers that overflow a double (data near ±1e308) make every statistic inf or NaN: a
  // model of nulls must never be written as if it were a fit.
  if (!std::isfinite(fit.cor_total.ss) || !std::isfinite(fit.residual.ss) ||
      !std::isfinite(fit.model.ss) || !beta.allFinite()) {
    throw InputError(data.source + ": the response values (from " +
                     io::format_double(data.y.minCoeff()) + " to " +
                     io::format_double(data.y.maxCoeff()) +
                     ") overflow the fit's sums of squares; rescale the response (another unit)");
  }
  const double ms_res = df_res > 0 ? fit.residual.ss / df_res : NAN;
  set_f_test(fit.model, ms_res, df_res);

  // Coefficients in coded units.
  const double sigma2 = ms_res;
  for (std::size_t t = 0; t < p; ++t) {
    const auto ti = static_cast<Eigen::Index>(t);
    Coefficient c;
    c.key = term_key(fit.terms[t], data.factors);
    c.letters = term_letters(fit.terms[t]);
    c.estimate = beta(ti);
    if (df_res > 0) {
      c.std_error = std::sqrt(sigma2 * fit.xtx_inverse(ti, ti));
      if (*c.std_error > 0) {
        c.t = c.estimate / *c.std_error;
        c.p = t_two_sided(*c.t, df_res);
      }
    }
    if (t > 0) {
      const double centred_ss = (x.col(ti).array() - x.col(ti).mean()).square().sum();
      c.vif = fit.xtx_inverse(ti, ti) * centred_ss;
    }
    fit.coded.push_back(c);
  }
  // The same polynomial in actual units: β_a = T β_c, Cov_a = T Cov_c Tᵀ.
  fit.coded_to_actual = coded_to_actual(fit.terms, data.factors);
  const Eigen::VectorXd beta_actual = fit.coded_to_actual * beta;
  if (!beta_actual.allFinite()) {
    throw InputError(data.source +
                     ": the coefficients in actual units overflow a double (factor values far "
                     "from zero against their range); rescale the factors (another unit)");
  }
  const Eigen::MatrixXd cov_actual =
      fit.coded_to_actual * fit.xtx_inverse * fit.coded_to_actual.transpose();
  for (std::size_t t = 0; t < p; ++t) {
    const auto ti = static_cast<Eigen::Index>(t);
    Coefficient c;
    c.key = fit.coded[t].key;
    c.letters = fit.coded[t].letters;
    c.estimate = beta_actual(ti);
    if (df_res > 0) {
      c.std_error = std::sqrt(sigma2 * cov_actual(ti, ti));
      if (*c.std_error > 0) {
        c.t = c.estimate / *c.std_error;
        c.p = t_two_sided(*c.t, df_res);
      }
    }
    fit.actual.push_back(c);
  }

  // Partial (Type III) SS of a single-df term: b_j² / [(XᵀX)⁻¹]_jj, the increase in
  // residual SS when that term alone is dropped. Sequential (Type I) SS: squared effects.
  for (std::size_t t = 1; t < p; ++t) {
    const auto ti = static_cast<Eigen::Index>(t);
    const auto& c = fit.coded[t];
    std::string label = c.letters;
    if (degree(fit.terms[t]) == 1) label += "-" + c.key;
    AnovaRow partial{label, c.key, beta(ti) * beta(ti) / fit.xtx_inverse(ti, ti), 1, {}, {}};
    set_f_test(partial, ms_res, df_res);
    fit.type3.push_back(partial);
    AnovaRow seq{label, c.key, effects(ti) * effects(ti), 1, {}, {}};
    set_f_test(seq, ms_res, df_res);
    fit.type1.push_back(seq);
  }
  std::string names;
  for (const auto& f : data.factors)
    names += (names.empty() ? "" : ", ") + f.name;
  for (const std::string group : {"FO", "TWI", "PQ"}) {
    AnovaRow row{group + "(" + names + ")", group, 0.0, 0, {}, {}};
    for (std::size_t t = 1; t < p; ++t) {
      if (rsm_group(fit.terms[t]) != group) continue;
      row.ss += fit.type1[t - 1].ss;
      ++row.df;
    }
    if (row.df == 0) continue;
    set_f_test(row, ms_res, df_res);
    fit.type1_groups.push_back(row);
  }

  // Lack of fit against pure error from replicated design points.
  const PureError pe = pure_error_of(data);
  fit.pure_error = {"Pure Error", "", pe.ss, pe.df, {}, {}};
  const int df_lof = df_res - pe.df;
  if (pe.df > 0 && df_lof > 0) {
    AnovaRow lof{"Lack of Fit", "", std::max(0.0, fit.residual.ss - pe.ss), df_lof, {}, {}};
    set_f_test(lof, pe.ss / pe.df, pe.df);
    fit.lack_of_fit = lof;
  }

  fit.stats = statistics(data.y, fit.fitted, fit.residuals, fit.leverage, p);

  // Warnings a careful analyst would want to see.
  if (df_res == 0) {
    fit.warnings.push_back(
        "the model is saturated (as many runs as terms): no residual degrees of freedom, so no "
        "standard errors, F or p values");
  }
  if (pe.df == 0) {
    fit.warnings.push_back(
        "no replicated design points: pure error and the lack-of-fit test are not available");
  } else if (df_lof == 0) {
    fit.warnings.push_back(
        "as many distinct design points as terms: the lack-of-fit test has no degrees of "
        "freedom");
  }
  std::string lev1;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (fit.leverage(i) >= 1.0 - 1e-9) {
      lev1 += (lev1.empty() ? "" : ", ") + std::to_string(data.line[static_cast<std::size_t>(i)]);
    }
  }
  if (!lev1.empty()) {
    fit.warnings.push_back("point(s) with leverage 1 at CSV line(s) " + lev1 +
                           ": the model passes through them exactly and PRESS / predicted R² "
                           "are undefined");
  }
  if (fit.stats.pred_r2 && std::isfinite(fit.stats.adj_r2) &&
      std::fabs(*fit.stats.pred_r2 - fit.stats.adj_r2) > 0.2) {
    fit.warnings.push_back("predicted R² (" + io::format_double(*fit.stats.pred_r2) +
                           ") and adjusted R² (" + io::format_double(fit.stats.adj_r2) +
                           ") differ by more than 0.2: check for outliers, a block effect or a "
                           "model that is too large");
  }
  if (fit.stats.pred_r2 && *fit.stats.pred_r2 < 0) {
    fit.warnings.push_back(
        "predicted R² is negative: the overall mean predicts new runs better than this model");
  }
  if (fit.stats.adeq_precision && *fit.stats.adeq_precision < 4.0) {
    fit.warnings.push_back("adequate precision below 4: the signal is weak against the noise");
  }
  return fit;
}

FitSummary summarize_orders(const DesignData& data) {
  FitSummary s;
  const double n = static_cast<double>(data.runs());
  const double mean = data.y.mean();
  s.mean_vs_total = {"Mean vs Total", "", n * mean * mean, 1, {}, {}};
  const PureError pe = pure_error_of(data);
  if (pe.df > 0) s.pure_error = AnovaRow{"Pure Error", "", pe.ss, pe.df, {}, {}};
  const std::size_t k = data.factors.size();
  const std::size_t distinct = data.distinct_points();
  std::vector<ModelOrder> orders{ModelOrder::linear};
  if (k > 1) orders.push_back(ModelOrder::two_factor_interaction);
  orders.push_back(ModelOrder::quadratic);

  double previous_rss = (data.y.array() - mean).square().sum();
  int previous_p = 1;
  std::string previous_name = "Mean";
  const Eigen::MatrixXd z = data.coded();
  for (const auto order : orders) {
    OrderSummary o;
    o.order = order;
    const auto terms = model_terms(k, order);
    const Eigen::MatrixXd x = model_matrix(z, terms);
    o.note = estimability(x, distinct, terms, data.factors, order);
    o.sequential.source = order_title(order) + " vs " + previous_name;
    if (!o.note.empty()) {
      o.aliased = true;
      s.orders.push_back(o);
      continue;
    }
    const auto p = static_cast<int>(terms.size());
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
    const Eigen::VectorXd beta = qr.solve(data.y);
    const Eigen::VectorXd fitted = x * beta;
    const Eigen::VectorXd e = data.y - fitted;
    const Eigen::MatrixXd q1 =
        qr.householderQ() * Eigen::MatrixXd::Identity(x.rows(), static_cast<Eigen::Index>(p));
    const Eigen::VectorXd h = q1.rowwise().squaredNorm();
    const double rss = e.squaredNorm();
    const int df_res = static_cast<int>(n) - p;
    o.sequential.ss = std::max(0.0, previous_rss - rss);
    o.sequential.df = p - previous_p;
    set_f_test(o.sequential, df_res > 0 ? rss / df_res : NAN, df_res);
    const int df_lof = df_res - pe.df;
    if (pe.df > 0 && df_lof > 0) {
      AnovaRow lof{order_title(order), "", std::max(0.0, rss - pe.ss), df_lof, {}, {}};
      set_f_test(lof, pe.ss / pe.df, pe.df);
      o.lack_of_fit = lof;
    }
    o.stats = statistics(data.y, fitted, e, h, terms.size());
    s.residual = {"Residual", "", rss, df_res, {}, {}};
    if (o.sequential.p && *o.sequential.p < 0.05) s.suggested = order_title(order);
    previous_rss = rss;
    previous_p = p;
    previous_name = order_title(order);
    s.orders.push_back(o);
  }
  return s;
}

}  // namespace sagmill::rsm
