# Benchmarks print numbers; they never assert timing. Run them with scripts/bench.sh.
add_subdirectory(clock_sync)
add_subdirectory(sim_audio)
add_subdirectory(sim_video)
