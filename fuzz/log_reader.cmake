# The event-log reader fuzzer (eventlog area); include()d by fuzz/CMakeLists.txt.
# Run: fuzz_log_reader -max_total_time=60 CORPUS_DIR   (seeds: any .siglog / .jsonl files)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "fuzz_log_reader needs clang (libFuzzer); skipped")
  return()
endif()
add_executable(fuzz_log_reader fuzz_log_reader.cpp)
target_link_libraries(fuzz_log_reader PRIVATE sigtrack::eventlog)
sigtrack_project_target(fuzz_log_reader)
target_compile_options(fuzz_log_reader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_log_reader PRIVATE -fsanitize=fuzzer)
# Coverage feedback from inside the readers (the fuzzer's own file gets it from -fsanitize=fuzzer).
target_compile_options(sigtrack_eventlog PRIVATE -fsanitize=fuzzer-no-link)
