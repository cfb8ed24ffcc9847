# Tests mirror the source tree: tests/<module>/<area>/test_<topic>.cpp.
add_subdirectory(common)
add_subdirectory(sim)
foreach(module audition vision stereo speaker association attention motor viewer launch system faults)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
