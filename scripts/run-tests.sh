#!/usr/bin/env bash
# Installs the dependencies, builds sagmill with warnings as errors, and runs the whole
# test suite except the studies labelled 'slow' (run those with: ctest --test-dir
# build -L slow). The build goes to build/ (override with SAGMILL_BUILD_DIR). MPI is on,
# so that the MPI sweep is built and tested (mpirun -np 2 against a serial run). With
# doxygen installed, the API documentation is built too and must have no warnings. With
# clang++ installed, each fuzz target runs for a short while (tests/fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build="${SAGMILL_BUILD_DIR:-build}"
jobs="${SAGMILL_JOBS:-2}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSAGMILL_WERROR=ON \
  -DSAGMILL_BUILD_TESTS=ON -DSAGMILL_BUILD_BENCHMARKS=ON -DSAGMILL_WITH_MPI=ON
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" -LE slow -j "$jobs" --output-on-failure --timeout 1200
# The fuzz targets of the input readers (tests/fuzz, docs/security.md): a short run of each
# (SAGMILL_FUZZ_SECONDS, 30 s) in a clang build of their own, with ASan and UBSan. Skipped
# without clang++ (scripts/install-deps.sh installs it) or with SAGMILL_FUZZ_CI=0.
if [[ "${SAGMILL_FUZZ_CI:-1}" != 0 ]] && command -v clang++ >/dev/null 2>&1; then
  fuzz="${SAGMILL_FUZZ_BUILD_DIR:-$build-fuzz}"
  cmake -S . -B "$fuzz" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAGMILL_FUZZ=ON -DSAGMILL_BUILD_TESTS=OFF \
    -DSAGMILL_BUILD_BENCHMARKS=OFF
  cmake --build "$fuzz" -j "$jobs" --target fuzz_config fuzz_csv fuzz_model fuzz_checkpoint fuzz_mesh
  ctest --test-dir "$fuzz" -L fuzz -j "$jobs" --output-on-failure
fi
if command -v doxygen >/dev/null 2>&1; then
  cmake --build "$build" --target docs
  warnings="$build/docs/doxygen-warnings.log"
  if [[ -s "$warnings" ]]; then
    echo "run-tests: Doxygen warnings ($warnings):" >&2
    cat "$warnings" >&2
    exit 1
  fi
fi
