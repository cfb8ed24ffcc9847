# Tests of the Focus-of-Attention module: tests/attention/<part>/test_<topic>.cpp.
foreach(part focus timeline app scenario)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
