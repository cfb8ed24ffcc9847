# PNG files, the video writer and the X window.
sigtrack_add_module_part(viewer output
  SOURCES src/outputs.cpp
  DEPS opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs opencv_videoio opencv_highgui fmt::fmt)
