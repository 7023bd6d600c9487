// A known data race in an OpenMP loop: scripts/run-sanitizers.sh builds it as the suite is
// built and requires ThreadSanitizer (with Archer) to report it, so that a TSan stage that
// quietly sees nothing (a missing runtime, a suppression too wide) cannot pass.
#include <cstdio>

int main() {
  long sum = 0;
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 100000; ++i)
    sum += i;  // the race: no reduction, no atomic
  std::printf("%ld\n", sum);
  return 0;
}
