# End-to-end tests of the sig-viewer executable: offline rendering of a small event log, and a
# live (headless) run with SIGUSR1.
foreach(t offline_render live_headless)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.cpp)
    sigtrack_add_test(test_viewer_${t} SOURCES test_${t}.cpp
      DEPS sigtrack::viewer_core sigtrack::eventlog sigtrack::node Boost::boost opencv_videoio opencv_imgcodecs
      LABELS integration TIMEOUT 120)
    if(TARGET sig-viewer)
      add_dependencies(test_viewer_${t} sig-viewer)
    endif()
  endif()
endforeach()
