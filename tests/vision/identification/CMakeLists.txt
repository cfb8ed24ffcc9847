# Tests of vision/identification: Online LDA against textbook Fisherfaces and against its own
# batch model, P_v against hand and table values, alignment, and accuracy on the ORL faces
# (images 1-5 enrol, 6-10 test) next to OpenCV's recognizers (contrib `face`).
find_package(OpenCV REQUIRED COMPONENTS face)
sigtrack_add_vision_test(test_vision_online_lda SOURCES test_online_lda.cpp
  DEPS sigtrack::vision_identification LABELS unit TIMEOUT 60)
sigtrack_add_vision_test(test_vision_identifier SOURCES test_identifier.cpp
  DEPS sigtrack::vision_identification LABELS unit TIMEOUT 60)
sigtrack_add_vision_test(test_vision_orl_accuracy SOURCES test_orl_accuracy.cpp
  DEPS sigtrack::vision_pipeline sigtrack::sim_scene opencv_face opencv_imgcodecs
  LABELS unit TIMEOUT 300)
