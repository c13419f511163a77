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

option(EVOGAIT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang), everything with ASan and UBSan" OFF)

add_compile_options(-Wall -Wextra -Werror)
if(EVOGAIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EVOGAIT_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EVOGAIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
# MuJoCo 2.2.2's CMake config refers to libqhull's headers: libqhull-dev must be installed.
find_package(mujoco REQUIRED)
find_package(tomlplusplus REQUIRED)
# URDF import reads the XML with tinyxml2, the parser MuJoCo itself links (libtinyxml2-dev ships
# a CMake config).
find_package(tinyxml2 REQUIRED)
find_package(SQLite3 REQUIRED)
# Offscreen rendering for `evogait video` (EGL surfaceless, no X server).
find_package(OpenGL REQUIRED COMPONENTS EGL)
# `evogait dashboard` serves HTTP with cpp-httplib (libcpp-httplib-dev: no CMake config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The report viewer (web/) is bundled with npm at build time and compiled into the library.
find_program(EVOGAIT_NPM npm REQUIRED)
find_program(EVOGAIT_NODE node REQUIRED)

configure_file(include/evogait/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/evogait/core/version.hpp @ONLY)

set(EVOGAIT_VIEWER_JS ${CMAKE_BINARY_DIR}/web/viewer.js)
set(EVOGAIT_VIEWER_CPP ${CMAKE_BINARY_DIR}/generated/viewer_bundle.cpp)
file(GLOB EVOGAIT_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/src/*.js)
add_custom_command(
  OUTPUT ${EVOGAIT_VIEWER_JS} ${EVOGAIT_VIEWER_CPP}
  COMMAND ${EVOGAIT_NPM} run --silent build -- ${EVOGAIT_VIEWER_JS} ${EVOGAIT_VIEWER_CPP}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/web
  DEPENDS ${EVOGAIT_VIEWER_SOURCES} web/build.mjs web/package.json web/package-lock.json
  COMMENT "Bundling the report viewer (web/) into viewer_bundle.cpp"
  VERBATIM)

# The run database's schema, compiled in from src/store/schema.sql.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/src/store/schema.sql EVOGAIT_SCHEMA)
set(EVOGAIT_SCHEMA_CPP ${CMAKE_BINARY_DIR}/generated/schema.cpp)
configure_file(src/store/schema.cpp.in ${EVOGAIT_SCHEMA_CPP} @ONLY)

# The library: every part of evogait except the command-line front end.
add_library(evogait
  src/core/rng.cpp
  src/core/files.cpp
  src/core/settings.cpp
  src/core/json.cpp
  src/core/stats.cpp
  src/core/csv.cpp
  src/core/suggest.cpp
  src/servo/ssc32.cpp
  src/servo/dynamixel2.cpp
  src/space/space.cpp
  src/optim/optimizer.cpp
  src/optim/registry.cpp
  src/optim/cma_common.cpp
  src/optim/cma_settings.cpp
  src/optim/cmaes.cpp
  src/optim/sep_cmaes.cpp
  src/optim/ga.cpp
  src/optim/directed_ga.cpp
  src/optim/micro_population.cpp
  src/optim/micro_ga.cpp
  src/optim/musga.cpp
  src/optim/micro_ais.cpp
  src/sim/model_files.cpp
  src/sim/urdf.cpp
  src/sim/toml_reader.cpp
  src/sim/robot_toml.cpp
  src/sim/robot_toml_defaults.cpp
  src/sim/robot_toml_hardware.cpp
  src/sim/robot_folder.cpp
  src/sim/bare_mjcf.cpp
  src/sim/inference.cpp
  src/sim/motors.cpp
  src/sim/robot.cpp
  src/sim/metrics.cpp
  src/sim/metrics_accumulator.cpp
  src/sim/randomization.cpp
  src/sim/imu.cpp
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
  src/eval/live.cpp
  src/eval/stand.cpp
  src/eval/mpi.cpp
  src/store/sqlite.cpp
  src/store/store.cpp
  src/store/write.cpp
  src/store/read.cpp
  ${EVOGAIT_SCHEMA_CPP}
  src/store/table.cpp
  src/run/config.cpp
  src/run/task.cpp
  src/run/resolve.cpp
  src/run/recording.cpp
  src/run/outputs.cpp
  src/run/recorded.cpp
  src/run/from_run.cpp
  src/run/sweep.cpp
  src/run/servo_export.cpp
  src/run/servo_play.cpp
  src/run/evaluate_server.cpp
  src/run/servo_emulate.cpp
  src/run/mpi_run.cpp
  src/report/report.cpp
  src/report/video.cpp
  src/report/dashboard.cpp
  ${EVOGAIT_VIEWER_CPP}
)
target_include_directories(evogait PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann/json and fmt are in nearly every file and dominate compile time.
set(EVOGAIT_PCH <nlohmann/json.hpp> <fmt/format.h> <string> <vector> <memory> <algorithm>)
target_precompile_headers(evogait PRIVATE ${EVOGAIT_PCH})
target_link_libraries(evogait PUBLIC nlohmann_json::nlohmann_json mujoco::mujoco Eigen3::Eigen
                      PRIVATE fmt::fmt tomlplusplus::tomlplusplus SQLite::SQLite3
                              OpenGL::EGL tinyxml2::tinyxml2 PkgConfig::HTTPLIB)
# MPI (OpenMPI: libopenmpi-dev, openmpi-bin) for `--mpi`, built whenever it is found; without
# it `--mpi` says so.
option(EVOGAIT_WITH_MPI "Build the MPI evaluator when MPI is found" ON)
set(EVOGAIT_PC_MPI "")
set(EVOGAIT_CONFIG_MPI "")
if(EVOGAIT_WITH_MPI AND NOT EVOGAIT_FUZZ)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    target_link_libraries(evogait PRIVATE MPI::MPI_CXX)
    set_source_files_properties(src/eval/mpi.cpp PROPERTIES COMPILE_DEFINITIONS EVOGAIT_MPI
                                SKIP_PRECOMPILE_HEADERS ON)
    find_program(EVOGAIT_MPIEXEC NAMES mpirun mpiexec)
    set(EVOGAIT_PC_MPI " ompi-cxx")
    set(EVOGAIT_CONFIG_MPI "find_dependency(MPI COMPONENTS CXX)")
  else()
    message(STATUS "evogait: MPI not found (Debian: libopenmpi-dev): --mpi is not available")
  endif()
endif()
# Built-in robots are found under the source tree's robots/ unless EVOGAIT_DATA points
# elsewhere.
# Installed (cmake --install), they are under share/evogait, where the library looks when the
# source tree is gone.
target_compile_definitions(evogait PRIVATE EVOGAIT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                           EVOGAIT_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/evogait")

# The Python module `evogait` (src/python), built when pybind11 is found: it lands in
# <build>/python/ (PYTHONPATH=build/python) and installs into the interpreter's site packages.
# Debian's python3-numpy and pybind11 belong to /usr/bin/python3, which is used unless
# Python3_EXECUTABLE says otherwise (the first python3 on PATH may be another interpreter).
option(EVOGAIT_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
if(EVOGAIT_BUILD_PYTHON AND NOT EVOGAIT_FUZZ AND NOT EVOGAIT_SANITIZE)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  # pybind11's FindPython reads Python_EXECUTABLE: the same interpreter, headers and all.
  if(NOT DEFINED Python_EXECUTABLE AND DEFINED Python3_EXECUTABLE)
    set(Python_EXECUTABLE ${Python3_EXECUTABLE})
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set_target_properties(evogait PROPERTIES POSITION_INDEPENDENT_CODE ON)
    pybind11_add_module(evogait_python MODULE src/python/module.cpp)
    set_target_properties(evogait_python PROPERTIES OUTPUT_NAME evogait
                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    target_link_libraries(evogait_python PRIVATE evogait fmt::fmt)
    message(STATUS "evogait: Python module for ${Python_EXECUTABLE} in ${CMAKE_BINARY_DIR}/python")
  else()
    message(STATUS "evogait: pybind11 not found (Debian: pybind11-dev): no Python module")
  endif()
endif()

# The experiments behind `evogait bench ...` (they reproduce the papers' tables).
add_library(evogait_bench
  bench/functions.cpp
  bench/optimizers_bench.cpp
  bench/seed000_bench.cpp
  bench/function_suite.cpp
  bench/overhead_bench.cpp
  bench/throughput.cpp
  bench/getup_bench.cpp
  bench/hardware_bench.cpp
  bench/mpi_bench.cpp
  bench/robustness_bench.cpp
)
target_include_directories(evogait_bench PUBLIC bench)
target_link_libraries(evogait_bench PUBLIC evogait PRIVATE Eigen3::Eigen fmt::fmt mujoco::mujoco)

add_executable(evogait_cli
  src/cli/main.cpp
  src/cli/learn_cmd.cpp
  src/cli/resume_cmd.cpp
  src/cli/runs_cmd.cpp
  src/cli/show_cmd.cpp
  src/cli/evaluate_cmd.cpp
  src/cli/export_cmd.cpp
  src/cli/replay_cmd.cpp
  src/cli/sweep_cmd.cpp
  src/cli/table_cmd.cpp
  src/cli/stand_cmd.cpp
  src/cli/servo_cmd.cpp
  src/cli/robot_cmd.cpp
  src/cli/common.cpp
  src/cli/report_cmd.cpp
  src/cli/dashboard_cmd.cpp
  src/cli/video_cmd.cpp
  src/cli/bench_cmd.cpp
  src/cli/bench_getup_cmd.cpp
  src/cli/bench_hardware_cmd.cpp
  src/cli/bench_mpi_cmd.cpp
  src/cli/bench_robustness_cmd.cpp
  src/cli/live_cmd.cpp
)
set_target_properties(evogait_cli PROPERTIES OUTPUT_NAME evogait)
target_precompile_headers(evogait_cli PRIVATE ${EVOGAIT_PCH} <CLI/CLI.hpp>)
# The front end and the test suites only call into the library: optimizing them buys no speed
# and most of the build time.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(evogait_cli PRIVATE -O1)
endif()
target_link_libraries(evogait_cli PRIVATE evogait evogait_bench CLI11::CLI11 fmt::fmt)

if(EVOGAIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(EVOGAIT_TESTS
    tests/alloc_counter.cpp
    tests/core/rng_test.cpp
    tests/core/files_test.cpp
    tests/core/settings_test.cpp
    tests/core/suggest_test.cpp
    tests/core/json_test.cpp
    tests/servo/ssc32_test.cpp
    tests/servo/dynamixel2_test.cpp
    tests/space/space_test.cpp
    tests/optim/optimizer_test.cpp
    tests/optim/conformance_test.cpp
    tests/optim/cmaes_test.cpp
    tests/optim/sep_cmaes_test.cpp
    tests/optim/ga_test.cpp
    tests/optim/directed_ga_test.cpp
    tests/optim/micro_population_test.cpp
    tests/optim/micro_ga_test.cpp
    tests/optim/musga_test.cpp
    tests/optim/micro_ais_test.cpp
    tests/bench/functions_test.cpp
    tests/bench/hardware_bench_test.cpp
    tests/bench/robustness_bench_test.cpp
    tests/bench/optimizers_bench_test.cpp
    tests/sim/robot_test.cpp
    tests/sim/robot_toml_test.cpp
    tests/sim/urdf_test.cpp
    tests/sim/robot_folder_test.cpp
    tests/sim/bare_mjcf_test.cpp
    tests/sim/motors_test.cpp
    tests/sim/inference_test.cpp
    tests/sim/metrics_test.cpp
    tests/sim/imu_test.cpp
    tests/sim/episode_test.cpp
    tests/gait/gait_test.cpp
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
    tests/eval/mpi_test.cpp
    tests/eval/learn_test.cpp
    tests/eval/stand_test.cpp
    tests/store/store_test.cpp
    tests/report/report_test.cpp
    tests/report/dashboard_test.cpp
    tests/run/sweep_test.cpp
    tests/store/table_test.cpp
    tests/run/task_test.cpp
    tests/run/config_test.cpp
    tests/run/resolve_test.cpp
    tests/run/mpi_run_test.cpp
    tests/run/outputs_test.cpp
    tests/run/servo_export_test.cpp
    tests/run/servo_play_test.cpp
    tests/run/evaluate_server_test.cpp
    tests/run/servo_emulate_test.cpp
    tests/run/recording_test.cpp
    tests/run/recorded_test.cpp
    tests/eval/live_test.cpp
  )
  add_executable(evogait_tests ${EVOGAIT_TESTS})
  target_link_libraries(evogait_tests PRIVATE evogait evogait_bench Eigen3::Eigen fmt::fmt
                        mujoco::mujoco SQLite::SQLite3 PkgConfig::HTTPLIB GTest::gtest_main)
  target_precompile_headers(evogait_tests PRIVATE ${EVOGAIT_PCH} <gtest/gtest.h>)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(evogait_tests PRIVATE -O1)
  endif()
  gtest_discover_tests(evogait_tests DISCOVERY_TIMEOUT 60)

  # A test seam kept out of the program: preloaded into `evogait`, it kills the process inside a
  # generation's transaction, before COMMIT (bench/kill_resume.sh).
  add_library(evogait_kill_in_commit MODULE tests/support/kill_in_commit.cpp)
  target_link_libraries(evogait_kill_in_commit PRIVATE SQLite::SQLite3 ${CMAKE_DL_LIBS})

  # The parts include only downward, and no source file grows past 700 lines (docs/design.md).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME house_include_graph
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/house/include_graph_test.py
                   ${CMAKE_CURRENT_SOURCE_DIR})

  # End-to-end tests of the program: exit codes, --help, --json shapes.
  add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/cli_test.sh $<TARGET_FILE:evogait_cli>)
  add_test(NAME cli_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/sweep_test.sh $<TARGET_FILE:evogait_cli>)
  add_test(NAME cli_report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/report_test.sh $<TARGET_FILE:evogait_cli>)
  add_test(NAME cli_live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/live_test.sh $<TARGET_FILE:evogait_cli>)
  # The run database: kill -9 and resume, concurrent writers, runs/show/export/replay, bad input.
  add_test(NAME cli_resume
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/resume_test.sh $<TARGET_FILE:evogait_cli>)
  # Hostile input, table-driven: exit status, one line, nothing written or changed.
  add_test(NAME cli_hostile
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/hostile_test.sh $<TARGET_FILE:evogait_cli>)
  # The Python module against the program's own runs, and the DEAP and Optuna examples.
  if(TARGET evogait_python)
    add_test(NAME python_module
             COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/python/module_test.py
                     $<TARGET_FILE:evogait_cli>)
    set_tests_properties(python_module PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endif()
  # cmake --install used from outside the tree: find_package(evogait), pkg-config, the Python
  # module, every public header on its own.
  add_test(NAME install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/install_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR} $<$<TARGET_EXISTS:evogait_python>:${Python_EXECUTABLE}>)
  # The longest test: started first, so that the others run beside it.
  set_tests_properties(install PROPERTIES COST 1000)
  # --mpi under mpirun: every layout bit-identical to threads, hung and dead ranks, sweeps, bad
  # input.
  if(EVOGAIT_MPIEXEC)
    add_test(NAME cli_mpi
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/mpi_test.sh $<TARGET_FILE:evogait_cli>)
  endif()
  # evogait evaluate --stdio from a shell pipe and a Python client.
  add_test(NAME cli_evaluate
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/evaluate_test.sh $<TARGET_FILE:evogait_cli>)
  # Runs recorded by evogait 0.1.0 load, replay, resume and report.
  add_test(NAME cli_fixture
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/fixture_test.sh $<TARGET_FILE:evogait_cli>)
  # The report in headless Debian chromium (playwright-core); the screenshot stays in the build
  # folder as the test's artifact.
  # A test that could not run one of its parts here (no ffmpeg, no tmpfs) says so as skipped.
  set_tests_properties(cli_report cli_resume PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME report_browser
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/report/browser_test.sh $<TARGET_FILE:evogait_cli>
                   ${EVOGAIT_NODE} ${CMAKE_BINARY_DIR}/test-artifacts/report)
  # The report's charts alone (hover, zoom, log y, smoothing, legend, export) in chromium.
  add_test(NAME report_charts
           COMMAND ${EVOGAIT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/report/charts_test.mjs
                   ${CMAKE_BINARY_DIR}/test-artifacts/charts.png)
  # The dashboard while a run learns into its database, in headless chromium.
  add_test(NAME report_dashboard
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/report/dashboard_test.sh $<TARGET_FILE:evogait_cli>
                   ${EVOGAIT_NODE} ${CMAKE_BINARY_DIR}/test-artifacts/dashboard)
  add_test(NAME video
           COMMAND ${EVOGAIT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/report/video_test.mjs
                   $<TARGET_FILE:evogait_cli> ${CMAKE_BINARY_DIR}/test-work/video)
endif()

# The parsers of hostile input, each a libFuzzer target (tests/fuzz/NAME_fuzz.cpp): run for a
# while by scripts/fuzz in a clang build with EVOGAIT_FUZZ; their corpora (tests/fuzz/corpus/NAME)
# replayed by the normal build's tests, every input ever found kept passing.
set(EVOGAIT_FUZZ_TARGETS robot_toml model urdf settings command_string run_record ssc32
                          dynamixel2 evaluate_request)
foreach(target ${EVOGAIT_FUZZ_TARGETS})
  if(EVOGAIT_FUZZ)
    add_executable(evogait_fuzz_${target} tests/fuzz/${target}_fuzz.cpp)
    target_link_options(evogait_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(evogait_fuzz_${target} PRIVATE evogait)
    target_compile_definitions(evogait_fuzz_${target}
                               PRIVATE EVOGAIT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  elseif(EVOGAIT_BUILD_TESTS)
    add_executable(evogait_fuzz_replay_${target} tests/fuzz/${target}_fuzz.cpp
                                                 tests/fuzz/replay_main.cpp)
    target_link_libraries(evogait_fuzz_replay_${target} PRIVATE evogait)
    target_compile_definitions(evogait_fuzz_replay_${target}
                               PRIVATE EVOGAIT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_test(NAME fuzz_corpus_${target}
             COMMAND evogait_fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/corpus/${target})
  endif()
endforeach()

# cmake --install: the program, the library with its public headers and CMake package
# (find_package(evogait) -> evogait::evogait) and pkg-config file, the built-in robots, and the
# Python module into the interpreter's dist-packages under the prefix.
include(CMakePackageConfigHelpers)
install(TARGETS evogait EXPORT evogaitTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS evogait_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/evogait DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/generated/evogait/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evogait/core)
install(DIRECTORY robots DESTINATION ${CMAKE_INSTALL_DATADIR}/evogait)
install(EXPORT evogaitTargets NAMESPACE evogait::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evogait)
configure_package_config_file(cmake/evogaitConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/evogaitConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evogait)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/evogaitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/evogaitConfig.cmake ${CMAKE_BINARY_DIR}/evogaitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evogait)
configure_file(cmake/evogait.pc.in ${CMAKE_BINARY_DIR}/evogait.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/evogait.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(TARGET evogait_python)
  install(TARGETS evogait_python LIBRARY DESTINATION
          ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()

if(EVOGAIT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(evogait_microbench bench/micro/optimizer_overhead.cpp)
  target_link_libraries(evogait_microbench PRIVATE evogait evogait_bench benchmark::benchmark)
endif()
