#pragma once
// What a DEM run of a mill config reads besides the config itself, and the speed range a
// run accepts: the checks a run protocol makes of its inputs before any work.
#include <filesystem>
#include <string>
#include <vector>

#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/io/input_files.hpp"

namespace sagmill::io {
class ConfigSection;
}

namespace sagmill::dem {

/// The files read_mill_spec(root, base_dir) reads, each hashed: the materials file
/// ("materials_file" relative to base_dir, or the shipped materials/paper-table1.toml when the
/// config has neither it nor [[material]] tables) and an imported drum mesh ([drum.mesh]
/// file, relative to base_dir). Call it after read_mill_spec, which reports a missing file
/// in its own words. sag_dem records these in its checkpoints and summaries (a resumed run
/// refuses changed inputs), sag_sweep hashes them into its config hash.
std::vector<io::InputFile> mill_input_files(const io::ConfigSection& root,
                                            const std::filesystem::path& base_dir);

/// The largest |ω| a run accepts: 3 × the critical speed √(g/R) of the drum (R = diameter/2,
/// g = |the run's gravity|); sag_dem's --speed and every speed of a config's [speed] share it.
double max_drum_speed_rad_s(const MillSpec& spec);

/// InputError naming `source` and the [speed] keys when a speed of spec.speed lies outside
/// ±max_drum_speed_rad_s (or is not finite).
void check_speed_range(const MillSpec& spec, const std::string& source);

}  // namespace sagmill::dem
