#include "sagmill/rsm/report.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "sagmill/io/csv.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::rsm {

Analysis analyse(const DesignData& data, const AnalysisOptions& options) {
  Analysis a;
  a.options = options;
  a.fit = fit_response_surface(data, options.order);
  a.summary = summarize_orders(data);
  a.canonical = canonical_analysis(a.fit, options.ridge_threshold);
  a.optimum = find_optimum(a.fit, options.goal, options.level);
  return a;
}

namespace {

using nlohmann::json;

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
json num(const std::optional<double>& v) {
  return v ? num(*v) : json(nullptr);
}

json row_json(const AnovaRow& r, bool with_test = true) {
  json j{{"ss", num(r.ss)}, {"df", r.df}};
  if (with_test) {
    j["ms"] = r.df > 0 ? num(r.ms()) : json(nullptr);
    j["F"] = num(r.f);
    j["p"] = num(r.p);
  }
  return j;
}

json point_json(const std::vector<Factor>& factors, const Eigen::VectorXd& v) {
  json j = json::object();
  for (std::size_t i = 0; i < factors.size(); ++i) {
    j[factors[i].name] = num(v(static_cast<Eigen::Index>(i)));
  }
  return j;
}

json interval_json(const std::optional<Interval>& iv) {
  if (!iv) return nullptr;
  return {{"level", iv->level},          {"df", iv->df},
          {"se_fit", num(iv->se_fit)},   {"ci_low", num(iv->ci_low)},
          {"ci_high", num(iv->ci_high)}, {"pi_low", num(iv->pi_low)},
          {"pi_high", num(iv->pi_high)}};
}

json stats_json(const FitStatistics& s) {
  return {{"std_dev", num(s.std_dev)},       {"mean", num(s.mean)},
          {"cv_percent", num(s.cv_percent)}, {"r2", num(s.r2)},
          {"adj_r2", num(s.adj_r2)},         {"pred_r2", num(s.pred_r2)},
          {"press", num(s.press)},           {"adeq_precision", num(s.adeq_precision)}};
}

std::string goal_name(Goal g) {
  return g == Goal::maximize ? "maximize" : "minimize";
}

}  // namespace

json model_json(const Analysis& a) {
  const auto& f = a.fit;
  const auto& d = f.data;
  json j;
  j["format"] = "sagmill-rsm-model";
  j["format_version"] = 1;
  j["generator"] = a.options.generator;
  j["version"] = a.options.generator.value("version", "");
  j["description"] = order_title(f.order) + " response surface of '" + d.response +
                     "' fitted by sag_fit in coded variables (-1..+1 over each factor's range)";
  j["source"] = d.source;
  j["factors"] = json::array();
  for (const auto& fac : d.factors) {
    j["factors"].push_back({{"name", fac.name},
                            {"low", fac.low},
                            {"high", fac.high},
                            {"centre", coding_centre(fac)},
                            {"half_range", coding_half_range(fac)}});
  }
  j["response"] = d.response;
  j["model_order"] = order_name(f.order);
  j["n"] = d.runs();
  j["rows_read"] = d.rows_read;
  j["rows_excluded"] = d.rows_excluded;
  j["distinct_points"] = f.distinct_points;
  json coef = json::object(), coded = json::object(), se = json::object(), se_a = json::object(),
       t = json::object(), p = json::object(), p_a = json::object(), vif = json::object();
  for (std::size_t i = 0; i < f.terms.size(); ++i) {
    const auto& c = f.coded[i];
    const auto& ca = f.actual[i];
    coef[c.key] = num(ca.estimate);
    coded[c.key] = num(c.estimate);
    se[c.key] = num(c.std_error);
    t[c.key] = num(c.t);
    p[c.key] = num(c.p);
    se_a[c.key] = num(ca.std_error);
    p_a[c.key] = num(ca.p);
    if (c.vif) vif[c.key] = num(c.vif);
  }
  j["coefficients"] = coef;
  j["coded_coefficients"] = coded;
  j["std_errors"] = se;
  j["t_values"] = t;
  j["p_values"] = p;
  j["actual_std_errors"] = se_a;
  j["actual_p_values"] = p_a;
  j["vif"] = vif;
  const auto& s = f.stats;
  j["r2"] = num(s.r2);
  j["adj_r2"] = num(s.adj_r2);
  j["pred_r2"] = num(s.pred_r2);
  j["press"] = num(s.press);
  j["std_dev"] = num(s.std_dev);
  j["mean"] = num(s.mean);
  j["cv_percent"] = num(s.cv_percent);
  j["adeq_precision"] = num(s.adeq_precision);
  j["model"] = row_json(f.model);
  json type3 = json::object(), type1 = json::object(), groups = json::object();
  for (const auto& r : f.type3)
    type3[r.key] = row_json(r);
  for (const auto& r : f.type1)
    type1[r.key] = row_json(r);
  for (const auto& r : f.type1_groups)
    groups[r.key] = row_json(r);
  j["anova"] = {{"type3", type3}, {"type1", type1}, {"type1_groups", groups}};
  j["residual"] = {{"ss", num(f.residual.ss)},
                   {"df", f.residual.df},
                   {"ms", f.residual.df > 0 ? num(f.residual.ms()) : json(nullptr)}};
  j["lack_of_fit"] = f.lack_of_fit ? row_json(*f.lack_of_fit) : json(nullptr);
  j["pure_error"] = row_json(f.pure_error, false);
  j["cor_total"] = row_json(f.cor_total, false);
  json cov_terms = json::array(), cov = json::array();
  for (const auto& c : f.coded)
    cov_terms.push_back(c.key);
  for (Eigen::Index r = 0; r < f.xtx_inverse.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < f.xtx_inverse.cols(); ++c)
      row.push_back(f.xtx_inverse(r, c));
    cov.push_back(row);
  }
  j["covariance"] = {{"basis", "coded"},
                     {"terms", cov_terms},
                     {"xtx_inverse", cov},
                     {"note", "coefficient covariance = residual.ms * xtx_inverse (coded units)"}};

  const auto& c = a.canonical;
  if (c.available) {
    json vecs = json::array();
    for (Eigen::Index col = 0; col < c.eigenvectors.cols(); ++col) {
      json v = json::array();
      for (Eigen::Index r = 0; r < c.eigenvectors.rows(); ++r)
        v.push_back(c.eigenvectors(r, col));
      vecs.push_back(v);
    }
    json vals = json::array();
    for (Eigen::Index i = 0; i < c.eigenvalues.size(); ++i)
      vals.push_back(c.eigenvalues(i));
    j["stationary_point"] = {{"coded", point_json(d.factors, c.stationary_coded)},
                             {"actual", point_json(d.factors, c.stationary_actual)},
                             {"predicted", num(c.predicted)},
                             {"inside_design_region", c.inside_design_region},
                             {"nature", c.nature},
                             {"eigenvalues", vals},
                             {"eigenvectors", vecs},
                             {"threshold", c.threshold},
                             {"note", c.note}};
  } else {
    j["stationary_point"] = nullptr;
  }
  const auto& o = a.optimum;
  j["optimum"] = {{"goal", goal_name(o.goal)},
                  {"coded", point_json(d.factors, o.coded)},
                  {"actual", point_json(d.factors, o.actual)},
                  {"predicted", num(o.predicted)},
                  {"interval", interval_json(o.interval)},
                  {"on_boundary", o.on_boundary},
                  {"algorithm", o.algorithm}};
  json orders = json::array();
  for (const auto& os : a.summary.orders) {
    json oj{{"order", order_name(os.order)}, {"aliased", os.aliased}};
    if (os.aliased) {
      oj["note"] = os.note;
    } else {
      oj["sequential"] = row_json(os.sequential);
      oj["sequential"]["source"] = os.sequential.source;
      oj["lack_of_fit"] = os.lack_of_fit ? row_json(*os.lack_of_fit) : json(nullptr);
      oj["statistics"] = stats_json(os.stats);
    }
    orders.push_back(oj);
  }
  j["fit_summary"] = {{"mean_vs_total", row_json(a.summary.mean_vs_total, false)},
                      {"orders", orders},
                      {"suggested", a.summary.suggested}};
  j["warnings"] = f.warnings;
  return j;
}

namespace {

// printf into a std::string.
std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

std::string g(double v, int width = 12, int digits = 6) {
  if (!std::isfinite(v)) return fmt("%*s", width, "-");
  return fmt("%*.*g", width, digits, v);
}
std::string g(const std::optional<double>& v, int width = 12, int digits = 6) {
  return v ? g(*v, width, digits) : fmt("%*s", width, "-");
}
std::string pval(const std::optional<double>& p, int width = 10) {
  if (!p) return fmt("%*s", width, "-");
  if (*p < 1e-4) return fmt("%*s", width, "< 0.0001");
  return fmt("%*.4f", width, *p);
}
std::string stars(const std::optional<double>& p) {
  if (!p) return "";
  if (*p < 0.001) return " ***";
  if (*p < 0.01) return " **";
  if (*p < 0.05) return " *";
  if (*p < 0.1) return " .";
  return "";
}

std::string anova_line(const AnovaRow& r, int label_width) {
  return fmt("%-*s", label_width, r.source.c_str()) + g(r.ss, 14) + fmt("%5d", r.df) +
         (r.df > 0 ? g(r.ms(), 14) : fmt("%14s", "-")) + g(r.f, 11, 5) + pval(r.p) + stars(r.p) +
         "\n";
}

std::string coefficient_table(const std::vector<Coefficient>& cs, bool letters, bool vif) {
  std::string out =
      fmt("  %-24s%14s%13s%10s%10s", "Term", "Estimate", "Std. Error", "t value", "Pr(>|t|)");
  out += vif ? fmt("%9s\n", "VIF") : "\n";
  for (const auto& c : cs) {
    const std::string name = letters && c.letters != "Intercept" ? c.letters + " " + c.key : c.key;
    out += fmt("  %-24s", name.c_str()) + g(c.estimate, 14, 7) + g(c.std_error, 13, 5) +
           g(c.t, 10, 4) + pval(c.p);
    if (vif) out += g(c.vif, 9, 4);
    out += stars(c.p) + "\n";
  }
  return out;
}

}  // namespace

std::string format_report(const Analysis& a) {
  const auto& f = a.fit;
  const auto& d = f.data;
  const auto& gen = a.options.generator;
  std::string out =
      io::provenance_comment(gen.value("tool", "sag_fit"), gen.value("config_hash", "")) + "\n";
  if (!a.options.command.empty()) out += "# " + a.options.command + "\n";
  out += "\n" + order_title(f.order) + " response surface for " + d.response + "\n";
  out += fmt("Data: %s: %zu rows read, %zu used", d.source.c_str(), d.rows_read, d.runs());
  if (d.rows_excluded > 0) {
    out += fmt(", %zu left out (status not 'ok')", d.rows_excluded);
  }
  out += fmt("; %zu distinct design points; %zu terms\n", f.distinct_points, f.terms.size());
  out += "\nCoding: coded = (actual - centre) / half-range (-1 .. +1 over the data)\n";
  for (std::size_t i = 0; i < d.factors.size(); ++i) {
    const auto& fac = d.factors[i];
    Powers p(d.factors.size(), 0);
    p[i] = 1;
    out += fmt("  %-3s %-20s centre %-12s half-range %-12s [%s, %s]\n", term_letters(p).c_str(),
               fac.name.c_str(), io::format_double(coding_centre(fac)).c_str(),
               io::format_double(coding_half_range(fac)).c_str(),
               io::format_double(fac.low).c_str(), io::format_double(fac.high).c_str());
  }
  out += "\nCoefficients in coded units (VIF: variance inflation of the coded term):\n";
  out += coefficient_table(f.coded, true, true);
  out += "\nCoefficients in actual units:\n";
  out += coefficient_table(f.actual, false, false);
  out += "---\nSignif. codes:  0 '***' 0.001 '**' 0.01 '*' 0.05 '.' 0.1 ' ' 1\n";
  out += "\nFinal equation in actual units:\n  " + d.response + " =";
  for (const auto& c : f.actual) {
    out += fmt(" %+.10g", c.estimate);
    if (c.key != "intercept") out += " * " + c.key;
  }
  out += "\n";
  out += "\nMultiple R-squared: " + g(f.stats.r2, 0, 6) +
         ",  Adjusted R-squared: " + g(f.stats.adj_r2, 0, 6) + "\n";
  out += "F-statistic: " + g(f.model.f, 0, 6) +
         fmt(" on %d and %d DF,  p-value: ", f.model.df, f.residual.df) + g(f.model.p, 0, 4) + "\n";

  const int w = 28;
  out += "\nAnalysis of Variance Table (sequential sums of squares, Type I, as R rsm):\n";
  out +=
      fmt("%-*s%14s%5s%14s%11s%10s\n", w, "Source", "Sum Sq", "Df", "Mean Sq", "F value", "Pr(>F)");
  for (const auto& r : f.type1_groups)
    out += anova_line(r, w);
  AnovaRow res = f.residual;
  res.source = "Residuals";
  out += anova_line(res, w);
  if (f.lack_of_fit) out += anova_line(*f.lack_of_fit, w);
  if (f.pure_error.df > 0) out += anova_line(f.pure_error, w);

  out += "\nSequential (Type I) sums of squares by term, in model order:\n";
  for (const auto& r : f.type1)
    out += anova_line(r, w);

  out += "\nANOVA for the " + order_title(f.order) +
         " model (partial sums of squares, Type III, as Design-Expert):\n";
  out += fmt("%-*s%14s%5s%14s%11s%10s\n", w, "Source", "Sum of Squares", "df", "Mean Square",
             "F-value", "p-value");
  out += anova_line(f.model, w);
  for (const auto& r : f.type3)
    out += anova_line(r, w);
  out += anova_line(f.residual, w);
  if (f.lack_of_fit) {
    out += anova_line(*f.lack_of_fit, w);
    out += anova_line(f.pure_error, w);
  } else if (f.pure_error.df > 0) {
    out += fmt("%-*s", w, "Lack of Fit") + "  not testable: no lack-of-fit degrees of freedom\n";
    out += anova_line(f.pure_error, w);
  } else {
    out += fmt("%-*s", w, "Lack of Fit") +
           "  not available: no replicated design points, so no pure error\n";
  }
  out += anova_line(f.cor_total, w);

  const auto& s = f.stats;
  out += "\nFit statistics:\n";
  out += "  Std. Dev.      " + g(s.std_dev, 14) + "    R²              " + g(s.r2, 12) + "\n";
  out += "  Mean           " + g(s.mean, 14) + "    Adjusted R²     " + g(s.adj_r2, 12) + "\n";
  out +=
      "  C.V. %         " + g(s.cv_percent, 14) + "    Predicted R²    " + g(s.pred_r2, 12) + "\n";
  out += "  PRESS          " + g(s.press, 14) + "    Adeq Precision  " + g(s.adeq_precision, 12) +
         "\n";

  out += "\nFit summary (model orders compared, as Design-Expert):\n";
  out += "  Sequential model sums of squares (F against the residual of the larger model):\n";
  out += "  " + anova_line(a.summary.mean_vs_total, w);
  for (const auto& o : a.summary.orders) {
    if (o.aliased) {
      out += fmt("  %-*s  aliased: %s\n", w, o.sequential.source.c_str(), o.note.c_str());
    } else {
      out += "  " + anova_line(o.sequential, w);
    }
  }
  out += "  " + anova_line(a.summary.residual, w);
  out += "  Lack-of-fit tests:\n";
  if (!a.summary.pure_error) {
    out += "    not available: no replicated design points\n";
  } else {
    for (const auto& o : a.summary.orders) {
      if (o.lack_of_fit) {
        out += "  " + anova_line(*o.lack_of_fit, w);
      } else {
        out += fmt("  %-*s  -\n", w, order_title(o.order).c_str());
      }
    }
    out += "  " + anova_line(*a.summary.pure_error, w);
  }
  out += fmt("  Model summary statistics:\n  %-*s%12s%12s%12s%12s%14s\n", w, "Source", "Std. Dev.",
             "R²", "Adj. R²", "Pred. R²", "PRESS");
  for (const auto& o : a.summary.orders) {
    if (o.aliased) {
      out += fmt("  %-*s  aliased\n", w, order_title(o.order).c_str());
      continue;
    }
    out += fmt("  %-*s", w, order_title(o.order).c_str()) + g(o.stats.std_dev) + g(o.stats.r2) +
           g(o.stats.adj_r2) + g(o.stats.pred_r2) + g(o.stats.press, 14) + "\n";
  }
  out += "  Suggested: " +
         (a.summary.suggested.empty() ? std::string("none (no order adds "
                                                    "significant terms)")
                                      : a.summary.suggested) +
         "\n";

  const auto& c = a.canonical;
  out += "\nStationary point of response surface:\n";
  if (!c.available) {
    out += "  " + c.note + "\n";
  } else {
    out += fmt("  %-20s%16s%16s\n", "", "coded", "actual");
    for (std::size_t i = 0; i < d.factors.size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      out += fmt("  %-20s", d.factors[i].name.c_str()) + g(c.stationary_coded(ii), 16, 7) +
             g(c.stationary_actual(ii), 16, 7) + "\n";
    }
    out += "  predicted " + d.response + " there: " + g(c.predicted, 0, 7) +
           (c.inside_design_region ? " (inside the design region)\n"
                                   : " (outside the design region)\n");
    out += "\nEigenanalysis (coded units):\n  eigenvalues: ";
    for (Eigen::Index i = 0; i < c.eigenvalues.size(); ++i)
      out += g(c.eigenvalues(i), 13, 6);
    out += "\n  eigenvectors (columns):\n";
    for (Eigen::Index r = 0; r < c.eigenvectors.rows(); ++r) {
      out += fmt("  %-11s", d.factors[static_cast<std::size_t>(r)].name.c_str());
      for (Eigen::Index col = 0; col < c.eigenvectors.cols(); ++col) {
        out += g(c.eigenvectors(r, col), 13, 6);
      }
      out += "\n";
    }
    out += "  nature: " + c.nature + (c.note.empty() ? "" : " — " + c.note) + "\n";
  }

  const auto& o = a.optimum;
  out +=
      "\nBest point inside the design region (" + goal_name(o.goal) + ", " + o.algorithm + "):\n";
  for (std::size_t i = 0; i < d.factors.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    out += fmt("  %-20s", d.factors[i].name.c_str()) + g(o.actual(ii), 16, 8) + "   (coded " +
           g(o.coded(ii), 0, 6) + ")\n";
  }
  out += "  predicted " + d.response + ": " + g(o.predicted, 0, 8);
  if (o.interval) {
    const auto& iv = *o.interval;
    out += fmt("\n  %g%% confidence interval of the mean: [", 100 * iv.level) + g(iv.ci_low, 0, 8) +
           ", " + g(iv.ci_high, 0, 8) +
           fmt("]\n  %g%% prediction interval of one run: [", 100 * iv.level) + g(iv.pi_low, 0, 8) +
           ", " + g(iv.pi_high, 0, 8) + "]";
  } else {
    out += " (no interval: no residual degrees of freedom)";
  }
  out += o.on_boundary ? "\n  (on the boundary of the design region)\n" : "\n";

  if (!f.warnings.empty()) {
    out += "\nWarnings:\n";
    for (const auto& wng : f.warnings)
      out += "  - " + wng + "\n";
  }
  return out;
}

}  // namespace sagmill::rsm
