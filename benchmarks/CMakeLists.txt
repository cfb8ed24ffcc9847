# Benchmarks print numbers; they never assert timing. Run them with scripts/bench.sh.
add_subdirectory(clock_sync)
add_subdirectory(sim_audio)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim_video/CMakeLists.txt)
  add_subdirectory(sim_video)
endif()
