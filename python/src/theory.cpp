// sagmill.theory: the paper's §2 ball-trajectory model, as sag_theory --json prints it.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "sagmill/analytic/ball_trajectory.hpp"
#include "sagmill/analytic/theory_config.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "theory_json.hpp"

namespace sagmill::python {

namespace {

// The argument within the range of the config key it stands for (analytic::TheoryRanges),
// as sag_theory checks its options.
void check(const char* name, double v, const io::Range& range, double scale = 1.0) {
  if (!range.contains(v * scale)) {
    io::Range shown = range;
    shown.min /= scale;
    shown.max /= scale;
    throw InputError(std::string(name) + " " + io::format_double(v) + ": allowed " +
                     shown.describe());
  }
}

py::dict theory(double radius_m, double omega_rad_s, std::optional<double> mass_kg,
                std::optional<double> gravity_m_s2) {
  using R = analytic::TheoryRanges;
  check("radius_m", radius_m, R::diameter_m(), 2.0);
  check("omega_rad_s", omega_rad_s, R::speed_rad_s());
  if (mass_kg) check("mass_kg", *mass_kg, R::mass_kg());
  if (gravity_m_s2) check("gravity_m_s2", *gravity_m_s2, R::gravity_m_s2());
  // The defaults are sag_theory's: the ball and g of the shipped data/theory.toml.
  const auto cfg = io::Config::load_file(io::find_data_file("theory.toml"));
  const auto tc = analytic::read_theory_config(cfg.root());
  cfg.reject_unknown_keys();
  const double mass = mass_kg.value_or(tc.ball_density_kg_m3 * M_PI / 6.0 * tc.ball_diameter_m *
                                       tc.ball_diameter_m * tc.ball_diameter_m);
  const double g = gravity_m_s2.value_or(tc.gravity_m_s2);
  return to_python(app::to_json(analytic::ball_trajectory(radius_m, omega_rad_s, mass, g)));
}

}  // namespace

void init_theory(py::module_& m) {
  m.def("theory", &theory, py::arg("radius_m"), py::arg("omega_rad_s"),
        py::arg("mass_kg") = py::none(), py::arg("gravity_m_s2") = py::none(),
        R"doc(The paper's §2 ball-trajectory model (Eqs. 1-12) at one drum speed.

radius_m: drum radius R (m); omega_rad_s: drum speed (rad/s); mass_kg: ball mass (kg,
default: the ball of data/theory.toml); gravity_m_s2 (m/s², default: that file's g).
Returns the dict sag_theory --radius R --speed W --json prints (without "generator"):
detachment angle, launch speed, flight, drop height, impact speed and energy, in SI units
(keys carry the unit). InputError for an argument outside the config key's range.)doc");
}

}  // namespace sagmill::python
