// The charge's share of the mill's inertia from a DEM fill (the only part of the control
// library that runs the DEM engine).
#include <cmath>
#include <sstream>

#include "sagmill/control/mill_inertia.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/axial_inertia.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/sweep_config.hpp"

namespace sagmill::control {

ChargeInertia charge_inertia_from_fill(const sweep::SweepConfig& config, double size_mm,
                                       double number) {
  const auto cases = sweep::plan_cases(config);
  const sweep::Case* found = nullptr;
  for (const auto& c : cases) {
    if (std::abs(c.size_mm - size_mm) <= 1e-9 * std::max(1.0, size_mm) &&
        static_cast<double>(c.number) == number)
      found = &c;
  }
  if (!found) {
    std::ostringstream msg;
    msg << config.source << ": the case (size_mm, number) = (" << size_mm << ", " << number
        << ") is not in the sweep's plan; it has";
    for (std::size_t i = 0; i < cases.size() && i < 20; ++i)
      msg << (i ? "," : "") << " (" << cases[i].size_mm << ", " << cases[i].number << ")";
    if (cases.size() > 20) msg << " … (" << cases.size() << " cases)";
    throw InputError(msg.str());
  }
  // The sweep's own mill of that case (seed included): the fill its table was measured on.
  dem::Mill mill(sweep::case_mill(config, *found, config.speeds_rad_s.front()));
  mill.fill();
  const dem::AxialInertia a = dem::axial_inertia(mill.simulation().particles());
  const double f = mill.full_drum_factor();
  ChargeInertia out;
  out.mass_kg = a.mass_kg * f;
  out.inertia_kg_m2 = a.inertia_kg_m2 * f;
  out.radius_of_gyration_m = a.radius_of_gyration_m;
  out.centre_of_mass_radius_m = a.centre_of_mass_radius_m;
  out.particles = a.particles;
  out.full_drum_factor = f;
  out.fill_time_s = mill.fill_report().settle_time_s;
  std::ostringstream src;
  src.precision(4);
  src << "DEM fill of " << found->key() << ", " << a.particles << " particles"
      << (f != 1.0 ? " in the slice × " : "");
  if (f != 1.0) src << f;
  src << "; centre of mass at r = " << a.centre_of_mass_radius_m << " m";
  out.source = src.str();
  return out;
}

}  // namespace sagmill::control
