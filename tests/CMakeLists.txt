find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# The first Python interpreter that has `module`: the one found, else
# Debian's own (which `.ci/install-deps` gives its packages); the one found
# if neither has it.
# With SAME_VERSION, only an interpreter of the found one's major.minor
# version (which the Python module is built for).
function(sting_python_with module out)
  set(${out} ${Python3_EXECUTABLE} PARENT_SCOPE)
  set(check "import ${module}")
  if(ARGN STREQUAL "SAME_VERSION")
    set(check "${check}; import sys; sys.exit(sys.version_info[:2] != (${Python3_VERSION_MAJOR}, ${Python3_VERSION_MINOR}))")
  endif()
  foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "${check}" RESULT_VARIABLE missing
                    OUTPUT_QUIET ERROR_QUIET)
    if(missing EQUAL 0)
      set(${out} ${candidate} PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()
# The schema checks use an independent validator, python3-jsonschema.
sting_python_with(jsonschema STING_SCHEMA_PYTHON)
sting_python_with(pandas STING_PANDAS_PYTHON)
sting_python_with(pandas STING_WALKTHROUGH_PYTHON SAME_VERSION)

function(sting_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sting::sting Boost::headers GTest::gtest GTest::gtest_main sting_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    STING_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STING_BINARY="$<TARGET_FILE:sting_cli>"
    STING_PROJECT_VERSION="${PROJECT_VERSION}"
    STING_SCHEMA_PYTHON="${STING_SCHEMA_PYTHON}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # The tests share one precompiled header (the library's heavy headers and
  # GoogleTest), made by the first of them.
  if(STING_PCH)
    if(NOT TARGET units_test OR name STREQUAL "units_test")
      target_precompile_headers(${name} PRIVATE ${STING_PCH_HEADERS} <gtest/gtest.h>)
    else()
      target_precompile_headers(${name} REUSE_FROM units_test)
    endif()
  endif()
endfunction()

sting_test(units_test model/units_test.cc core/enum_names_test.cc core/random_test.cc
  core/hermite_test.cc core/sha256_test.cc core/parallel_test.cc)
sting_test(history_test model/history_test.cc)
sting_test(aero_test aero/aero_test.cc)
sting_test(transient_test dynamics/transient_test.cc dynamics/massless_test.cc
  dynamics/frequency_test.cc dynamics/plunge_test.cc dynamics/friction_events_test.cc)
sting_test(aeroelastic_test dynamics/aeroelastic_test.cc)
sting_test(quadrature_test beam/quadrature_test.cc)
sting_test(statics_test beam/statics_test.cc)
sting_test(rayleigh_test beam/rayleigh_test.cc)
sting_test(lumping_test beam/lumping_test.cc)
sting_test(influence_test beam/influence_test.cc)
sting_test(modes_test beam/modes_test.cc)
sting_test(weibull_test beam/weibull_test.cc identify/weibull_estimate_test.cc)
sting_test(problem_reader_test io/problem_reader_test.cc io/input_limits_test.cc)
sting_test(csv_reader_test io/csv_reader_test.cc)
sting_test(optimize_test optimize/optimize_test.cc optimize/failure_constraint_test.cc
  optimize/nlopt_solve_test.cc)
sting_test(identify_test identify/identify_test.cc)
sting_test(study_test study/study_test.cc)
add_dependencies(identify_test sting_cli)
sting_test(cli_test cli/cli_test.cc cli/validation_test.cc cli/problems_test.cc cli/modes_cli_test.cc
  cli/aero_cli_test.cc cli/simulate_cli_test.cc cli/transient_cli_test.cc cli/optimize_cli_test.cc
  cli/identify_cli_test.cc cli/study_cli_test.cc cli/aeroelastic_cli_test.cc cli/weibull_cli_test.cc
  cli/tutorial_test.cc cli/slurm_cli_test.cc)
add_dependencies(cli_test sting_cli)

# The fuzz corpora replayed as ordinary tests (tests/fuzz/run.sh fuzzes).
foreach(target problem_reader units csv identify study)
  add_executable(replay_${target} fuzz/fuzz_${target}.cc fuzz/replay_main.cc)
  target_link_libraries(replay_${target} PRIVATE sting::sting sting_warnings)
  add_test(NAME fuzz_corpus_${target}
           COMMAND replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
endforeach()

# The architecture: no include goes up the layers (the build runs the same
# check), the documentation's links and paths resolve, and no function in
# src/ or cli/ is longer than 120 lines.
add_test(NAME layers
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
# Every CSV the program writes, read with Python's csv module: unique
# headers in one style, numbers in the numeric columns.
add_test(NAME csv_conventions
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_csv.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:sting_cli>)
set_tests_properties(csv_conventions PROPERTIES LABELS docs)
add_test(NAME schema_shipped
         COMMAND ${STING_SCHEMA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_schema.py shipped
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:sting_cli>)
# The cookbook's scripts (docs/cookbook.md), run as a reader runs them, from
# the repository root; exit status 77 is a skip (pandas or GNU parallel
# missing). identify_seeds.py runs one short fit (its default takes a minute).
set(STING_COOKBOOK ${PROJECT_SOURCE_DIR}/examples/cookbook)
add_test(NAME cookbook_ci_gate COMMAND sh ${STING_COOKBOOK}/ci_gate.sh)
add_test(NAME cookbook_parallel_trims COMMAND sh ${STING_COOKBOOK}/parallel_trims.sh)
# The GNU parallel recipe for a study's shards, merged: equal to one run
# (into a folder whose name holds a space, a quote and a #).
add_test(NAME cookbook_study_shards_parallel
         COMMAND sh -c [[d=$(mktemp -d) && sh "$0" "" "$d/o'neil #1" 4 && "$STING" study examples/guide/lhs_radii.study.json --out "$d/l" --quiet && cmp "$d/o'neil #1/results.csv" "$d/l/results.csv"; s=$?; rm -rf "$d"; exit $s]]
                 ${STING_COOKBOOK}/study_shards_parallel.sh)
add_test(NAME cookbook_results_to_pandas
         COMMAND ${STING_PANDAS_PYTHON} ${STING_COOKBOOK}/results_to_pandas.py)
add_test(NAME cookbook_identify_seeds
         COMMAND ${Python3_EXECUTABLE} ${STING_COOKBOOK}/identify_seeds.py --starts 2 --seeds 1)
set_tests_properties(cookbook_ci_gate cookbook_parallel_trims cookbook_study_shards_parallel
                     cookbook_results_to_pandas cookbook_identify_seeds PROPERTIES
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} SKIP_RETURN_CODE 77
                     ENVIRONMENT "STING=$<TARGET_FILE:sting_cli>" LABELS docs)
# The Python module against the program (tests/python, pytest).
if(sting_python_module)
  sting_python_with(pytest STING_PYTEST_PYTHON SAME_VERSION)
  add_test(NAME python_module
           COMMAND ${STING_PYTEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;STING=$<TARGET_FILE:sting_cli>")
  # The walkthrough, headless (77: pandas or matplotlib missing, a skip).
  add_test(NAME python_walkthrough
           COMMAND ${STING_WALKTHROUGH_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/walkthrough.py)
  set_tests_properties(python_walkthrough PROPERTIES LABELS python SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()
# `sting study --slurm` on a real one-node Slurm that the script starts (as
# root, with slurm-wlm and munge; 77, a skip, where Slurm cannot start).
add_test(NAME cluster_slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_study.sh $<TARGET_FILE:sting_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_slurm PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 900)
add_test(NAME docs_links
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_links.py ${PROJECT_SOURCE_DIR})
add_test(NAME function_lengths
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/function_lengths.py --max 120 src cli
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
