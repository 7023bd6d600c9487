// What this host gives a second thread on simple loads, without sagmill: arithmetic, an L2
// sweep, memory latency, a fork/join, a handoff between cores (docs/performance.md,
// scripts/bench/host_scaling.sh). Not a ceiling for the engine: the engine's gain also
// moves with windows these probes do not show.
//
//   bench_host alu | l2 | walk MIB | fork | handoff KIB
//
// alu:  a dependent floating-point chain (multiply, add, square root), the same work on
//       every thread: weak scaling, the ideal is the same time on 1 and 2 threads.
// l2:   a read-modify-write sweep of 1 MiB per thread (resident in the 1 MiB L2), weak.
// walk: a dependent random walk over one shared array of MIB MiB (a single random cycle,
//       Sattolo), the walk's steps split between the threads: strong scaling, the ideal is
//       half the time on 2 threads.
// fork: the cost of one empty `omp parallel for` (fork, join, one barrier), in µs.
// handoff KIB: what it costs to read data the other core has just written. Thread 0 writes
//       KIB KiB, a barrier, then thread 0 (same core) or thread 1 (the other core) reads it
//       all; ns per 64-byte line of each (run on 2 threads).
//
// Each prints one line "HOST probe=P threads=T ..." with seconds= and work= (alu, l2,
// walk), us_per_region= (fork) or same_core_ns_per_line= and other_core_ns_per_line=
// (handoff). The gain of a probe is (work per second on 2 threads) / (on 1 thread);
// host_scaling.sh computes it from interleaved runs.
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

namespace {

// Work units per probe, so that a probe runs about a second on one thread here.
constexpr long kAluSteps = 150000000;
constexpr int kL2Sweeps = 3000;
constexpr long kWalkSteps = 20000000;
constexpr int kForks = 100000;

int alu() {
  double sink = 0.0;
  const double t0 = omp_get_wtime();
#pragma omp parallel reduction(+ : sink)
  {
    double a = 1.0001, b = 0.5, c = 0.25, d = 0.125;
    for (long k = 0; k < kAluSteps; ++k) {
      a = a * 0.9999999 + b;
      b = b * 0.9999998 + c;
      c = c * 1.0000001 - d * 1e-9;
      d = std::sqrt(d + 1e-12) * 0.5;
    }
    sink += a + b + c + d;
  }
  const double s = omp_get_wtime() - t0;
  // Work done: kAluSteps per thread.
  std::printf("HOST probe=alu threads=%d seconds=%.4f work=%.6g checksum=%.6g\n",
              omp_get_max_threads(), s, static_cast<double>(kAluSteps) * omp_get_max_threads(),
              sink);
  return 0;
}

int l2() {
  double sink = 0.0;
  double seconds = 0.0;
#pragma omp parallel reduction(+ : sink)
  {
    std::vector<double> v(131072, 1.0);  // 1 MiB
#pragma omp barrier
    const double t0 = omp_get_wtime();
    for (int r = 0; r < kL2Sweeps; ++r) {
      double s = 0.0;
      for (double& x : v) {
        s += x;
        x = x * 0.999999 + 1e-7;
      }
      sink += s;
    }
#pragma omp barrier
#pragma omp master
    seconds = omp_get_wtime() - t0;
  }
  std::printf("HOST probe=l2 threads=%d seconds=%.4f work=%.6g checksum=%.6g\n",
              omp_get_max_threads(), seconds,
              static_cast<double>(kL2Sweeps) * 131072.0 * omp_get_max_threads(), sink);
  return 0;
}

int walk(std::size_t mib) {
  const std::size_t n = mib * 1024 * 1024 / sizeof(std::uint64_t);
  std::vector<std::uint64_t> next(n);
  for (std::size_t i = 0; i < n; ++i)
    next[i] = i;
  std::uint64_t s = 1;
  for (std::size_t i = n - 1; i > 0; --i) {  // Sattolo: one cycle through every slot
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(next[i], next[(s >> 11) % i]);
  }
  std::uint64_t sink = 0;
  const double t0 = omp_get_wtime();
#pragma omp parallel reduction(+ : sink)
  {
    const int nt = omp_get_num_threads();
    std::uint64_t j = static_cast<std::uint64_t>(omp_get_thread_num()) * n / nt;
    for (long k = 0; k < kWalkSteps / nt; ++k)
      j = next[j];
    sink += j;
  }
  const double sec = omp_get_wtime() - t0;
  std::printf("HOST probe=walk%zu threads=%d seconds=%.4f work=%.6g checksum=%llu\n", mib,
              omp_get_max_threads(), sec, static_cast<double>(kWalkSteps),
              static_cast<unsigned long long>(sink));
  return 0;
}

int fork() {
  double sink = 0.0;
  const double t0 = omp_get_wtime();
  for (int k = 0; k < kForks; ++k) {
#pragma omp parallel for reduction(+ : sink)
    for (int i = 0; i < 64; ++i)
      sink += i;
  }
  const double sec = omp_get_wtime() - t0;
  std::printf("HOST probe=fork threads=%d seconds=%.4f us_per_region=%.3f checksum=%.6g\n",
              omp_get_max_threads(), sec, sec / kForks * 1e6, sink);
  return 0;
}

int handoff(std::size_t kib) {
  const std::size_t n = kib * 1024 / sizeof(std::uint64_t);
  std::vector<std::uint64_t> v(n, 1);
  constexpr int kReps = 100;
  double read_s[2] = {0.0, 0.0};
  std::uint64_t sink = 0;
  if (omp_get_max_threads() < 2) {
    std::fprintf(stderr, "bench_host handoff: needs OMP_NUM_THREADS=2\n");
    return 2;
  }
#pragma omp parallel num_threads(2) reduction(+ : sink)
  {
    const int me = omp_get_thread_num();
    for (int reader = 0; reader < 2; ++reader) {
      for (int r = 0; r < kReps; ++r) {
        if (me == 0) {
          for (std::size_t i = 0; i < n; ++i)
            v[i] += i;
        }
#pragma omp barrier
        if (me == reader) {
          const double t0 = omp_get_wtime();
          std::uint64_t a = 0;
          for (std::size_t i = 0; i < n; ++i)
            a += v[i];
          read_s[reader] += omp_get_wtime() - t0;
          sink += a;
        }
#pragma omp barrier
      }
    }
  }
  const double lines = static_cast<double>(n) / 8.0 * kReps;
  std::printf(
      "HOST probe=handoff%zu threads=2 same_core_ns_per_line=%.2f other_core_ns_per_line=%.2f "
      "checksum=%llu\n",
      kib, read_s[0] / lines * 1e9, read_s[1] / lines * 1e9, static_cast<unsigned long long>(sink));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "alu") == 0) return alu();
  if (argc >= 2 && std::strcmp(argv[1], "l2") == 0) return l2();
  if (argc >= 3 && std::strcmp(argv[1], "walk") == 0) {
    const long mib = std::strtol(argv[2], nullptr, 10);
    if (mib >= 1 && mib <= 4096) return walk(static_cast<std::size_t>(mib));
  }
  if (argc >= 2 && std::strcmp(argv[1], "fork") == 0) return fork();
  if (argc >= 3 && std::strcmp(argv[1], "handoff") == 0) {
    const long kib = std::strtol(argv[2], nullptr, 10);
    if (kib >= 1 && kib <= 1048576) return handoff(static_cast<std::size_t>(kib));
  }
  std::fprintf(
      stderr,
      "usage: bench_host alu | l2 | walk MIB (1..4096) | fork | handoff KIB (1..1048576)\n");
  return 2;
}
