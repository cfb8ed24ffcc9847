# DM_2D -> DM_1D by the column median (paper 2, Eq. 9-10), runs of similar disparity, the centre
# of gravity of each lengthwise object, triangulation (Z = f·B/d).
sigtrack_add_module_part(stereo objects
  SOURCES src/objects.cpp
  DEPS sigtrack::config sigtrack::geometry opencv_core
  PRIVATE_DEPS fmt::fmt)
