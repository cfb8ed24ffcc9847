# Eq. (9)-(10), segmentation, centre of gravity, triangulation on hand-made disparity maps.
sigtrack_add_test(test_stereo_column_median SOURCES test_column_median.cpp
  DEPS sigtrack::stereo_objects LABELS unit TIMEOUT 30)
# When a run stands out (issue 11): walls, people in front of them, at the border, side by side.
sigtrack_add_test(test_stereo_stands_out SOURCES test_stands_out.cpp
  DEPS sigtrack::stereo_objects LABELS unit TIMEOUT 30)
