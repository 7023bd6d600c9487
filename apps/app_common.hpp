#pragma once
// What every sagmill app does the same way: exit codes, error reporting, the output-folder
// policy (sagmill/io/output_folder.hpp). docs/security.md is the reference.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace sagmill::app {

/// Exit codes shared by all apps (docs/security.md):
///   0 done; 1 the run failed (it cannot go on: an unstable step, a solver failure, an output
///   that could not be written once the work had begun — a full disk); 2 bad input or usage
///   (a config, option, data file, model file, checkpoint or output folder the user can fix;
///   nothing was written); 3 interrupted by SIGINT or SIGTERM (the state is saved where the
///   app can resume: run the same command, or `resume`, again).
enum ExitCode : int { kOk = 0, kFailure = 1, kBadInput = 2, kInterrupted = 3 };

/// Runs `body`, printing "<tool>: error: ..." to stderr for an exception and returning
/// kBadInput for an InputError (the user can fix it) and kFailure otherwise. Standard output
/// that could not be written (a full disk, a closed pipe) turns an exit code 0 into kFailure
/// with a message: a result is never lost silently.
int run_guarded(const std::string& tool, const std::function<int()>& body);

/// Thrown where an app stops for a signal noted by catch_interrupts(); run_guarded prints it
/// and returns kInterrupted.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// SIGINT and SIGTERM are noted from now on (interrupt_signal() turns non-zero); the app stops
/// where it checks. sag_dem and sag_sweep save their state first; sag_control stops between
/// samples, leaving no output (and no folder it made).
void catch_interrupts();
/// The signal noted by catch_interrupts() (0: none).
int interrupt_signal();

/// SIGINT and SIGTERM end the app at once with kInterrupted and a message on stderr: for apps
/// whose outputs are written only at the end, under DeferInterrupts, so that none is half
/// written.
void exit_on_interrupt(const std::string& tool);

/// While alive, SIGINT and SIGTERM wait (they are blocked, then delivered): the files written
/// in its scope are all written, or none.
class DeferInterrupts {
 public:
  DeferInterrupts();
  ~DeferInterrupts();
  DeferInterrupts(const DeferInterrupts&) = delete;
  DeferInterrupts& operator=(const DeferInterrupts&) = delete;
};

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
