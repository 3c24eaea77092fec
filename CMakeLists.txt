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
option(REINIT_BUILD_PYTHON "build the Python package (python/, pybind11)" ON)
# the Python extension links the static libraries: every object position-independent
if(REINIT_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# the lanes: Highway (vectors, run-time choice of the instruction set) and SLEEF (sin/cos)
find_package(hwy REQUIRED)
find_library(SLEEF_LIBRARY sleef REQUIRED)
# big survival maps as NetCDF-4 (sweep/store/map_netcdf; bench/format_choice.py measured the choice)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)

# the commit the binary is built from (+dirty), stamped into every output; refreshed at every
# build, the header changes only when the commit does
set(REINIT_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/core/engine/version.h)
add_custom_target(reinit_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DDST=${REINIT_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${REINIT_VERSION_HEADER}
  COMMENT "version stamp")

option(REINIT_WERROR "treat warnings as errors (scripts/test.sh turns it on when CI=true)" OFF)

# warnings on for every target (tests and benchmarks too); results must not depend on the
# machine: no fast-math, no FMA contraction
set(REINIT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(REINIT_WERROR)
  list(APPEND REINIT_WARNINGS -Werror)
endif()
add_compile_options(-ffp-contract=off)

# ---- the layers: one static library per folder of core/ and sweep/, each linking only the
# layers it may use. The table of who may use whom is docs/architecture.md ("Layers");
# scripts/check_layers.py (the test layer_check) checks these links and every #include against it.
#   reinit_layer(TARGET FOLDER USES target... [EXTERNAL lib...])
function(reinit_layer target folder)
  cmake_parse_arguments(L "" "" "USES;EXTERNAL" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  add_library(${target} STATIC ${srcs})
  target_link_libraries(${target} PUBLIC ${L_USES} ${L_EXTERNAL})
  target_compile_options(${target} PRIVATE ${REINIT_WARNINGS})
endfunction()

# core: JSON and files < model (parameters, scenario, policies) < physics (the right-hand side
# over SIMD lanes) < engine (walker, runs, batch, snapshot) < stability (stride map, Floquet)
reinit_layer(reinit_core_io core/io EXTERNAL nlohmann_json::nlohmann_json)
target_include_directories(reinit_core_io PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
reinit_layer(reinit_core_model core/model USES reinit_core_io EXTERNAL Eigen3::Eigen)
reinit_layer(reinit_core_physics core/physics USES reinit_core_model EXTERNAL hwy::hwy ${SLEEF_LIBRARY})
# the lanes for AVX-512, AVX2, SSE4 and the scalar fallback (SSSE3 only costs compile time)
set_source_files_properties(core/physics/lanes.cpp PROPERTIES COMPILE_DEFINITIONS "HWY_DISABLED_TARGETS=HWY_SSSE3")
reinit_layer(reinit_core_engine core/engine USES reinit_core_physics)
add_dependencies(reinit_core_engine reinit_version)
reinit_layer(reinit_core_stability core/stability USES reinit_core_engine)
add_library(reinit_core INTERFACE)
target_link_libraries(reinit_core INTERFACE reinit_core_stability)

# sweep: sampling < config (grids, axes, cell numbering) < store (maps, journals, shards) <
# run (cells on threads and lanes) < boundary (critical, adaptive, branch) | random (mfpt)
reinit_layer(reinit_sweep_sampling sweep/sampling USES reinit_core_model)
reinit_layer(reinit_sweep_config sweep/config USES reinit_sweep_sampling)
reinit_layer(reinit_sweep_store sweep/store USES reinit_sweep_config reinit_core_engine EXTERNAL PkgConfig::NETCDF)
reinit_layer(reinit_sweep_run sweep/run USES reinit_sweep_store EXTERNAL OpenMP::OpenMP_CXX)
reinit_layer(reinit_sweep_boundary sweep/boundary USES reinit_sweep_run reinit_core_stability)
reinit_layer(reinit_sweep_random sweep/random USES reinit_sweep_run)
add_library(reinit_sweep INTERFACE)
target_link_libraries(reinit_sweep INTERFACE reinit_sweep_boundary reinit_sweep_random)

# ---- optimizer: phi_c schedules with NLopt
reinit_layer(reinit_optimizer optimizer USES reinit_sweep_boundary reinit_sweep_random
             EXTERNAL NLopt::nlopt OpenMP::OpenMP_CXX)

# ---- the one executable: its commands as a library (the Python package calls the same
# functions, cli/api.h), and main
file(GLOB REINIT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM REINIT_CLI_SOURCES ${CMAKE_SOURCE_DIR}/cli/main.cpp)
add_library(reinit_cli STATIC ${REINIT_CLI_SOURCES})
target_link_libraries(reinit_cli PUBLIC reinit_sweep reinit_optimizer CLI11::CLI11)
target_compile_options(reinit_cli PRIVATE ${REINIT_WARNINGS})
# reinit report runs scripts/report.py of this checkout (or $REINIT_SCRIPTS)
target_compile_definitions(reinit_cli PRIVATE REINIT_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")
add_executable(reinit cli/main.cpp)
target_link_libraries(reinit PRIVATE reinit_cli)
target_compile_options(reinit PRIVATE ${REINIT_WARNINGS})

# ---- the Python package: python/reinit (pure Python) beside the extension reinit._core, in
# BUILD/python; `PYTHONPATH=BUILD/python python3 -c "import reinit"` (README, docs/python.md)
if(REINIT_BUILD_PYTHON)
  # Debian's Python (its numpy, pandas, xarray), not another one first on PATH
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(reinit_python MODULE NO_EXTRAS python/module.cpp)
  set_target_properties(reinit_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/reinit)
  target_link_libraries(reinit_python PRIVATE reinit_cli)
  target_compile_options(reinit_python PRIVATE ${REINIT_WARNINGS})
  file(GLOB REINIT_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/reinit/*.py)
  foreach(f ${REINIT_PY_SOURCES})
    get_filename_component(n ${f} NAME)
    add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/reinit/${n}
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${CMAKE_BINARY_DIR}/python/reinit/${n}
                       DEPENDS ${f})
    list(APPEND REINIT_PY_COPIES ${CMAKE_BINARY_DIR}/python/reinit/${n})
  endforeach()
  add_custom_target(reinit_python_files ALL DEPENDS ${REINIT_PY_COPIES})
  add_dependencies(reinit_python reinit_python_files)
endif()

if(REINIT_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  file(GLOB REINIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(reinit_tests ${REINIT_TEST_SOURCES})
  target_link_libraries(reinit_tests PRIVATE reinit_sweep reinit_optimizer Catch2::Catch2WithMain)
  target_compile_options(reinit_tests PRIVATE ${REINIT_WARNINGS})
  target_compile_definitions(reinit_tests PRIVATE
    REINIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    REINIT_BINARY="$<TARGET_FILE:reinit>")
  add_dependencies(reinit_tests reinit)
  # CTest splits names at ';': a test named with one would never run
  foreach(src ${REINIT_TEST_SOURCES})
    file(STRINGS ${src} bad REGEX "TEST_CASE\\(\"[^\"]*;")
    if(bad)
      message(FATAL_ERROR "${src}: a test name holds ';', which CTest splits (use ','): ${bad}")
    endif()
    # nor one that starts with '-': CTest passes the name to the test binary, which reads it as an option
    file(STRINGS ${src} dash REGEX "TEST_CASE\\(\"-")
    if(dash)
      message(FATAL_ERROR "${src}: a test name starts with '-', which the test binary reads as an option: ${dash}")
    endif()
  endforeach()
  # a test that cannot run here prints "reinit-test: skipped: why" (test::skip_visibly): CTest
  # lists it as skipped, never as passed
  catch_discover_tests(reinit_tests PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "reinit-test: skipped:")

  # plotting scripts, run headless on outputs the tests make with the reinit binary; and every
  # other tests/python/test_*.py, among them test_mutate.py (scripts/mutate.sh --check on this
  # tree, skipped while scripts/mutate.sh runs the suite on a mutated clone: REINIT_MUTATION)
  add_test(NAME python_plots
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_SOURCE_DIR}/tests/python -v)
  # (the sanitizer build runs the cookbook's recipes and the report pages several times slower)
  set_tests_properties(python_plots PROPERTIES TIMEOUT 1500
    ENVIRONMENT "REINIT_BINARY=$<TARGET_FILE:reinit>;MPLBACKEND=Agg;REINIT_SOURCE_DIR=${CMAKE_SOURCE_DIR};REINIT_TEST_OUTPUT=${CMAKE_BINARY_DIR}/test_output")

  # the Python package against the executable: same bits, validation, GIL, Ctrl-C, progress
  if(REINIT_BUILD_PYTHON)
    add_test(NAME python_package
             COMMAND ${Python3_EXECUTABLE} -m unittest discover -s ${CMAKE_SOURCE_DIR}/tests/python_package -v)
    set_tests_properties(python_package PROPERTIES TIMEOUT 900
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;REINIT_BINARY=$<TARGET_FILE:reinit>;MPLBACKEND=Agg;REINIT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endif()

  # no function over 80 lines in core/, sweep/, optimizer/, cli/, bench/ (issue 11)
  add_test(NAME function_length
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_function_length.py --max 80
                   core sweep optimizer cli bench
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

  # the layers of docs/architecture.md: every #include and library link obeys its table
  add_test(NAME layer_check COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_layers.py)
  # the dependency picture in docs/ is what the build gives (configures a scratch tree)
  add_test(NAME architecture_graph COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/architecture_graph.py --check)
  set_tests_properties(architecture_graph PROPERTIES TIMEOUT 300)
  # four outputs byte for byte against the recorded ones (scripts/same_bits.py says when to rerecord)
  add_test(NAME same_bits COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/same_bits.py
           $<TARGET_FILE:reinit> --compare ${CMAKE_SOURCE_DIR}/tests/data/same_bits)
  set_tests_properties(same_bits PROPERTIES TIMEOUT 300)

  # a real one-node Slurm cluster (tests/slurm/); label "slurm" runs it on its own
  if(EXISTS ${CMAKE_SOURCE_DIR}/tests/slurm/run_slurm_test.sh)
    add_test(NAME slurm_cluster COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm/run_slurm_test.sh
             $<TARGET_FILE:reinit>)
    set_tests_properties(slurm_cluster PROPERTIES LABELS slurm TIMEOUT 900 RUN_SERIAL TRUE)
  endif()
endif()

if(REINIT_BUILD_BENCH)
  file(GLOB REINIT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  foreach(src ${REINIT_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE reinit_sweep reinit_optimizer)
    target_compile_options(${name} PRIVATE ${REINIT_WARNINGS})
  endforeach()
  if(REINIT_BUILD_TESTS)
    # bench/check_recovery.py runs bench_recovery and tests the numbers of its JSON output
    set(REINIT_CHECK_RECOVERY /usr/bin/python3 ${CMAKE_SOURCE_DIR}/bench/check_recovery.py)
    # the early-exit study keeps working on a small grid with a known near miss: the
    # one-section rule (tol 0.3) must show a false recovery, the default rule (k = 2, tol 0.15) none
    add_test(NAME bench_recovery_smoke
             COMMAND ${REINIT_CHECK_RECOVERY} near_miss -- $<TARGET_FILE:bench_recovery> --strides 20 -j 2
                     ${CMAKE_SOURCE_DIR}/tests/data/recovery_smoke.json)
    set_tests_properties(bench_recovery_smoke PROPERTIES TIMEOUT 300)
    # --check fails a rule that the grid shows to be wrong (the one-section rule above) ...
    add_test(NAME bench_recovery_check_fails
             COMMAND ${REINIT_CHECK_RECOVERY} check_fails -- $<TARGET_FILE:bench_recovery> --check --rule 1,0.3
                     --strides 20 -j 2 ${CMAKE_SOURCE_DIR}/tests/data/recovery_smoke.json)
    set_tests_properties(bench_recovery_check_fails PROPERTIES TIMEOUT 300)
    # ... and the demo's own rule (tolerance 0.5, looser than the default) holds on the demo's
    # whole grid, run without early exit to 20 strides after the push
    add_test(NAME demo_early_exit_check
             COMMAND ${REINIT_CHECK_RECOVERY} check_passes -- $<TARGET_FILE:bench_recovery> --check --strides 20 -j 2
                     ${CMAKE_SOURCE_DIR}/configs/sweep_demo.json)
    set_tests_properties(demo_early_exit_check PROPERTIES TIMEOUT 600)
  endif()
endif()
