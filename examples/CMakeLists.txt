# Each example is a small program against the library (sting::sting) and is also a test.
add_executable(example_tapered_sting tapered_sting.cc)
target_link_libraries(example_tapered_sting PRIVATE sting::sting sting_warnings)
add_test(NAME example_tapered_sting COMMAND example_tapered_sting)

add_executable(example_table2 table2.cc)
target_link_libraries(example_table2 PRIVATE sting::sting sting_warnings)
target_compile_definitions(example_table2 PRIVATE STING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME example_table2 COMMAND example_table2)

add_executable(example_integrator_accuracy integrator_accuracy.cc)
target_link_libraries(example_integrator_accuracy PRIVATE sting::sting sting_warnings)
target_compile_definitions(example_integrator_accuracy PRIVATE STING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME example_integrator_accuracy COMMAND example_integrator_accuracy)
