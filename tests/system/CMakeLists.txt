# System tests (issue 11): recording a live session and replaying it.
#   recording/  the recorder decorators (common sources/recorder.hpp), unit
#   e2e/        scripts/record.sh + scripts/replay.sh on a bundled scene, all nodes, e2e + long
function(sigtrack_add_system_test name)
  sigtrack_add_test(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endfunction()

sigtrack_add_system_test(test_system_recorder SOURCES recording/test_recorder.cpp
  DEPS sigtrack::sources PkgConfig::SNDFILE LABELS unit TIMEOUT 60)

sigtrack_add_system_test(test_system_record_replay SOURCES e2e/test_record_replay.cpp
  DEPS Boost::boost nlohmann_json::nlohmann_json PkgConfig::SNDFILE LABELS "e2e;long" TIMEOUT 420)
foreach(t sig-sound sig-face sig-speaker sig-stereo sig-association sig-attention sig-motor
    sig-viewer sig-bag sig-scene sig-score)
  if(TARGET ${t})
    add_dependencies(test_system_record_replay ${t})
  endif()
endforeach()

sigtrack_add_system_test(test_system_paper2_scenario SOURCES e2e/test_paper2_scenario.cpp
  DEPS Boost::boost nlohmann_json::nlohmann_json LABELS "e2e;long" TIMEOUT 420)
foreach(t sig-sound sig-face sig-speaker sig-stereo sig-association sig-attention sig-motor
    sig-viewer sig-bag sig-scene sig-score)
  if(TARGET ${t})
    add_dependencies(test_system_paper2_scenario ${t})
  endif()
endforeach()

sigtrack_add_system_test(test_system_paper1_scenarios SOURCES e2e/test_paper1_scenarios.cpp
  DEPS Boost::boost nlohmann_json::nlohmann_json LABELS "e2e;long" TIMEOUT 900)
foreach(t sig-sound sig-face sig-speaker sig-stereo sig-association sig-attention sig-motor
    sig-viewer sig-bag sig-scene sig-score)
  if(TARGET ${t})
    add_dependencies(test_system_paper1_scenarios ${t})
  endif()
endforeach()
# The whole-system runs are real-time on 2 cores: never two at once.
set_tests_properties(test_system_record_replay test_system_paper2_scenario
  test_system_paper1_scenarios PROPERTIES RESOURCE_LOCK whole_system)
