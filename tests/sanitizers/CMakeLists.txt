# Canaries of a sanitizer build (SAGMILL_SANITIZE): programs with a known defect that the
# sanitizers in effect must report. Each test passes only when the report appears, so a
# sanitizer stage that silently checks nothing fails (scripts/run-sanitizers.sh).
if(SAGMILL_SANITIZE MATCHES "address|undefined")
  add_executable(sanitizer_overflow_canary overflow_canary.cpp)
  target_link_libraries(sanitizer_overflow_canary PRIVATE sagmill_build_flags)
endif()
if(SAGMILL_SANITIZE MATCHES "address")
  add_test(NAME Sanitizers.AddressSanitizerStopsAHeapOverflow
           COMMAND sanitizer_overflow_canary 0)
  set_tests_properties(Sanitizers.AddressSanitizerStopsAHeapOverflow PROPERTIES
    LABELS unit PASS_REGULAR_EXPRESSION "AddressSanitizer: heap-buffer-overflow")
endif()
if(SAGMILL_SANITIZE MATCHES "undefined")
  add_test(NAME Sanitizers.UndefinedBehaviorSanitizerStopsASignedOverflow
           COMMAND sanitizer_overflow_canary 1)
  set_tests_properties(Sanitizers.UndefinedBehaviorSanitizerStopsASignedOverflow PROPERTIES
    LABELS unit PASS_REGULAR_EXPRESSION "runtime error: signed integer overflow")
endif()
if(SAGMILL_SANITIZE STREQUAL "thread")
  add_executable(sanitizer_race_canary race_canary.cpp)
  target_link_libraries(sanitizer_race_canary PRIVATE sagmill_build_flags OpenMP::OpenMP_CXX)
  # Run as the TSan stage runs the suite: with Archer and the same options.
  add_test(NAME Sanitizers.ThreadSanitizerReportsAnOpenMPRace COMMAND sanitizer_race_canary)
  set_tests_properties(Sanitizers.ThreadSanitizerReportsAnOpenMPRace PROPERTIES
    LABELS unit PASS_REGULAR_EXPRESSION "ThreadSanitizer: data race")
endif()
