# End-to-end tests of the sig-sound executable (issue 4, "Accuracy" and "Bad input"): scenes
# rendered with sim/audio (crossed head models, rooms, noise, motor noise), the real binary run in
# batch mode on the WAVs, its events scored against the rendering's truth.
add_library(sigtrack_test_sound_scenes STATIC sound_scenes.cpp)
target_link_libraries(sigtrack_test_sound_scenes PUBLIC sigtrack::sim_audio sigtrack::eventlog
  PkgConfig::SNDFILE Boost::boost fmt::fmt)
sigtrack_project_target(sigtrack_test_sound_scenes)

function(sigtrack_sound_app_test name source timeout)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    return()
  endif()
  sigtrack_add_test(${name} SOURCES ${source} DEPS sigtrack_test_sound_scenes
    LABELS integration TIMEOUT ${timeout})
  if(TARGET sig-sound)
    add_dependencies(${name} sig-sound)
  endif()
endfunction()

sigtrack_sound_app_test(test_sound_bad_input test_bad_input.cpp 60)
sigtrack_sound_app_test(test_sound_accuracy_one_talker test_accuracy_one_talker.cpp 240)
sigtrack_sound_app_test(test_sound_two_talkers test_two_talkers.cpp 180)
sigtrack_sound_app_test(test_sound_f0_in_room test_f0_in_room.cpp 180)
sigtrack_sound_app_test(test_sound_false_events test_false_events.cpp 120)
sigtrack_sound_app_test(test_sound_motor_noise test_motor_noise.cpp 180)
# The harness itself (scorer, voicing rule, rendered truth), without sig-sound.
sigtrack_add_test(test_sound_scenes SOURCES test_sound_scenes.cpp DEPS sigtrack_test_sound_scenes
  LABELS unit TIMEOUT 60)
# sig-sound on the simulator's live source (sim:), closed loop replayed from a motor log.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_live_sim.cpp)
  sigtrack_add_test(test_sound_live_sim SOURCES test_live_sim.cpp
    DEPS sigtrack_test_sound_scenes sigtrack::sim_render LABELS integration TIMEOUT 120)
  if(TARGET sig-sound)
    add_dependencies(test_sound_live_sim sig-sound)
  endif()
endif()
