# Tests of the Audition module: tests/audition/<part>/test_<topic>.cpp.
foreach(part spectrum harmonics localization pipeline app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
