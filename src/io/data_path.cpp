#include "sagmill/io/data_path.hpp"

#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "sagmill/io/error.hpp"

namespace sagmill::io {
namespace {

std::filesystem::path executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::filesystem::path find_data_file(std::string_view relative) {
  std::vector<std::filesystem::path> roots;
  if (const char* env = std::getenv("SAGMILL_DATA_DIR"); env && *env) roots.emplace_back(env);
  if (const auto dir = executable_dir(); !dir.empty()) {
    roots.push_back(dir.parent_path() / "share" / "sagmill" / "data");
  }
  roots.emplace_back(SAGMILL_SOURCE_DATA_DIR);
  std::string searched;
  for (const auto& root : roots) {
    const auto candidate = root / std::string(relative);
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
    searched += "\n  " + candidate.string();
  }
  throw InputError("data file '" + std::string(relative) + "' not found; searched:" + searched +
                   "\n(set SAGMILL_DATA_DIR to the folder holding sagmill's data/)");
}

}  // namespace sagmill::io
