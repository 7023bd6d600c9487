#include "convert.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

namespace sagmill::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j)
        l.append(to_python(v));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items())
        d[py::str(k)] = to_python(v);
      return std::move(d);
    }
    default:
      return py::none();
  }
}

nlohmann::json to_json(py::handle o) {
  if (o.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) return o.cast<std::int64_t>();
  if (py::isinstance<py::float_>(o)) return o.cast<double>();
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::isinstance<py::dict>(o)) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : o.cast<py::dict>())
      j[py::str(k).cast<std::string>()] = to_json(v);
    return j;
  }
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : o)
      j.push_back(to_json(v));
    return j;
  }
  // numpy scalars and the like: as the float they convert to.
  if (py::hasattr(o, "__float__")) return o.cast<double>();
  throw py::type_error("cannot convert " + py::repr(o).cast<std::string>() + " to JSON");
}

namespace {

std::string quoted(const std::string& s) {
  // A TOML basic string is a JSON string for every character JSON escapes.
  return nlohmann::json(s).dump();
}

std::string key_text(const std::string& k) {
  bool bare = !k.empty();
  for (const char c : k) {
    bare = bare && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  }
  return bare ? k : quoted(k);
}

bool is_table(py::handle v) {
  return py::isinstance<py::dict>(v);
}
bool is_table_array(py::handle v) {
  if (!(py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v))) return false;
  const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
  if (py::len(s) == 0) return false;
  for (const auto& e : s)
    if (!is_table(e)) return false;
  return true;
}

std::string value_text(py::handle v, const std::string& where) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string r = py::repr(v).cast<std::string>();
    if (r.find_first_of(".eE") == std::string::npos) r += ".0";
    return r;
  }
  if (py::isinstance<py::str>(v)) return quoted(v.cast<std::string>());
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    bool first = true;
    for (const auto& e : v) {
      if (!first) out += ", ";
      first = false;
      out += value_text(e, where);
    }
    return out + "]";
  }
  if (py::hasattr(v, "__float__") && !py::hasattr(v, "__len__")) {
    return value_text(py::float_(v.cast<double>()), where);
  }
  throw py::type_error("config key " + where + ": " + py::repr(v).cast<std::string>() +
                       " is not a TOML value (bool, int, float, str, list, dict)");
}

void write_table(std::ostringstream& os, const py::dict& d, const std::string& path) {
  // Plain keys first (they belong to this table), then the sub-tables.
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    if (is_table(v) || is_table_array(v)) continue;
    os << key_text(key) << " = " << value_text(v, path.empty() ? key : path + "." + key) << '\n';
  }
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    const std::string sub = path.empty() ? key_text(key) : path + "." + key_text(key);
    if (is_table(v)) {
      os << "\n[" << sub << "]\n";
      write_table(os, v.cast<py::dict>(), sub);
    } else if (is_table_array(v)) {
      for (const auto& e : v) {
        os << "\n[[" << sub << "]]\n";
        write_table(os, e.cast<py::dict>(), sub);
      }
    }
  }
}

}  // namespace

std::string dict_to_toml(const py::dict& d) {
  std::ostringstream os;
  os << "# written by the sagmill Python module from a dict\n";
  write_table(os, d, "");
  return os.str();
}

}  // namespace sagmill::python
