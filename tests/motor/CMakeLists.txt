# Tests of the Motor Control module (issue 9): tests/motor/<part>/test_<topic>.cpp.
foreach(part control plant backends app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
