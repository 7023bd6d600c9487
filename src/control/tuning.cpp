#include "sagmill/control/tuning.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>

#include "sagmill/io/error.hpp"

namespace sagmill::control {

double tune_objective(const Metrics& m, const TuneOptions& o, double duration_s) {
  double j =
      m.itae + o.chattering_weight * (std::isfinite(m.chattering_pp) ? m.chattering_pp : 0.0);
  // A run that never enters the band is worse than any run that does.
  if (!std::isfinite(m.settling_time_s)) j += 1e3 * (1.0 + duration_s);
  return j;
}

namespace {

struct Context {
  const SimulationSetup* setup;
  const MetricsOptions* metrics;
  const TuneOptions* options;
  int evaluations = 0;
};

SmcGains gains_from(const double* x, const SmcGains& base) {
  SmcGains g = base;
  g.c = std::exp(x[0]);
  g.k = std::exp(x[1]);
  g.epsilon = std::exp(x[2]);
  return g;
}

Metrics run_with(const SimulationSetup& setup, const MetricsOptions& metrics, const SmcGains& g) {
  SimulationSetup s = setup;
  s.controller.smc = g;
  SimulationOptions options;
  options.metrics = &metrics;  // of every sample, as the run goes: no stored series
  options.max_trace_rows = 2;
  return *simulate(s, options).metrics;
}

double objective(unsigned /*n*/, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  if (grad) return HUGE_VAL;  // derivative-free algorithms only
  ++ctx->evaluations;
  try {
    const auto m = run_with(*ctx->setup, *ctx->metrics, gains_from(x, ctx->setup->controller.smc));
    return tune_objective(m, *ctx->options, ctx->setup->duration_s);
  } catch (const SimulationError&) {
    return 1e12;  // a failed run is the worst possible point
  }
}

}  // namespace

const std::vector<std::string>& tune_algorithms() {
  static const std::vector<std::string> names = {"LN_BOBYQA",  "LN_COBYLA",       "LN_NELDERMEAD",
                                                 "LN_SBPLX",   "LN_NEWUOA_BOUND", "GN_DIRECT_L",
                                                 "GN_CRS2_LM", "GN_ISRES",        "GN_ESCH"};
  return names;
}

TuneResult tune_smc(const SimulationSetup& setup, const MetricsOptions& metrics,
                    const TuneOptions& o) {
  if (setup.controller.kind == ControllerKind::kPi)
    throw InputError("tune searches sliding mode gains (c, k, epsilon); the PI loop has none");
  const double lo[3] = {o.lower.c, o.lower.k, o.lower.epsilon};
  const double hi[3] = {o.upper.c, o.upper.k, o.upper.epsilon};
  for (int i = 0; i < 3; ++i) {
    if (!(lo[i] > 0.0) || !(hi[i] >= lo[i]) || !std::isfinite(hi[i]))
      throw InputError("tune bounds must satisfy 0 < lower <= upper (finite)");
  }
  if (o.max_evaluations < 1) throw InputError("tune: --max-evals must be >= 1");
  // The objective is a simulation: no gradient. A gradient-based algorithm (LD_*, GD_*)
  // would stop at once with 0 evaluations and "succeed"; refused here, before any run.
  const auto& allowed = tune_algorithms();
  if (std::find(allowed.begin(), allowed.end(), o.algorithm) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed)
      list += (list.empty() ? "" : ", ") + a;
    throw InputError("tune: --algorithm " + o.algorithm +
                     (o.algorithm.size() > 1 && o.algorithm[1] == 'D'
                          ? " needs the objective's gradient, which a simulation does not give"
                          : " is not a derivative-free NLopt algorithm with bounds") +
                     "; allowed: " + list);
  }
  const nlopt_algorithm algo = nlopt_algorithm_from_string(o.algorithm.c_str());
  if (static_cast<int>(algo) < 0)
    throw InputError("tune: unknown NLopt algorithm \"" + o.algorithm + "\"");

  TuneResult r;
  r.initial = setup.controller.smc;
  double x[3] = {std::log(std::clamp(r.initial.c, lo[0], hi[0])),
                 std::log(std::clamp(r.initial.k, lo[1], hi[1])),
                 std::log(std::clamp(r.initial.epsilon, lo[2], hi[2]))};
  double lx[3], hx[3];
  for (int i = 0; i < 3; ++i) {
    lx[i] = std::log(lo[i]);
    hx[i] = std::log(hi[i]);
  }
  r.before = run_with(setup, metrics, r.initial);
  r.objective_before = tune_objective(r.before, o, setup.duration_s);

  Context ctx{&setup, &metrics, &o};
  nlopt_opt opt = nlopt_create(algo, 3);
  if (!opt) throw InputError("tune: NLopt cannot create \"" + o.algorithm + "\" for 3 variables");
  nlopt_set_lower_bounds(opt, lx);
  nlopt_set_upper_bounds(opt, hx);
  nlopt_set_min_objective(opt, objective, &ctx);
  nlopt_set_maxeval(opt, o.max_evaluations);
  nlopt_set_xtol_rel(opt, 1e-4);
  double best = 0.0;
  const nlopt_result res = nlopt_optimize(opt, x, &best);
  nlopt_destroy(opt);
  r.nlopt_result = nlopt_result_to_string(res);
  if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED)
    throw SimulationError("tune: NLopt failed: " + r.nlopt_result);
  r.evaluations = ctx.evaluations;
  r.best = gains_from(x, r.initial);
  r.after = run_with(setup, metrics, r.best);
  r.objective_after = tune_objective(r.after, o, setup.duration_s);
  if (r.objective_after > r.objective_before) {  // never report a worse point as the result
    r.best = r.initial;
    r.after = r.before;
    r.objective_after = r.objective_before;
  }
  return r;
}

}  // namespace sagmill::control
