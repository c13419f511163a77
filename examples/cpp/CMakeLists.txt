# A program of your own on an installed evogait: find_package(evogait), link evogait::evogait.
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/usr/local && cmake --build build-example
cmake_minimum_required(VERSION 3.20)
project(evogait_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(evogait 0.1 REQUIRED)
add_executable(one_plus_one one_plus_one.cpp)
target_link_libraries(one_plus_one PRIVATE evogait::evogait)
