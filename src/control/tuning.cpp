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
  bool pi = false;
};

SmcGains gains_from(const double* x, const SmcGains& base) {
  SmcGains g = base;
  g.c = std::exp(x[0]);
  g.k = std::exp(x[1]);
  g.epsilon = std::exp(x[2]);
  return g;
}

PiGains pi_from(const double* x) {
  return PiGains{std::exp(x[0]), std::exp(x[1])};
}

Metrics run_setup(const SimulationSetup& s, const MetricsOptions& metrics) {
  SimulationOptions options;
  options.metrics = &metrics;
  options.max_trace_rows = 2;
  return *simulate(s, options).metrics;
}

Metrics run_pi(const SimulationSetup& setup, const MetricsOptions& metrics, const PiGains& g) {
  SimulationSetup s = setup;
  s.controller.pi = g;
  return run_setup(s, metrics);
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
    const auto m =
        ctx->pi ? run_pi(*ctx->setup, *ctx->metrics, pi_from(x))
                : run_with(*ctx->setup, *ctx->metrics, gains_from(x, ctx->setup->controller.smc));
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

namespace {

nlopt_algorithm checked_algorithm(const TuneOptions& o) {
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
  return algo;
}

// Minimises the objective over n log-space variables x in [lx, hx] from x; returns the
// NLopt result name. SimulationError when NLopt fails.
std::string optimise(nlopt_algorithm algo, unsigned n, double* x, const double* lx,
                     const double* hx, Context& ctx, const TuneOptions& o) {
  nlopt_opt opt = nlopt_create(algo, n);
  if (!opt) {
    throw InputError("tune: NLopt cannot create \"" + o.algorithm + "\" for " + std::to_string(n) +
                     " variables");
  }
  nlopt_set_lower_bounds(opt, lx);
  nlopt_set_upper_bounds(opt, hx);
  nlopt_set_min_objective(opt, objective, &ctx);
  nlopt_set_maxeval(opt, o.max_evaluations);
  nlopt_set_xtol_rel(opt, 1e-4);
  double best = 0.0;
  const nlopt_result res = nlopt_optimize(opt, x, &best);
  nlopt_destroy(opt);
  const std::string name = nlopt_result_to_string(res);
  if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED)
    throw SimulationError("tune: NLopt failed: " + name);
  return name;
}

}  // namespace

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
  const nlopt_algorithm algo = checked_algorithm(o);

  TuneResult r;
  r.kind = setup.controller.kind;
  r.initial = setup.controller.smc;
  r.pi_initial = r.pi_best = setup.controller.pi;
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
  r.nlopt_result = optimise(algo, 3, x, lx, hx, ctx, o);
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

TuneResult tune_controller(const SimulationSetup& setup, const MetricsOptions& metrics,
                           const TuneOptions& o) {
  if (setup.controller.kind != ControllerKind::kPi) return tune_smc(setup, metrics, o);
  const PiGains start = setup.controller.pi;
  if (!(start.kp > 0.0) || !(start.ki > 0.0) || !std::isfinite(start.kp) ||
      !std::isfinite(start.ki))
    throw InputError("tune: the PI search runs in log space and needs kp > 0 and ki > 0 to start");
  if (!(o.pi_span > 1.0) || !std::isfinite(o.pi_span))
    throw InputError("tune: the PI span must be a finite number > 1");
  TuneResult r;
  r.kind = ControllerKind::kPi;
  r.initial = r.best = setup.controller.smc;
  r.pi_initial = start;
  r.pi_lower = {o.pi_lower.kp > 0.0 ? o.pi_lower.kp : start.kp / o.pi_span,
                o.pi_lower.ki > 0.0 ? o.pi_lower.ki : start.ki / o.pi_span};
  r.pi_upper = {o.pi_upper.kp > 0.0 ? o.pi_upper.kp : start.kp * o.pi_span,
                o.pi_upper.ki > 0.0 ? o.pi_upper.ki : start.ki * o.pi_span};
  const double lo[2] = {r.pi_lower.kp, r.pi_lower.ki}, hi[2] = {r.pi_upper.kp, r.pi_upper.ki};
  for (int i = 0; i < 2; ++i) {
    if (!(lo[i] > 0.0) || !(hi[i] >= lo[i]) || !std::isfinite(hi[i]))
      throw InputError("tune: PI bounds must satisfy 0 < lower <= upper (finite)");
  }
  const nlopt_algorithm algo = checked_algorithm(o);
  double x[2] = {std::log(std::clamp(start.kp, lo[0], hi[0])),
                 std::log(std::clamp(start.ki, lo[1], hi[1]))};
  const double lx[2] = {std::log(lo[0]), std::log(lo[1])};
  const double hx[2] = {std::log(hi[0]), std::log(hi[1])};
  r.before = run_pi(setup, metrics, start);
  r.objective_before = tune_objective(r.before, o, setup.duration_s);
  Context ctx{&setup, &metrics, &o};
  ctx.pi = true;
  r.nlopt_result = optimise(algo, 2, x, lx, hx, ctx, o);
  r.evaluations = ctx.evaluations;
  r.pi_best = pi_from(x);
  r.after = run_pi(setup, metrics, r.pi_best);
  r.objective_after = tune_objective(r.after, o, setup.duration_s);
  if (r.objective_after > r.objective_before) {
    r.pi_best = start;
    r.after = r.before;
    r.objective_after = r.objective_before;
  }
  return r;
}

}  // namespace sagmill::control
