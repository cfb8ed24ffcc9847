# Eq. (9)-(10), segmentation, centre of gravity, triangulation on hand-made disparity maps.
sigtrack_add_test(test_stereo_column_median SOURCES test_column_median.cpp
  DEPS sigtrack::stereo_objects LABELS unit TIMEOUT 30)
