#include "app_common.hpp"

#include <exception>
#include <iostream>

#include "sagmill/io/error.hpp"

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

}  // namespace sagmill::app
