#pragma once
// Conversions between Python objects and what the library reads and writes: JSON documents
// (summary.json, model files) as dicts, a dict of config keys as the TOML text the library
// validates, and owned vectors as numpy arrays without a copy.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

namespace sagmill::python {

namespace py = pybind11;

/// A JSON value as the Python object json.loads would give (numbers exactly).
py::object to_python(const nlohmann::json& j);
/// A Python object of dicts, lists, str, bool, int, float and None as JSON.
nlohmann::json to_json(py::handle o);

/// A dict of config keys (nested dicts are sections, lists of dicts arrays of tables) as
/// TOML text. Floats are written as Python's repr (the shortest text that reads back as the
/// same double), so a dict and the file it came from (tomllib) give the same run.
/// TypeError for a value TOML cannot hold.
std::string dict_to_toml(const py::dict& d);

/// A vector moved into a capsule, seen by a numpy array without a copy (the array owns it).
template <class T>
py::array_t<T> adopt(std::vector<T>&& v) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule base(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, {sizeof(T)}, owned->data(),
                        base);
}

}  // namespace sagmill::python
