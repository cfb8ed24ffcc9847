# The output part: PNG files and video writers (which FOURCC works with Debian's OpenCV 4.6), and
# the highgui window under a virtual X server (Xvfb, installed by scripts/setup.sh), screenshot
# taken through Xlib.
sigtrack_add_test(test_viewer_video SOURCES test_video.cpp
  DEPS sigtrack::viewer_output opencv_videoio opencv_imgcodecs LABELS unit TIMEOUT 60)
find_package(X11)
if(X11_FOUND)
  sigtrack_add_test(test_viewer_window SOURCES test_window_xvfb.cpp x_screenshot.cpp
    DEPS sigtrack::viewer_output sigtrack::viewer_render opencv_imgcodecs ${X11_LIBRARIES}
    LABELS integration TIMEOUT 60)
  target_include_directories(test_viewer_window PRIVATE ${X11_INCLUDE_DIR})
endif()
