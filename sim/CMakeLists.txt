# sim/: the scene simulator (issue 3) — scene files, ground truth, rendering.
# Each part is a static library sigtrack_sim_<part> (alias sigtrack::sim_<part>) with its headers
# under sim/<part>/include/sigtrack/sim/.
function(sigtrack_add_sim_part part)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sigtrack_sim_${part} STATIC ${ARG_SOURCES})
  target_include_directories(sigtrack_sim_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(sigtrack_sim_${part} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  sigtrack_project_target(sigtrack_sim_${part})
  set_target_properties(sigtrack_sim_${part} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(sigtrack::sim_${part} ALIAS sigtrack_sim_${part})
endfunction()

add_subdirectory(scene)
add_subdirectory(truth)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/audio/CMakeLists.txt)
  add_subdirectory(audio)
endif()
add_subdirectory(render)
add_subdirectory(tools)
