#pragma once
// The two kinds of failure every sagmill module reports. Apps map InputError to
// exit code 2 (the user can fix it) and everything else to exit code 1.
#include <stdexcept>
#include <string>

namespace sagmill {

/// Bad input: a config key, a CSV cell, a mesh, a command-line value. The message
/// names the source, the key or position, the value and what is allowed.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A computation that cannot go on (unstable DEM step, solver failure). The message
/// says what diverged, where and when.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sagmill
