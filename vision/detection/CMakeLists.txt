# Face detection: YuNet through cv::FaceDetectorYN, or OpenCV cascades; the box filters and the
# paper's skin-colour check. Loading the model is its only file I/O.
sigtrack_add_module_part(vision detection
  SOURCES src/face_detector.cpp src/yunet_detector.cpp src/cascade_detector.cpp
  DEPS sigtrack::config opencv_core opencv_imgproc opencv_objdetect opencv_dnn)
