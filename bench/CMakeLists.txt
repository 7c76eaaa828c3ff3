# Google Benchmark programs. Targets are stated beside each benchmark; quote medians from
#   build/bin/<name>_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
add_executable(simulator_bench simulator_bench.cpp)
reloc_target_defaults(simulator_bench)
target_link_libraries(simulator_bench PRIVATE reloc::simulator reloc::test_support
                                              benchmark::benchmark benchmark::benchmark_main)

add_executable(detector_bench detector_bench.cpp)
reloc_target_defaults(detector_bench)
target_link_libraries(detector_bench PRIVATE reloc::detector reloc::simulator reloc::test_support
                                             benchmark::benchmark benchmark::benchmark_main)

add_executable(seif_bench seif_bench.cpp)
reloc_target_defaults(seif_bench)
target_link_libraries(seif_bench PRIVATE reloc::seif reloc::detector reloc::simulator
                                         reloc::test_support benchmark::benchmark
                                         benchmark::benchmark_main)

add_executable(relocator_bench relocator_bench.cpp)
reloc_target_defaults(relocator_bench)
target_link_libraries(relocator_bench PRIVATE reloc::relocator reloc::pipeline reloc::test_support
                                              benchmark::benchmark benchmark::benchmark_main)
