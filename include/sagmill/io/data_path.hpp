#pragma once
// Locating the shipped default data (configs, meshes, models).
#include <filesystem>
#include <string_view>

namespace sagmill::io {

/// The first existing file among: `$SAGMILL_DATA_DIR/<relative>`,
/// `<executable dir>/../share/sagmill/data/<relative>` (installed tree), and the
/// source tree's data/ directory recorded at build time. InputError listing the
/// places searched when none exists.
std::filesystem::path find_data_file(std::string_view relative);

}  // namespace sagmill::io
