cmake_minimum_required(VERSION 3.25)
project(evogait VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EVOGAIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EVOGAIT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(EVOGAIT_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)

add_compile_options(-Wall -Wextra -Werror)
if(EVOGAIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
# MuJoCo 2.2.2's CMake config refers to libqhull's headers: libqhull-dev must be installed.
find_package(mujoco REQUIRED)
find_package(tomlplusplus REQUIRED)

configure_file(include/evogait/version.hpp.in ${CMAKE_BINARY_DIR}/generated/evogait/version.hpp @ONLY)

# The library: every part of evogait except the command-line front end.
add_library(evogait
  src/core/rng.cpp
  src/space/space.cpp
  src/optim/optimizer.cpp
  src/optim/registry.cpp
  src/optim/cmaes.cpp
  src/optim/ga.cpp
  src/optim/directed_ga.cpp
  src/optim/micro_ga.cpp
  src/optim/segmented_micro_ga.cpp
  src/optim/micro_ais.cpp
  src/sim/robot.cpp
  src/sim/episode.cpp
  src/sim/falls.cpp
  src/gait/gait.cpp
  src/gait/oscillator.cpp
  src/gait/cpg.cpp
  src/gait/fourier.cpp
  src/gait/locus.cpp
  src/gait/command_string.cpp
  src/gait/keyframes.cpp
  src/gait/recovery.cpp
  src/fitness/fitness.cpp
  src/eval/evaluator.cpp
  src/eval/learn.cpp
  src/eval/getup_task.cpp
)
target_include_directories(evogait PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(evogait PUBLIC nlohmann_json::nlohmann_json mujoco::mujoco
                      PRIVATE Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus)
# Built-in robots are found under the source tree's robots/ unless EVOGAIT_DATA points
# elsewhere.
target_compile_definitions(evogait PRIVATE EVOGAIT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The experiments behind `evogait bench ...` (they reproduce the papers' tables).
add_library(evogait_bench
  bench/functions.cpp
  bench/optimizers_bench.cpp
  bench/throughput.cpp
  bench/getup_bench.cpp
)
target_include_directories(evogait_bench PUBLIC bench)
target_link_libraries(evogait_bench PUBLIC evogait PRIVATE Eigen3::Eigen fmt::fmt mujoco::mujoco)

add_executable(evogait_cli
  src/cli/main.cpp
  src/cli/learn_cmd.cpp
  src/cli/bench_cmd.cpp
  src/cli/bench_getup_cmd.cpp
)
set_target_properties(evogait_cli PROPERTIES OUTPUT_NAME evogait)
target_link_libraries(evogait_cli PRIVATE evogait evogait_bench CLI11::CLI11 fmt::fmt)

if(EVOGAIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(EVOGAIT_TESTS
    tests/alloc_counter.cpp
    tests/core/rng_test.cpp
    tests/space/space_test.cpp
    tests/optim/optimizer_test.cpp
    tests/optim/conformance_test.cpp
    tests/optim/cmaes_test.cpp
    tests/optim/ga_test.cpp
    tests/optim/directed_ga_test.cpp
    tests/optim/micro_ga_test.cpp
    tests/optim/segmented_micro_ga_test.cpp
    tests/optim/micro_ais_test.cpp
    tests/bench/functions_test.cpp
    tests/bench/optimizers_bench_test.cpp
    tests/sim/robot_test.cpp
    tests/sim/episode_test.cpp
    tests/sim/falls_test.cpp
    tests/gait/oscillator_test.cpp
    tests/gait/cpg_test.cpp
    tests/gait/fourier_test.cpp
    tests/gait/locus_test.cpp
    tests/gait/command_string_test.cpp
    tests/gait/keyframes_test.cpp
    tests/gait/recovery_test.cpp
    tests/robots/robots_test.cpp
    tests/fitness/fitness_test.cpp
    tests/eval/evaluator_test.cpp
    tests/eval/learn_test.cpp
    tests/eval/getup_task_test.cpp
  )
  add_executable(evogait_tests ${EVOGAIT_TESTS})
  target_link_libraries(evogait_tests PRIVATE evogait evogait_bench Eigen3::Eigen fmt::fmt
                        mujoco::mujoco GTest::gtest_main)
  gtest_discover_tests(evogait_tests DISCOVERY_TIMEOUT 60)

  # End-to-end tests of the program: exit codes, --help, --json shapes.
  add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/cli_test.sh $<TARGET_FILE:evogait_cli>)
endif()

if(EVOGAIT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(evogait_microbench bench/micro/optimizer_overhead.cpp)
  target_link_libraries(evogait_microbench PRIVATE evogait evogait_bench benchmark::benchmark)
endif()
