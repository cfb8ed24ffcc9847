# Tests of vision/localization: hand-computed rays, an intrinsics file with lens distortion,
# paper Eq. (4).
sigtrack_add_vision_test(test_vision_localization SOURCES test_localization.cpp
  DEPS sigtrack::vision_localization LABELS unit TIMEOUT 60)
