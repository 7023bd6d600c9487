# libFuzzer targets of the readers of untrusted input (SAGMILL_FUZZ=ON, clang++; a build folder
# of its own). ctest -L fuzz runs each for SAGMILL_FUZZ_SECONDS from its seed corpus
# (tests/fuzz/<target>/; new inputs go to the build folder's corpus/<target>/, crashes to
# artifacts/). tests/fuzz/README.md says how to run them longer and what they found.
set(SAGMILL_FUZZ_SECONDS 30 CACHE STRING "seconds each fuzz target runs under ctest -L fuzz")
# A fixed seed makes a ctest run repeatable (a CI failure replays from the same seeds and
# seed), so that CI is a regression gate; 0 is libFuzzer's random seed, for exploring.
set(SAGMILL_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the ctest runs (0: random)")

function(sagmill_add_fuzzer name seeds)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} sagmill_build_flags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${seeds})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  set(dict "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${seeds}.dict)
    set(dict "-dict=${CMAKE_CURRENT_SOURCE_DIR}/${seeds}.dict")
  endif()
  add_test(NAME fuzz.${seeds}
    COMMAND sh -c "mkdir -p '${corpus}' '${artifacts}' && exec '$<TARGET_FILE:${name}>' \
-max_total_time=${SAGMILL_FUZZ_SECONDS} -seed=${SAGMILL_FUZZ_SEED} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
-artifact_prefix='${artifacts}/${seeds}-' ${dict} '${corpus}' '${CMAKE_CURRENT_SOURCE_DIR}/${seeds}'")
  math(EXPR timeout "${SAGMILL_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz.${seeds} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

sagmill_add_fuzzer(fuzz_config config DEPS sagmill::io sagmill::analytic sagmill::dem)
sagmill_add_fuzzer(fuzz_csv csv DEPS sagmill::io sagmill::rsm)
sagmill_add_fuzzer(fuzz_model model DEPS sagmill::io sagmill::rsm)
sagmill_add_fuzzer(fuzz_checkpoint checkpoint DEPS sagmill::io sagmill::dem)
sagmill_add_fuzzer(fuzz_mesh mesh DEPS sagmill::dem)
