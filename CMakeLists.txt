cmake_minimum_required(VERSION 3.25)
project(sting VERSION 0.1.0 DESCRIPTION "Wind-tunnel sting design and analysis" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# A static library's files need not wait for the libraries it links: the
# layers compile side by side (only the program's link waits for them).
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STING_BUILD_TESTS "Build the unit and command-line tests" ON)
option(STING_BUILD_EXAMPLES "Build the example programs (each also a test)" ON)
option(STING_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(STING_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(STING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STING_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(STING_PCH "Precompile the third-party headers most files parse (nlohmann-json, Eigen, fmt, CLI11, GoogleTest)" ON)
option(STING_UNITY_BUILD "Compile the library and the program in batches of files (faster clean builds; off for editing)" ON)
option(STING_CHECK_LAYERS "Fail the build on an include that goes up the layers (needs Python 3)" ON)

set(STING_PYTHON AUTO CACHE STRING
  "Build the Python module (src/python/): ON, OFF, or AUTO (on where pybind11 and the Python headers are found)")
set_property(CACHE STING_PYTHON PROPERTY STRINGS AUTO ON OFF)
# The libraries go into the Python module too, a shared object: position-
# independent code always, so that turning the module on or off rebuilds
# nothing (the program is a position-independent executable anyway).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Header-only: Boost.Odeint integrates the transient; the tests use
# Boost.Math's quadrature as an independent reference.
find_package(Boost 1.74 REQUIRED)
# The optimisers (sting optimize, sting identify).
find_package(NLopt CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
if(STING_CHECK_LAYERS OR STING_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
endif()
set(sting_python_module OFF)
if(NOT STING_PYTHON STREQUAL "OFF")
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_Development.Module_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python3_Development.Module_FOUND AND pybind11_FOUND)
    set(sting_python_module ON)
  elseif(STING_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "STING_PYTHON=ON needs pybind11 and the Python headers (apt-get install pybind11-dev python3-dev)")
  else()
    message(STATUS "The Python module is not built: pybind11 or the Python headers are missing")
  endif()
endif()

add_library(sting_warnings INTERFACE)
target_compile_options(sting_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wconversion -Wno-sign-conversion $<$<BOOL:${STING_WARNINGS_AS_ERRORS}>:-Werror>
  # GCC 12 reports a false -Warray-bounds inside libstdc++'s red-black tree
  # wherever nlohmann::json objects are built from initializer lists (GCC PR
  # 107138), and a false -Wrestrict in std::string concatenation at -O3 (GCC
  # PR 105329), and a false -Wstringop-overflow in std::string's _M_replace
  # that the precompiled header exposes; the sanitizer build checks bounds at
  # run time instead.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-restrict -Wno-stringop-overflow>)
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
# So are the JSON Schemas of the problem and study files (`sting schema`).
file(READ ${PROJECT_SOURCE_DIR}/docs/schema/problem.schema.json STING_PROBLEM_SCHEMA)
file(READ ${PROJECT_SOURCE_DIR}/docs/schema/study.schema.json STING_STUDY_SCHEMA)
configure_file(src/sting/io/embedded_schemas.h.in
  ${PROJECT_BINARY_DIR}/generated/sting_embedded_schemas.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/docs/schema/problem.schema.json ${PROJECT_SOURCE_DIR}/docs/schema/study.schema.json)

# The library, one static target per layer (README.md, "Development"), lowest
# first; each links the one below it, so a layer sees its own headers and
# those below. tests/tools/check_layers.py fails the build on an include that
# goes up.
function(sting_layer layer below)
  add_library(sting_${layer} STATIC ${ARGN})
  add_library(sting::${layer} ALIAS sting_${layer})
  target_compile_features(sting_${layer} PUBLIC cxx_std_20)
  if(below)
    target_link_libraries(sting_${layer} PUBLIC sting::${below})
  endif()
  # The warnings (and sanitizer flags) apply to this build, not to a
  # project that links the installed library.
  target_link_libraries(sting_${layer} PRIVATE $<BUILD_INTERFACE:sting_warnings>)
  set_target_properties(sting_${layer} PROPERTIES EXPORT_NAME ${layer})
  set_target_properties(sting_${layer} PROPERTIES UNITY_BUILD ${STING_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
  # One precompiled header serves every layer from model up (they share
  # their flags); core, below nlohmann-json and Eigen, has a few small files.
  if(STING_PCH AND NOT layer STREQUAL "core")
    if(layer STREQUAL "model")
      target_precompile_headers(sting_model PRIVATE ${STING_PCH_HEADERS})
    else()
      target_precompile_headers(sting_${layer} REUSE_FROM sting_model)
    endif()
  endif()
endfunction()
# The heavy headers most files include, parsed once per build instead of
# once per file.
set(STING_PCH_HEADERS <algorithm> <cmath> <functional> <optional> <string> <vector>
  <fmt/format.h> <nlohmann/json.hpp> <Eigen/Dense>)

# The program's version and commit (core/version.h), written at every build.
set(STING_VERSION_SOURCE ${PROJECT_BINARY_DIR}/generated/sting_version.cc)
add_custom_target(sting_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${STING_VERSION_SOURCE} -P ${PROJECT_SOURCE_DIR}/src/sting/core/version.cmake
  BYPRODUCTS ${STING_VERSION_SOURCE}
  COMMENT "Recording the program's version and commit"
  VERBATIM)

sting_layer(core ""
  src/sting/core/errors.cc
  src/sting/core/parallel.cc
  src/sting/core/process.cc
  src/sting/core/progress.cc
  src/sting/core/random.cc
  src/sting/core/sha256.cc
  ${STING_VERSION_SOURCE}
)
set_source_files_properties(${STING_VERSION_SOURCE} PROPERTIES GENERATED ON SKIP_UNITY_BUILD_INCLUSION ON)
add_dependencies(sting_core sting_version_source)
target_include_directories(sting_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sting_core PUBLIC fmt::fmt Threads::Threads)

sting_layer(model core
  src/sting/model/analysis.cc
  src/sting/model/identify.cc
  src/sting/model/optimize.cc
  src/sting/model/study.cc
  src/sting/model/units.cc
  src/sting/model/history.cc
)
target_compile_definitions(sting_model PUBLIC JSON_DIAGNOSTICS=1)
# Eigen: the least-squares Fourier fit of a sampled time history.
target_link_libraries(sting_model PUBLIC nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen)

sting_layer(beam model
  src/sting/beam/quadrature.cc
  src/sting/beam/beam_model.cc
  src/sting/beam/statics.cc
  src/sting/beam/weibull.cc
  src/sting/beam/rayleigh.cc
  src/sting/beam/lumping.cc
  src/sting/beam/influence.cc
  src/sting/beam/modes.cc
  src/sting/beam/fem.cc
)
target_link_libraries(sting_beam PUBLIC Eigen3::Eigen)

sting_layer(aero beam
  src/sting/aero/aero_system.cc
  src/sting/aero/static_aeroelastic.cc
)

sting_layer(dynamics aero
  src/sting/dynamics/transient.cc
  src/sting/dynamics/transient_run.cc
  src/sting/dynamics/transient_failure.cc
  src/sting/dynamics/friction_events.cc
  src/sting/dynamics/aeroelastic.cc
)
target_link_libraries(sting_dynamics PRIVATE Boost::headers)

sting_layer(optimize dynamics
  src/sting/optimize/evaluator.cc
  src/sting/optimize/optimizer.cc
  src/sting/optimize/nlopt_solve.cc
  src/sting/optimize/sensitivities.cc
  src/sting/optimize/failure_constraint.cc
)
target_link_libraries(sting_optimize PRIVATE NLopt::nlopt ${CMAKE_DL_LIBS})
# Ipopt as a module loaded when an optimisation asks for it
# (optimize/ipopt_adapter.h), so that no command pays for loading Ipopt's
# libraries at start: beside the program in the build folder, in
# LIBDIR/sting when installed.
add_library(sting_ipopt MODULE src/sting/optimize/ipopt_module.cc)
target_include_directories(sting_ipopt PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sting_ipopt PRIVATE PkgConfig::IPOPT sting_warnings)
set_target_properties(sting_ipopt PROPERTIES PREFIX "" OUTPUT_NAME sting_ipopt
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
file(RELATIVE_PATH STING_IPOPT_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/sting)
target_compile_definitions(sting_optimize PRIVATE
  STING_IPOPT_MODULE_BUILT="$<TARGET_FILE:sting_ipopt>"
  STING_IPOPT_MODULE_FROM_BINDIR="${STING_IPOPT_FROM_BINDIR}"
  STING_IPOPT_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/sting/sting_ipopt.so")
add_dependencies(sting_optimize sting_ipopt)

sting_layer(identify optimize
  src/sting/identify/identify.cc
  src/sting/identify/weibull_estimate.cc
)

sting_layer(study identify
  src/sting/study/design.cc
  src/sting/study/records.cc
  src/sting/study/sensitivity.cc
  src/sting/study/pareto.cc
)

sting_layer(io study
  src/sting/io/json_reader.cc
  src/sting/io/input_file.cc
  src/sting/io/problem_reader.cc
  src/sting/io/csv_reader.cc
  src/sting/io/aero_reader.cc
  src/sting/io/simulation_reader.cc
  src/sting/io/optimize_reader.cc
  src/sting/io/weibull_reader.cc
  src/sting/io/weibull_results.cc
  src/sting/io/identify_reader.cc
  src/sting/io/identify_results.cc
  src/sting/io/study_reader.cc
  src/sting/io/study_results.cc
  src/sting/io/atomic_file.cc
  src/sting/io/results.cc
  src/sting/io/plot.cc
  src/sting/io/modes_results.cc
  src/sting/io/aero_results.cc
  src/sting/io/aeroelastic_results.cc
  src/sting/io/transient_results.cc
  src/sting/io/optimize_results.cc
)
target_include_directories(sting_io PRIVATE ${PROJECT_BINARY_DIR}/generated)

sting_layer(app io
  src/sting/app/analyses.cc
  src/sting/app/slurm.cc
  src/sting/app/study.cc
)

# The whole library, as the command line, the tests and the examples use it
# (and a project that installs it: find_package(sting) gives sting::sting).
add_library(sting::sting ALIAS sting_app)
set_target_properties(sting_app PROPERTIES EXPORT_NAME sting)

if(STING_CHECK_LAYERS)
  add_custom_target(sting_layers ALL
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/tools/check_layers.py ${PROJECT_SOURCE_DIR}
    COMMENT "Checking that no include goes up the layers"
    VERBATIM)
  add_dependencies(sting_core sting_layers)
endif()

# The commands and the command line (cli/run.h), for the program and the
# Python module.
add_library(sting_commands STATIC
  cli/run.cc
  cli/session.cc
  cli/common.cc
  cli/commands.cc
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
  cli/cmd_schema.cc
)
target_link_libraries(sting_commands PUBLIC sting::app CLI11::CLI11 PRIVATE sting_warnings)
target_include_directories(sting_commands PUBLIC ${PROJECT_SOURCE_DIR}/cli
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
set_target_properties(sting_commands PROPERTIES UNITY_BUILD ${STING_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
if(STING_PCH)
  target_precompile_headers(sting_commands PRIVATE ${STING_PCH_HEADERS} <CLI/CLI.hpp>)
endif()

add_executable(sting_cli cli/main.cc)
set_target_properties(sting_cli PROPERTIES OUTPUT_NAME sting
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(sting_cli PRIVATE sting_commands sting_warnings)

# The Python module: build/python/sting/ is an importable package
# (PYTHONPATH=build/python), installed into site-packages under the prefix.
if(sting_python_module)
  # NO_EXTRAS: no link-time optimisation (its lto-wrapper notes would break
  # -Werror builds) and no stripping; the module is a thin layer.
  pybind11_add_module(sting_python MODULE NO_EXTRAS src/python/module.cc)
  target_link_libraries(sting_python PRIVATE sting_commands sting_warnings)
  set_target_properties(sting_python PROPERTIES OUTPUT_NAME _sting
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/sting)
  configure_file(src/python/sting/__init__.py ${PROJECT_BINARY_DIR}/python/sting/__init__.py COPYONLY)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
    OUTPUT_VARIABLE STING_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  install(TARGETS sting_python LIBRARY DESTINATION ${STING_PYTHON_SITE}/sting)
  # (Beside the extension, where its optimiser looks first.)
  install(TARGETS sting_ipopt LIBRARY DESTINATION ${STING_PYTHON_SITE}/sting)
  install(FILES src/python/sting/__init__.py DESTINATION ${STING_PYTHON_SITE}/sting)
endif()

# cmake --install: the program, the libraries and their headers, the
# material library and a CMake package, so that another project's
# find_package(sting) gives sting::sting (tests/install builds one).
install(TARGETS sting_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS sting_ipopt LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sting)
install(TARGETS sting_core sting_model sting_beam sting_aero sting_dynamics sting_optimize
                sting_identify sting_study sting_io sting_app
        EXPORT stingTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY src/sting DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES materials/standard.json DESTINATION ${CMAKE_INSTALL_DATADIR}/sting/materials)
install(FILES docs/schema/problem.schema.json docs/schema/study.schema.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sting/schema)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/sting)
set(STING_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sting)
install(EXPORT stingTargets NAMESPACE sting:: DESTINATION ${STING_CMAKE_DIR})
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/stingConfig.cmake @ONLY CONTENT [[
# find_package(sting): the sting library (sting::sting) and what it links.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 CONFIG)
find_dependency(nlohmann_json 3.11 CONFIG)
find_dependency(fmt CONFIG)
find_dependency(Threads)
find_dependency(Boost 1.74)
find_dependency(NLopt CONFIG)
include("${CMAKE_CURRENT_LIST_DIR}/stingTargets.cmake")
]])
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stingConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stingConfig.cmake ${PROJECT_BINARY_DIR}/stingConfigVersion.cmake
        DESTINATION ${STING_CMAKE_DIR})

if(STING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STING_BUILD_EXAMPLES)
  enable_testing()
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
