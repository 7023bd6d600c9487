# Google Benchmark programs: run by hand (never registered with ctest), e.g.
#   build/tests/bench/bench_dem --benchmark_counters_tabular=true
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE sagmill::dem benchmark::benchmark sagmill_build_flags)
target_compile_definitions(bench_dem PRIVATE SAGMILL_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                             SAGMILL_BENCH_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/drum.cmake OPTIONAL)
