# Clock-sync accuracy under 0-20 ms jitter (a printed table) and add_sample cost (Google Benchmark).
add_executable(bench_clock_sync bench_clock_sync.cpp)
target_link_libraries(bench_clock_sync PRIVATE sigtrack::clock benchmark::benchmark)
sigtrack_project_target(bench_clock_sync)
set_target_properties(bench_clock_sync PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
