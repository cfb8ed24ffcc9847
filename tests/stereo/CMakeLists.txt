# Tests of the Stereo Vision module: tests/stereo/<part>/test_<topic>.cpp.
foreach(part calibration disparity objects pipeline app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
