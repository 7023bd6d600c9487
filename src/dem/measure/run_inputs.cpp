#include "sagmill/dem/measure/run_inputs.hpp"

#include <cmath>

#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/vec3.hpp"

#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace fs = std::filesystem;

std::vector<io::InputFile> mill_input_files(const io::ConfigSection& root,
                                            const fs::path& base_dir) {
  // The same getters (keys, fallbacks) read_mill_spec and load_drum_mesh use, so that the
  // recorded schema is unchanged; the paths are resolved the way they resolve them.
  std::vector<io::InputFile> files;
  if (root.has("materials_file")) {
    fs::path f = root.get_string("materials_file", "");
    if (f.is_relative()) f = base_dir / f;
    files.push_back(io::hash_input_file("materials", f));
  } else if (root.section_array("material").empty()) {
    files.push_back(
        io::hash_input_file("materials", io::find_data_file("materials/paper-table1.toml")));
  }
  const io::ConfigSection mesh = root.section("drum").section("mesh");
  if (mesh.has("file")) {
    fs::path f = mesh.get_string("file", "");
    if (f.is_relative()) f = base_dir / f;
    files.push_back(io::hash_input_file("mesh", f));
  }
  return files;
}

double max_drum_speed_rad_s(const MillSpec& spec) {
  return 3.0 *
         analytic::critical_speed_rad_s(0.5 * spec.drum.diameter_m, norm(spec.simulation.gravity));
}

void check_speed_range(const MillSpec& spec, const std::string& source) {
  const double limit = max_drum_speed_rad_s(spec);
  const auto& w = spec.speed.omegas();
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (std::isfinite(w[k]) && std::abs(w[k]) <= limit) continue;
    const std::string key = w.size() == 1 ? "speed.omega_rad_s"
                                          : "speed.omega_start_rad_s / omega_rad_s / "
                                            "schedule_omega_rad_s[" +
                                                std::to_string(k) + "]";
    throw InputError(source + ": key '" + key + "': " + io::format_double(w[k]) +
                     " rad/s: allowed range [" + io::format_double(-limit) + ", " +
                     io::format_double(limit) +
                     "] rad/s (3 × the critical speed of this drum, as for --speed)");
  }
}

}  // namespace sagmill::dem
