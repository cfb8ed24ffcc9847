# System tests (issue 11): the whole system end to end, recording a live session and replaying it.
#   recording/  the recorder decorators (common sources/recorder.hpp), unit
#   e2e/        whole-system runs (scripts/demo.sh, record.sh, replay.sh) on the bundled scenes,
#               e2e + long
function(sigtrack_add_system_test name)
  sigtrack_add_test(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endfunction()

sigtrack_add_system_test(test_system_recorder SOURCES recording/test_recorder.cpp
  DEPS sigtrack::video_sources PkgConfig::SNDFILE LABELS unit TIMEOUT 60)

# A test of the whole system: every node and tool built first (its scripts run them).
function(sigtrack_add_whole_system_test name source)
  sigtrack_add_system_test(${name} SOURCES ${source}
    DEPS Boost::boost nlohmann_json::nlohmann_json ${ARGN})
  foreach(t sig-sound sig-face sig-speaker sig-stereo sig-association sig-attention sig-motor
      sig-viewer sig-bag sig-scene sig-score)
    if(TARGET ${t})
      add_dependencies(${name} ${t})
    endif()
  endforeach()
endfunction()

sigtrack_add_whole_system_test(test_system_record_replay e2e/test_record_replay.cpp
  PkgConfig::SNDFILE LABELS "e2e;long" TIMEOUT 420)
sigtrack_add_whole_system_test(test_system_paper2_scenario e2e/test_paper2_scenario.cpp
  LABELS "e2e;long" TIMEOUT 420)
sigtrack_add_whole_system_test(test_system_paper1_scenarios e2e/test_paper1_scenarios.cpp
  LABELS "e2e;long" TIMEOUT 900)
# The whole-system runs are real-time on 2 cores: never two at once.
set_tests_properties(test_system_record_replay test_system_paper2_scenario
  test_system_paper1_scenarios PROPERTIES RESOURCE_LOCK whole_system)
