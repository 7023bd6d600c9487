#pragma once
// The files a run read, each with its content hash, so that a run continued later (a resumed
// checkpoint, a sweep's journal) can tell whether its inputs are still what it began with.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace sagmill::io {

struct InputFile {
  std::string role;            ///< what the file is to the run: "config", "materials", "mesh"
  std::filesystem::path path;  ///< as the run opened it
  std::uint64_t bytes = 0;     ///< size
  std::string hash;            ///< content_hash of the bytes ("fnv1a64:…")
};

/// Hashes a file by streaming it (any size). InputError naming the role and the file when it
/// is missing, a folder or unreadable.
InputFile hash_input_file(std::string role, const std::filesystem::path& path);

/// The entry of a file whose content the caller has already read (e.g. a config's text).
InputFile input_from_text(std::string role, const std::filesystem::path& path,
                          std::string_view content);

/// [{role, path, bytes, hash}] and back (InputError naming `source` for a malformed list).
nlohmann::json input_files_json(const std::vector<InputFile>& files);
std::vector<InputFile> input_files_from_json(const nlohmann::json& j, const std::string& source);

/// The recorded files whose content differs now, or that are gone, one line each:
/// "materials file /x/m.toml (fnv1a64:… when the run began, fnv1a64:… now)".
std::vector<std::string> changed_input_files(const std::vector<InputFile>& recorded);

}  // namespace sagmill::io
