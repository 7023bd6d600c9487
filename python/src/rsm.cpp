// sagmill.fit / sagmill.predict: the response surface of sag_fit (docs/rsm.md).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/rsm/design_data.hpp"
#include "sagmill/rsm/prediction.hpp"
#include "sagmill/rsm/report.hpp"
#include "sagmill/rsm/response_model.hpp"

namespace sagmill::python {

namespace {

py::object opt(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

py::dict anova_row(const rsm::AnovaRow& r) {
  py::dict d;
  d["source"] = r.source;
  d["key"] = r.key;
  d["ss"] = r.ss;
  d["df"] = r.df;
  d["ms"] = r.ms();
  d["f"] = opt(r.f);
  d["p"] = opt(r.p);
  return d;
}

py::list anova_rows(const std::vector<rsm::AnovaRow>& rows) {
  py::list l;
  for (const auto& r : rows)
    l.append(anova_row(r));
  return l;
}

py::dict interval(const rsm::Interval& iv) {
  py::dict d;
  d["estimate"] = iv.estimate;
  d["level"] = iv.level;
  d["df"] = iv.df;
  d["se_fit"] = iv.se_fit;
  d["ci_low"] = iv.ci_low;
  d["ci_high"] = iv.ci_high;
  d["pi_low"] = iv.pi_low;
  d["pi_high"] = iv.pi_high;
  return d;
}

// A CSV table from a path, or from a dict of equally long columns (written as the CSV text
// the library parses, numbers as Python's repr: the same doubles).
io::CsvTable table_of(const py::object& data, std::string& text) {
  if (!py::isinstance<py::dict>(data)) {
    const std::string path = py::str(data).cast<std::string>();
    text = io::read_file(path, 1ull << 28);
    return io::parse_csv(text, path);
  }
  const auto cols = data.cast<py::dict>();
  std::vector<std::string> names;
  std::vector<py::list> values;
  for (const auto& [k, v] : cols) {
    names.push_back(py::str(k).cast<std::string>());
    values.push_back(py::list(py::reinterpret_borrow<py::object>(v)));
  }
  std::size_t rows = values.empty() ? 0 : py::len(values.front());
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (py::len(values[c]) != rows) {
      throw InputError("<dict>: column '" + names[c] + "' has " +
                       std::to_string(py::len(values[c])) + " values, column '" + names[0] + "' " +
                       std::to_string(rows));
    }
  }
  text.clear();
  for (std::size_t c = 0; c < names.size(); ++c)
    text += (c ? "," : "") + names[c];
  text += '\n';
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      py::object v = values[c][r];
      if (py::isinstance<py::str>(v)) {
        text += (c ? "," : "") + v.cast<std::string>();
      } else {
        text += (c ? "," : "") + py::repr(py::float_(v.cast<double>())).cast<std::string>();
      }
    }
    text += '\n';
  }
  return io::parse_csv(text, "<dict>");
}

struct Fit {
  rsm::Analysis analysis;
  rsm::ResponseModel model;  ///< the model file's content, read back (for predict)
};

rsm::ResponseModel model_of(const py::object& model) {
  if (py::isinstance<Fit>(model)) return model.cast<const Fit&>().model;
  if (py::isinstance<py::dict>(model)) return rsm::model_from_json(to_json(model), "<dict>");
  return rsm::load_model(py::str(model).cast<std::string>());
}

void check_level(double level) {
  if (!(level > 0.0 && level < 1.0)) {
    throw InputError("level " + io::format_double(level) + ": must lie strictly between 0 and 1");
  }
}

std::unique_ptr<Fit> fit(const py::object& data, const std::vector<std::string>& factors,
                         const std::string& response, const std::string& model,
                         const std::string& goal, double level, double ridge_threshold) {
  check_level(level);
  if (!(ridge_threshold >= 0.0 && ridge_threshold < 1.0)) {
    throw InputError("ridge_threshold must lie in [0, 1)");
  }
  if (goal != "maximize" && goal != "minimize") {
    throw InputError("goal '" + goal + "': allowed: maximize, minimize");
  }
  std::string text;
  const auto table = table_of(data, text);
  const auto design = rsm::design_from_table(table, factors, response);
  rsm::AnalysisOptions o;
  o.order = rsm::parse_order(model);
  o.goal = goal == "maximize" ? rsm::Goal::maximize : rsm::Goal::minimize;
  o.level = level;
  o.ridge_threshold = ridge_threshold;
  std::string effective = "|factors=";
  for (const auto& f : factors)
    effective += f + ",";
  effective += "|response=" + response + "|model=" + model + "|goal=" + goal;
  o.generator = io::provenance_json("python", io::content_hash(text + effective));
  o.command = "sagmill.fit(...)";
  auto f = std::make_unique<Fit>();
  {
    py::gil_scoped_release release;
    f->analysis = rsm::analyse(design, o);
  }
  f->model = rsm::model_from_json(rsm::model_json(f->analysis), "<fit>");
  return f;
}

py::dict prediction(const rsm::ResponseModel& model, const std::map<std::string, double>& values,
                    double level) {
  check_level(level);
  const auto p = rsm::predict_with_interval(model, values, level);
  py::dict d;
  d["response"] = model.response.empty() ? "response" : model.response;
  d["settings"] = values;
  d["value"] = p.value;
  d["inside_design_region"] = p.inside_design_region;
  if (p.interval) {
    d["interval"] = interval(*p.interval);
  } else {
    d["interval"] = py::none();
    d["interval_note"] = p.interval_note;
  }
  return d;
}

}  // namespace

void init_rsm(py::module_& m) {
  py::class_<Fit>(m, "Fit", R"doc(A fitted response surface with its full analysis (sag_fit fit).

model: the model file's content (dict; json.dump it to get sag_fit's --out file);
report: the text report sag_fit prints; anova, anova_type1, coefficients, statistics:
the ANOVA as data; canonical: the canonical analysis (stationary point, eigen-analysis);
optimum: the constrained optimum in the design region; predict(**settings).)doc")
      .def_property_readonly("model",
                             [](const Fit& f) { return to_python(rsm::model_json(f.analysis)); })
      .def_property_readonly("report", [](const Fit& f) { return rsm::format_report(f.analysis); })
      .def_property_readonly(
          "anova",
          [](const Fit& f) {
            const auto& r = f.analysis.fit;
            py::dict d;
            d["model"] = anova_row(r.model);
            d["terms"] = anova_rows(r.type3);
            d["residual"] = anova_row(r.residual);
            d["lack_of_fit"] = r.lack_of_fit ? py::object(anova_row(*r.lack_of_fit)) : py::none();
            d["pure_error"] = anova_row(r.pure_error);
            d["cor_total"] = anova_row(r.cor_total);
            return d;
          },
          "Type III ANOVA (Design-Expert's): model, terms, residual, lack of fit, pure error, "
          "total; rows with source, key, ss, df, ms, f, p.")
      .def_property_readonly(
          "anova_type1", [](const Fit& f) { return anova_rows(f.analysis.fit.type1); },
          "Sequential (type I) sums of squares of each term in order.")
      .def_property_readonly(
          "coefficients",
          [](const Fit& f) {
            py::list l;
            const auto& r = f.analysis.fit;
            for (std::size_t i = 0; i < r.coded.size(); ++i) {
              const auto& c = r.coded[i];
              py::dict d;
              d["key"] = c.key;
              d["letters"] = c.letters;
              d["coded"] = c.estimate;
              d["actual"] = r.actual[i].estimate;
              d["std_error"] = opt(c.std_error);
              d["t"] = opt(c.t);
              d["p"] = opt(c.p);
              d["vif"] = opt(c.vif);
              l.append(d);
            }
            return l;
          },
          "Coefficients in coded and actual units, with standard error, t, p and VIF.")
      .def_property_readonly("statistics",
                             [](const Fit& f) {
                               const auto& s = f.analysis.fit.stats;
                               py::dict d;
                               d["std_dev"] = s.std_dev;
                               d["mean"] = s.mean;
                               d["cv_percent"] = s.cv_percent;
                               d["r2"] = s.r2;
                               d["adj_r2"] = s.adj_r2;
                               d["pred_r2"] = opt(s.pred_r2);
                               d["press"] = opt(s.press);
                               d["adeq_precision"] = opt(s.adeq_precision);
                               return d;
                             })
      .def_property_readonly("fitted",
                             [](const Fit& f) -> Eigen::VectorXd { return f.analysis.fit.fitted; })
      .def_property_readonly(
          "residuals", [](const Fit& f) -> Eigen::VectorXd { return f.analysis.fit.residuals; })
      .def_property_readonly(
          "canonical",
          [](const Fit& f) {
            const auto& c = f.analysis.canonical;
            py::dict d;
            d["available"] = c.available;
            d["note"] = c.note;
            d["nature"] = c.nature;
            d["eigenvalues"] = c.eigenvalues;
            d["eigenvectors"] = c.eigenvectors;
            d["gradient"] = c.gradient;
            d["b"] = c.b;
            d["threshold"] = c.threshold;
            d["stationary_coded"] = c.stationary_coded;
            d["stationary_actual"] = c.stationary_actual;
            d["predicted"] = c.predicted;
            d["inside_design_region"] = c.inside_design_region;
            return d;
          },
          "Canonical analysis in coded units: B, g, eigenvalues (ascending) and eigenvectors "
          "(columns), the stationary point (coded and actual) and its nature.")
      .def_property_readonly("optimum",
                             [](const Fit& f) {
                               const auto& o = f.analysis.optimum;
                               py::dict d;
                               d["goal"] = o.goal == rsm::Goal::maximize ? "maximize" : "minimize";
                               d["coded"] = o.coded;
                               d["actual"] = o.actual;
                               d["predicted"] = o.predicted;
                               d["interval"] =
                                   o.interval ? py::object(interval(*o.interval)) : py::none();
                               d["on_boundary"] = o.on_boundary;
                               d["algorithm"] = o.algorithm;
                               return d;
                             })
      .def(
          "predict",
          [](const Fit& f, double level, const py::kwargs& kw) {
            return prediction(f.model, kw.cast<std::map<std::string, double>>(), level);
          },
          py::arg("level") = 0.95, "predict(level=0.95, **settings): as sagmill.predict.");

  m.def("fit", &fit, py::arg("data"), py::arg("factors"), py::arg("response"),
        py::arg("model") = "quadratic", py::arg("goal") = "maximize", py::arg("level") = 0.95,
        py::arg("ridge_threshold") = 0.1,
        R"doc(Fits a response surface (sag_fit fit): data is a CSV file (path) or a dict of
columns (name -> sequence; a "status" column drops rows that are not "ok"); factors and
response name columns (with their units, e.g. "size_mm"); model "linear", "2fi" or
"quadratic"; goal of the optimum; level of the intervals. The GIL is released while it
fits. Returns a Fit; InputError for a bad table or argument.)doc");
  m.def(
      "predict",
      [](const py::object& model, const std::map<std::string, double>& settings, double level) {
        return prediction(model_of(model), settings, level);
      },
      py::arg("model"), py::arg("settings"), py::arg("level") = 0.95,
      R"doc(Evaluates a model (sag_fit predict --json): model is a model file (path), its dict
or a Fit; settings maps every factor to its value in actual units. Returns value,
inside_design_region and the confidence and prediction interval (or why there is none).)doc");
}

}  // namespace sagmill::python
