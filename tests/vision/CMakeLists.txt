# Tests of the Vision module: tests/vision/<part>/test_<topic>.cpp. Real data: the ORL faces
# (../shared/data/orl_faces, $SIG_DATA_DIR), the YuNet model (../shared/models) and the cascades
# of opencv-data; a test whose data is missing fails naming it.
# sigtrack_add_test with the shared test helpers (tests/support, tests/vision/support) on the
# include path.
function(sigtrack_add_vision_test name)
  sigtrack_add_test(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support
                                             ${PROJECT_SOURCE_DIR}/tests/support)
endfunction()

foreach(part identification detection localization facedb pipeline app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
