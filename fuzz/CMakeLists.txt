# libFuzzer targets (clang only): configure with CXX=clang++-14 -DSIGTRACK_FUZZ=ON
# (scripts/test.sh does, with ASan+UBSan). Each fuzzer is also a ctest test (label `fuzz`) that
# runs it for SIGTRACK_FUZZ_SECONDS on its seed corpus.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "SIGTRACK_FUZZ needs clang (libFuzzer); no fuzz targets")
  return()
endif()
set(SIGTRACK_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzzer runs in the test suite")
add_custom_target(sigtrack_fuzz_all)

# sigtrack_add_fuzzer(<name> SOURCES ... DEPS ... [COVER <targets whose code should be instrumented>])
function(sigtrack_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;COVER" ${ARGN})
  if(NOT TARGET ${name})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_DEPS})
    sigtrack_project_target(${name})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endif()
  foreach(t ${ARG_COVER})
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  add_dependencies(sigtrack_fuzz_all ${name})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${corpus})
  file(GLOB seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*)
  if(seeds)
    file(COPY ${seeds} DESTINATION ${corpus})
  endif()
  add_test(NAME ${name}_run COMMAND ${name} -max_total_time=${SIGTRACK_FUZZ_SECONDS} -rss_limit_mb=2048
           -print_final_stats=1 ${corpus})
  set_tests_properties(${name}_run PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

sigtrack_add_fuzzer(fuzz_frame_decoder SOURCES fuzz_frame_decoder.cpp DEPS sigtrack::wire
  COVER sigtrack_wire)
include(${CMAKE_CURRENT_LIST_DIR}/log_reader.cmake)
