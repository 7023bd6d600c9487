# Google Benchmark programs: run by hand (never registered with ctest), e.g.
#   build/tests/bench/bench_dem --benchmark_counters_tabular=true
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE sagmill::dem benchmark::benchmark sagmill_build_flags)
target_compile_definitions(bench_dem PRIVATE SAGMILL_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                             SAGMILL_BENCH_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/drum.cmake OPTIONAL)
# The sagmill half of the LIGGGHTS side-by-side (scripts/bench/side_by_side.sh).
add_executable(bench_side_by_side bench_side_by_side.cpp)
target_link_libraries(bench_side_by_side PRIVATE sagmill::dem sagmill_build_flags)
# The host's own 1→2-thread gain on independent work, without sagmill
# (scripts/bench/host_scaling.sh).
add_executable(bench_host bench_host.cpp)
target_link_libraries(bench_host PRIVATE OpenMP::OpenMP_CXX sagmill_build_flags)
