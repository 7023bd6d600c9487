// _sagmill: the compiled part of the sagmill Python package (docs/python.md).
#include <omp.h>

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_sagmill, m) {
  m.doc() =
      "sagmill: DEM of a SAG mill, the paper's analytic model, the response surface and the "
      "drive's sliding-mode control, over the same C++ library as the apps. SI units; names "
      "carry their unit (omega_rad_s).";
  // Bad input (a config key, a value out of range, a foreign checkpoint) is the library's
  // InputError, whose message names the file, key, value and limit: a ValueError here.
  auto input_error = py::register_exception<sagmill::InputError>(m, "InputError", PyExc_ValueError);
  auto simulation_error =
      py::register_exception<sagmill::SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  // Shown as sagmill.InputError (the package's name for them) in tracebacks.
  input_error.attr("__module__") = "sagmill";
  simulation_error.attr("__module__") = "sagmill";

  m.attr("__version__") = sagmill::kVersion;
  m.def(
      "set_threads",
      [](int n) {
        if (n < 1 || n > 1024) {
          throw sagmill::InputError("threads " + std::to_string(n) + ": allowed range [1, 1024]");
        }
        omp_set_num_threads(n);
      },
      py::arg("n"),
      "Sets the number of OpenMP threads of the DEM engine and the sweep (as the apps' "
      "--threads): 1 to 1024. It holds for the calling Python thread.");
  m.def("get_threads", &omp_get_max_threads, "The OpenMP threads a run would use now.");
  m.def(
      "provenance",
      [] { return sagmill::python::to_python(sagmill::io::provenance_json("python", "")); },
      "The build's provenance block (version, revision, compiler, flags), as in every output.");

  sagmill::python::init_theory(m);
  sagmill::python::init_dem(m);
  sagmill::python::init_rsm(m);
  sagmill::python::init_control(m);
  sagmill::python::init_sweep(m);
}
