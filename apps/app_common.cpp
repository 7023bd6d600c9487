#include "app_common.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::app {

bool run_plot_script(const std::string& tool, const std::string& script_path,
                     const char* env_override, const std::string& out_dir,
                     const std::string& what) {
  namespace fs = std::filesystem;
  const char* env = std::getenv(env_override);
  const fs::path script = env ? fs::path(env) : fs::path(script_path);
  if (!fs::exists(script)) {
    std::fprintf(stderr, "%s: warning: %s not found, no %s\n", tool.c_str(),
                 script.string().c_str(), what.c_str());
    return false;
  }
  const fs::path log = fs::path(out_dir) / (script.stem().string() + ".log");
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + out_dir +
                          "' > /dev/null 2> '" + log.string() + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "%s: warning: %s failed (see %s), no %s\n", tool.c_str(),
                 script.string().c_str(), log.string().c_str(), what.c_str());
    return false;
  }
  std::error_code ec;
  fs::remove(log, ec);
  return true;
}

int run_guarded(const std::string& tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    return kFailure;
  }
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kBadInput;
  }
  return std::nullopt;
}

void print_version(const std::string& tool) {
  std::cout << tool << ' ' << io::provenance_json(tool, "").dump() << '\n';
}

}  // namespace sagmill::app
