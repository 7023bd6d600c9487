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

/// Prints "<tool> <provenance JSON>" for --version.
void print_version(const std::string& tool);

}  // namespace sagmill::app
