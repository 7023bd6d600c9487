# A project outside sagmill that links the installed library.
cmake_minimum_required(VERSION 3.25)
project(sagmill_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(sagmill 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sagmill::sagmill)
