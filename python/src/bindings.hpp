#pragma once
// The parts of the _sagmill extension, each adding its functions and classes to the module.
#include <pybind11/pybind11.h>

namespace sagmill::python {

void init_theory(pybind11::module_& m);
void init_dem(pybind11::module_& m);
void init_rsm(pybind11::module_& m);
void init_control(pybind11::module_& m);
void init_sweep(pybind11::module_& m);

}  // namespace sagmill::python
