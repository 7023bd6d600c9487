// A known heap overflow and a signed overflow: scripts/run-sanitizers.sh builds them with
// the suite's sanitizer flags and requires AddressSanitizer and UndefinedBehaviorSanitizer
// to stop each, so that a stage whose sanitizers are not in effect cannot pass.
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  const int which = argc > 1 ? std::atoi(argv[1]) : 0;
  if (which == 0) {
    std::vector<int> v(8);
    volatile std::size_t i = 8;
    std::printf("%d\n", v.data()[i]);  // one past the end
  } else {
    volatile int big = INT_MAX;
    std::printf("%d\n", big + argc);  // signed overflow
  }
  return 0;
}
