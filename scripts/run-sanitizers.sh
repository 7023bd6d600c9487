#!/usr/bin/env bash
# The sanitizer jobs of CI (.ci/run runs them after the README's test command):
#
#  1. AddressSanitizer + UndefinedBehaviorSanitizer (GCC): the whole suite but the 'slow'
#     studies, built in build-asan/ (SAGMILL_ASAN_BUILD_DIR). Any finding fails its test
#     (-fno-sanitize-recover, halt_on_error).
#  2. ThreadSanitizer on the OpenMP kernels and the sweep's thread pool (clang with LLVM's
#     libomp and its Archer tool, which tells TSan about OpenMP's barriers, reductions and
#     tasks; GCC's libgomp is not instrumented, and TSan would report its synchronisation
#     as races): every dem unit test (the engine's parallel passes on 1-3 threads) and the
#     sweep runner's tests, built in build-tsan/ (SAGMILL_TSAN_BUILD_DIR). No suppressions;
#     one option: ignore_noninstrumented_modules=1, which Archer asks for, so that the
#     OpenMP runtime's own memory (libomp's allocator, not instrumented) is not reported
#     as sagmill's races.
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
      # The suite, and the canaries (tests/sanitizers): ASan and UBSan must stop known defects.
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
      cmake --build "$build" -j "$jobs" --target test_dem test_sweep sanitizer_race_canary
      export OMP_TOOL_LIBRARIES="$archer"
      export TSAN_OPTIONS="ignore_noninstrumented_modules=1:halt_on_error=1:second_deadlock_stack=1:history_size=4"
      # First the canary: TSan, as set up here, must report a known race.
      ctest --test-dir "$build" -R '^Sanitizers[.]' --output-on-failure
      "$build/tests/dem/test_dem" --gtest_brief=1 --gtest_filter="${SAGMILL_TSAN_FILTER:-*}"
      "$build/tests/sweep/test_sweep" --gtest_brief=1 --gtest_filter="SweepRunner.*"
      unset OMP_TOOL_LIBRARIES TSAN_OPTIONS
      echo "run-sanitizers: ThreadSanitizer found nothing in test_dem and the sweep runner"
      ;;
    *) echo "run-sanitizers: unknown stage '$stage' (asan, tsan)" >&2; exit 2 ;;
  esac
done
