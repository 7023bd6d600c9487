#pragma once
// What every sagmill app does the same way: exit codes and error reporting.
#include <functional>
#include <string>

namespace sagmill::app {

/// Exit codes shared by all apps.
enum ExitCode : int { kOk = 0, kFailure = 1, kBadInput = 2 };

/// Runs `body`, printing "<tool>: error: ..." to stderr for an exception and
/// returning kBadInput for an InputError (the user can fix it) and kFailure otherwise.
int run_guarded(const std::string& tool, const std::function<int()>& body);

}  // namespace sagmill::app
