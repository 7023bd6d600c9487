#include "app_common.hpp"

#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::app {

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
