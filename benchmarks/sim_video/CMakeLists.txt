# Real-time factor of the camera and stereo renderers (sim/video) on one core.
add_executable(bench_sim_video bench_sim_video.cpp)
target_link_libraries(bench_sim_video PRIVATE sigtrack::sim_video)
sigtrack_project_target(bench_sim_video)
set_target_properties(bench_sim_video PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
target_compile_definitions(bench_sim_video PRIVATE SIGTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
