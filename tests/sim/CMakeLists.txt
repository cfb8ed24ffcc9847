# Tests of the scene simulator: tests/sim/<part>/.
add_subdirectory(scene)
add_subdirectory(truth)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/audio/CMakeLists.txt)
  add_subdirectory(audio)
endif()
add_subdirectory(render)
