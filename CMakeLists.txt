cmake_minimum_required(VERSION 3.20)
project(reinit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(REINIT_BUILD_TESTS "build the Catch2 tests" ON)
option(REINIT_BUILD_BENCH "build the benchmarks" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# the commit the binary is configured from, stamped into every output
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE REINIT_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR REINIT_GIT_COMMIT STREQUAL "")
  set(REINIT_GIT_COMMIT "unknown")
endif()
configure_file(core/version.h.in ${CMAKE_BINARY_DIR}/generated/core/version.h @ONLY)

# warnings on; results must not depend on the machine: no fast-math, no FMA contraction
set(REINIT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
add_compile_options(-ffp-contract=off)

add_library(reinit_core
  core/model.cpp core/dynamics.cpp core/walker.cpp core/simulate.cpp
  core/config_io.cpp core/report.cpp)
target_include_directories(reinit_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(reinit_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(reinit_core PRIVATE ${REINIT_WARNINGS})

add_executable(reinit cli/main.cpp cli/commands.cpp cli/cmd_simulate.cpp cli/cmd_more.cpp)
target_link_libraries(reinit PRIVATE reinit_core CLI11::CLI11)
target_compile_options(reinit PRIVATE ${REINIT_WARNINGS})

if(REINIT_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_executable(reinit_tests
    tests/dynamics_test.cpp tests/rk4_test.cpp tests/neuron_test.cpp tests/walker_test.cpp
    tests/config_test.cpp tests/cli_test.cpp)
  target_link_libraries(reinit_tests PRIVATE reinit_core Catch2::Catch2WithMain)
  target_compile_definitions(reinit_tests PRIVATE
    REINIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    REINIT_BINARY="$<TARGET_FILE:reinit>")
  add_dependencies(reinit_tests reinit)
  catch_discover_tests(reinit_tests PROPERTIES TIMEOUT 600)
endif()

if(REINIT_BUILD_BENCH)
  add_executable(bench_rhs bench/bench_rhs.cpp)
  target_link_libraries(bench_rhs PRIVATE reinit_core)
endif()
