#include "sagmill/rsm/prediction.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "sagmill/io/error.hpp"
#include "sagmill/rsm/design_data.hpp"
#include "sagmill/rsm/fit.hpp"
#include "sagmill/rsm/model_terms.hpp"

namespace sagmill::rsm {

Interval interval_at(double estimate, const Eigen::VectorXd& x0, const Eigen::MatrixXd& xtx_inverse,
                     double residual_ms, int residual_df, double level) {
  if (residual_df <= 0) throw InputError("no residual degrees of freedom: no interval");
  Interval iv;
  iv.estimate = estimate;
  iv.level = level;
  iv.df = residual_df;
  const double h0 = x0.dot(xtx_inverse * x0);
  iv.se_fit = std::sqrt(residual_ms * h0);
  const double t = t_critical(level, residual_df);
  iv.ci_low = estimate - t * iv.se_fit;
  iv.ci_high = estimate + t * iv.se_fit;
  const double se_new = std::sqrt(residual_ms * (1.0 + h0));
  iv.pi_low = estimate - t * se_new;
  iv.pi_high = estimate + t * se_new;
  return iv;
}

ModelPrediction predict_with_interval(const ResponseModel& model,
                                      const std::map<std::string, double>& values, double level) {
  ModelPrediction out;
  out.value = model.predict(values);
  out.inside_design_region = model.inside_design_region(values);
  const auto& doc = model.document;
  const bool has_cov = doc.contains("covariance") && doc["covariance"].is_object();
  const bool has_res = doc.contains("residual") && doc["residual"].is_object() &&
                       doc["residual"].contains("df") && doc["residual"]["df"].is_number() &&
                       doc["residual"].contains("ss") && doc["residual"]["ss"].is_number();
  if (!has_cov || !has_res) {
    out.interval_note =
        "no interval: the model file has no coefficient covariance and residual (it gives "
        "coefficients only, as the paper's Eq. 13 does)";
    return out;
  }
  const auto& df_json = doc["residual"]["df"];
  if (!df_json.is_number_integer() || df_json.get<long long>() > (1ll << 30)) {
    out.interval_note = "no interval: the model file's residual df is not a whole number";
    return out;
  }
  const int df = static_cast<int>(df_json.get<long long>());
  if (df <= 0) {
    out.interval_note = "no interval: the fit had no residual degrees of freedom";
    return out;
  }
  const auto& cov = doc["covariance"];
  if (!cov.contains("terms") || !cov["terms"].is_array() || !cov.contains("xtx_inverse") ||
      !cov["xtx_inverse"].is_array()) {
    throw InputError("model file: 'covariance' needs arrays 'terms' and 'xtx_inverse'");
  }
  if (cov["terms"].size() != model.terms.size()) {
    throw InputError("model file: 'covariance.terms' lists " + std::to_string(cov["terms"].size()) +
                     " terms, the model has " + std::to_string(model.terms.size()));
  }
  const auto p = static_cast<Eigen::Index>(cov["terms"].size());
  if (static_cast<Eigen::Index>(cov["xtx_inverse"].size()) != p) {
    throw InputError("model file: 'covariance.xtx_inverse' must be " + std::to_string(p) + " × " +
                     std::to_string(p));
  }
  Eigen::MatrixXd c(p, p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const auto& row = cov["xtx_inverse"][static_cast<std::size_t>(i)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != p) {
      throw InputError("model file: 'covariance.xtx_inverse' must be square");
    }
    for (Eigen::Index j = 0; j < p; ++j) {
      const auto& v = row[static_cast<std::size_t>(j)];
      if (!v.is_number()) throw InputError("model file: non-number in 'covariance.xtx_inverse'");
      c(i, j) = v.get<double>();
    }
  }
  // Term values at the point in coded units, in the covariance's term order.
  Eigen::VectorXd z(static_cast<Eigen::Index>(model.factors.size()));
  for (std::size_t j = 0; j < model.factors.size(); ++j) {
    const auto& f = model.factors[j];
    z(static_cast<Eigen::Index>(j)) = (values.at(f.name) - coding_centre(f)) / coding_half_range(f);
  }
  std::vector<Powers> terms;
  for (const auto& key : cov["terms"]) {
    if (!key.is_string()) throw InputError("model file: 'covariance.terms' must be strings");
    terms.push_back(parse_term(key.get<std::string>(), model.factors).powers);
  }
  const double ms = doc["residual"]["ss"].get<double>() / df;
  const Interval iv = interval_at(out.value, term_vector(z, terms), c, ms, df, level);
  if (!std::isfinite(iv.ci_low) || !std::isfinite(iv.ci_high) || !std::isfinite(iv.pi_low) ||
      !std::isfinite(iv.pi_high) || !std::isfinite(iv.se_fit)) {
    out.interval_note =
        "no interval: it is not finite at this point (a negative or overflowing variance in "
        "the model file's covariance and residual)";
    return out;
  }
  out.interval = iv;
  return out;
}

std::map<std::string, double> parse_settings(const std::string& text) {
  std::map<std::string, double> values;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set: expected name=value, got '" + item + "'");
    }
    const std::string name = item.substr(0, eq);
    const std::string number = item.substr(eq + 1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
    if (number.empty() || ec != std::errc() || ptr != number.data() + number.size() ||
        !std::isfinite(v)) {
      throw InputError("--set: '" + name + "': expected a finite number, got '" + number + "'");
    }
    if (!values.emplace(name, v).second) throw InputError("--set: '" + name + "' given twice");
  }
  if (values.empty()) throw InputError("--set: no factor values given (e.g. a=1,b=2)");
  return values;
}

}  // namespace sagmill::rsm
