#!/usr/bin/env bash
# The sanitizer jobs of CI (.ci/run runs them after the README's test command):
#
#  1. AddressSanitizer + UndefinedBehaviorSanitizer (GCC): the whole suite but the 'slow'
#     studies, built in build-asan/ (SAGMILL_ASAN_BUILD_DIR). Any finding fails its test
#     (-fno-sanitize-recover, halt_on_error).
#  2. ThreadSanitizer on the OpenMP kernels (clang with LLVM's libomp and its Archer tool,
#     which tells TSan about OpenMP's barriers and tasks; GCC's libgomp is not
#     instrumented, and TSan would report its synchronisation as races): the dem unit tests
#     that run the engine on several threads, built in build-tsan/ (SAGMILL_TSAN_BUILD_DIR).
#     No suppressions.
#
#   bash scripts/run-sanitizers.sh [asan|tsan]...   (default: both)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${SAGMILL_JOBS:-2}"
stages=("$@")
[[ ${#stages[@]} -gt 0 ]] || stages=(asan tsan)

for stage in "${stages[@]}"; do
  case "$stage" in
    asan)
      build="${SAGMILL_ASAN_BUILD_DIR:-build-asan}"
      cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAGMILL_WERROR=ON \
        -DSAGMILL_BUILD_TESTS=ON -DSAGMILL_BUILD_BENCHMARKS=OFF -DSAGMILL_WITH_MPI=OFF \
        -DSAGMILL_SANITIZE=address,undefined
      cmake --build "$build" -j "$jobs"
      ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_string_checks=1" \
      UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
        ctest --test-dir "$build" -LE "slow|fuzz" -j "$jobs" --output-on-failure --timeout 2400
      ;;
    tsan)
      build="${SAGMILL_TSAN_BUILD_DIR:-build-tsan}"
      archer="$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | sort -V | tail -1)"
      [[ -n "$archer" ]] || { echo "run-sanitizers: libarcher.so missing (apt-get install libomp-dev)" >&2; exit 1; }
      CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DSAGMILL_WERROR=ON -DSAGMILL_BUILD_TESTS=ON -DSAGMILL_BUILD_BENCHMARKS=OFF \
        -DSAGMILL_WITH_MPI=OFF -DSAGMILL_SANITIZE=thread
      cmake --build "$build" -j "$jobs" --target test_dem
      # The tests that run the engine's parallel passes (pair pass, gather, list build,
      # reductions, reaction blocks) on 2 and 3 threads.
      OMP_TOOL_LIBRARIES="$archer" ARCHER_OPTIONS="verbose=1" \
      TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4" \
        "$build/tests/dem/test_dem" --gtest_filter="${SAGMILL_TSAN_FILTER:-Determinism.*:ThreadSplit.*:NeighborList.*:PeriodicZ.*:MeshDrumWall.*}"
      ;;
    *) echo "run-sanitizers: unknown stage '$stage' (asan, tsan)" >&2; exit 2 ;;
  esac
done
