#pragma once
// Whole-file writes that never leave a half-written file behind: the content goes to
// a temporary file in the same directory, is flushed to disk, then renamed over the
// target (rename is atomic on POSIX file systems).
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace sagmill::io {

/// Writes `content` to `path` atomically; creates missing parent directories.
/// Throws std::runtime_error naming the path on any failure (the target is untouched).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// The environment variable that raises every reader's file-size limit (never lowers it).
inline constexpr const char* kMaxInputBytesVariable = "SAGMILL_MAX_INPUT_BYTES";

/// Reads a whole file. Refuses files larger than `max_bytes`, or than the value of
/// SAGMILL_MAX_INPUT_BYTES when that is larger (untrusted input). Throws InputError
/// naming the path when it is missing, unreadable or too large, naming the limit and the
/// variable that raises it.
std::string read_file(const std::filesystem::path& path, std::size_t max_bytes = 1ull << 30);

}  // namespace sagmill::io
