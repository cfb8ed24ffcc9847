# The event-log reader fuzzer (eventlog area); include()d by fuzz/CMakeLists.txt.
# Seeds: fuzz/corpus/fuzz_log_reader/ (small .siglog / .jsonl files).
sigtrack_add_fuzzer(fuzz_log_reader SOURCES fuzz_log_reader.cpp DEPS sigtrack::eventlog
  COVER sigtrack_eventlog)
