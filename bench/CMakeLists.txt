# Google Benchmark programs. Targets are stated beside each benchmark; quote medians from
#   build/bin/simulator_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
add_executable(simulator_bench simulator_bench.cpp)
reloc_target_defaults(simulator_bench)
target_link_libraries(simulator_bench PRIVATE reloc::simulator reloc::test_support
                                              benchmark::benchmark benchmark::benchmark_main)
