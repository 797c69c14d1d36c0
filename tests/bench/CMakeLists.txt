add_executable(bench_beam bench_beam.cc)
target_link_libraries(bench_beam PRIVATE sting::core benchmark::benchmark sting_warnings)
add_executable(bench_aero bench_aero.cc)
target_link_libraries(bench_aero PRIVATE sting::core benchmark::benchmark sting_warnings)
