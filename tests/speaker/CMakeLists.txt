# Tests of the Speaker module: tests/speaker/<part>/test_<topic>.cpp.
foreach(part vad features gmm models pipeline app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
