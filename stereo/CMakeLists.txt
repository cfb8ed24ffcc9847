# stereo/: the Stereo Vision module, sig-stereo (issue 7; paper 2 §3.4).
# Each part is a static library sigtrack_stereo_<part> (alias sigtrack::stereo_<part>) with its
# headers under stereo/<part>/include/sigtrack/stereo/; sigtrack::stereo is all of them.
#   core          the types the parts hand each other (header only)
#   calibration   chessboard calibration, the calibration file, rectification, the affine fallback
#   disparity     rectified pair in, masked disparity map out (StereoBM or StereoSGBM)
#   objects       column median (Eq. 9-10), lengthwise segments, centre of gravity, triangulation
#   pipeline      frame pairs in, StereoFrame events out
#   app           the sig-stereo executable

# Stereo needs OpenCV's calib3d (matchers, calibration, rectification) and features2d (the affine
# fallback's feature matches) beyond what common/ asks for; both are in libopencv-dev.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
set(SIGTRACK_STEREO_OPENCV opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
  opencv_features2d)

sigtrack_add_module(stereo PARTS calibration disparity objects pipeline CORE_DEPS sigtrack::geometry opencv_core)
