# An outside project that uses an installed sagmill: configure it with the install prefix
# on CMAKE_PREFIX_PATH, e.g.
#   cmake --install build --prefix /opt/sagmill
#   cmake -S examples/consumer -B build-example -DCMAKE_PREFIX_PATH=/opt/sagmill
#   cmake --build build-example
#   SAGMILL_DATA_DIR=/opt/sagmill/share/sagmill/data build-example/sagmill_example
# The tests/integration `example_consumer` test does exactly this against a fresh install.
cmake_minimum_required(VERSION 3.25)
project(sagmill_example CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The package brings its own dependencies (Eigen, SUNDIALS, NLopt, OpenMP, Bullet, ...).
find_package(sagmill 0.1 CONFIG REQUIRED)

add_executable(sagmill_example main.cpp)
# sagmill::sagmill is every module; a tool may link only what it uses (sagmill::dem, ...).
target_link_libraries(sagmill_example PRIVATE sagmill::sagmill)
