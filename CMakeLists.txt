cmake_minimum_required(VERSION 3.25)
project(sting VERSION 0.1.0 DESCRIPTION "Wind-tunnel sting design and analysis" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STING_BUILD_TESTS "Build the unit and command-line tests" ON)
option(STING_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STING_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(STING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STING_FUZZ "Build the libFuzzer targets (clang)" OFF)

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(Threads REQUIRED)
# The optimisers (sting optimize).
find_package(NLopt CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(sting_warnings INTERFACE)
target_compile_options(sting_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wconversion -Wno-sign-conversion $<$<BOOL:${STING_WARNINGS_AS_ERRORS}>:-Werror>
  # GCC 12 reports a false -Warray-bounds inside libstdc++'s red-black tree
  # wherever nlohmann::json objects are built from initializer lists (GCC PR
  # 107138), and a false -Wrestrict in std::string concatenation at -O3 (GCC
  # PR 105329); the sanitizer build checks bounds at run time instead.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-restrict>)
if(STING_FUZZ)
  # Coverage instrumentation for the code under test; the fuzz targets link
  # libFuzzer itself.
  target_compile_options(sting_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(STING_SANITIZE)
  target_compile_options(sting_warnings INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(sting_warnings INTERFACE -fsanitize=address,undefined)
endif()

# The shipped material library is built into the program.
file(READ ${PROJECT_SOURCE_DIR}/materials/standard.json STING_STANDARD_MATERIALS)
configure_file(src/sting/io/embedded_materials.h.in
  ${PROJECT_BINARY_DIR}/generated/sting_embedded_materials.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/materials/standard.json)

add_library(sting_core
  src/sting/model/errors.cc
  src/sting/model/units.cc
  src/sting/model/history.cc
  src/sting/beam/quadrature.cc
  src/sting/beam/beam_model.cc
  src/sting/beam/statics.cc
  src/sting/beam/weibull.cc
  src/sting/beam/rayleigh.cc
  src/sting/beam/lumping.cc
  src/sting/beam/influence.cc
  src/sting/beam/modes.cc
  src/sting/beam/fem.cc
  src/sting/aero/aero_system.cc
  src/sting/aero/static_aeroelastic.cc
  src/sting/dynamics/transient.cc
  src/sting/dynamics/transient_run.cc
  src/sting/dynamics/transient_failure.cc
  src/sting/dynamics/aeroelastic.cc
  src/sting/io/json_reader.cc
  src/sting/io/input_file.cc
  src/sting/io/problem_reader.cc
  src/sting/io/csv_reader.cc
  src/sting/io/aero_reader.cc
  src/sting/io/simulation_reader.cc
  src/sting/io/optimize_reader.cc
  src/sting/io/weibull_reader.cc
  src/sting/io/weibull_results.cc
  src/sting/identify/weibull_estimate.cc
  src/sting/io/identify_reader.cc
  src/sting/io/identify_results.cc
  src/sting/io/study_reader.cc
  src/sting/io/study_results.cc
  src/sting/study/analyses.cc
  src/sting/study/study.cc
  src/sting/identify/identify.cc
  src/sting/io/atomic_file.cc
  src/sting/io/results.cc
  src/sting/io/plot.cc
  src/sting/io/modes_results.cc
  src/sting/io/aero_results.cc
  src/sting/io/aeroelastic_results.cc
  src/sting/io/transient_results.cc
  src/sting/io/optimize_results.cc
  src/sting/optimize/evaluator.cc
  src/sting/optimize/optimizer.cc
  src/sting/optimize/sensitivities.cc
  src/sting/optimize/failure_constraint.cc
)
add_library(sting::core ALIAS sting_core)
target_include_directories(sting_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(sting_core PUBLIC JSON_DIAGNOSTICS=1)
target_link_libraries(sting_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE NLopt::nlopt PkgConfig::IPOPT Threads::Threads sting_warnings)

add_executable(sting_cli
  cli/main.cc
  cli/common.cc
  cli/cmd_check.cc
  cli/cmd_static.cc
  cli/cmd_influence.cc
  cli/cmd_modes.cc
  cli/cmd_divergence.cc
  cli/cmd_aeroelastic.cc
  cli/cmd_trim.cc
  cli/cmd_simulate.cc
  cli/cmd_optimize.cc
  cli/cmd_identify.cc
  cli/cmd_study.cc
  cli/cmd_weibull.cc
)
set_target_properties(sting_cli PROPERTIES OUTPUT_NAME sting
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(sting_cli PRIVATE sting::core CLI11::CLI11 sting_warnings)

if(STING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(STING_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(STING_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(tests/bench)
endif()
