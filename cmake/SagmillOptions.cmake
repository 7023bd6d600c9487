# User-facing build options. Everything is off or portable by default so that the
# binaries run on any x86-64 HPC node.
option(SAGMILL_BUILD_TESTS "Build the GoogleTest suite (ctest)" ON)
option(SAGMILL_BUILD_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
option(SAGMILL_WITH_MPI "Distribute sweeps over MPI ranks (needs libopenmpi-dev)" OFF)
option(SAGMILL_NATIVE "Tune for the build machine's CPU (-march=native); not portable" OFF)
option(SAGMILL_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(SAGMILL_FUZZ "libFuzzer targets of the input readers (tests/fuzz; needs clang++)" OFF)
set(SAGMILL_SANITIZE "" CACHE STRING
    "Sanitizer build: empty, address, undefined, address,undefined or thread")
set_property(CACHE SAGMILL_SANITIZE PROPERTY STRINGS "" address undefined "address,undefined" thread)

if(SAGMILL_SANITIZE AND NOT SAGMILL_SANITIZE MATCHES "^(address|undefined|address,undefined|thread)$")
  message(FATAL_ERROR "SAGMILL_SANITIZE='${SAGMILL_SANITIZE}': allowed are address, undefined, "
                      "address,undefined, thread")
endif()

# Flags applied to every sagmill target (not to consumers).
add_library(sagmill_build_flags INTERFACE)
target_compile_options(sagmill_build_flags INTERFACE
  -Wall -Wextra -Wpedantic $<$<BOOL:${SAGMILL_WERROR}>:-Werror>)
if(SAGMILL_NATIVE)
  target_compile_options(sagmill_build_flags INTERFACE -march=native)
endif()
if(SAGMILL_SANITIZE)
  set(_san "-fsanitize=${SAGMILL_SANITIZE}")
  if(SAGMILL_SANITIZE MATCHES "undefined")
    # Every finding fails the test that made it, instead of a line in a log.
    set(_san "${_san};-fno-sanitize-recover=undefined")
  endif()
  target_compile_options(sagmill_build_flags INTERFACE ${_san} -fno-omit-frame-pointer -g)
  target_link_options(sagmill_build_flags INTERFACE ${_san})
  # An instrumented library needs the sanitizer runtime in whatever links it, and the same
  # flags in whatever compiles against its headers, including an outside project using the
  # installed package (sagmill_add_module exports these).
  set(SAGMILL_CONSUMER_LINK_OPTIONS ${_san})
endif()
if(SAGMILL_FUZZ)
  # Every sagmill target instrumented for libFuzzer's coverage, with ASan and UBSan; the fuzz
  # executables link the fuzzer itself (tests/fuzz/CMakeLists.txt).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SAGMILL_FUZZ=ON needs clang++ (libFuzzer): configure a build folder of "
                        "its own with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  if(SAGMILL_SANITIZE)
    message(FATAL_ERROR "SAGMILL_FUZZ=ON brings its own sanitizers (address, undefined): leave "
                        "SAGMILL_SANITIZE empty")
  endif()
  set(_fuzz_san "-fsanitize=address,undefined;-fno-sanitize-recover=undefined")
  target_compile_options(sagmill_build_flags INTERFACE -fsanitize=fuzzer-no-link ${_fuzz_san}
                         -fno-omit-frame-pointer -g)
  target_link_options(sagmill_build_flags INTERFACE ${_fuzz_san})
  set(SAGMILL_CONSUMER_LINK_OPTIONS ${_fuzz_san})
endif()
install(TARGETS sagmill_build_flags EXPORT sagmillTargets)
