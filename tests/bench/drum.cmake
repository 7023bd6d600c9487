# Google Benchmark of the whole engine step in the full default drum (mesh, lifters,
# 10,000 x 75 mm ore, 1.5 rad/s, steady state); see docs/performance.md, "Drum".
# Registered from tests/bench/CMakeLists.txt with include(.../drum.cmake).
add_executable(bench_drum ${CMAKE_CURRENT_LIST_DIR}/bench_drum.cpp)
target_link_libraries(bench_drum PRIVATE sagmill::dem benchmark::benchmark sagmill_build_flags)
