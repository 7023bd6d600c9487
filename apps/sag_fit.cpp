// sag_fit: response-surface fit with a full ANOVA (fit), and model evaluation (predict).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app_common.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/output_folder.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/rsm/prediction.hpp"
#include "sagmill/rsm/report.hpp"

namespace {

using sagmill::InputError;
namespace io = sagmill::io;
namespace rsm = sagmill::rsm;

struct FitArgs {
  std::string data;
  std::vector<std::string> factors;
  std::string response;
  std::string out;
  std::string report;
  std::string model = "quadratic";
  std::string goal = "maximize";
  double level = 0.95;
  double ridge = 0.1;
};

struct PredictArgs {
  std::string model;
  std::string set;
  double level = 0.95;
  bool json = false;
};

void check_level(double level) {
  if (!(level > 0.0 && level < 1.0)) {
    throw InputError("--level " + io::format_double(level) + ": must lie strictly between 0 and 1");
  }
}

int run_fit(const FitArgs& a) {
  check_level(a.level);
  if (!(a.ridge >= 0.0 && a.ridge < 1.0)) throw InputError("--ridge-threshold must lie in [0, 1)");
  if (a.goal != "maximize" && a.goal != "minimize") {
    throw InputError("--goal '" + a.goal + "': allowed: maximize, minimize");
  }
  // The outputs before any work: never the input, writable (docs/security.md).
  io::check_output_file(a.out, "--out", {a.data});
  if (!a.report.empty()) {
    io::check_output_file(a.report, "--report", {a.data});
    if (io::same_path(a.report, a.out)) {
      throw InputError("--report " + a.report + " is the model file --out " + a.out +
                       ": give each its own file");
    }
  }
  const std::string text = io::read_file(a.data, 1ull << 28);
  const auto table = io::parse_csv(text, a.data);
  const auto data = rsm::design_from_table(table, a.factors, a.response);

  std::string effective = "|factors=";
  for (const auto& f : a.factors)
    effective += f + ",";
  effective += "|response=" + a.response + "|model=" + a.model + "|goal=" + a.goal +
               "|level=" + io::format_double(a.level) + "|ridge=" + io::format_double(a.ridge);
  rsm::AnalysisOptions opt;
  opt.order = rsm::parse_order(a.model);
  opt.goal = a.goal == "maximize" ? rsm::Goal::maximize : rsm::Goal::minimize;
  opt.level = a.level;
  opt.ridge_threshold = a.ridge;
  opt.generator = io::provenance_json("sag_fit", io::content_hash(text + effective));
  opt.command = "sag_fit fit " + a.data + " --factors ";
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    opt.command += (i ? "," : "") + a.factors[i];
  opt.command += " --response " + a.response + " --model " + a.model + " --out " + a.out;

  const auto analysis = rsm::analyse(data, opt);
  const std::string report = rsm::format_report(analysis);
  // Everything is computed before anything is written: bad input leaves no file behind; a
  // signal waits until both files are written.
  {
    const sagmill::app::DeferInterrupts whole;
    io::write_file_atomically(a.out, rsm::model_json(analysis).dump(2) + "\n");
    if (!a.report.empty()) io::write_file_atomically(a.report, report);
  }
  std::cout << report;
  return sagmill::app::kOk;
}

int run_predict(const PredictArgs& a) {
  check_level(a.level);
  const auto model = rsm::load_model(a.model);
  const auto values = rsm::parse_settings(a.set);
  const auto pred = rsm::predict_with_interval(model, values, a.level);
  const std::string hash = io::content_hash(io::read_file(a.model, 64u << 20) + "|set=" + a.set +
                                            "|level=" + io::format_double(a.level));
  const std::string response = model.response.empty() ? "response" : model.response;
  if (a.json) {
    nlohmann::json j;
    j["model"] = a.model;
    j["response"] = response;
    j["settings"] = values;
    j["value"] = pred.value;
    j["inside_design_region"] = pred.inside_design_region;
    if (pred.interval) {
      const auto& iv = *pred.interval;
      j["interval"] = {{"level", iv.level},    {"df", iv.df},           {"se_fit", iv.se_fit},
                       {"ci_low", iv.ci_low},  {"ci_high", iv.ci_high}, {"pi_low", iv.pi_low},
                       {"pi_high", iv.pi_high}};
    } else {
      j["interval"] = nullptr;
      j["interval_note"] = pred.interval_note;
    }
    j["generator"] = io::provenance_json("sag_fit", hash);
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << io::provenance_comment("sag_fit", hash) << '\n';
    std::cout << "model: " << a.model << '\n';
    for (const auto& [name, v] : values)
      std::cout << "  " << name << " = " << io::format_double(v) << '\n';
    std::printf("%s = %.10g\n", response.c_str(), pred.value);
    if (pred.interval) {
      const auto& iv = *pred.interval;
      std::printf("  %g%% confidence interval of the mean: [%.10g, %.10g] (se %.4g, %d df)\n",
                  100 * iv.level, iv.ci_low, iv.ci_high, iv.se_fit, iv.df);
      std::printf("  %g%% prediction interval of one run: [%.10g, %.10g]\n", 100 * iv.level,
                  iv.pi_low, iv.pi_high);
    } else {
      std::cout << "  " << pred.interval_note << '\n';
    }
    if (!pred.inside_design_region) {
      std::cout << "  warning: the point lies outside the model's design region (extrapolation)\n";
    }
  }
  return sagmill::app::kOk;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sag_fit: response-surface fit with ANOVA, canonical analysis and optimum;\n"
      "model evaluation with confidence and prediction intervals.\n"
      "Exit codes: 0 done, 1 failed, 2 bad input or usage (nothing written)."};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "print the version and exit");

  FitArgs fa;
  auto* fit = app.add_subcommand("fit", "fit a response surface to a CSV table");
  fit->add_option("data", fa.data, "CSV table with a header row")->required();
  fit->add_option("--factors", fa.factors, "factor columns, comma separated (a,b[,c...])")
      ->required()
      ->delimiter(',');
  fit->add_option("--response", fa.response, "response column")->required();
  fit->add_option("--out", fa.out, "model file to write (JSON)")->required();
  fit->add_option("--report", fa.report, "also write the text report to this file");
  fit->add_option("--model", fa.model, "model order: linear, 2fi or quadratic")
      ->capture_default_str();
  fit->add_option("--goal", fa.goal, "optimum search: maximize or minimize")->capture_default_str();
  fit->add_option("--level", fa.level, "confidence level of intervals")->capture_default_str();
  fit->add_option("--ridge-threshold", fa.ridge,
                  "canonical analysis: |eigenvalue| below this fraction of the largest is zero")
      ->capture_default_str();

  PredictArgs pa;
  auto* predict = app.add_subcommand("predict", "evaluate a model file at a point");
  predict->add_option("--model", pa.model, "model file (JSON)")->required();
  predict->add_option("--set", pa.set, "factor values, e.g. size_mm=60,number=9000")->required();
  predict->add_option("--level", pa.level, "confidence level of intervals")->capture_default_str();
  predict->add_flag("--json", pa.json, "print JSON");

  if (const auto code = sagmill::app::parse_command_line(app, argc, argv)) return *code;
  sagmill::app::exit_on_interrupt("sag_fit");
  if (version) {
    sagmill::app::print_version("sag_fit");
    return sagmill::app::kOk;
  }
  if (fit->parsed()) return run_fit(fa);
  if (predict->parsed()) return run_predict(pa);
  std::cerr << app.help();
  return sagmill::app::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  return sagmill::app::run_guarded("sag_fit", [&] { return run(argc, argv); });
}
