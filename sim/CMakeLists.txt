# sim/: the scene simulator (issue 3) — scene files, ground truth, rendering.
# Each part is a static library sigtrack_sim_<part> (alias sigtrack::sim_<part>) with its headers
# under sim/<part>/include/sigtrack/sim/.

# In dependency order: a part may use only the parts before it. The live source, the scorer and
# the events part are optional while they are being built.
foreach(part scene truth audio score events video render live tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
