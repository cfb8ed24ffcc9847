# Face identification: crops, Online LDA (Eigen), P_v (Boost.Math).
sigtrack_add_module_part(vision identification
  SOURCES src/online_lda.cpp src/face_identifier.cpp
  DEPS sigtrack::config Eigen3::Eigen opencv_core opencv_imgproc
  PRIVATE_DEPS Boost::headers)
