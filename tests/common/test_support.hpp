#pragma once
// Small helpers for tests that run the apps as a user would.
#include <filesystem>
#include <functional>
#include <string>

namespace sagmill::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `command` through /bin/sh; captures stdout and stderr separately.
CommandResult run_command(const std::string& command);

/// Absolute path of an app built in this tree (apps/<name>).
std::string app_path(const std::string& name);

/// Absolute path of a file under the source tree's data/.
std::string data_path(const std::string& relative);

/// The message of the sagmill::InputError that `f` throws, or "" when it throws none.
std::string error_of(const std::function<void()>& f);

/// A fresh, empty folder removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace sagmill::test
