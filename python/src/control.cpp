// sagmill.control: a control scenario of sag_control run (docs/control.md): every controller
// of the scenario simulated, its metrics and its traces as numpy arrays.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "sagmill/control/metrics.hpp"
#include "sagmill/control/scenario.hpp"
#include "sagmill/control/simulation.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::python {

namespace {

namespace ctl = sagmill::control;

py::dict trace(ctl::TimeSeries&& s) {
  py::dict d;
  d["t_s"] = adopt(std::move(s.t));
  d["speed_rad_s"] = adopt(std::move(s.speed));
  d["target_rad_s"] = adopt(std::move(s.target));
  d["omega_m_rad_s"] = adopt(std::move(s.omega_m));
  d["iq_ref_a"] = adopt(std::move(s.iq_ref));
  d["id_a"] = adopt(std::move(s.id));
  d["iq_a"] = adopt(std::move(s.iq));
  d["torque_e_n_m"] = adopt(std::move(s.torque_e));
  d["torque_load_n_m"] = adopt(std::move(s.torque_load));
  d["surface"] = adopt(std::move(s.surface));
  d["vd_v"] = adopt(std::move(s.vd));
  d["vq_v"] = adopt(std::move(s.vq));
  return d;
}

py::list control(const std::string& scenario, std::optional<std::string> controller,
                 std::optional<double> duration_s, std::optional<double> sample_period_s,
                 std::optional<std::string> model, std::size_t max_trace_rows) {
  if (max_trace_rows == 1) {
    throw InputError("max_trace_rows 1: a trace needs its first and last sample (0: all)");
  }
  ctl::ScenarioOverrides ov;
  ov.controller = controller;
  ov.duration_s = duration_s;
  ov.sample_period_s = sample_period_s;
  ov.model_path = model;
  const auto sc = ctl::load_scenario(scenario, ov);  // every key and run checked
  if (sc.live) {
    throw InputError(scenario +
                     ": [load] live = a DEM co-simulation, which the Python module does not "
                     "run yet; use sag_control run");
  }
  py::list runs;
  for (const auto kind : sc.controllers) {
    ctl::SimulationOptions options;
    options.metrics = &sc.metrics;
    options.max_trace_rows = max_trace_rows;
    std::optional<ctl::SimulationResult> r;
    {
      py::gil_scoped_release release;
      r.emplace(ctl::simulate(ctl::setup_for(sc, kind), options));
    }
    py::dict run;
    run["controller"] = ctl::to_string(kind);
    run["target_speed_rad_s"] = sc.target.target_speed_rad_s;
    run["samples"] = r->samples;
    run["trace_stride"] = r->trace_stride;
    run["wall_time_s"] = r->wall_time_s;
    run["metrics"] = to_python(ctl::metrics_json(*r->metrics));
    run["trace"] = trace(std::move(r->series));
    runs.append(run);
  }
  return runs;
}

}  // namespace

void init_control(py::module_& m) {
  m.def("control", &control, py::arg("scenario"), py::arg("controller") = py::none(),
        py::arg("duration_s") = py::none(), py::arg("sample_period_s") = py::none(),
        py::arg("model") = py::none(), py::arg("max_trace_rows") = 0,
        R"doc(Runs a control scenario (sag_control run): every controller it names, or only
`controller`; duration_s (s), sample_period_s (s) and model (a model file) as the app's
--duration, --sample-period, --model. Returns one dict per controller: controller,
target_speed_rad_s (rad/s, controlled frame), samples, metrics (the numbers of
sag_control run --json: rise and settling time in s, overshoot in %, IAE, ISE, ITAE, ...)
and trace: numpy arrays t_s, speed_rad_s, target_rad_s, omega_m_rad_s, iq_ref_a, id_a,
iq_a, torque_e_n_m, torque_load_n_m, surface, vd_v, vq_v (owned by the arrays, no copy).
max_trace_rows: 0 keeps every sample, n >= 2 at most n rows (every trace_stride-th and the
last). The GIL is released while a controller runs. A live DEM co-simulation scenario is
refused (InputError).)doc");
}

}  // namespace sagmill::python
