# Tests of the Viewer module: tests/viewer/<part>/test_<topic>.cpp.
foreach(part model render output app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
