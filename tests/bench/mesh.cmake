# Google Benchmark of the drum-mesh wall: BVH candidate query, exact sphere–mesh contact and
# MeshDrumWall::find_contacts per sphere for the default Φ6 × 4 m drum with 24 lifters.
# Registered from tests/bench/CMakeLists.txt with
#   include(${CMAKE_CURRENT_SOURCE_DIR}/mesh.cmake)
add_executable(bench_mesh ${CMAKE_CURRENT_LIST_DIR}/bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE sagmill::dem benchmark::benchmark sagmill_build_flags)
