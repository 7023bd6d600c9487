#pragma once
// What every sagmill app does the same way: exit codes and error reporting.
#include <functional>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace sagmill::app {

/// Exit codes shared by all apps.
enum ExitCode : int { kOk = 0, kFailure = 1, kBadInput = 2 };

/// Runs `body`, printing "<tool>: error: ..." to stderr for an exception and
/// returning kBadInput for an InputError (the user can fix it) and kFailure otherwise.
int run_guarded(const std::string& tool, const std::function<int()>& body);

/// Parses the command line. Returns the exit code to stop with (kOk after --help,
/// kBadInput for a bad option, with CLI11's message printed), or nothing to go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

/// Runs a plotting script of scripts/ (Debian's /usr/bin/python3 with matplotlib) on an
/// output folder: `script` is the path, `env_override` the environment variable that
/// replaces it. A missing or failing script is a warning (what was not drawn), never an
/// error: the numbers are written already. The script's stderr goes to DIR/<name>.log,
/// removed when it succeeds. Returns whether it drew.
bool run_plot_script(const std::string& tool, const std::string& script, const char* env_override,
                     const std::string& out_dir, const std::string& what);

/// Prints "<tool> <provenance JSON>" for --version.
void print_version(const std::string& tool);

}  // namespace sagmill::app
