# Real-time factor of the binaural renderer (sim/audio) on one core (Google Benchmark).
add_executable(bench_sim_audio bench_sim_audio.cpp)
target_link_libraries(bench_sim_audio PRIVATE sigtrack::sim_audio benchmark::benchmark)
sigtrack_project_target(bench_sim_audio)
set_target_properties(bench_sim_audio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
