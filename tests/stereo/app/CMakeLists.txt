# sig-stereo as a process: batch, sim:, node mode (with sig-bag), calibrate, bad input.
find_package(ZLIB REQUIRED)
sigtrack_add_test(test_sig_stereo SOURCES test_sig_stereo.cpp
  DEPS sigtrack::stereo_calibration sigtrack::sim_video sigtrack::sim_truth sigtrack::eventlog
       opencv_imgcodecs ZLIB::ZLIB Boost::boost
  LABELS integration TIMEOUT 240)
foreach(tool sig-stereo sig-bag)
  if(TARGET ${tool})
    add_dependencies(test_sig_stereo ${tool})
  endif()
endforeach()
