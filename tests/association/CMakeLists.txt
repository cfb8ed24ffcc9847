# Tests of the Association module: tests/association/<part>/test_<topic>.cpp.
foreach(part intake formation fusion engine replay app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
